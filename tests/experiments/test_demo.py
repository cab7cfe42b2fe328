"""The demo (a driver maps a room and drives to places; the thesis run; one report) and the
reproduce protocol, on tiny runs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from privnav.experiments.demo import DemoRoute, run_demo
from privnav.routes import drive_protocol, route_pairs, summarise, table

SMALL = {"camera": {"height_px": 48, "width_px": 64}}
CHORD = {"scene": {**SMALL, "track": {"network": "chord"}}}

TINY_THESIS = """\
name: thesis
steps: 128
seeds: [0]
parallel: 1
n_starts: 1
eval_max_steps: 20
train:
  n_envs: 1
  vec_env: dummy
  checkpoint_every: 128
  features: cifar
  ppo: {n_steps: 64, batch_size: 64, n_epochs: 1}
  env:
    scene: {camera: {height_px: 48, width_px: 64}}
runs:
  - {name: hline, hash: "hline:segment=8,bin=16"}
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    from privnav.training.train import train
    from privnav.training.train_config import load_train_config

    config = load_train_config(
        None,
        hash="hline",
        task="network",
        algo="dagger",
        total_steps=128,
        n_envs=1,
        vec_env="dummy",
        checkpoint_every=128,
        env=CHORD,
        dagger={"steps_per_round": 128, "mirror": True},
    )
    return train(config, tmp_path_factory.mktemp("runs") / "nav")


def test_the_demo_drives_to_each_place_in_turn_and_writes_one_report(run, tmp_path) -> None:
    from privnav.driver import DriverSettings, make_driver

    driver = make_driver([run], tmp_path / "driver", DriverSettings(map_side_m=0.0))
    thesis = tmp_path / "thesis.yaml"
    thesis.write_text(TINY_THESIS)
    lines: list[str] = []
    route = DemoRoute(room=2000001, start=("loop-a", 5.0), goals=("table", "desk"))
    out = run_demo(tmp_path / "demo", thesis, report=lines.append, driver=driver, route=route)
    first = json.loads((out / "navigation" / "1-to-table.json").read_text())
    second = json.loads((out / "navigation" / "2-to-desk.json").read_text())
    assert first["start"] == ["loop-a", 5.0] and first["goal"] == "table"
    # the second drive starts where the first stopped
    assert second["start"] == first["ended_on"]
    assert (out / "navigation" / "1-to-table.png").stat().st_size > 10_000
    assert any(line.startswith("  navigator [") for line in lines), lines
    # the thesis run trains beside the drives: each of its lines says whose it is
    thesis_lines = [part for line in lines if "thesis run |" in line for part in line.split("\n")]
    assert any("hline-s0" in part for part in thesis_lines), lines
    assert all(part.startswith("thesis run | ") for part in thesis_lines), thesis_lines
    assert first["said"] and all("m: " in said for said in first["said"])
    report = (out / "report.md").read_text()
    assert "## Navigation: the shipped driver in a room it never saw" in report
    assert "![to desk](navigation/2-to-desk.png)" in report
    assert "## The thesis's smallest experiment" in report
    assert re.search(r"PPO trained for 128 steps lapped [01] of 1 starts \(mean coverage", report)
    assert (
        "](thesis/figures/rewards.png)" in report and (out / "thesis/figures/rewards.png").is_file()
    )
    # the map holds hashes only: no array of it is an image of the camera's size
    import numpy as np

    with np.load(out / "navigation" / "map.npz") as data:
        assert all(data[k].shape[-2:] != (48, 64) for k in data.files)
    # again: everything is kept, nothing driven or trained twice
    again: list[str] = []
    run_demo(tmp_path / "demo", thesis, report=again.append, driver=driver, route=route)
    assert not any("driving" in line or "mapping" in line for line in again), again


def test_the_protocol_resumes_and_drives_the_same_pairs(run, tmp_path) -> None:
    from privnav.driver import DriverSettings, make_driver
    from privnav.navigation import load_network_map
    from privnav.routes import map_path

    driver = make_driver([run], tmp_path / "driver", DriverSettings(map_side_m=0.0))
    said: list[str] = []
    rows = drive_protocol(driver, tmp_path / "p", n_rooms=1, skip=0, routes=2, report=said.append)
    assert [r["pair"] for r in rows] == [0, 1] and {r["room"] for r in rows} == {2000000}
    assert said and said[0].startswith("room 2000000: ")
    network_map = load_network_map(
        map_path(tmp_path / "p" / "maps", rows[0]["label"].split(" (")[1][:-1], 2000000)
    )
    pairs = route_pairs(network_map, 2000000, 2)
    assert [(list(s), g) for s, g in pairs] == [(r["start"], r["goal"]) for r in rows]
    again = drive_protocol(driver, tmp_path / "p", n_rooms=1, skip=0, routes=2, report=said.append)
    assert again == rows and len(said) == 1  # nothing driven twice
    md = table(summarise(rows, tmp_path / "p" / "maps"))
    assert "| driver (hline:" in md and "| test | normal | 2 (1 x 1) |" in md
    with pytest.raises(ValueError, match="jobs must be >= 1; got 0"):
        drive_protocol(driver, tmp_path / "p", jobs=0)


def test_reproduce_refuses_rooms_outside_the_protocol(capsys) -> None:
    from privnav.cli import main

    assert main(["reproduce", "navigation", "--rooms", "0"]) == 2
    assert "--rooms must be in 1..48; got 0" in capsys.readouterr().err
