"""The RL trainers beside the thesis PPO: the symmetric action, PPO's levers, the value warm-up
of ``init_from`` and SAC (real sim, real SB3, tiny budgets)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from test_train import tiny_config as tiny  # the same tiny run (tests/training on sys.path)

from privnav.config import ConfigError, from_mapping
from privnav.training.policies import SymmetricActionPolicy, env_actions, policy_targets
from privnav.training.runs import load_model
from privnav.training.train import TrainConfig, train

OBS = np.zeros((1, 64, 64), np.uint8)  # hline:segment=8's (1, 64, 64), whatever the frame


def _mean(model, obs: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        tensor = model.policy.obs_to_tensor(obs)[0]
        return model.policy.get_distribution(tensor).distribution.mean.numpy()


def test_a_new_symmetric_policy_drives_at_half_throttle_where_the_thesis_policy_stands(
    tmp_path: Path,
):
    lr = {"ppo": {"learning_rate": 1e-12}}  # the saved policy is the initial one
    thesis = load_model(train(tiny(**lr), tmp_path / "clip"))
    symmetric = load_model(
        train(tiny(ppo={"action": "symmetric", "learning_rate": 1e-12}), tmp_path / "sym")
    )
    assert isinstance(symmetric.policy, SymmetricActionPolicy)  # and so after save and load
    # both Gaussians start with a mean near 0; SB3 clips the thesis's throttle there to 0
    for model in (thesis, symmetric):
        assert np.all(np.abs(_mean(model, OBS)) < 0.1)
    assert thesis.predict(OBS, deterministic=True)[0][1] < 0.1
    assert symmetric.predict(OBS, deterministic=True)[0][1] == pytest.approx(0.5, abs=0.05)
    # any sample maps inside the car's bounds, the ends of [-1, 1] to the ends of the bounds
    samples = np.array([[-7.0, -7.0], [-1.0, -1.0], [0.0, 0.0], [1.0, 1.0], [7.0, 7.0]], np.float32)
    np.testing.assert_allclose(
        env_actions(symmetric.policy, samples),
        [[-1, 0], [-1, 0], [0, 0.5], [1, 1], [1, 1]],
    )
    np.testing.assert_allclose(
        env_actions(thesis.policy, samples), [[-1, 0], [-1, 0], [0, 0], [1, 1], [1, 1]]
    )
    labels = np.array([[0.3, 0.6], [-1.0, 0.0]], np.float32)
    for model in (thesis, symmetric):
        np.testing.assert_allclose(
            env_actions(model.policy, policy_targets(model.policy, labels)), labels, atol=1e-6
        )
    np.testing.assert_allclose(
        policy_targets(symmetric.policy, labels), [[0.3, 0.2], [-1.0, -1.0]], atol=1e-6
    )


def test_the_levers_reach_sb3(tmp_path: Path):
    model = load_model(
        train(
            tiny(
                ppo={
                    "action": "symmetric",
                    "use_sde": True,
                    "schedule": "linear",
                    "normalize_reward": True,
                    "share_features": False,
                }
            ),
            tmp_path / "run",
        )
    )
    assert model.use_sde
    policy = model.policy  # the value head's CNN is its own, and so after save and load
    assert not policy.share_features_extractor
    assert policy.vf_features_extractor is not policy.pi_features_extractor
    assert model.lr_schedule(0.5) == pytest.approx(1.5e-4)  # 3e-4 falling linearly to 0
    assert model.clip_range(0.25) == pytest.approx(0.05)
    assert model.predict(OBS, deterministic=True)[0][1] == pytest.approx(0.5, abs=0.1)
    for field, value in [("action", "tanh"), ("schedule", "cosine"), ("value_warmup_steps", -1)]:
        with pytest.raises(ConfigError, match=field):
            from_mapping(TrainConfig, {"ppo": {field: value}})


def test_value_warm_up_fits_the_value_head_and_leaves_the_policy_as_loaded(tmp_path: Path):
    source = train(
        tiny(algo="dagger", total_steps=256, dagger={"steps_per_round": 128, "probe_steps": 0}),
        tmp_path / "dagger",
    )
    warm = tiny(
        init_from=str(source),
        total_steps=256,
        ppo={"value_warmup_steps": 256, "n_epochs": 4},
        checkpoint_every=10**6,
    )
    run = train(warm, tmp_path / "warm")
    loaded, tuned = load_model(source).policy.state_dict(), load_model(run).policy.state_dict()
    assert json.loads((run / "training.json").read_text())["total_steps"] == 256  # warm-up counts
    fit = json.loads((run / "value_warmup.json").read_text())
    assert fit["value_loss_last"] < fit["value_loss_first"]
    changed = {name for name in loaded if not torch.equal(loaded[name], tuned[name])}
    assert changed and changed <= {"value_net.weight", "value_net.bias"}, changed
    with pytest.raises(ConfigError, match="value_warmup_steps"):
        tiny(ppo={"value_warmup_steps": 64})  # nothing loaded to warm up
    with pytest.raises(ValueError, match=r"ppo\.action"):
        train(
            dataclasses.replace(warm, ppo=dataclasses.replace(warm.ppo, action="symmetric")),
            tmp_path / "other",
        )
    assert not (tmp_path / "other").exists()
    with pytest.raises(ValueError, match=r"ppo\.share_features"):
        train(
            dataclasses.replace(warm, ppo=dataclasses.replace(warm.ppo, share_features=False)),
            tmp_path / "separate",
        )
    assert not (tmp_path / "separate").exists()


def test_sac_trains_saves_resumes_and_keeps_only_hashes_in_its_replay_buffer(
    tmp_path: Path, monkeypatch
):
    import privnav.training.callbacks as callbacks_module

    real_save = callbacks_module.save_model

    def save_then_stop(model, path):
        real_save(model, path)
        raise KeyboardInterrupt  # stopped right after the first checkpoint

    sac = {"learning_starts": 32, "batch_size": 16, "buffer_size": 500, "train_freq": 4}
    config = tiny(algo="sac", sac=sac, total_steps=128, checkpoint_every=64)
    monkeypatch.setattr(callbacks_module, "save_model", save_then_stop)
    with pytest.raises(KeyboardInterrupt):
        train(config, tmp_path / "run")
    monkeypatch.setattr(callbacks_module, "save_model", real_save)
    buffers = list((tmp_path / "run" / "checkpoints").glob("replay_*"))
    assert [b.name for b in buffers] == ["replay_64_steps.pkl"]  # its memory, to resume with
    # what the run keeps for replay is the policy's uint8 input, never a frame
    from stable_baselines3.common.save_util import load_from_pkl

    buffer = load_from_pkl(buffers[0])
    assert buffer.observations.dtype == np.uint8 and buffer.observations.shape[-3:] == (1, 64, 64)
    # 63 of 64: SB3 calls the callback before it stores the step's own transition
    assert buffer.pos == 63 and buffer.observations[:63].any()
    run = train(config, tmp_path / "run", resume=True)
    assert not list((run / "checkpoints").glob("replay_*"))  # gone once finished
    assert json.loads((run / "training.json").read_text())["resumed_from"] == 64
    model = load_model(run)
    assert type(model).__name__ == "SAC" and model.num_timesteps == 128
    action = model.predict(OBS, deterministic=True)[0]
    assert -1 <= action[0] <= 1 and 0 <= action[1] <= 1
    with pytest.raises(ConfigError, match="init_from"):
        tiny(algo="sac", init_from=str(run))
    with pytest.raises(ConfigError, match="ent_coef"):
        from_mapping(TrainConfig, {"algo": "sac", "sac": {"ent_coef": "always"}})


def test_the_branched_command_head_routes_each_command_through_its_own_layers():
    import torch
    from gymnasium import spaces

    from privnav.training.policies import CommandCNN

    space = spaces.Dict(
        {"hash": spaces.Box(0, 255, (1, 16, 16), np.uint8), "command": spaces.Discrete(4)}
    )
    net = CommandCNN(space, cnn="cifar", features_dim=8, branched=True)
    obs = {"hash": torch.rand(2, 1, 16, 16), "command": torch.eye(4)[[1, 1]]}
    out = net(obs)
    out.sum().backward()
    grads = [
        sum(p.grad.abs().sum() for p in head.parameters() if p.grad is not None)
        for head in net.heads
    ]
    assert grads[1] > 0 and grads[0] == grads[2] == grads[3] == 0  # only "left"'s branch learns
    other = net({**obs, "command": torch.eye(4)[[3, 3]]})
    assert not torch.allclose(out, other)
