from __future__ import annotations

import dataclasses
import math

import gymnasium as gym
import numpy as np
import pytest

from privnav.envs import RANDOM_ROOMS_ID, RoomLoopConfig
from privnav.sim import Track, TrackConfig, make_scene
from privnav.sim.layout import WALKER_LANE_GAP_M
from privnav.sim.rooms import SPLIT_OFFSETS, random_scene, room_ids, split_of
from privnav.sim.world import RoomSim

SMALL = {"camera": {"height_px": 48, "width_px": 64}}


def test_room_splits_are_disjoint_and_each_room_is_its_own():
    ids = {split: set(room_ids(split, 500)) for split in SPLIT_OFFSETS}  # type: ignore[arg-type]
    assert not ids["train"] & ids["val"] and not ids["train"] & ids["test"]
    assert not ids["val"] & ids["test"]
    assert all(split_of(r) == split for split, rs in ids.items() for r in rs)
    scenes = [random_scene(r) for r in (*room_ids("train", 3), *room_ids("test", 3))]
    assert len({repr(s) for s in scenes}) == 6  # every room differs...
    assert random_scene(room_ids("test", 1)[0]) == scenes[3]  # ...and is the same every time
    with pytest.raises(ValueError, match="unknown split 'holdout'"):
        room_ids("holdout", 3)  # type: ignore[arg-type]


def test_random_rooms_vary_what_the_distribution_says_and_stay_drivable():
    scenes = [random_scene(r) for r in room_ids("train", 12)]
    assert {s.track.clockwise for s in scenes} == {True, False}
    widths = [s.track.lane_width_m for s in scenes]
    assert 0.5 <= min(widths) < max(widths) <= 0.75
    assert (
        len({s.tape_edge_rgb for s in scenes}) > 3 and len({s.light.ambient for s in scenes}) == 12
    )
    assert min(s.obstacle_clearance_m for s in scenes) < 0.08  # furniture close to the tape
    for scene in scenes:
        track = Track(scene.track)
        assert 1 / np.max(np.abs(track.curvature)) >= 0.8
        assert np.max(np.abs(track.points[:, 0])) <= scene.room_x_m / 2 - 0.7


def test_the_clockwise_loop_really_turns_the_other_way():
    anti = Track(TrackConfig())
    clock = Track(TrackConfig(clockwise=True))
    ds = anti.config.spacing_m
    assert math.isclose(float(np.sum(anti.curvature) * ds), 2 * math.pi, rel_tol=0.02)
    assert math.isclose(float(np.sum(clock.curvature) * ds), -2 * math.pi, rel_tol=0.02)
    assert math.isclose(anti.length_m, clock.length_m, rel_tol=1e-6)
    np.testing.assert_allclose(anti.points[0], clock.points[0], atol=1e-9)  # same start point
    right_anti = float(np.mean(anti.curvature < 0))
    right_clock = float(np.mean(clock.curvature > 0))  # left turns of the clockwise loop
    assert right_anti < 0.3 and math.isclose(right_anti, right_clock, abs_tol=0.01)


def test_walkers_walk_beside_the_lane_and_touching_one_is_a_collision():
    scene = make_scene("default", {"walkers": 3, **SMALL})
    sim = RoomSim(scene)
    for t in np.linspace(0, 20, 41):
        sim.set_time(float(t))
        for x, y in sim.walker_positions():
            assert (
                abs(sim.track.project(x, y).cte_m)
                >= sim.track.half_width_m + WALKER_LANE_GAP_M - 0.02
            )
    sim.set_time(3.0)
    sim.set_car_pose(*sim.track.pose_at(0.0))
    before = sim.walker_positions()
    x, y = before[0]
    sim.set_car_pose(x, y, 0.0)
    assert "walker_0" in sim.touching()
    sim.set_time(4.0)
    sim.set_car_pose(*sim.track.pose_at(0.0))
    assert sim.walker_positions()[0] != before[0]  # they move
    sim.close()


def test_random_rooms_env_draws_a_room_per_episode_and_takes_one_by_id():
    env = gym.make(RANDOM_ROOMS_ID, hash="hline", rooms="val", n_rooms=3, scene=SMALL)
    seen = set()
    for seed in range(8):
        _, info = env.reset(seed=seed)
        seen.add(info["room"])
    assert seen <= set(room_ids("val", 3)) and len(seen) > 1
    _, info = env.reset(options={"room": room_ids("val", 3)[2], "start": 0.5})
    assert info["room"] == room_ids("val", 3)[2]
    with pytest.raises(ValueError, match="not one of the 3 val rooms"):
        env.reset(options={"room": room_ids("test", 1)[0]})
    env.close()


def test_episodes_per_room_keeps_a_room_that_many_episodes_then_draws_the_next():
    def rooms(k: int, episodes: int = 12) -> list[int]:
        env = gym.make(
            RANDOM_ROOMS_ID, hash="hline", rooms="val", n_rooms=6, scene=SMALL, episodes_per_room=k
        )
        drawn = [env.reset(seed=3)[1]["room"]]
        drawn += [env.reset()[1]["room"] for _ in range(episodes - 1)]
        env.close()
        return drawn

    every, thirds = rooms(1), rooms(3)
    assert len(set(every)) > 2  # a room an episode, as before
    for block in range(4):  # the same room for 3 episodes, then the next draw
        assert len(set(thirds[3 * block : 3 * block + 3])) == 1
    assert set(thirds) <= set(room_ids("val", 6)) and len(set(thirds)) > 1  # the same rooms
    with pytest.raises(ValueError, match="episodes_per_room must be an int >= 1; got 0"):
        gym.make(RANDOM_ROOMS_ID, hash="hline", rooms="val", n_rooms=2, episodes_per_room=0)


def test_a_training_distribution_shapes_the_rooms_and_leaves_the_default_ones_alone():
    from privnav.sim.rooms import RoomDistribution
    from privnav.training.run_env import make_env
    from privnav.training.train_config import load_train_config

    assert random_scene(5) == random_scene(5, dist=RoomDistribution(floor_rgb=(70, 200)))
    wide = {"floor_rgb": [30, 240], "ambient": [0.2, 1.0]}
    rooms = [random_scene(i, dist=RoomDistribution(**wide)) for i in range(40)]
    floors = np.array([room.floor_rgb for room in rooms])
    ambients = np.array([room.light.ambient for room in rooms])
    assert floors.min() < 70 and floors.max() >= 200  # outside the default [70, 200)
    assert ambients.min() < 0.5 and ambients.max() > 0.85
    config = load_train_config(
        None,
        hash="hline",
        rooms=4,
        room_distribution={"floor_rgb": [250, 251]},
        env={"scene": SMALL},
    )
    env = make_env(config)
    env.reset(seed=0)
    assert tuple(env.unwrapped.scene_config.floor_rgb) == (250, 250, 250)
    env.close()
    with pytest.raises(ValueError, match=r"room_distribution.*rooms > 0"):
        load_train_config(None, hash="hline", room_distribution={"ambient": [0.2, 1.0]})
    with pytest.raises(ValueError, match=r"unknown key.*ambiant.*valid keys"):
        load_train_config(None, hash="hline", rooms=4, room_distribution={"ambiant": [0, 1]})


def test_any_tape_colour_changes_the_tape_and_nothing_else_in_the_room():
    import colorsys

    from privnav.sim.rooms import TAPE_EDGE_COLOURS, RoomDistribution

    any_colour = RoomDistribution(tape_colours="any")
    hues = []
    for room in range(60):
        palette, wheel = random_scene(room), random_scene(room, dist=any_colour)
        rest = {"tape_edge_rgb": [0, 0, 0], "tape_centre_rgb": [0, 0, 0]}
        assert dataclasses.replace(palette, **rest) == dataclasses.replace(wheel, **rest)
        assert wheel.tape_edge_rgb != palette.tape_edge_rgb
        for rgb in (wheel.tape_edge_rgb, wheel.tape_centre_rgb):
            hue, sat, val = colorsys.rgb_to_hsv(*(np.asarray(rgb) / 255))
            assert sat <= 0.9 + 0.01 and 0.7 - 0.01 <= val
            hues.append(hue)

    # a palette tape is one of 4 colours with each channel scaled by 0.88-1.05; an any-hue tape is
    # mostly none of them, and the wheel fills every sixth of the hue circle
    def near_palette(rgb: list[int]) -> bool:
        return any(
            all(0.88 * b - 1 <= c <= min(255, 1.05 * b) + 1 for c, b in zip(rgb, base, strict=True))
            for base in TAPE_EDGE_COLOURS
        )

    assert all(near_palette(random_scene(r).tape_edge_rgb) for r in range(60))
    assert sum(near_palette(random_scene(r, dist=any_colour).tape_edge_rgb) for r in range(60)) < 15
    assert len(set(np.floor(np.array(hues) * 6).astype(int))) == 6
    with pytest.raises(ValueError, match=r"tape_colours.*'palette' or 'any'.*'rainbow'"):
        RoomDistribution(tape_colours="rainbow")
    with pytest.raises(ValueError, match=r"tape_value.*0 <= low <= high <= 1"):
        RoomDistribution(tape_value=(0.9, 1.2))
    with pytest.raises(ValueError, match=r"tape_saturation.*\(low, high\)"):
        RoomDistribution(tape_saturation=(0.1, 0.2, 0.3))


def test_every_suite_condition_renders_differently_from_the_training_room():
    from privnav.evaluation.suite import SUITES, condition_env

    config = RoomLoopConfig(scene=SMALL)
    frames = {}
    for condition in SUITES["quick"]:
        env = condition_env(condition, "hline", config, debug_view=True)
        room = env.unwrapped
        options = [{"start": k / 8} for k in range(8)]
        if condition.rooms is not None:
            options = [{**o, "room": room.room_ids[0]} for o in options]  # type: ignore[attr-defined]
        shots = []
        for option in options:
            env.reset(options=option)
            env.step(np.array([0.0, 0.5], np.float32))  # walkers move on each step
            shots.append(room.debug_camera_frame().copy())  # type: ignore[attr-defined]
        frames[condition.name] = np.stack(shots)
        env.close()
    reference = frames.pop("training room")
    for name, shots in frames.items():
        assert not np.array_equal(shots, reference), name


def test_the_validation_suite_drives_validation_rooms_no_run_selects_on():
    from privnav.evaluation.suite import evaluate_suite_policy

    def stand_still(observation, info):
        return np.array([0.0, 0.0], np.float32)

    config = RoomLoopConfig(scene=SMALL)
    result = evaluate_suite_policy(stand_still, "hline", config, suite="validation", max_steps=2)
    (condition,) = result["conditions"]
    rooms = [attempt["room"] for attempt in condition["attempts"]]
    assert rooms == [room for room in room_ids("val", 24)[8:] for _ in range(2)]
    assert condition["success"]["estimate"] == 0.0  # standing still is no lap
