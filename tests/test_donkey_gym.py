"""gym-donkeycar's env through shimmy and HashObservation, without the Donkey Simulator.

gym-donkeycar 1.0 (the version on PyPI) speaks the old ``gym`` API and, in ``__init__``, starts
a Unity process and blocks until that simulator connects over TCP. The test keeps
gym-donkeycar's own ``DonkeyEnv`` (its spaces, reset, step, frame skip) and replaces only the two
simulator-side objects: the Unity process, and the socket link, by a stand-in that serves
frames rendered by privnav's room at the Donkey camera's 120x160 RGB.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from privnav.hashes import make_hash, to_grey
from privnav.wrappers import HashObservation

donkey_env = pytest.importorskip("gym_donkeycar.envs.donkey_env")
shimmy = pytest.importorskip("shimmy")


class NoUnity:
    def start(self, *args: Any, **kwargs: Any) -> None: ...

    def quit(self) -> None: ...


class RoomSimLink:
    """Stands in for ``DonkeyUnitySimContoller``: frames from privnav's room, not from Unity."""

    served: list[np.ndarray] = []  # noqa: RUF012 (the test reads what was served)

    def __init__(self, level: int, time_step: float = 0.05, port: int = 9091) -> None:
        from privnav.sim import SceneConfig, Track
        from privnav.sim.world import RoomSim

        scene = SceneConfig()  # its camera is the Donkey camera: 120x160 RGB
        self.track = Track(scene.track)
        self.sim = RoomSim(scene)
        self.actions: list[np.ndarray] = []
        self.s_m = 0.0

    def get_sensor_size(self) -> tuple[int, int, int]:
        return (120, 160, 3)

    def wait_until_loaded(self) -> None: ...

    def reset(self) -> None:
        self.s_m = 0.0
        self.sim.set_car_pose(*self.track.pose_at(self.s_m))

    def take_action(self, action: np.ndarray) -> None:
        """Moves the car along the lane by its throttle (the dynamics are Unity's, not tested)."""
        self.actions.append(np.asarray(action))
        self.s_m += 0.1 * float(action[1])
        self.sim.set_car_pose(*self.track.pose_at(self.s_m))

    def observe(self) -> tuple[np.ndarray, float, bool, dict[str, Any]]:
        frame = self.sim.render_camera()
        RoomSimLink.served.append(frame)
        return frame, 1.0, False, {"cte": 0.0}


def test_hash_observation_wraps_gym_donkeycar_through_shimmy(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setattr(donkey_env, "DonkeyUnityProcess", NoUnity)
    monkeypatch.setattr(donkey_env, "DonkeyUnitySimContoller", RoomSimLink)
    monkeypatch.setattr(donkey_env.time, "sleep", lambda s: None)  # reset waits 1 s for Unity
    legacy = donkey_env.GeneratedTrackEnv()  # gym-donkeycar's own class, old gym API
    env = HashObservation(shimmy.GymV21CompatibilityV0(env=legacy), "hline")

    assert env.observation_space.shape == (1, 64, 64) and env.observation_space.dtype == np.uint8
    assert env.action_space.shape == (2,) and env.action_space.high[1] == legacy.THROTTLE_MAX
    hline = make_hash("hline")
    obs, info = env.reset(seed=0)
    first = RoomSimLink.served[-1]
    assert first.shape == (120, 160, 3) and np.array_equal(obs, hline.encode(to_grey(first)))
    obs, reward, terminated, truncated, info = env.step(np.array([0.1, 0.3], dtype=np.float32))
    # the frame skip of 2 reached the link; the last frame served is the one hashed
    assert len(legacy.viewer.actions) == 2 and reward == 1.0 and not (terminated or truncated)
    assert not np.array_equal(RoomSimLink.served[-1], first)  # the car moved: another frame
    assert np.array_equal(obs, hline.encode(to_grey(RoomSimLink.served[-1])))
    assert info == {"cte": 0.0}  # nothing image-like leaves through info
    env.close()
    legacy.viewer.sim.close()
