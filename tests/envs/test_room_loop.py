from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from privnav.envs import ENV_IDS, donkey_reward, progress_reward
from privnav.sim import PurePursuitDriver

HASH_SPECS = [None, "hline", "hvline:regions=4,bin=16"]
INFO_KEYS = {"cte", "pos", "yaw", "speed", "forward_vel", "hit", "progress", "laps"}


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("spec", HASH_SPECS)
def test_every_registered_env_passes_gymnasium_and_sb3_checks(env_id, spec):
    env = gym.make(env_id, hash=spec, scene={"camera": {"height_px": 48, "width_px": 64}})
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped, warn=False)
    env.close()


def _rollout(env, seed, n=25):
    obs, info = env.reset(seed=seed)
    trace = [obs.copy()]
    infos = [info]
    rng = np.random.default_rng(0)
    for _ in range(n):
        obs, reward, terminated, truncated, info = env.step(
            np.array([rng.uniform(-0.3, 0.3), 0.7], np.float32)
        )
        trace.append(obs.copy())
        infos.append({**info, "reward": reward})
        if terminated or truncated:
            break
    return trace, infos


def test_seeded_rollouts_are_identical():
    env = gym.make("privnav/RoomLoop-v0", hash="hvline")
    a_obs, a_info = _rollout(env, seed=7)
    b_obs, b_info = _rollout(env, seed=7)
    c_obs, _ = _rollout(env, seed=8)
    assert len(a_obs) == len(b_obs)
    assert all(np.array_equal(x, y) for x, y in zip(a_obs, b_obs, strict=True))
    assert a_info == b_info
    assert not np.array_equal(a_obs[0], c_obs[0])
    env.close()


def test_observations_share_no_memory():
    env = gym.make("privnav/RoomLoop-v0", hash="hline")
    first, _ = env.reset(seed=0)
    second, *_ = env.step(np.array([0.0, 1.0], np.float32))
    assert not np.shares_memory(first, second)
    raw = gym.make("privnav/RoomLoop-v0")
    r1, _ = raw.reset(seed=0)
    r2, *_ = raw.step(np.array([0.0, 1.0], np.float32))
    assert not np.shares_memory(r1, r2)
    assert r1.shape == (1, 120, 160)
    env.close()
    raw.close()


def test_a_colour_hash_sees_the_camera_in_colour_and_its_luma_as_the_grey_hash():
    spec = "hvline:segment=4,bin=8,grid_rows=3,grid_cols=7,band_top_pct=40,agc=1"
    grey, _ = _rollout(gym.make("privnav/RoomLoop-v0", hash=spec), seed=3, n=5)
    colour, _ = _rollout(gym.make("privnav/RoomLoop-v0", hash=f"{spec},colour=1"), seed=3, n=5)
    rgb, _ = _rollout(gym.make("privnav/RoomLoop-v0", hash="none:colour=1"), seed=3, n=5)
    assert colour[0].shape == (126, 32, 32) and rgb[0].shape == (3, 120, 160)
    assert all(np.array_equal(g, c[:42]) for g, c in zip(grey, colour, strict=True))
    assert any(np.any(c[42:84] != c[:42]) for c in colour)  # the opponent planes are not luma
    assert not np.array_equal(rgb[0][0], rgb[0][1])  # red is not green in the default room


def test_frame_stack_sends_the_last_hashes_oldest_first():
    spec = "hvline:segment=4,bin=8,grid_rows=2,grid_cols=3,band_top_pct=50"
    single = gym.make("privnav/RoomLoop-v0", hash=spec)
    stacked = gym.make("privnav/RoomLoop-v0", hash=spec, frame_stack=3)
    c = single.observation_space.shape[0]
    assert stacked.observation_space.shape == (3 * c, *single.observation_space.shape[1:])
    hashes, _ = _rollout(single, seed=3, n=4)
    stacks, _ = _rollout(stacked, seed=3, n=4)
    assert len(hashes) == len(stacks) == 5
    assert all(stacked.observation_space.contains(obs) for obs in stacks)
    for t, obs in enumerate(stacks):
        # slot j of step t holds the hash of step t - 2 + j (the first hash before the start)
        for j in range(3):
            expected = hashes[max(t - 2 + j, 0)]
            assert np.array_equal(obs[j * c : (j + 1) * c], expected), (t, j)
    assert not np.array_equal(stacks[4][:c], stacks[4][2 * c :])  # the car moved
    single.close()
    stacked.close()


def test_initial_states_vary_and_cover_the_loop():
    env = gym.make("privnav/RoomLoop-v0", hash="hline")
    starts = []
    for seed in range(12):
        _, info = env.reset(seed=seed)
        starts.append(info)
        assert set(info) >= INFO_KEYS and info["hit"] == "none" and info["progress"] == 0.0
        assert abs(info["cte"]) <= 0.05 + 1e-6
    s = np.array([i["s"] for i in starts]) / env.unwrapped.track.length_m
    assert len(np.unique(np.round(s, 3))) == 12
    assert np.histogram(s, bins=4, range=(0, 1))[0].min() >= 1
    env.close()


def test_bend_starts_put_random_starts_before_the_bends():
    plain = gym.make("privnav/RoomLoop-v0", hash="hline")
    bends = gym.make("privnav/RoomLoop-v0", hash="hline", bend_starts=1.0)
    track = plain.unwrapped.track
    change = np.abs(np.gradient(track.curvature, track.s_m))  # |dk/ds| [1/m^2]

    def sharp_ahead(s_m: float) -> bool:  # a fast curvature change 0.5-2 m ahead
        ahead = (s_m + np.linspace(0.5, 2.0, 31)) % track.length_m
        return bool(change[np.searchsorted(track.s_m, ahead, side="right") - 1].max() > 1.0)

    uniform = np.mean([sharp_ahead(plain.reset(seed=k)[1]["s"]) for k in range(100)])
    before_bends = np.mean([sharp_ahead(bends.reset(seed=k)[1]["s"]) for k in range(100)])
    assert before_bends >= uniform + 0.15, (uniform, before_bends)
    off = gym.make("privnav/RoomLoop-v0", hash="hline", bend_starts=0.0)
    assert [off.reset(seed=k)[1]["s"] for k in range(5)] == [
        plain.reset(seed=k)[1]["s"] for k in range(5)
    ]  # 0 draws nothing: earlier runs' starts are unchanged
    for env in (plain, bends, off):
        env.close()


def test_reset_start_option_places_the_car_on_the_centreline():
    env = gym.make("privnav/RoomLoop-v0", hash="hline")
    track = env.unwrapped.track
    for start in (0.0, 0.25, 0.9):
        _, info = env.reset(options={"start": start})
        assert track.progress_delta(start * track.length_m, info["s"]) == pytest.approx(0, abs=0.02)
        assert abs(info["cte"]) < 1e-6
    for bad in (1.0, -0.1, "a"):
        with pytest.raises(ValueError, match=r"start.*\[0, 1\)"):
            env.reset(options={"start": bad})
    with pytest.raises(ValueError, match="unknown option"):
        env.reset(options={"begin": 0.1})
    env.close()


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        ((0.1, 0.4, 1.0, "none", True), -1.0),  # done
        ((0.5, 0.4, 1.0, "none", False), -1.0),  # off the track
        ((-0.5, 0.4, 1.0, "none", False), -1.0),
        ((0.1, 0.4, 1.0, "wall_north", False), -2.0),  # collision
        ((0.1, 0.4, 0.8, "none", False), (1 - 0.25) * 0.8),  # forward, centring term
        ((-0.2, 0.4, 0.5, "none", False), 0.25),
        ((0.1, 0.4, -0.3, "none", False), -0.3),  # reversing: no centring term
        ((0.0, 0.4, 0.0, "none", False), 0.0),
    ],
)
def test_donkey_reward_follows_eq_5_4_case_by_case(args, expected):
    assert donkey_reward(*args) == pytest.approx(expected)
    assert progress_reward(*args) == pytest.approx(expected)


def test_env_terminates_off_track_and_on_collision():
    env = gym.make("privnav/RoomLoop-v0", hash="hline")
    env.reset(options={"start": 0.0})
    for _ in range(200):
        _, reward, terminated, truncated, info = env.step(np.array([1.0, 1.0], np.float32))
        if terminated:
            break
    assert terminated and not truncated and reward == -1.0
    assert abs(info["cte"]) > 0.4 or info["hit"] != "none"
    # touching a piece of furniture ends the episode and names it
    base = env.unwrapped
    obstacle = base.sim.obstacles[0]
    env.reset(options={"start": 0.0})
    base._state.x_m, base._state.y_m = obstacle.x_m, obstacle.y_m
    _, reward, terminated, _, info = env.step(np.array([0.0, 0.0], np.float32))
    assert info["hit"] == obstacle.name and terminated and reward == -1.0
    env.close()


def test_truncated_on_the_time_limit():
    env = gym.make("privnav/RoomLoop-v0", hash="hline", max_steps=5)
    env.reset(seed=0)
    flags = [env.step(np.array([0.0, 0.0], np.float32))[3] for _ in range(5)]
    assert flags == [False, False, False, False, True]
    env.close()


def test_expert_completes_a_lap_from_8_starts_within_0_2_m():
    env = gym.make("privnav/RoomLoop-v0", hash="hline")
    base = env.unwrapped
    expert = PurePursuitDriver(base.track, base.scene_config.car)
    for k in range(8):
        _, info = env.reset(options={"start": k / 8})
        max_cte, hits = 0.0, set()
        for _ in range(2000):
            _, _, terminated, truncated, info = env.step(expert.act(info["pos"], info["yaw"]))
            max_cte = max(max_cte, abs(info["cte"]))
            hits.add(info["hit"])
            if terminated or truncated or info["laps"] >= 1:
                break
        assert info["laps"] == 1, f"start {k}/8: progress {info['progress']:.2f}"
        assert max_cte <= 0.2 and hits == {"none"}
    env.close()


def test_laps_count_only_forward_laps():
    env = gym.make("privnav/RoomLoop-v0", hash="hline", max_steps=5000)
    base = env.unwrapped
    env.reset(options={"start": 0.5})
    # teleport backwards along the loop: progress goes negative, laps stays 0
    track = base.track
    for k in range(1, 40):
        x, y, heading = track.pose_at(0.5 * track.length_m - 0.2 * k)
        base._state.x_m, base._state.y_m, base._state.yaw_rad = x, y, heading + math.pi
        base._state.speed_mps = 0.0
        _, _, _, _, info = env.step(np.array([0.0, 0.0], np.float32))
    assert info["progress"] < -0.3 and info["laps"] == 0
    env.close()


def _arrays_in(value):
    if isinstance(value, np.ndarray):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from _arrays_in(v)
    elif isinstance(value, list | tuple):
        for v in value:
            yield from _arrays_in(v)


@pytest.mark.parametrize("spec", ["hline", "hvline:regions=4", "random-lines", "hline:colour=1"])
def test_raw_frames_never_reach_obs_info_or_render(spec):
    env = gym.make("privnav/RoomLoop-v0", hash=spec, render_mode="rgb_array", debug_view=True)
    obs, info = env.reset(seed=0)
    for _ in range(3):
        obs, _, _, _, info = env.step(np.array([0.1, 0.8], np.float32))
    grey = env.unwrapped.debug_camera_frame()
    rgb = env.unwrapped.sim.render_camera()
    top = env.render()
    assert top.shape == (480, 640, 3)
    for array in [obs, top, *_arrays_in(info)]:
        data = np.ascontiguousarray(array).tobytes()
        for frame in (grey, rgb):
            assert frame.shape != array.shape or not np.array_equal(frame, array)
            assert frame.tobytes()[:2048] not in data  # no copy of the frame, even embedded
    env.close()
    private = gym.make("privnav/RoomLoop-v0", hash=spec)
    with pytest.raises(PermissionError, match="debug_view=True"):
        private.unwrapped.debug_camera_frame()
    private.close()


@pytest.mark.parametrize(
    ("kwargs", "error", "words"),
    [
        ({"preset": "castle"}, ValueError, ["unknown preset", "castle", "plain"]),
        ({"reward": "speed"}, ValueError, ["unknown reward", "speed", "donkey", "progress"]),
        ({"max_cte_m": -1.0}, ValueError, ["max_cte_m", "-1.0"]),
        ({"max_steps": 0}, ValueError, ["max_steps", "0"]),
        ({"frame_stack": 0}, ValueError, ["frame_stack", ">= 1", "0"]),
        ({"bend_starts": 1.5}, ValueError, ["bend_starts", "[0, 1]", "1.5"]),
        ({"junction_starts": 0.5}, ValueError, ["road networks", "junction_starts=0.5"]),
        ({"merge_starts": 0.25}, ValueError, ["road networks", "merge_starts=0.25"]),
        ({"off_loop_share": 0.75}, ValueError, ["the loop would ignore", "off_loop_share=0.75"]),
        ({"untaped_share": 0.25}, ValueError, ["road networks", "untaped_share=0.25"]),
        ({"hash": "hline:bin=3"}, ValueError, ["bin", "bin=3"]),
        ({"scene": {"camera": {"width_px": -5}}}, ValueError, ["width_px", "-5"]),
        ({"colour": "red"}, ValueError, ["RoomLoopEnv", "unknown key", "colour", "max_cte_m"]),
    ],
)
def test_bad_env_arguments_raise_clear_errors(kwargs, error, words):
    with pytest.raises(error) as excinfo:
        gym.make("privnav/RoomLoop-v0", **kwargs)
    assert all(word in str(excinfo.value) for word in words), str(excinfo.value)


def test_unsupported_render_mode_is_rejected():
    from privnav.envs import RoomLoopEnv

    with pytest.raises(ValueError, match=r"render_mode.*rgb_array.*'human'"):
        RoomLoopEnv(render_mode="human")
