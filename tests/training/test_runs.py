from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from privnav.training.runs import (
    EPISODE_FIELDS,
    POSITION_FIELDS,
    RunExistsError,
    append_rows,
    create_run,
    default_run_name,
    find_runs,
    load_run_config,
    read_episodes,
    read_positions,
    truncate_rows,
)
from privnav.training.train_config import TrainConfig


def test_default_run_names_say_raw_for_raw_frames_and_the_hash_name_otherwise():
    assert default_run_name(TrainConfig(hash=None, seed=3)).name.startswith("raw-s3-")
    assert default_run_name(TrainConfig(hash="none:height=64,width=64")).name.startswith("raw-s0-")
    assert default_run_name(TrainConfig(hash="hvline:regions=4")).name.startswith("hvline-s0-")


def test_csv_readers_read_columns_by_name_and_truncation_drops_later_rows(tmp_path: Path):
    rows = [{"timestep": t, "env": 0, "x": 0.5 * t, "y": -t} for t in (10, 20, 30)]
    append_rows(tmp_path / "positions.csv", POSITION_FIELDS, rows[:2])
    append_rows(tmp_path / "positions.csv", POSITION_FIELDS, rows[2:])  # header written once
    positions = read_positions(tmp_path)
    np.testing.assert_array_equal(positions["timestep"], [10, 20, 30])
    np.testing.assert_allclose(positions["x"], [5.0, 10.0, 15.0])
    np.testing.assert_allclose(positions["y"], [-10, -20, -30])
    truncate_rows(tmp_path / "positions.csv", POSITION_FIELDS, 20)
    np.testing.assert_array_equal(read_positions(tmp_path)["timestep"], [10, 20])
    episode = dict.fromkeys(EPISODE_FIELDS, 1) | {"hit": "sofa", "reward": 2.5}
    append_rows(tmp_path / "episodes.csv", EPISODE_FIELDS, [episode])
    assert read_episodes(tmp_path)["reward"].tolist() == [2.5]
    assert read_episodes(tmp_path / "nowhere")["timestep"].dtype == np.int64


def test_a_run_folder_stores_the_canonical_spec_and_is_never_overwritten(tmp_path: Path):
    config = TrainConfig(hash="hline:segment=8")
    run = create_run(tmp_path / "run", config, command="privnav train")
    assert load_run_config(run) == config and load_run_config(run).hash == config.hash
    assert "hash: hline:bin=4,regions=1,segment=8" in (run / "config.yaml").read_text()
    with pytest.raises(RunExistsError, match="--resume"):
        create_run(run, config)
    assert find_runs(tmp_path) == [run]
    with pytest.raises(ValueError, match="holds no runs"):
        find_runs(run)


@pytest.mark.parametrize(
    "module", ["privnav.figures.plots", "privnav.sim", "privnav.training.train_config"]
)
def test_plots_maps_and_configs_load_without_torch_or_mujoco(module):
    code = (
        f"import sys, {module}; from privnav.sim import map_geometry, make_scene; "
        "map_geometry(make_scene('default')); "
        "print(sorted(m for m in ('mujoco', 'torch', 'stable_baselines3') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    loaded = result.stdout.strip()
    # a config names its room through privnav.envs.config, which builds nothing
    assert loaded == "[]"


def test_the_mujoco_free_map_matches_the_compiled_room():
    from privnav.sim import make_scene, map_geometry
    from privnav.sim.world import RoomSim

    scene = make_scene("default", {"person": True})
    sim = RoomSim(scene)
    compiled = {o.name for o in sim.obstacles}
    sim.close()
    geometry = map_geometry(scene)
    assert set(geometry.obstacles) == compiled | {"person"} and len(compiled) == 8
