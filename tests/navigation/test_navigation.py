"""The navigator: a map of hashes, localisation, planning, commands; a route driven to a place."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from privnav.navigation import (
    TAIL_M,
    WRAP_M,
    DriveOptions,
    Navigator,
    build_network_map,
    command_expert,
    drive_to,
    load_network_map,
    make_network_env,
    save_network_map,
)
from privnav.sim.network import COMMANDS, HOLD_M

SMALL = {"camera": {"height_px": 48, "width_px": 64}}
CHORD = {"scene": {**SMALL, "track": {"network": "chord"}}}
DOCK = {"scene": {**SMALL, "track": {"network": "dock"}}}


@pytest.fixture(scope="module")
def chord_map():
    return build_network_map("hline", CHORD)


def test_the_map_holds_hashes_of_every_edge_and_the_places(chord_map, tmp_path) -> None:
    assert set(chord_map.edge_names) == {"loop-a", "loop-b", "chord"}
    for k, name in enumerate(chord_map.edge_names):
        s = chord_map.s_m[chord_map.edge_index == k]
        assert s.min() < 0.1 and s.max() > chord_map.edges[name]["length_m"] - 0.2
    assert chord_map.hashes.shape[1:] == (1, 64, 64)  # hashes, never 48x64 frames
    assert chord_map.places  # furniture beside the tape
    path = save_network_map(chord_map, tmp_path / "chord.npz")
    loaded = load_network_map(path)
    assert loaded.edges == chord_map.edges and loaded.places == chord_map.places
    np.testing.assert_array_equal(loaded.hashes, chord_map.hashes)
    with pytest.raises(FileExistsError):
        save_network_map(chord_map, path)


LED = DriveOptions(map_steer=1.0)
"""The map's steering alone."""


def test_the_expert_completes_the_route_the_navigator_plans(chord_map) -> None:
    env = make_network_env("hline", CHORD, max_steps=1500)
    edges = env.unwrapped.network.edges
    end = edges["loop-a"].length_m
    place = next(p for p in chord_map.places if p.edge in ("chord", "loop-b"))
    for start in [("loop-a", end - 3.0), ("chord", 0.5)]:
        result = drive_to(env, CHORD, chord_map, place.name, command_expert(env), start=start)
        assert result["success"], result
        assert result["driven"] == result["intended"]
        assert result["localisation_within_0.5m"] > 0.9
    env.close()


def test_odometry_moves_the_navigators_belief_at_the_cars_own_pace(chord_map, monkeypatch):
    assert 0.02 < chord_map.frame_m < 0.06  # the expert's ~0.57 m/s at 15 frames a second
    env = make_network_env("hline", CHORD, max_steps=120)
    expert = command_expert(env)

    def slow(obs, info):  # the expert's steering at half its throttle
        action = expert(obs, info)
        return np.array([action[0], action[1] / 2], np.float32)

    advances: list[float] = []
    step = Navigator.step

    def watch(self, hash, advance=1.0):
        advances.append(advance)
        return step(self, hash, advance)

    monkeypatch.setattr(Navigator, "step", watch)
    place = next(p for p in chord_map.places if p.edge == "chord")
    for odometry in (False, True):
        advances.clear()
        drive_to(
            env,
            CHORD,
            chord_map,
            place.name,
            slow,
            ("loop-a", 0.5),
            options=DriveOptions(odometry=odometry),
        )
        cruising = np.median(advances[30:])  # past the start's speed-up
        if odometry:
            assert advances[0] == 0.0  # standing at the start
            assert 0.3 < cruising < 0.8, cruising  # about half the mapping drive's pace
        else:
            assert set(advances) == {1.0}  # the mapping drive's pace, whatever the car does
    env.close()


def test_a_wrong_command_takes_the_other_branch(chord_map) -> None:
    env = make_network_env("hline", CHORD, max_steps=300)
    end = env.unwrapped.network.edges["loop-a"].length_m
    taken = {}
    for command in ("left", "straight"):
        obs, info = env.reset(options={"edge": "loop-a", "s_m": end - 2.5})
        act = command_expert(env)
        for _ in range(150):
            obs = {**obs, "command": ["follow", "left", "right", "straight"].index(command)}
            obs, _, terminated, truncated, info = env.step(act(obs, info))
            if terminated or truncated:
                break
        taken[command] = info["edges_driven"]
    assert taken["left"] == ["loop-a", "chord"]
    assert taken["straight"] == ["loop-a", "loop-b"]
    env.close()


def test_the_maps_steering_drives_a_car_that_does_not_steer(chord_map, tmp_path) -> None:
    """The map keeps the expert's steering at each frame; with ``map_steer=1`` a driver that
    never steers follows the lane by it alone, from hashes (teach and repeat), and without it
    leaves the lane within seconds."""
    assert chord_map.steering.shape == chord_map.s_m.shape
    assert chord_map.steering.max() > 0.3 and chord_map.steering.min() < -0.3  # both ways round
    loaded = load_network_map(save_network_map(chord_map, tmp_path / "chord.npz"))
    np.testing.assert_array_equal(loaded.steering, chord_map.steering)
    navigator = Navigator(chord_map, "cabinet")
    for i in range(290, 301):  # the map's own hashes: the belief settles on frame 300
        navigator.step(chord_map.hashes[i])
    assert navigator.prior_steering() == pytest.approx(chord_map.steering[300], abs=0.02)
    env = make_network_env("hline", CHORD, max_steps=600)

    def blind(obs, info):
        return np.array([0.0, 0.6], np.float32)

    start = ("loop-b", 1.0)
    alone = drive_to(env, CHORD, chord_map, "cabinet", blind, start=start)
    led = drive_to(env, CHORD, chord_map, "cabinet", blind, start=start, options=LED)
    assert not alone["success"] and alone["max_abs_cte_m"] > 0.4, alone
    assert led["success"] and led["max_abs_cte_m"] < 0.2, led
    env.close()


def test_the_maps_steering_can_be_left_to_the_driver_at_a_commanded_junction(chord_map) -> None:
    """``map_steer_follow_only``: the prior steers while the command is ``follow`` and not
    while a junction's branch is commanded, so a driver that never steers, led by the map up to
    the junction, leaves the lane there; led all the way, it takes the chord."""
    env = make_network_env("hline", CHORD, max_steps=400)

    def blind(obs, info):
        return np.array([0.0, 0.6], np.float32)

    start = ("loop-a", chord_map.edges["loop-a"]["length_m"] - 3.0)
    led = drive_to(env, CHORD, chord_map, "desk", blind, start=start, options=LED)
    assert led["success"] and led["driven"] == ["loop-a", "chord"], led
    left = drive_to(
        env,
        CHORD,
        chord_map,
        "desk",
        blind,
        start=start,
        options=DriveOptions(map_steer=1.0, map_steer_follow_only=True),
    )
    assert not left["success"] and left["max_abs_cte_m"] > 0.4 and left["driven"] == ["loop-a"]
    assert left["announcements"][0][1].startswith("left at the junction ahead")
    env.close()


def test_the_maps_steering_leads_toward_the_commanded_branch(chord_map, tmp_path) -> None:
    """A map keeps the expert's steering toward each branch of a decision, before the junction
    and just past it on either branch; led by it, a driver that holds to the loop takes the
    commanded chord, and led by a map without it (the mapping drive's branch) it does not."""
    bs = chord_map.branch_steering
    assert bs.shape == (len(chord_map.s_m), len(COMMANDS))
    names = chord_map.edge_names
    loop_b = (chord_map.edge_index == names.index("loop-b")) & (chord_map.s_m < HOLD_M)
    chord = (chord_map.edge_index == names.index("chord")) & (chord_map.s_m < HOLD_M)
    left, straight = COMMANDS.index("left"), COMMANDS.index("straight")
    np.testing.assert_array_equal(bs[loop_b, straight], chord_map.steering[loop_b])
    # told left but believed on loop-b's first metre: the chord's steering at the same metres
    assert np.abs(bs[loop_b, left] - chord_map.steering[loop_b]).max() > 0.2
    np.testing.assert_allclose(bs[chord, left], chord_map.steering[chord])
    lengths = np.array([chord_map.edges[n]["length_m"] for n in names])[chord_map.edge_index]
    far = (chord_map.s_m >= HOLD_M) & (chord_map.s_m < lengths - TAIL_M)  # as it always was
    np.testing.assert_array_equal(bs[far], np.repeat(chord_map.steering[far, None], 4, 1))
    loaded = load_network_map(save_network_map(chord_map, tmp_path / "chord.npz"))
    np.testing.assert_array_equal(loaded.branch_steering, bs)

    env = make_network_env("hline", CHORD, max_steps=400)
    expert = command_expert(env)

    def stubborn(obs, info):  # the expert, told straight on whatever the navigator says
        return expert({**obs, "command": straight}, info)

    start = ("loop-a", chord_map.edges["loop-a"]["length_m"] - 3.0)
    old = dataclasses.replace(chord_map, branch_steering=None)
    drives = {
        which: drive_to(
            env, CHORD, m, "desk", stubborn, start=start, options=DriveOptions(map_steer=0.8)
        )["driven"]
        for which, m in (("branches", chord_map), ("first branch", old))
    }
    assert drives == {
        "branches": ["loop-a", "chord"],
        "first branch": ["loop-a", "loop-b", "loop-a"],
    }
    env.close()


def test_side_passes_find_a_car_off_the_centreline(tmp_path) -> None:
    """A grid hash sees the lane move between its cells when the car drives 8 cm beside the
    centreline: a map of the centreline loses it (and never announces arrival), a map with
    side passes 10 cm left and right keeps it."""
    grid = "hvline:bin=8,grid_rows=2,grid_cols=5,band_top_pct=40,segment=4"
    plain = build_network_map(grid, CHORD)
    sided = build_network_map(grid, CHORD, side_m=(-0.1, 0.1))
    np.testing.assert_array_equal(sided.hashes, plain.hashes)  # the centreline as before
    assert sided.side_hashes.shape == (2, *plain.hashes.shape) and plain.side_hashes is None
    loaded = load_network_map(save_network_map(sided, tmp_path / "sided.npz"))
    assert loaded.side_m == (-0.1, 0.1)
    np.testing.assert_array_equal(loaded.side_hashes, sided.side_hashes)
    env = make_network_env(grid, CHORD, max_steps=400)
    expert = env.unwrapped.route_expert(offset_m=-0.08)  # 8 cm right of the centreline

    def beside(obs, info):
        return expert.act(info["pos"], info["yaw"])

    drives = {
        name: drive_to(env, CHORD, m, "cabinet", beside, start=("loop-b", 0.5))
        for name, m in (("plain", plain), ("sided", sided))
    }
    for drive in drives.values():
        assert 0.06 < drive["max_abs_cte_m"] < 0.12  # beside the centreline, as asked
    assert drives["sided"]["arrived"] and drives["sided"]["localisation_within_0.5m"] > 0.95
    assert not drives["plain"]["arrived"] and drives["plain"]["localisation_within_0.5m"] < 0.6
    with pytest.raises(ValueError, match="side_m: expected non-zero offsets"):
        build_network_map(grid, CHORD, side_m=(0.0,))
    env.close()


def test_the_maps_steering_is_refused_out_of_range_or_from_a_map_without_it(chord_map) -> None:
    env = make_network_env("hline", CHORD, max_steps=10)
    act = command_expert(env)
    with pytest.raises(ValueError, match=r"map_steer must be in \[0, 1\]; got 1.5"):
        DriveOptions(map_steer=1.5)
    old = dataclasses.replace(chord_map, steering=None)  # a map made before maps kept it
    with pytest.raises(ValueError, match="map_steer > 0 needs a map that holds"):
        drive_to(env, CHORD, old, "cabinet", act, options=DriveOptions(map_steer=0.5))
    assert (
        drive_to(env, CHORD, old, "cabinet", act, options=DriveOptions(max_steps=5))["steps"] == 5
    )  # without: fine
    with pytest.raises(ValueError, match="this map holds no steering"):
        Navigator(old, "cabinet").prior_steering()
    env.close()


def test_a_map_of_another_room_is_refused(chord_map) -> None:
    with pytest.raises(ValueError, match="made in another room"):
        chord_map.check_room({"scene": {**SMALL, "track": {"network": "dock"}}})
    with pytest.raises(ValueError, match="no place 'moon'"):
        Navigator(chord_map, "moon")


def test_the_navigator_announces_the_turn_before_the_junction(chord_map) -> None:
    env = make_network_env("hline", CHORD, max_steps=600)
    end = env.unwrapped.network.edges["loop-a"].length_m
    chord_place = next(p for p in chord_map.places if p.edge == "chord")
    said = []
    drive_to(
        env,
        CHORD,
        chord_map,
        chord_place.name,
        command_expert(env),
        start=("loop-a", end - 4.0),
        on_decision=lambda step, decision: said.append(decision.announcement),
    )
    assert said[0].startswith("left at the junction ahead")
    assert said[-1] == f"arrived at {chord_place.name}"
    env.close()


def test_the_turn_is_held_past_the_junction_onto_the_goals_edge(chord_map) -> None:
    """Onto the goal's own edge the navigator still holds the junction's command for HOLD_M, as
    the env does in training (its branches are not yet a lane apart there): 'follow' at the
    junction's mouth leaves the branch to the policy's guess."""
    env = make_network_env("hline", CHORD, max_steps=600)
    end = env.unwrapped.network.edges["loop-a"].length_m
    place = next(p for p in chord_map.places if p.edge == "chord" and p.s_m > 2.0)
    act = command_expert(env)
    given = []  # the command on the chord's first 0.4 m (true position)

    def watch(obs, info):
        if info["edge"] == "chord" and info["edge_s"] < 0.4:
            given.append(COMMANDS[obs["command"]])
        return act(obs, info)

    result = drive_to(env, CHORD, chord_map, place.name, watch, start=("loop-a", end - 3.0))
    env.close()
    assert result["success"], result
    assert given and set(given) == {"left"}, given


def test_the_turn_is_held_when_the_estimate_jumps_to_the_other_branch(chord_map) -> None:
    """Just past a junction the branches look alike, and the estimate may move from the branch
    it chose to the other one. The junction's command still holds there for HOLD_M: it once
    fell to 'follow' 0.15 m past the junction, and a policy that needed 'right' for a few more
    frames kept to the loop, lap after lap (7 of v17's 16 failed validation routes)."""
    names = chord_map.edge_names

    def frames(edge, lo, hi):
        on = np.flatnonzero(
            (chord_map.edge_index == names.index(edge))
            & (chord_map.s_m >= lo)
            & (chord_map.s_m < hi)
        )
        return on[np.argsort(chord_map.s_m[on])]

    end = chord_map.edges["loop-a"]["length_m"]
    place = next(p for p in chord_map.places if p.edge == "chord" and p.s_m > 1.5)
    turn = chord_map.edges["loop-a"]["commands"]["chord"]
    # the map's own hashes: up to the junction, onto the chord, then on the other branch
    shown = [*frames("loop-a", end - 2.0, end + 1.0), *frames("chord", 0.0, 0.15)]
    shown += [*frames("loop-b", 0.2, 1.5)]
    navigator = Navigator(chord_map, place.name)
    said = {}  # (edge, s) the navigator believes -> its command
    for frame in shown:
        decision = navigator.step(chord_map.hashes[frame])
        said[(decision.edge, round(decision.s_m, 2))] = decision.command
    on_the_other = {s: c for (edge, s), c in said.items() if edge == "loop-b"}
    assert on_the_other, said  # the estimate did move to the other branch
    assert {c for s, c in on_the_other.items() if s < HOLD_M - 0.05} == {turn}, on_the_other
    assert {c for s, c in on_the_other.items() if s > HOLD_M + 0.05} == {"follow"}, on_the_other


def test_the_command_is_held_into_a_dead_end_as_far_as_onto_any_edge() -> None:
    """Driven into the dock when the route goes on round the loop, the navigator still says the
    junction's command for HOLD_M of the dock (2.2 m long): it once took a step on an edge
    shorter than 2 WRAP_M for a lap of it and said 'follow' from 0.7 m."""
    dock_map = build_network_map("hline", DOCK)
    env = make_network_env("hline", DOCK, max_steps=200)
    network = env.unwrapped.network
    end = network.edges["loop"].length_m
    assert network.edges["dock"].length_m < 2 * WRAP_M
    commands = network.junctions["loop"].commands
    place = next(p for p in dock_map.places if p.edge == "loop" and 1.0 < p.s_m < end - 4.0)
    act = command_expert(env)
    given = []  # the navigator's command on the dock's 0.3-0.9 m (true position)

    def into_the_dock(obs, info):
        if info["edge"] == "dock" and 0.3 < info["edge_s"] < 0.9:
            given.append(COMMANDS[obs["command"]])
        return act({**obs, "command": COMMANDS.index(commands["dock"])}, info)

    result = drive_to(env, DOCK, dock_map, place.name, into_the_dock, start=("loop", end - 3.0))
    env.close()
    assert result["driven"] == ["loop", "dock"], result
    assert given and set(given) == {commands["loop"]}, given


def test_the_navigator_commands_as_far_ahead_as_the_policy_was_trained(chord_map) -> None:
    """A policy trained with ``env.announce_m`` is commanded that far before a junction: the
    navigator takes the distance from the env it drives in."""
    chord_place = next(p for p in chord_map.places if p.edge == "chord")
    told_at = {}  # metres before the junction at the navigator's first turn command
    for announce_m in (1.5, 0.5):
        env = make_network_env("hline", CHORD, max_steps=600, announce_m=announce_m)
        end = env.unwrapped.network.edges["loop-a"].length_m
        act = command_expert(env)

        def watch(obs, info, act=act, end=end, announce_m=announce_m):
            if obs["command"] != 0 and announce_m not in told_at and info["edge"] == "loop-a":
                told_at[announce_m] = end - info["edge_s"]
            return act(obs, info)

        result = drive_to(env, CHORD, chord_map, chord_place.name, watch, start=("loop-a", end - 4))
        assert result["success"], result
        env.close()
    assert told_at[1.5] > 1.0 and told_at[0.5] < 0.8  # (the estimate's error, not the true s)
    with pytest.raises(ValueError, match="announce_m must be > 0"):
        Navigator(chord_map, chord_place.name, announce_m=0.0)


def _dagger_run(out: Path, steps: int, env: dict, mirror: bool = False) -> Path:
    """A tiny command-conditioned DAgger run on ``env``'s network, one round a 128 steps."""
    from privnav.training.train import train
    from privnav.training.train_config import load_train_config

    config = load_train_config(
        None,
        hash="hline",
        task="network",
        algo="dagger",
        total_steps=steps,
        n_envs=1,
        vec_env="dummy",
        checkpoint_every=steps,
        env=env,
        dagger={"steps_per_round": 128, "mirror": mirror},
    )
    return train(config, out)


def test_navmap_and_navigate_from_the_command_line(tmp_path, capsys) -> None:
    import json

    from privnav.cli import main

    run = _dagger_run(tmp_path / "run", 256, CHORD)
    assert main(["navmap", str(run), "--out", str(tmp_path / "map.npz")]) == 0
    assert "places:" in capsys.readouterr().out
    place = load_network_map(tmp_path / "map.npz").places[0].name
    assert load_network_map(tmp_path / "map.npz").side_m == (-0.1, 0.1)  # the recipe's maps
    assert main(["navmap", str(run), "--out", str(tmp_path / "centre.npz"), "--side-m", "0"]) == 0
    assert load_network_map(tmp_path / "centre.npz").side_m == ()
    assert main(["navmap", str(run), "--out", str(tmp_path / "bad.npz"), "--side-m", "-1"]) == 2
    assert "--side-m must be >= 0 m; got -1.0" in capsys.readouterr().err
    out = tmp_path / "nav"
    argv = ["navigate", str(run), "--map", str(tmp_path / "map.npz"), "--to", place]
    # a plain run drives by the recipe's settings: mirror-averaged, its gain, the map's steering
    assert main([*argv, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"to {place}:" in printed and "each with its mirror image" in printed
    result = json.loads((out / f"to-{place}-seed0.json").read_text())
    assert result["goal"] == place and result["intended"][0] == result["driven"][0]
    assert (out / f"to-{place}-seed0.png").stat().st_size > 10_000
    # flags override the recipe; the file name says which
    plain = ["--no-symmetric", "--steer-gain", "1", "--map-steer", "0"]
    assert main([*argv, "--out", str(out), *plain]) == 0
    alone = json.loads((out / f"to-{place}-seed0-symmetric0-gain1-mapsteer0.json").read_text())
    assert alone["start"] == result["start"] and alone["trail"] != result["trail"]
    # an ensemble of the run with itself: the mean of equal actions, the same drive
    assert main([*argv, "--out", str(out), "--ensemble", str(run)]) == 0
    twice = json.loads((out / f"to-{place}-seed0-ensemble2.json").read_text())
    assert twice["trail"] == result["trail"] and twice["driven"] == result["driven"]
    # steered by the map's steering alone (the map made now holds it): another drive
    assert main([*argv, "--out", str(out), "--map-steer", "1"]) == 0
    led = json.loads((out / f"to-{place}-seed0-mapsteer1.json").read_text())
    assert led["start"] == result["start"] and led["trail"] != alone["trail"]
    refused = main(
        [
            "navigate",
            str(run),
            "--map",
            str(tmp_path / "map.npz"),
            "--to",
            place,
            "--room",
            "2000000",
        ]
    )
    assert refused != 0
    assert "this map was made in another room" in capsys.readouterr().err


def test_a_policy_that_sees_two_hashes_a_frame_navigates_on_a_map_of_one(tmp_path) -> None:
    from privnav.config import to_mapping
    from privnav.navigation import navigate
    from privnav.training.runs import load_run_config

    run = _dagger_run(tmp_path / "stacked", 128, {**CHORD, "frame_stack": 2}, mirror=True)
    room = to_mapping(load_run_config(run).env)
    network_map = build_network_map("hline", room)  # the run's own fields: frame_stack 2
    one = make_network_env("hline", CHORD).observation_space["hash"].shape
    assert network_map.hashes.shape[1:] == one  # the map holds one hash a frame
    goal = network_map.places[0].name
    # the policy gets its two hashes (a wrong shape would fail its CNN), the navigator the newest
    result = navigate(run, network_map, goal, options=DriveOptions(max_steps=20, symmetric=True))
    assert result["steps"] >= 1 and len(result["trail"]) == result["steps"] + 1
    with pytest.raises(ValueError, match=r"as many hashes a frame.*1 \(frame_stack\).*2"):
        navigate(
            [run, _dagger_run(tmp_path / "single", 128, CHORD)],
            network_map,
            goal,
            options=DriveOptions(max_steps=5),
        )


def test_arrival_waits_for_the_estimate_to_reach_the_goal_not_leap_past_it(chord_map) -> None:
    """The map's own hashes walked along the chord through its place, then a leap 2 m past it:
    the rule before ``arrive_past_m`` announced arrival at the leap's first confident frame; the
    default does not (it plans on as past the goal), and ``arrive_frames`` waits that many
    frames in a row. A start whose first estimates lie past the goal, then jump back before it,
    has the goal ahead (v17 drove round the figure-of-eight for a goal 1.8 m ahead)."""
    place = next(p for p in chord_map.places if p.edge == "chord" and 1.5 < p.s_m)
    on_chord = np.flatnonzero(chord_map.edge_index == chord_map.edge_names.index("chord"))
    on_chord = on_chord[np.argsort(chord_map.s_m[on_chord])]
    s = chord_map.s_m[on_chord]
    before = on_chord[(s > place.s_m - 1.0) & (s < place.s_m - 0.3)]
    leap = int(on_chord[np.argmin(np.abs(s - (place.s_m + 2.0)))])
    walk = on_chord[(s > place.s_m - 1.0) & (s < place.s_m + 0.4)]

    def first_arrival(frames, **options):
        navigator = Navigator(chord_map, place.name, **options)
        for k, frame in enumerate(frames):
            decision = navigator.step(chord_map.hashes[frame])
            if decision.arrived:
                return k, decision.s_m
        return None, None

    leaping = [*before, *[leap] * 10]
    k, s_at = first_arrival(leaping, arrive_past_m=math.inf)
    assert k is not None and s_at - place.s_m > 1.5  # arrived where the estimate leapt to
    assert first_arrival(leaping) == (None, None)
    k1, _ = first_arrival(walk)
    k3, s3 = first_arrival(walk, arrive_frames=3)
    assert k1 is not None and k3 == k1 + 2 and 0 <= s3 - place.s_m <= 0.5
    # first frames that match a place past the goal (a start's first estimate may), then the
    # walk: the estimate jumps back before the goal, and the goal is ahead again
    k_back, s_back = first_arrival([*[leap] * 3, *walk])
    assert k_back is not None and -0.05 <= s_back - place.s_m <= 0.5, (k_back, s_back)
    with pytest.raises(ValueError, match="arrive_frames must be an int >= 1"):
        Navigator(chord_map, place.name, arrive_frames=0)
    with pytest.raises(ValueError, match="arrive_past_m must be > 0"):
        Navigator(chord_map, place.name, arrive_past_m=0.0)


def test_the_navigator_part_commands_arrives_and_takes_a_new_goal_while_driving(
    chord_map, tmp_path
):
    """The car part on the map's own hashes, walked along loop-a into the chord: it commands
    the chord's branch before the junction, says it arrived at the chord's place and holds
    ``arrived`` (the pilot stops); a new goal while driving clears it and plans again."""
    from privnav.deploy import NavigatorPart

    path = save_network_map(chord_map, tmp_path / "chord.npz")
    goal = next(p for p in chord_map.places if p.edge == "chord" and p.s_m > 1.0)
    other = next(p for p in chord_map.places if p.edge != "chord")
    said: list[str] = []
    part = NavigatorPart(path, goal=goal.name, on_announcement=said.append)

    def frames(edge: str, up_to_m: float) -> list[int]:
        on = np.flatnonzero(chord_map.edge_index == chord_map.edge_names.index(edge))
        on = on[np.argsort(chord_map.s_m[on])]
        return [int(k) for k in on if chord_map.s_m[k] <= up_to_m]

    end = chord_map.edges["loop-a"]["length_m"]
    walk = [k for k in frames("loop-a", end) if chord_map.s_m[k] > end - 3.0]
    walk += frames("chord", goal.s_m + 0.3)
    outputs = [part.run(chord_map.hashes[k]) for k in walk]
    commands = [command for command, *_ in outputs]
    assert chord_map.edges["loop-a"]["commands"]["chord"] in commands
    assert outputs[-1][2] is True and outputs[-1][3] == "chord"  # arrived, on the chord
    assert said[-1] == f"arrived at {goal.name}"
    prior = outputs[-1][1]
    assert prior is not None and -1.0 <= prior <= 1.0  # the map's steering
    again = part.run(chord_map.hashes[walk[-1]])
    assert again[0] == "follow" and again[2] is True  # arrived holds: the pilot stops
    moved_on = part.run(chord_map.hashes[walk[-1]], other.name)
    assert moved_on[2] is False and part.goal == other.name
    assert part.run(None) == ("follow", None, False, None, None)
    with pytest.raises(ValueError, match="no place 'moon'"):
        part.run(chord_map.hashes[walk[-1]], "moon")


def test_the_navigator_part_follows_a_list_of_turns_and_stops_after_the_last(chord_map, tmp_path):
    """A goal as the community asks for it: the turns at each junction. The map's own hashes
    walked along loop-a's end, the chord and loop-a again: the first junction's turn is the
    chord's, and after the last turn the car stops before the next junction."""
    from privnav.deploy import NavigatorPart

    path = save_network_map(chord_map, tmp_path / "chord.npz")
    junction = chord_map.edges["loop-a"]["commands"]
    to_chord = junction["chord"]
    (tmp_path / "turns.txt").write_text(f"# to the chord\n{to_chord}\n")
    part = NavigatorPart(path, goal=str(tmp_path / "turns.txt"))

    def frames(edge: str, start_m: float = 0.0) -> list[int]:
        on = np.flatnonzero(chord_map.edge_index == chord_map.edge_names.index(edge))
        on = on[np.argsort(chord_map.s_m[on])]
        return [int(k) for k in on if chord_map.s_m[k] >= start_m]

    end = chord_map.edges["loop-a"]["length_m"]
    walk = frames("loop-a", end - 3.0) + frames("chord") + frames("loop-a")
    outputs = [part.run(chord_map.hashes[k]) for k in walk]
    commands = [command for command, *_ in outputs]
    assert to_chord in commands[: len(frames("loop-a", end - 3.0))]
    stop = next(k for k, out in enumerate(outputs) if out[2])
    assert stop > len(walk) - len(frames("loop-a")) and outputs[stop][3] == "loop-a"
    assert outputs[stop][4] > end - 2.0  # before loop-a's junction, the second time
    assert part.said[-1] == "all 1 of the turns taken: stopped"
    other = next(c for c in ("left", "right", "straight") if c not in junction.values())
    (tmp_path / "wrong.txt").write_text(f"{other}\n")
    wrong = NavigatorPart(path, goal=str(tmp_path / "wrong.txt"))
    stopped = [wrong.run(chord_map.hashes[k]) for k in frames("loop-a", end - 3.0)]
    assert stopped[-1][2] and wrong.said[-1].startswith(f"no {other} at the junction ahead")
    (tmp_path / "bad.txt").write_text("left\nbackwards\n")
    with pytest.raises(ValueError, match="line 2: a turn must be one of"):
        NavigatorPart(path, goal=str(tmp_path / "bad.txt"))
