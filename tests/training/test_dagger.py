"""DAgger, ``init_from`` and best-model selection on validation rooms (real sim, real SB3)."""

from __future__ import annotations

import csv
import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch

from privnav.config import ConfigError, from_mapping
from privnav.envs import RandomRoomsEnv, RoomLoopConfig
from privnav.evaluation.evaluate import drive_attempt
from privnav.evaluation.policies import ExpertPolicy
from privnav.sim.rooms import room_ids
from privnav.training.model import load_init_weights
from privnav.training.policies import env_actions
from privnav.training.run_env import make_room_env
from privnav.training.runs import load_model, result_model_path
from privnav.training.train import TrainConfig, train

SMALL_ENV = {"scene": {"camera": {"height_px": 48, "width_px": 64}}}


def dagger_config(**changes) -> TrainConfig:
    base = {
        "hash": "hline:segment=8",
        "algo": "dagger",
        "total_steps": 768,
        "n_envs": 2,
        "vec_env": "dummy",
        "checkpoint_every": 10**6,
        "env": SMALL_ENV,
        # no memorisation probe unless a test asks (it drives rooms of its own)
        "dagger": {"steps_per_round": 256, "epochs": 8, "batch_size": 64, "probe_steps": 0},
    }
    base.update(changes)
    return from_mapping(TrainConfig, base)


def expert_states(config: TrainConfig, n: int = 300) -> tuple[np.ndarray, np.ndarray]:
    """Hashes and expert labels along an expert lap from a start the training never used."""
    env = make_room_env(config.hash, config.env)
    expert = ExpertPolicy(config.env)
    obs_seen, labels = [], []

    def policy(obs, info):
        action = expert(obs, info)
        obs_seen.append(obs)
        labels.append(action)
        return action

    try:
        while len(obs_seen) < n:
            drive_attempt(env, policy, {"start": 0.37, "lateral_m": 0.03})
    finally:
        env.close()
    return np.stack(obs_seen[:n]), np.stack(labels[:n])


def untrained_model(config: TrainConfig):
    """The same network with the initial weights of the run's seed."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from privnav.training.model import policy_kwargs_for
    from privnav.training.policies import POLICY_CLASSES

    venv = DummyVecEnv([lambda: make_room_env(config.hash, config.env)])
    policy = POLICY_CLASSES[config.ppo.action]
    model = PPO(policy, venv, policy_kwargs=policy_kwargs_for(config), seed=config.seed)
    venv.close()
    return model


def imitation_error(model, obs: np.ndarray, labels: np.ndarray) -> float:
    with torch.no_grad():
        tensor = model.policy.obs_to_tensor(obs)[0]
        mean = model.policy.get_distribution(tensor).distribution.mean.numpy()
    return float(np.mean((env_actions(model.policy, mean) - labels) ** 2))


@pytest.mark.parametrize("action", ["clip", "symmetric"])
def test_dagger_moves_the_policy_towards_the_expert_on_states_it_never_trained_on(
    tmp_path: Path, action: str
):
    config = dagger_config(ppo={"action": action})
    run = train(config, tmp_path / "run")
    obs, labels = expert_states(config)
    before = imitation_error(untrained_model(config), obs, labels)
    after = imitation_error(load_model(run), obs, labels)
    # measured: clip 0.23 -> 0.037, symmetric 0.053 -> 0.031 on one CPU (AVX512) and 0.053 ->
    # 0.033 on another (AVX2): it starts at half throttle, near the expert's 0.6; both end
    # within ~0.2 rms of the expert's actions (an untrained policy would stay at `before`)
    assert after < min(0.75 * before, 0.045), (before, after)
    rows = list(csv.DictReader((run / "dagger.csv").open()))
    assert [int(r["round"]) for r in rows] == [0, 1, 2]
    assert [float(r["beta"]) for r in rows] == [1.0, 0.5, 0.25]
    assert [int(r["samples"]) for r in rows] == [256, 512, 768]
    assert not (run / "dagger").exists()  # the dataset only exists to resume
    training = json.loads((run / "training.json").read_text())
    assert training["algo"] == "dagger" and training["total_steps"] == 768
    # the saved policy explores with the configured std if PPO fine-tunes it
    std = torch.exp(load_model(run).policy.log_std).detach().numpy()
    np.testing.assert_allclose(std, np.exp(config.dagger.log_std), rtol=1e-5)


def test_an_interrupted_dagger_run_resumes_with_its_dataset(tmp_path: Path, monkeypatch):
    import privnav.training.dagger as dagger_module

    real_append = dagger_module.append_rows
    calls = {"n": 0}

    def append_then_stop(path, fields, rows):
        real_append(path, fields, rows)
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt  # stopped after round 1's checkpoint

    monkeypatch.setattr(dagger_module, "append_rows", append_then_stop)
    config = dagger_config(total_steps=1024)
    with pytest.raises(KeyboardInterrupt):
        train(config, tmp_path / "run")
    assert sorted(p.name for p in (tmp_path / "run" / "dagger").iterdir()) == [
        "round_0000_256_steps.npz",
        "round_0001_512_steps.npz",
    ]
    monkeypatch.setattr(dagger_module, "append_rows", real_append)
    # a checkpoint past the last saved round (the training callback saves mid-round; a kill
    # during that round's update leaves it without the round's data): resumed from before it
    checkpoints = tmp_path / "run" / "checkpoints"
    shutil.copy(checkpoints / "model_512_steps.zip", checkpoints / "model_768_steps.zip")
    run = train(config, tmp_path / "run", resume=True)
    rows = list(csv.DictReader((run / "dagger.csv").open()))
    assert [int(r["round"]) for r in rows] == [0, 1, 2, 3]
    assert [int(r["samples"]) for r in rows] == [256, 512, 768, 1024]  # rounds 0-1 reloaded
    assert json.loads((run / "training.json").read_text())["resumed_from"] == 512


def test_init_from_copies_the_policy_weights_and_refuses_another_hash(tmp_path: Path):
    source = train(dagger_config(total_steps=256), tmp_path / "dagger")
    ppo = from_mapping(
        TrainConfig,
        {
            "hash": "hline:segment=8",
            "total_steps": 64,
            "n_envs": 1,
            "vec_env": "dummy",
            "env": SMALL_ENV,
            "init_from": str(source),
            "ppo": {"n_steps": 64, "batch_size": 64, "n_epochs": 1, "learning_rate": 1e-12},
        },
    )
    tuned = train(ppo, tmp_path / "ppo")
    plain = train(dataclasses.replace(ppo, init_from=None), tmp_path / "plain")
    expected = load_model(source).policy.state_dict()
    got = load_model(tuned).policy.state_dict()
    for name, tensor in expected.items():
        assert torch.allclose(got[name], tensor, atol=1e-6), name
    # the same PPO run without init_from keeps its own initial weights
    own = load_model(plain).policy.state_dict()
    assert not torch.allclose(own["action_net.weight"], expected["action_net.weight"], atol=1e-3)

    two_channels = dataclasses.replace(ppo, hash="hvline:segment=8")
    with pytest.raises(ValueError, match="init_from"):
        load_init_weights(load_model(plain), two_channels)
    with pytest.raises(ValueError, match="init_from"):  # refused before a folder is made
        train(two_channels, tmp_path / "refused")
    assert not (tmp_path / "refused").exists()
    missing = from_mapping(TrainConfig, {"hash": "hline", "init_from": str(tmp_path / "nothing")})
    with pytest.raises(FileNotFoundError, match="init_from"):
        train(missing, tmp_path / "never")
    assert not (tmp_path / "never").exists()


@pytest.fixture
def driven(monkeypatch) -> list[tuple[str, int]]:
    """Every (split, room id) a ``RandomRoomsEnv`` of this test resets into."""
    rooms: list[tuple[str, int]] = []
    real_reset_room = RandomRoomsEnv._reset_room

    def recording_reset_room(self, options):
        real_reset_room(self, options)
        rooms.append((self.split, self.room_id))

    monkeypatch.setattr(RandomRoomsEnv, "_reset_room", recording_reset_room)
    return rooms


def test_best_model_selection_drives_only_validation_rooms(tmp_path: Path, driven):
    config = dagger_config(total_steps=512, rooms=2, val_rooms=2, val_every=256, val_starts=1)
    run = train(config, tmp_path / "run")
    splits = {split for split, _ in driven}
    assert splits == {"train", "val"}  # training in train rooms, choosing in validation rooms
    assert {room for split, room in driven if split == "val"} == set(room_ids("val", 2))
    assert {room for split, room in driven if split == "train"} <= set(room_ids("train", 2))
    rows = list(csv.DictReader((run / "validation.csv").open()))
    assert [int(r["timestep"]) for r in rows] == [256, 512]
    assert all(int(r["attempts"]) == 2 and int(r["rooms"]) == 2 for r in rows)
    scores = [(float(r["success"]), float(r["mean_coverage"])) for r in rows]
    best_row = max(range(len(rows)), key=lambda i: (scores[i], i))
    assert rows[best_row]["best"] == "1"
    assert result_model_path(run) == run / "best_model.zip"
    # the results come from the validated checkpoint
    best = load_model(run)
    chosen = load_model(run, run / "checkpoints" / f"model_{rows[best_row]['timestep']}_steps.zip")
    for name, tensor in chosen.policy.state_dict().items():
        assert torch.equal(best.policy.state_dict()[name], tensor), name


def test_dagger_logs_its_error_in_training_and_validation_rooms_every_round(tmp_path: Path, driven):
    dagger = {"steps_per_round": 256, "epochs": 8, "batch_size": 64}
    config = dagger_config(
        total_steps=768, rooms=2, dagger={**dagger, "probe_steps": 200, "probe_rooms": 2}
    )
    run = train(config, tmp_path / "run")
    rows = list(csv.DictReader((run / "dagger.csv").open()))
    assert len(rows) == 3
    train_loss = [float(r["train_rooms_loss"]) for r in rows]
    val_loss = [float(r["val_rooms_loss"]) for r in rows]
    from privnav.training.expert import expert_states as probe_states
    from privnav.training.expert import probe_loss

    untrained = untrained_model(config).policy
    for split, losses in (("train", train_loss), ("val", val_loss)):
        before = probe_loss(untrained, probe_states(config, split, 2, 200, seed=10_000))
        # every round fits the expert far better than the untrained network (0.22 here)
        assert all(0 < loss < 0.6 * before for loss in losses), (split, losses, before)
        assert min(losses) < 0.25 * before, (split, losses, before)
    assert {room for split, room in driven if split == "val"} == set(room_ids("val", 2))
    assert {room for split, room in driven if split == "train"} <= set(room_ids("train", 2))
    # the probe never enters the dataset: 768 samples, all from the training envs
    assert int(rows[-1]["samples"]) == 768


def test_the_histogram_cnn_takes_any_side_from_4_to_64_and_many_channels():
    from gymnasium import spaces

    from privnav.training.extractors import HistogramCNN

    for shape in [(1, 64, 64), (24, 32, 32), (8, 4, 4), (24, 16, 16)]:
        net = HistogramCNN(spaces.Box(0, 255, shape, dtype=np.uint8))
        out = net(torch.zeros((3, *shape)))
        assert out.shape == (3, 256), shape
    with pytest.raises(ValueError, match="at least 4x4"):
        HistogramCNN(spaces.Box(0, 255, (1, 2, 2), dtype=np.uint8))


def test_dagger_and_room_settings_are_checked_by_name():
    with pytest.raises(ConfigError, match="algo"):
        from_mapping(TrainConfig, {"algo": "a2c"})
    with pytest.raises(ConfigError, match="rooms"):
        from_mapping(TrainConfig, {"rooms": -1})
    with pytest.raises(ConfigError, match="beta"):
        from_mapping(TrainConfig, {"dagger": {"beta": 1.5}})
    with pytest.raises(ConfigError, match=r"steer_weight must be >= 0; got -1"):
        from_mapping(TrainConfig, {"dagger": {"steer_weight": -1}})
    with pytest.raises(ConfigError, match="probe_steps"):
        from_mapping(TrainConfig, {"dagger": {"probe_steps": -1}})
    with pytest.raises(ConfigError, match="env_id"):
        from_mapping(TrainConfig, {"algo": "dagger", "env_id": "CarRacing-v3"})
    with pytest.raises(ConfigError, match=r"counterfactual.*task='network'"):
        from_mapping(TrainConfig, {"algo": "dagger", "dagger": {"counterfactual": True}})
    with pytest.raises(ConfigError, match=r"junction_starts.*task='network'"):
        from_mapping(TrainConfig, {"env": {"junction_starts": 0.5}})
    with pytest.raises(ConfigError, match=r"off_loop_share.*task='network'"):
        from_mapping(TrainConfig, {"env": {"off_loop_share": 0.75}})
    with pytest.raises(ConfigError, match=r"untaped_share.*task='network' and rooms > 0"):
        from_mapping(TrainConfig, {"task": "network", "env": {"untaped_share": 0.25}})
    assert RoomLoopConfig().max_steps == 1000


def test_junction_commands_can_be_drawn_more_often():
    from privnav.training.dagger_data import Dataset, draw_weights

    data = Dataset(8, {"hash": (1, 4, 4), "command": ()})
    data.add(
        {"hash": np.zeros((4, 1, 4, 4), np.uint8), "command": np.array([0, 0, 1, 3])},
        np.zeros((4, 2), np.float32),
    )
    assert draw_weights(data, 1.0) is None
    weights = draw_weights(data, 4.0)
    np.testing.assert_allclose(weights, [0.1, 0.1, 0.4, 0.4])


def test_full_lock_states_can_be_drawn_more_often():
    from privnav.training.dagger_data import Dataset, draw_weights

    data = Dataset(8, (1, 4, 4))
    steering = np.array([0.0, -1.0, 0.5, 1.0], np.float32)
    data.add(np.zeros((4, 1, 4, 4), np.uint8), np.stack([steering, np.full(4, 0.6)], 1))
    assert draw_weights(data, 4.0, 0.0) is None  # no command to weigh, no steering weight
    weights = draw_weights(data, 1.0, 2.0)  # odds 1, 3, 2, 3: by |steering|, not its sign
    np.testing.assert_allclose(weights, [1 / 9, 3 / 9, 2 / 9, 3 / 9])
    with_commands = Dataset(8, {"hash": (1, 4, 4), "command": ()})
    with_commands.add(
        {"hash": np.zeros((4, 1, 4, 4), np.uint8), "command": np.array([0, 0, 1, 3])},
        np.stack([steering, np.full(4, 0.6)], 1),
    )
    weights = draw_weights(with_commands, 4.0, 2.0)  # odds 1, 3, 8, 12: the two multiply
    np.testing.assert_allclose(weights, np.array([1, 3, 8, 12]) / 24)


@pytest.mark.parametrize("sparse", [False, True])
def test_counterfactual_commands_add_the_other_branch_with_its_own_label(sparse):
    from privnav.training.dagger_data import Dataset, add_alternatives

    class Expert:
        def alternatives(self, pos, yaw):
            return [(3, np.array([0.5, 0.6], np.float32))] if pos[0] > 0 else []

    data = Dataset(4, {"hash": (1, 2, 2), "command": ()}, sparse=sparse)
    observations = [
        {"hash": np.full((1, 2, 2), k, np.uint8), "command": np.int64(1)} for k in (7, 9)
    ]
    infos = [{"pos": (1.0, 0.0), "yaw": 0.0}, {"pos": (-1.0, 0.0), "yaw": 0.0}]
    add_alternatives(data, [Expert(), Expert()], observations, infos)
    assert data.size == 1  # only the first env is at a decision
    assert int(data.obs["command"][0]) == 3 and data.obs["hash"][0].max() == 7
    np.testing.assert_allclose(data.actions[0], [0.5, 0.6])
    assert int(observations[0]["command"]) == 1  # the env's own observation is untouched


def test_sparse_rows_give_back_the_dense_rows_they_were_given():
    from privnav.training.dagger_data import SparseRows

    rng = np.random.default_rng(0)
    dense = (rng.random((50, 3, 8, 8)) < 0.05) * rng.integers(1, 256, (50, 3, 8, 8))
    dense = dense.astype(np.uint8)
    dense[7] = 0  # a row with no entry at all
    rows = SparseRows((3, 8, 8))
    for chunk in np.array_split(dense, 6):
        rows.append(chunk)
    assert len(rows) == 50 and rows.nbytes < dense.nbytes / 3
    np.testing.assert_array_equal(rows[:], dense)
    np.testing.assert_array_equal(rows[7], dense[7])
    batch = rng.integers(50, size=64)
    np.testing.assert_array_equal(rows[batch], dense[batch])
    np.testing.assert_array_equal(rows[10:20], dense[10:20])
    again = SparseRows((3, 8, 8))
    again.add_saved(**rows.saved(30))
    again.append(rows)
    np.testing.assert_array_equal(again[:], np.concatenate([dense[30:], dense]))
    odd = SparseRows((3, 5))  # 15 bins: not whole 8-byte words
    odd.append(dense[:3, 0, 0, :5].reshape(1, 3, 5))
    np.testing.assert_array_equal(odd[0], dense[:3, 0, 0, :5])
    with pytest.raises(ValueError, match=r"rows must be \(n, \*\(3, 8, 8\)\); got \(3, 8, 8\)"):
        rows.append(dense[0])


@pytest.mark.parametrize("command", [False, True], ids=["cells", "cells+command"])
def test_the_update_reads_a_sparse_hash_as_the_dense_rows_give_it(command, monkeypatch):
    """The cells' first layer summed over the stored non-zero bins gives the action mean and
    the gradients of the densified rows (a layout of 2 planes, 2 x 3 cells, 2 kinds, 8 x 8)."""
    from gymnasium import spaces
    from stable_baselines3.common.policies import ActorCriticCnnPolicy, MultiInputActorCriticPolicy

    from privnav.training.dagger import _sparse_action_mean, _tensor
    from privnav.training.dagger_data import Dataset
    from privnav.training.expert import action_mean
    from privnav.training.extractors import CellGridCNN
    from privnav.training.policies import CommandCNN

    layout, shape = (2, 2, 3, 2), (24, 8, 8)
    box = spaces.Box(0, 255, shape, np.uint8)
    actions = spaces.Box(-1.0, 1.0, (2,), np.float32)
    torch.manual_seed(0)
    if command:
        space = spaces.Dict({"hash": box, "command": spaces.Discrete(4)})
        kwargs = {"cnn": "cells", "branched": True, "cnn_kwargs": {"layout": layout}}
        policy = MultiInputActorCriticPolicy(
            space,
            actions,
            lambda _: 1e-3,
            features_extractor_class=CommandCNN,
            features_extractor_kwargs=kwargs,
            net_arch=[],
        )
        data = Dataset(64, {"hash": shape, "command": ()}, sparse=True)
    else:
        policy = ActorCriticCnnPolicy(
            box,
            actions,
            lambda _: 1e-3,
            features_extractor_class=CellGridCNN,
            features_extractor_kwargs={"layout": layout},
        )
        data = Dataset(64, shape, sparse=True)
    rng = np.random.default_rng(1)
    rows = ((rng.random((40, *shape)) < 0.03) * rng.integers(1, 200, (40, *shape))).astype(np.uint8)
    rows[3] = 0  # a row without a bin
    obs = {"hash": rows, "command": rng.integers(0, 4, 40)} if command else rows
    data.add(obs, np.zeros((40, 2), np.float32))
    batch = rng.integers(40, size=32)
    sparse_mean = _sparse_action_mean(policy, data)
    assert sparse_mean is not None
    dense = action_mean(policy, _tensor(data.rows(batch)))
    dense.square().sum().backward()
    dense_grads = [p.grad.clone() for p in policy.parameters() if p.grad is not None]
    policy.zero_grad()
    sparse = sparse_mean(batch)
    sparse.square().sum().backward()
    sparse_grads = [p.grad.clone() for p in policy.parameters() if p.grad is not None]
    torch.testing.assert_close(sparse, dense, rtol=1e-5, atol=1e-6)
    assert len(sparse_grads) == len(dense_grads) > 4
    for a, b in zip(sparse_grads, dense_grads, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-5)
    assert (
        _sparse_action_mean(
            policy, Dataset(8, shape if not command else {"hash": shape, "command": ()})
        )
        is None
    )  # dense rows
    # the student's actions while collecting read the same bins (never the dense rows)
    from types import SimpleNamespace

    from privnav.training import dagger

    student, two = SimpleNamespace(policy=policy), data.rows(batch[:2])
    dense_actions = dagger._student_actions(student, two)

    def no_dense(*args):
        raise AssertionError("the sparse student densified its observations")

    monkeypatch.setattr(dagger, "action_mean", no_dense)
    np.testing.assert_allclose(
        dagger._student_actions(student, two, sparse=True), dense_actions, atol=1e-5
    )


@pytest.mark.parametrize(
    "make_optimiser",
    [
        lambda params: torch.optim.SGD(params, lr=0.5),
        lambda params: torch.optim.Adam(params, lr=0.05),  # as DAgger and SB3 build theirs
        lambda params: torch.optim.Adam(params, lr=0.05, fused=True),  # its version stays put
    ],
    ids=["sgd", "adam", "fused-adam"],
)
def test_driving_reads_the_first_layer_as_it_is_after_each_update_and_load(make_optimiser):
    """Without gradients the cells' first layer is read from a contiguous copy of its weight:
    an optimiser step and a loaded state dict must reach it, as the dense forward sees them,
    also from PyTorch's fused Adam, which updates the weight without moving its version
    counter."""
    from gymnasium import spaces

    from privnav.training.extractors import CellGridCNN

    torch.manual_seed(0)
    layout, shape = (2, 2, 3, 2), (24, 8, 8)
    net = CellGridCNN(spaces.Box(0, 255, shape, np.uint8), layout)
    other = CellGridCNN(spaces.Box(0, 255, shape, np.uint8), layout)
    rng = np.random.default_rng(2)
    rows = ((rng.random((2, *shape)) < 0.05) * rng.random((2, *shape))).astype(np.float32)
    flat = np.flatnonzero(rows)
    counts = np.bincount(flat // rows[0].size, minlength=2)
    values = torch.as_tensor(rows.reshape(-1)[flat])

    def agree() -> torch.Tensor:
        with torch.no_grad():
            sparse = net.forward_sparse(counts, flat % rows[0].size, values)
            torch.testing.assert_close(sparse, net(torch.as_tensor(rows)), rtol=1e-5, atol=1e-6)
        return sparse

    before = agree()
    optimiser = make_optimiser(net.parameters())
    net(torch.as_tensor(rows)).square().sum().backward()
    optimiser.step()
    after_step = agree()
    net.load_state_dict(other.state_dict())
    after_load = agree()
    assert not torch.allclose(before, after_step) and not torch.allclose(after_step, after_load)


def test_a_sparse_dataset_matches_a_dense_one_and_resumes_from_either(tmp_path):
    from privnav.training.dagger_data import Dataset

    rng = np.random.default_rng(1)
    shape = {"hash": (2, 4, 4), "command": ()}
    hashes = ((rng.random((12, 2, 4, 4)) < 0.2) * 9).astype(np.uint8)
    commands = rng.integers(4, size=12)
    actions = rng.random((12, 2)).astype(np.float32)
    dense, sparse = Dataset(12, shape), Dataset(12, shape, sparse=True)
    for data in (dense, sparse):
        data.add({"hash": hashes[:5], "command": commands[:5]}, actions[:5])
        data.add({"hash": hashes[5:], "command": commands[5:]}, actions[5:])
    batch = rng.integers(12, size=20)
    for key in shape:
        np.testing.assert_array_equal(sparse.rows(batch)[key], dense.rows(batch)[key])
    assert "obs_hash_sparse_index" in sparse.saved(0) and "obs_hash" in dense.saved(0)
    for source in (dense, sparse):  # a round file of either kind resumes either kind of dataset
        np.savez(tmp_path / "round.npz", **source.saved(5))
        for target in (Dataset(7, shape), Dataset(7, shape, sparse=True)):
            with np.load(tmp_path / "round.npz") as saved:
                target.add_saved(saved)
            assert target.size == 7
            np.testing.assert_array_equal(target.rows(np.arange(7))["hash"], hashes[5:])
            np.testing.assert_array_equal(target.actions[:7], actions[5:])


def test_mirrored_rows_swap_cells_commands_and_steering_and_undo_themselves():
    from privnav.training.dagger_data import Dataset, Mirror

    config = from_mapping(
        TrainConfig,
        {
            "algo": "dagger",
            "task": "network",
            "hash": "hvline:regions=2",
            "dagger": {"mirror": True},
        },
    )
    mirror = Mirror(config)
    hashes = np.arange(4, dtype=np.uint8)[None, :, None, None] * np.ones((2, 4, 3, 3), np.uint8)
    obs = {"hash": hashes, "command": np.array([1, 3])}  # left, straight
    actions = np.array([[0.5, 0.6], [-0.2, 0.3]], np.float32)
    flipped = mirror.obs(obs)
    assert flipped["hash"][0, :, 0, 0].tolist() == [2, 3, 0, 1]  # right cell's h, v first
    assert flipped["command"].tolist() == [2, 3]  # right, straight
    np.testing.assert_allclose(mirror.actions(actions), [[-0.5, 0.6], [0.2, 0.3]])
    back = mirror.obs(flipped)
    np.testing.assert_array_equal(back["hash"], hashes)
    assert back["command"].tolist() == [1, 3] and obs["command"].tolist() == [1, 3]

    from privnav.training.dagger_data import add_rows

    data = Dataset(4, {"hash": (4, 3, 3), "command": ()}, sparse=True)
    add_rows(data, obs, actions, mirror)
    assert data.size == 4 and data.obs["command"][:4].tolist() == [1, 3, 2, 3]
    raw = from_mapping(TrainConfig, {"algo": "dagger", "hash": "none", "dagger": {"mirror": True}})
    frames = np.arange(6, dtype=np.uint8).reshape(1, 1, 2, 3)
    assert Mirror(raw).obs(frames)[0, 0, 0].tolist() == [2, 1, 0]


def test_the_mirror_averaged_driver_cancels_a_lean_and_keeps_a_symmetric_policy():
    from privnav.navigation import mirror_averaged
    from privnav.training.dagger_data import Mirror

    config = from_mapping(
        TrainConfig, {"algo": "dagger", "task": "network", "hash": "hvline:regions=2"}
    )
    mirror = Mirror(config)
    hashes = np.zeros((4, 3, 3), np.uint8)
    hashes[0] = 9  # the left cell's h channel: the scene leans left
    seen = []

    def leaning(batch):  # steers +0.3 whatever it sees: a lean to one side
        seen.append(batch)
        return np.tile(np.array([0.3, 0.5], np.float32), (len(batch["command"]), 1))

    action = mirror_averaged(leaning, mirror)({"hash": hashes, "command": 1}, {})
    np.testing.assert_allclose(action, [0.0, 0.5], atol=1e-7)
    (batch,) = seen  # one batch of two: the frame, then its mirror
    assert batch["command"].tolist() == [1, 2]  # left, and right in the mirrored world
    assert batch["hash"][1, 2].max() == 9 and batch["hash"][1, 0].max() == 0

    def symmetric(batch):  # steers toward the brighter side's h channel: mirror-symmetric
        h = batch["hash"].reshape(len(batch["hash"]), 4, -1).sum(axis=2).astype(np.float32)
        steer = (h[:, 0] - h[:, 2]) / 100.0
        return np.stack([steer, np.full_like(steer, 0.4)], axis=1)

    action = mirror_averaged(symmetric, mirror)({"hash": hashes, "command": 3}, {})
    np.testing.assert_allclose(action, symmetric({"hash": hashes[None], "command": [3]})[0])
    assert action[0] == pytest.approx(0.81)


def test_an_ensemble_predicts_the_mean_of_its_models_actions_for_a_batch():
    from privnav.navigation import ensemble_predict

    class Fixed:  # SB3's predict: (actions, state), one row per observation
        def __init__(self, action):
            self.action = np.array(action, np.float32)

        def predict(self, obs, deterministic=False):
            assert deterministic
            return np.tile(self.action, (len(obs["command"]), 1)), None

    obs = {"hash": np.zeros((2, 4, 3, 3), np.uint8), "command": np.array([0, 1])}
    both = ensemble_predict([Fixed([0.4, 0.2]), Fixed([-0.2, 0.6])])(obs)
    np.testing.assert_allclose(both, [[0.1, 0.4], [0.1, 0.4]], atol=1e-7)
    assert both.dtype == np.float32
    one = ensemble_predict([Fixed([0.4, 0.2])])(obs)
    np.testing.assert_array_equal(one[0], np.array([0.4, 0.2], np.float32))


def test_a_steering_gain_scales_and_clips_the_steering_and_leaves_the_throttle():
    from privnav.navigation import with_steer_gain

    action = np.array([0.3, 0.6], np.float32)
    act = with_steer_gain(lambda obs, info: action, 1.5)
    np.testing.assert_allclose(act({}, {}), [0.45, 0.6], atol=1e-6)
    assert action.tolist() == pytest.approx([0.3, 0.6])  # the driver's own action is kept
    action[:] = [-0.8, 0.5]
    np.testing.assert_allclose(act({}, {}), [-1.0, 0.5], atol=1e-6)  # clipped to the range


def test_a_throttle_scale_slows_the_car_and_leaves_the_steering():
    import gymnasium as gym

    import privnav.envs  # noqa: F401  (registers the envs)
    from privnav.navigation import with_throttle_scale

    action = np.array([0.3, 0.6], np.float32)
    act = with_throttle_scale(lambda obs, info: action, 0.5)
    np.testing.assert_allclose(act({}, {}), [0.3, 0.3], atol=1e-6)
    assert action.tolist() == pytest.approx([0.3, 0.6])  # the driver's own action is kept

    def driven(scale: float) -> float:
        """Metres the car covers in 30 steps at the scaled throttle, steering straight."""
        env = gym.make(
            "privnav/RoadNetwork-v0", hash="hline", scene={"track": {"network": "chord"}}
        )
        slow = with_throttle_scale(lambda obs, info: np.array([0.0, 0.6], np.float32), scale)
        obs, info = env.reset(seed=0)
        start = np.array(info["pos"])
        for _ in range(30):
            obs, _, _, _, info = env.step(slow(obs, info))
        env.close()
        return float(np.linalg.norm(np.array(info["pos"]) - start))

    assert driven(0.5) == pytest.approx(0.5 * driven(1.0), rel=0.15)


def test_mirror_is_refused_for_a_hash_without_cells_and_outside_dagger():
    with pytest.raises(ConfigError, match=r"dagger.mirror.*RandomLines"):
        from_mapping(
            TrainConfig, {"algo": "dagger", "hash": "random-lines", "dagger": {"mirror": True}}
        )
    with pytest.raises(ConfigError, match=r"dagger.mirror.*algo='ppo'"):
        from_mapping(TrainConfig, {"algo": "ppo", "dagger": {"mirror": True}})
