"""gym-donkeycar's own ``DonkeyEnv``, unmodified, against privnav's room over a real socket.

gym-donkeycar 1.0 (the version on PyPI) speaks the old ``gym`` API, listens on a port and starts
the simulator binary that ``DONKEY_SIM_PATH`` names; here that binary is ``privnav-donkey-sim``,
which connects back and serves privnav's room with the Donkey Simulator's messages. The thesis's
pipeline (gym-donkeycar, a hash wrapper, Stable-Baselines3 PPO) then trains on it.
"""

from __future__ import annotations

import shutil
import socket
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from privnav.hashes import make_hash, to_grey
from privnav.wrappers import HashObservation

donkey_env = pytest.importorskip("gym_donkeycar.envs.donkey_env")
shimmy = pytest.importorskip("shimmy")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@pytest.fixture
def donkey(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Any:
    """gym-donkeycar's ``GeneratedRoadsEnv`` (level 0: privnav's loop room), its simulator the
    ``privnav-donkey-sim`` binary in a process of its own."""
    # beside this python (make test runs .venv/bin/pytest without putting .venv/bin on PATH)
    beside = Path(sys.executable).parent / "privnav-donkey-sim"
    binary = str(beside) if beside.is_file() else shutil.which("privnav-donkey-sim")
    assert binary is not None, "privnav-donkey-sim is not installed: pip install -e ."
    monkeypatch.chdir(tmp_path)  # the binary's log file: unitylog.txt, as Unity's
    monkeypatch.setenv("DONKEY_SIM_PATH", binary)
    monkeypatch.setenv("DONKEY_SIM_PORT", str(_free_port()))
    monkeypatch.setenv("DONKEY_SIM_HEADLESS", "1")
    monkeypatch.setenv("PRIVNAV_SIM_SCENES", "loop")
    legacy = donkey_env.GeneratedRoadsEnv()
    yield legacy
    legacy.close()  # kills the simulator process, as it kills Unity


def test_gym_donkeycar_drives_privnav_room_over_a_socket_and_ppo_trains_on_its_hash(
    donkey: Any, tmp_path: Path
):
    from stable_baselines3 import PPO

    env = HashObservation(shimmy.GymV21CompatibilityV0(env=donkey), "hline")
    assert env.observation_space.shape == (1, 64, 64) and env.observation_space.dtype == np.uint8
    assert env.action_space.shape == (2,) and env.action_space.high[1] == donkey.THROTTLE_MAX
    hline = make_hash("hline")
    obs, info = env.reset(seed=0)
    first = donkey.viewer.handler.image_array  # the frame the simulator sent, decoded by gym
    assert first.shape == (120, 160, 3) and first.dtype == np.uint8 and first.std() > 5
    assert np.array_equal(obs, hline.encode(to_grey(first)))
    for _ in range(5):
        obs, _, _, _, info = env.step(np.array([0.0, 0.5], np.float32))
    frame = donkey.viewer.handler.image_array
    assert not np.array_equal(frame, first)  # the car moved: another frame
    assert np.array_equal(obs, hline.encode(to_grey(frame)))
    assert set(info) == {"pos", "cte", "speed", "hit"}  # gym-donkeycar's info: no image in it
    assert info["speed"] > 0.2 and info["hit"] == "none"
    assert abs(float(np.hypot(info["pos"][0], info["pos"][2]))) > 0

    from stable_baselines3.common.logger import configure

    model = PPO("CnnPolicy", env, n_steps=32, batch_size=16, n_epochs=1, seed=0, device="cpu")
    model.set_logger(configure(str(tmp_path / "sb3"), ["csv"]))  # not SB3's folder under /tmp
    model.learn(total_timesteps=64)
    assert model.num_timesteps >= 64
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (2,)
