from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from gymnasium import spaces

from privnav.config import ConfigError, from_mapping
from privnav.envs import RoomLoopConfig
from privnav.evaluation.evaluate import evaluate_policy
from privnav.evaluation.policies import expert_policy
from privnav.training.extractors import CifarCNN, policy_kwargs
from privnav.training.run_env import observation_shape
from privnav.training.runs import latest_checkpoint, load_model, load_run_config
from privnav.training.train import PPOConfig, RunExistsError, TrainConfig, train

SMALL_ENV = {"scene": {"camera": {"height_px": 48, "width_px": 64}}}


def tiny_config(**changes) -> TrainConfig:
    base = {
        "hash": "hline:segment=8",
        "total_steps": 128,
        "n_envs": 1,
        "vec_env": "dummy",
        "checkpoint_every": 64,
        "env": SMALL_ENV,
        "ppo": {"n_steps": 64, "batch_size": 32, "n_epochs": 1},
    }
    for key, value in changes.items():  # sections (ppo, sac, dagger) merge with the base's
        base[key] = {**base[key], **value} if isinstance(value, dict) and key in base else value
    return from_mapping(TrainConfig, base)


def test_train_then_evaluate_writes_the_run_files_and_eval_schema(tmp_path: Path):
    from privnav.evaluation.evaluate import evaluate_run

    run = train(tiny_config(), tmp_path / "run")
    for name in (
        "config.yaml",
        "command.txt",
        "versions.txt",
        "model.zip",
        "training.json",
        "episodes.csv",
        "positions.csv",
    ):
        assert (run / name).is_file(), name
    assert list((run / "monitor").glob("*.monitor.csv")) and list((run / "tb").iterdir())
    assert latest_checkpoint(run)[1] == 128
    assert "git" in (run / "versions.txt").read_text()
    assert json.loads((run / "training.json").read_text())["total_steps"] == 128
    stored = yaml.safe_load((run / "config.yaml").read_text())
    assert stored["hash"] == "hline:bin=4,regions=1,segment=8" and stored["ppo"]["n_steps"] == 64

    evaluation = evaluate_run(run, n_starts=2, max_steps=30)
    report = json.loads((run / "eval.json").read_text())
    assert set(report) >= {
        "success",
        "n_starts",
        "laps_completed",
        "mean_coverage",
        "max_abs_cte_m",
        "collisions",
        "starts",
        "hash",
    }
    assert report["n_starts"] == 2 and report["hash"] == "hline:bin=4,regions=1,segment=8"
    for start in report["starts"]:
        assert set(start) == {
            "start",
            "lap_completed",
            "max_abs_cte_m",
            "collisions",
            "hit",
            "coverage",
            "lap_time_s",
            "steps",
            "end",
            "success",
        }
        assert start["end"] in {"lap", "off-track", "collision", "time-limit"}
    assert (run / "validation.png").stat().st_size > 10_000
    assert not evaluation.success  # 128 steps of PPO do not drive a lap

    before = (run / "eval.json").read_text()
    evaluate_run(run, n_starts=1, max_steps=20, checkpoint=64)
    at_64 = json.loads((run / "eval_64.json").read_text())
    assert at_64["checkpoint_steps"] == 64 and at_64["n_starts"] == 1
    assert (run / "validation_64.png").is_file() and (run / "eval.json").read_text() == before
    with pytest.raises(FileNotFoundError, match=r"checkpoint=100 .*model_64_steps.zip"):
        evaluate_run(run, n_starts=1, checkpoint=100)


def test_the_run_config_is_the_one_source_of_hash_and_env(tmp_path: Path):
    from privnav.training.runs import load_model

    run = train(tiny_config(hash="vline:segment=8,bin=8", features="cifar"), tmp_path / "run")
    stored = load_run_config(run)
    assert stored.hash == "vline:bin=8,regions=1,segment=8"  # canonical, as config.yaml holds it
    assert yaml.safe_load((run / "config.yaml").read_text())["hash"] == stored.hash
    assert isinstance(stored.env, RoomLoopConfig) and stored.env.scene == SMALL_ENV["scene"]
    model = load_model(run)
    assert model.observation_space.shape == (1, 32, 32) == observation_shape(stored)
    assert not hasattr(model, "privnav")  # no second copy of the metadata inside model.zip


def test_an_existing_run_is_never_overwritten(tmp_path: Path):
    run = train(tiny_config(), tmp_path / "run")
    before = (run / "model.zip").read_bytes()
    with pytest.raises(RunExistsError, match="--resume"):
        train(tiny_config(seed=1), run)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(RunExistsError, match="not empty"):
        train(tiny_config(), tmp_path / "other")
    assert (run / "model.zip").read_bytes() == before
    assert (tmp_path / "other" / "notes.txt").read_text() == "mine"
    # resuming a finished run changes nothing
    train(tiny_config(), run, resume=True)
    assert (run / "model.zip").read_bytes() == before


def test_resume_after_kill_9_continues_the_step_count(tmp_path: Path):
    run = tmp_path / "run"
    config = tmp_path / "config.yaml"
    config.write_text(
        yaml.safe_dump(
            {
                "hash": "hline:segment=8",
                "total_steps": 1024,
                "n_envs": 1,
                "vec_env": "dummy",
                "checkpoint_every": 128,
                "env": SMALL_ENV,
                "ppo": {"n_steps": 128, "batch_size": 64, "n_epochs": 1},
            }
        )
    )
    command = [
        sys.executable,
        "-m",
        "privnav.cli",
        "train",
        "--config",
        str(config),
        "--out",
        str(run),
        "--no-progress",
    ]
    proc = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    deadline = time.time() + 240
    while time.time() < deadline and (latest_checkpoint(run) or (None, 0))[1] < 256:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = latest_checkpoint(run)[1]
    assert 256 <= killed_at < 1024 and not (run / "model.zip").exists()

    resumed = subprocess.run([*command, "--resume"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((run / "training.json").read_text())
    assert summary["total_steps"] == 1024 and summary["resumed_from"] == latest_checkpoint_before(
        run, killed_at
    )
    timesteps = np.loadtxt(run / "episodes.csv", delimiter=",", skiprows=1, usecols=0, ndmin=1)
    assert np.all(np.diff(timesteps) >= 0)  # rows after the checkpoint were dropped, not duplicated


def latest_checkpoint_before(run: Path, step: int) -> int:
    steps = sorted(
        int(p.name.split("_")[1]) for p in (run / "checkpoints").glob("model_*_steps.zip")
    )
    return max(s for s in steps if s <= step)


def test_the_expert_through_the_same_evaluator_succeeds():
    config = RoomLoopConfig()
    evaluation = evaluate_policy(expert_policy(config), "hline", config, n_starts=8)
    assert evaluation.success and evaluation.laps_completed == 8
    assert all(
        s.max_abs_cte_m <= 0.2 and s.lap_time_s and s.coverage == 1.0 for s in evaluation.starts
    )


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ({"totl_steps": 5}, ["unknown key", "totl_steps", "valid keys", "total_steps", "n_envs"]),
        ({"ppo": {"lr": 0.1}}, ["TrainConfig.ppo", "lr", "learning_rate"]),
        ({"total_steps": "many"}, ["total_steps", "integer", "many"]),
        ({"ppo": {"learning_rate": "fast"}}, ["learning_rate", "number", "fast"]),
        ({"vec_env": "ray"}, ["vec_env", "'subproc'", "'dummy'", "ray"]),
        ({"features": "resnet"}, ["features", "'nature'", "'cifar'", "resnet"]),
        ({"hash": "hline:bin=5"}, ["bin", "bin=5"]),
        ({"env": {"max_cte": 1.0}}, ["max_cte", "max_cte_m"]),
        ({"n_envs": 3}, ["n_steps=2048", "n_envs=3"]),
        ({"total_steps": 0}, ["TrainConfig: total_steps", "0"]),
    ],
)
def test_config_errors_name_the_key_and_list_the_valid_ones(data, words):
    with pytest.raises(ConfigError) as excinfo:
        from_mapping(TrainConfig, data)
    message = str(excinfo.value)
    assert all(word in message for word in words), message
    assert "TrainConfig: TrainConfig" not in message  # the prefix is said once


def test_a_cnn_that_does_not_fit_the_hash_fails_before_the_run_folder_is_made(tmp_path: Path):
    config = tiny_config(hash="hline:bin=16", features="nature")  # loading it is fine
    with pytest.raises(ValueError, match=r"NatureCNN.*16x16.*cifar"):
        train(config, tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_loading_a_config_imports_neither_torch_nor_sb3():
    code = (
        "import sys; from privnav.training.train_config import load_train_config; "
        "load_train_config(None, ['ppo.batch_size=256'], hash='hvline:regions=2'); "
        "print(sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_cifar_cnn_takes_16x16_hashes_that_nature_cnn_cannot():
    space = spaces.Box(0, 255, (8, 16, 16), dtype=np.uint8)
    with pytest.raises(ValueError, match=r"NatureCNN.*36x36.*cifar"):
        policy_kwargs("nature", space)
    assert policy_kwargs("cifar", space)["features_extractor_class"] is CifarCNN
    for size in (4, 16, 64, 120):
        net = CifarCNN(spaces.Box(0, 255, (2, size, size), dtype=np.uint8))
        assert net(torch.zeros(3, 2, size, size)).shape == (3, 84)
    with pytest.raises(ValueError, match="unknown features"):
        policy_kwargs("vit", space)


@pytest.mark.parametrize("channels", [1, 2, 3])
def test_the_nature_features_are_sb3s_nature_cnn_in_channels_last_memory(channels: int):
    from stable_baselines3.common.torch_layers import NatureCNN

    from privnav.training.extractors import ChannelsLastNatureCNN

    space = spaces.Box(0, 255, (channels, 64, 64), dtype=np.uint8)
    assert policy_kwargs("nature", space)["features_extractor_class"] is ChannelsLastNatureCNN
    torch.manual_seed(0)
    reference = NatureCNN(space)
    net = ChannelsLastNatureCNN(space)
    net.load_state_dict(reference.state_dict())
    first = net.cnn[0].weight
    optimiser = torch.optim.Adam(net.parameters())
    x = torch.rand(5, channels, 64, 64)
    out, expected = net(x), reference(x)
    assert net.cnn[0].weight is first  # moved in place: the optimiser still holds it
    # channels innermost, even where one channel makes the default layout channels-last too
    assert all(w.stride()[1] == 1 for w in net.cnn.parameters() if w.dim() == 4)
    torch.testing.assert_close(out, expected, rtol=1e-5, atol=1e-6)
    (out**2).sum().backward()
    (expected**2).sum().backward()
    for (name, a), b in zip(net.named_parameters(), reference.parameters(), strict=True):
        torch.testing.assert_close(a.grad, b.grad, rtol=1e-4, atol=1e-6, msg=name)
    optimiser.step()
    # and a state dict goes back into SB3's class
    NatureCNN(space).load_state_dict(net.state_dict())
    # runs saved before the extractors had a module of their own name them in policies
    from privnav.training import extractors, policies

    assert all(
        getattr(policies, name) is getattr(extractors, name)
        for name in ("CifarCNN", "HistogramCNN", "CellGridCNN", "ChannelsLastNatureCNN")
    )


def test_the_cell_grid_cnn_reads_each_cell_on_its_own_and_every_cell_the_same_way():
    from privnav.hashes.symmetry import cell_layout
    from privnav.training.extractors import CellGridCNN

    spec = "hvline:bin=8,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1,segment=4"
    layout = cell_layout(spec)
    assert layout == (3, 3, 7, 2)
    space = spaces.Box(0, 255, (126, 8, 8), dtype=np.uint8)
    net = CellGridCNN(space, layout)
    torch.manual_seed(0)
    x = torch.rand(2, 126, 8, 8)
    assert net(x).shape == (2, 256)
    index = np.arange(126).reshape(
        layout
    )  # channel ((plane * rows + row) * cols + col) * kinds + kind
    cell = torch.as_tensor(index[:, 1, 3].ravel())
    changed = x.clone()
    changed[:, cell] += 1.0
    # only the one cell's features move (before the convolutions across the grid) ...
    moved = (
        (net.cell(net.cell_inputs(changed)) - net.cell(net.cell_inputs(x))).abs().sum(dim=(0, 1))
    )
    assert moved[1, 3] > 0 and torch.count_nonzero(moved) == 1
    # ... and the same histograms in another cell give the same features there
    other = torch.as_tensor(index[:, 2, 0].ravel())
    swapped = x.clone()
    swapped[:, other] = x[:, cell]
    assert torch.allclose(
        net.cell(net.cell_inputs(swapped))[:, :, 2, 0], net.cell(net.cell_inputs(x))[:, :, 1, 3]
    )
    with pytest.raises(ValueError, match=r"layout.*126 channels.*\(3, 3, 6, 2\)"):
        CellGridCNN(space, (3, 3, 6, 2))
    with pytest.raises(ValueError, match=r"features='cells'.*grid of cells.*layout=None"):
        policy_kwargs("cells", space)
    assert policy_kwargs("cells", space, layout)["features_extractor_kwargs"] == {"layout": layout}
    with pytest.raises(ValueError, match=r"features='cells'.*grid of cells.*RawImage"):
        from_mapping(TrainConfig, {"hash": "none", "features": "cells"})


def test_ppo_defaults_are_the_thesis_settings():
    config = TrainConfig()
    assert config.total_steps == 75_000 and config.ppo.n_steps == 2048
    assert PPOConfig().batch_size == 64 and PPOConfig().learning_rate == 3e-4


def test_target_kl_and_initial_std_reach_sb3(tmp_path: Path):
    run = train(
        tiny_config(
            ppo={
                "n_steps": 64,
                "batch_size": 32,
                "n_epochs": 1,
                "target_kl": 0.01,
                "log_std_init": -1.0,
            }
        ),
        tmp_path / "run",
    )
    from privnav.training.runs import load_model

    model = load_model(run)
    assert model.target_kl == 0.01
    std = torch.exp(model.policy.log_std).detach().numpy()
    np.testing.assert_allclose(std, np.exp(-1.0), atol=0.01)  # 2 updates barely move it
    with pytest.raises(ConfigError, match="target_kl"):
        from_mapping(PPOConfig, {"target_kl": 0})


@pytest.mark.parametrize(
    ("spec", "shape"),
    [
        ("hvline:segment=8,regions=4,bin=64", (8, 4, 4)),  # more channels than its side
        ("hvline:segment=8,bin=16,grid_rows=2,grid_cols=6,band_top_pct=50", (24, 16, 16)),
    ],
)
def test_many_channel_hashes_reach_the_network_channel_first(tmp_path: Path, spec, shape):
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*channels-last.*")
        run = train(tiny_config(hash=spec, features="cifar"), tmp_path / "run")
    model = load_model(run)
    assert model.observation_space.shape == shape
    first_conv = model.policy.features_extractor.cnn[0]
    assert first_conv.in_channels == shape[0]
    # the network sees the observation as it is: channel c of the input is channel c of the hash
    obs = np.zeros((1, *shape), np.uint8)
    obs[0, shape[0] - 1] = 255  # only the last channel lit
    with torch.no_grad():
        tensor, _ = model.policy.obs_to_tensor(obs)
    assert tensor.shape == (1, *shape) and float(tensor[0, -1].min()) == 255.0
    assert float(tensor[0, :-1].max()) == 0.0


def test_a_narrower_training_lane_is_evaluated_in_the_criterions_lane():
    """A run trained in a 0.15 m lane still laps in its evaluation when it drives 0.17 m off."""
    config = RoomLoopConfig(max_cte_m=0.15)
    evaluation = evaluate_policy(expert_policy(config, offset_m=0.17), "hline", config, n_starts=2)
    assert [s.end for s in evaluation.starts] == ["lap", "lap"]
    assert all(0.15 < s.max_abs_cte_m <= 0.2 for s in evaluation.starts), evaluation.starts
    strict = dataclasses.replace(config, max_cte_m=0.1)
    narrow = evaluate_policy(
        expert_policy(strict, offset_m=0.17), "hline", strict, n_starts=1, success_cte_m=0.1
    )
    assert narrow.starts[0].end == "off-track"
