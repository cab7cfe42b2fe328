from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.utils.env_checker import check_env

from privnav.hashes import make_hash
from privnav.wrappers import HashObservation


class StubImageEnv(gym.Env[np.ndarray, int]):
    """A tiny image env: random frames of a given shape, keeping the last one for tests."""

    def __init__(self, shape: tuple[int, ...]) -> None:
        self.observation_space = spaces.Box(0, 255, shape, dtype=np.uint8)
        self.action_space = spaces.Discrete(2)
        self.last: np.ndarray | None = None

    def _frame(self) -> np.ndarray:
        self.last = self.np_random.integers(0, 256, self.observation_space.shape, dtype=np.uint8)
        return self.last

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        return self._frame(), {}

    def step(self, action: int):
        return self._frame(), 0.0, False, False, {}


@pytest.mark.parametrize(
    ("shape", "to_hwc"),
    [
        ((32, 48), lambda f: f),
        ((32, 48, 1), lambda f: f[..., 0]),
        ((32, 48, 3), lambda f: f),
        ((1, 32, 48), lambda f: f[0]),
        ((3, 32, 48), lambda f: np.moveaxis(f, 0, -1)),
    ],
)
def test_hash_observation_hashes_every_image_layout(shape, to_hwc):
    env = HashObservation(StubImageEnv(shape), "hvline:segment=8")
    assert env.observation_space.shape == (2, 64, 64)
    obs, _ = env.reset(seed=0)
    raw = env.unwrapped.last
    np.testing.assert_array_equal(obs, make_hash("hvline:segment=8").encode(to_hwc(raw)))
    assert env.observation_space.contains(obs)
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize(
    ("space", "error", "words"),
    [
        (spaces.Box(0, 1, (32, 48), dtype=np.float32), TypeError, ["uint8 Box", "float32"]),
        (spaces.Discrete(3), TypeError, ["uint8 Box", "Discrete"]),
        (spaces.Box(0, 255, (32, 48, 4), dtype=np.uint8), ValueError, ["(H, W, 3)", "(32, 48, 4)"]),
        (spaces.Box(0, 255, (5,), dtype=np.uint8), ValueError, ["(5,)"]),
    ],
)
def test_hash_observation_rejects_non_image_spaces(space, error, words):
    env = StubImageEnv((8, 8))
    env.observation_space = space
    with pytest.raises(error) as excinfo:
        HashObservation(env, "hline:segment=4")
    assert all(word in str(excinfo.value) for word in words)


@pytest.mark.parametrize("shape", [(32, 48, 3), (3, 32, 48)])
def test_a_colour_hash_observation_reads_the_rgb_frame(shape):
    env = HashObservation(StubImageEnv(shape), "hline:segment=8,colour=1")
    assert env.observation_space.shape == (3, 64, 64)
    obs, _ = env.reset(seed=0)
    raw = env.unwrapped.last
    rgb = raw if shape[2] == 3 else np.moveaxis(raw, 0, -1)
    np.testing.assert_array_equal(obs, make_hash("hline:segment=8,colour=1").encode(rgb))


@pytest.mark.parametrize("shape", [(32, 48), (32, 48, 1), (1, 32, 48)])
def test_a_colour_hash_refuses_a_grey_env(shape):
    with pytest.raises(ValueError, match=r"reads colour \(colour=1\).*RGB image"):
        HashObservation(StubImageEnv(shape), "hline:segment=8,colour=1")


def test_hash_observation_on_carracing_a_real_third_party_image_env():
    pytest.importorskip("Box2D", reason='CarRacing needs box2d: pip install "gymnasium[box2d]"')
    env = HashObservation(gym.make("CarRacing-v3"), "hvline:segment=16,regions=2")
    assert env.observation_space.shape == (4, 64, 64)
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, *_ = env.step(env.action_space.sample())
    assert obs.dtype == np.uint8 and env.observation_space.contains(obs)
    # 96x96 frame, k=16, two 48-px halves: 96*3 h-segments and 6*48 v-segments per half
    counts = make_hash("hvline:segment=16,regions=2").channel_feature_counts(96, 96)
    assert counts == [288, 288, 288, 288]
    check_env(env.unwrapped)  # the raw env is valid...
    check_env(env, skip_render_check=True)  # ...and so is the hashed one
    env.close()
