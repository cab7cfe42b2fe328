"""``privnav design``: the search runs on real training and real attacks, resumes, writes the front."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from privnav.config import ConfigError
from privnav.design import DesignSpace, load_design, params_of, spec_of
from privnav.hashes import make_hash

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def test_a_spec_and_its_trial_parameters_round_trip_and_stay_in_the_space():
    space = DesignSpace()
    spec = "hvline:segment=8,bin=8,grid_rows=2,grid_cols=6,band_top_pct=50,agc=1"
    assert spec_of(params_of(spec, space), space) == make_hash(spec).spec
    with pytest.raises(ValueError, match="not in the search space"):
        params_of("hvline:segment=8,bin=2", space)  # bin 2 is not a choice
    with pytest.raises(ValueError, match="not in the search space"):
        params_of("random-circles", space)


def test_design_configs_are_checked_before_anything_runs(tmp_path: Path):
    design = load_design(CONFIGS / "design.yaml")
    assert design.trials >= 40 and design.train_config(design.references[0]).algo == "dagger"
    with pytest.raises(ConfigError, match=r"trails.*valid keys"):
        load_design(CONFIGS / "design.yaml", ["trails=3"])
    with pytest.raises(ConfigError, match="not in the search space"):
        load_design(CONFIGS / "design.yaml", ["enqueue=['patch:bin=2']"])


def test_the_smoke_design_runs_resumes_and_writes_the_front(tmp_path: Path):
    pytest.importorskip("optuna")
    from privnav.design import run_design

    config = load_design(CONFIGS / "design-smoke.yaml")
    root = run_design(config, tmp_path, report=lambda _: None)
    front = json.loads((root / "front.json").read_text())
    assert front["completed"] >= 3 and front["objectives"] == [
        "utility",
        "room_reid",
        "inversion_db",
    ]
    first = front["candidates"]
    # the enqueued hash went first, and every candidate is a real run and a real attack
    assert make_hash(config.enqueue[0]).spec in {c["spec"] for c in first}
    for c in first:
        run = root / c["run"]
        assert (run / "validation.csv").is_file() and (run / "dagger.csv").is_file()
        assert 0.0 <= c["utility"] <= 1.0 and 0.0 <= c["room_reid"] <= 1.0
        assert c["room_reid_chance"] == 0.5  # 2 validation rooms of the privacy dataset
    assert any(c["pareto"] for c in first)
    assert [r["spec"] for r in front["references"]] == ["none:height=16,width=16"]
    assert (root / "front.png").stat().st_size > 10_000 and "**front**" in (
        root / "front.md"
    ).read_text()

    # more trials: the search goes on from where it stopped, retraining nothing
    stamps = {c["run"]: (root / c["run"] / "model.zip").stat().st_mtime_ns for c in first}
    more = load_design(CONFIGS / "design-smoke.yaml", [f"trials={front['completed'] + 1}"])
    run_design(more, tmp_path, report=lambda _: None)
    again = json.loads((root / "front.json").read_text())
    assert again["completed"] >= front["completed"] + 1
    assert stamps == {run: (root / run / "model.zip").stat().st_mtime_ns for run in stamps}
    with pytest.raises(ValueError, match="different config"):
        run_design(load_design(CONFIGS / "design-smoke.yaml", ["seed=5"]), tmp_path)

    # the front of a study as it stands, without new trials (also while a search runs)
    from privnav.cli import main

    (root / "front.json").unlink()
    args = ["design", str(CONFIGS / "design-smoke.yaml"), "--out", str(tmp_path), "--front-only"]
    assert main([*args, "--set", f"trials={again['completed']}"]) == 0
    assert json.loads((root / "front.json").read_text())["completed"] == again["completed"]
    assert main(["design", str(CONFIGS / "design-smoke.yaml"), "--out", str(tmp_path / "x"),
                 "--front-only"]) == 2  # fmt: skip
