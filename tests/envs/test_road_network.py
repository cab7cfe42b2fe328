"""The road-network task: commands, the route expert, the branch taken, what leaves the env."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import privnav.envs  # noqa: F401  (registers the envs)
from privnav.sim.network import COMMANDS

SMALL = {"camera": {"height_px": 48, "width_px": 64}}


def make(network: str, **kwargs: object) -> gym.Env:
    scene = {**SMALL, "track": {"network": network}}
    return gym.make("privnav/RoadNetwork-v0", hash="hline", scene=scene, **kwargs)


def drive(env: gym.Env, options: dict, steps: int, command: str | None = None):
    """The route expert drives; ``command`` instead steers by that command at every junction
    (the env re-plans to obey it), as a policy would."""
    obs, info = env.reset(seed=0, options=options)
    expert = env.unwrapped.route_expert()
    seen = []
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(expert.act(info["pos"], info["yaw"]))
        seen.append((info["command"], int(obs["command"])))
        if terminated or truncated:
            break
    return obs, info, seen, terminated


def test_the_expert_completes_a_route_and_is_told_each_junction() -> None:
    env = make("chord", max_steps=800)
    route = ["loop-a", "chord", "loop-a", "loop-b"]
    obs, info, seen, terminated = drive(env, {"route": route, "s_m": 0.5}, 800)
    assert not terminated
    assert info["edges_driven"][:4] == route
    commands = [c for i, (c, _) in enumerate(seen) if i == 0 or seen[i - 1][0] != c]
    assert commands[:4] == ["follow", "left", "follow", "straight"]
    assert all(COMMANDS[index] == name for name, index in seen)  # obs and info agree
    assert set(obs) == {"hash", "command"} and obs["hash"].dtype == np.uint8
    env.close()


def test_the_other_branch_is_taken_when_the_route_says_so() -> None:
    env = make("chord", max_steps=400)
    end = env.unwrapped.network.edges["loop-a"].length_m
    _, chord, _, _ = drive(env, {"route": ["loop-a", "chord"], "s_m": end - 2.5}, 120)
    _, straight, _, _ = drive(env, {"route": ["loop-a", "loop-b"], "s_m": end - 2.5}, 120)
    assert chord["edges_driven"] == ["loop-a", "chord"]
    assert straight["edges_driven"] == ["loop-a", "loop-b"]
    env.close()


def test_the_dock_ends_the_episode_as_a_truncation() -> None:
    env = make("dock", max_steps=1000)
    end = env.unwrapped.network.edges["loop"].length_m
    _, info, _, terminated = drive(env, {"route": ["loop", "dock"], "s_m": end - 1.0}, 400)
    assert info["dead_end"] and not terminated and info["edge"] == "dock"
    env.close()


def test_no_raw_pixels_in_observations_or_info() -> None:
    env = make("eight", max_steps=50)
    _obs, info = env.reset(seed=1)
    assert env.observation_space["hash"].shape == (1, 64, 64)  # the hash, not a 48x64 frame
    for value in info.values():
        assert not (isinstance(value, np.ndarray) and value.size > 16)
    with pytest.raises(PermissionError):
        env.unwrapped.debug_camera_frame()
    env.close()


def test_bad_reset_options_name_what_was_wrong() -> None:
    env = make("chord")
    with pytest.raises(ValueError, match="unknown edge 'sofa'"):
        env.reset(options={"edge": "sofa"})
    with pytest.raises(ValueError, match="no way from 'loop-b' onto 'chord'"):
        env.reset(options={"route": ["loop-b", "chord"]})
    with pytest.raises(ValueError, match="s_m"):
        env.reset(options={"edge": "chord", "s_m": 99.0})
    env.close()


def test_random_network_rooms_of_a_split() -> None:
    env = gym.make("privnav/RandomNetworks-v0", hash="hline", rooms="test", n_rooms=3, scene=SMALL)
    kinds = set()
    for room in (2_000_000, 2_000_001, 2_000_002):
        _obs, info = env.reset(options={"room": room})
        kinds.add(env.unwrapped.network.name)
        assert info["room"] == room and info["edge"] in env.unwrapped.network.edges
    assert kinds <= {"chord", "dock", "eight"}
    env.close()


def where(info: dict) -> tuple:
    return info["pos"], info["yaw"]


def test_untaped_share_drives_off_the_loop_with_its_continuation_untaped() -> None:
    """The masking ablation's rooms as training data: a junction start between the loop and a
    way off it is driven with the loop's continuation untaped and the route off the loop; the
    next episode in a room is taped again (the compiled room kept), and the expert never drives
    the untaped edge (nor labels it as the other command's way)."""
    kwargs = {"hash": "hline", "rooms": "test", "n_rooms": 8, "scene": SMALL}
    env = gym.make("privnav/RandomNetworks-v0", junction_starts=1.0, untaped_share=1.0, **kwargs)
    base = env.unwrapped
    for room, network, stay in ((2_000_006, "dock", "loop"), (2_000_002, "eight", None)):
        _, info = env.reset(seed=0, options={"room": room})
        assert base.network.name == network
        assert base.untaped_edges == ((stay,) if stay else ())  # an eight has nothing to untape
    room = 2_000_000  # a chord
    env.reset(options={"room": room, "edge": "loop-a", "s_m": 1.0})
    taped = base.sim
    assert base.untaped_edges == ()
    _, info = env.reset(options={"room": room})
    assert base.untaped_edges == ("loop-b",) and base.next_edge == "chord"
    assert base.sim is not taped
    expert = base.route_expert()
    told = set()
    for _ in range(240):
        _, _, terminated, truncated, info = env.step(expert.act(*where(info)))
        told.add(info["command"])
        assert expert.alternatives(*where(info)) == []  # no label for the untaped way
        if terminated or truncated:
            break
    assert "left" in told  # (where a taped room's labels would be)
    assert info["edges_driven"][:3] == ["loop-a", "chord", "loop-a"]
    assert "loop-b" not in info["edges_driven"]
    env.reset(options={"room": room, "edge": "loop-a", "s_m": 1.0})
    assert base.sim is taped and base.untaped_edges == ()
    env.close()
    with pytest.raises(ValueError, match="untaped_share must be in"):
        make("chord", untaped_share=1.5)
    with pytest.raises(ValueError, match=r"untaped_share draws untaped rooms.*RandomNetworks"):
        make("chord", untaped_share=0.5)


def test_junction_starts_put_random_starts_before_a_decision() -> None:
    env = make("chord", junction_starts=1.0)
    end = env.unwrapped.network.edges["loop-a"].length_m
    for seed in range(5):
        _, info = env.reset(seed=seed)
        assert info["edge"] == "loop-a" and end - 5.05 <= info["edge_s"] <= end - 1.45
    env.close()
    with pytest.raises(ValueError, match="junction_starts must be in"):
        make("chord", junction_starts=2.0)
    with pytest.raises(ValueError, match="bend_starts is for the loop"):
        make("chord", bend_starts=0.5)


def test_merge_starts_put_random_starts_before_a_merge() -> None:
    env = make("chord", merge_starts=1.0)
    edges = env.unwrapped.network.edges
    seen = set()
    for seed in range(8):
        _, info = env.reset(seed=seed)
        end = edges[info["edge"]].length_m
        assert info["edge"] in ("chord", "loop-b") and end - 4.05 <= info["edge_s"] <= end - 1.45
        seen.add(info["edge"])
    assert seen == {"chord", "loop-b"}  # both edges that join loop-a
    env.close()
    env = make("dock", merge_starts=1.0)  # no merge: anywhere, by length
    assert {env.reset(seed=seed)[1]["edge"] for seed in range(12)} == {"loop", "dock"}
    env.close()
    with pytest.raises(ValueError, match=r"merge_starts must be in \[0, 1 - junction_starts\]"):
        make("chord", junction_starts=0.5, merge_starts=0.6)


def test_the_command_is_given_announce_m_before_the_junction() -> None:
    def first_told(announce_m: float) -> float:
        """Metres before the junction at which the command is first given (and its
        counterfactual labels first offered)."""
        env = make("chord", max_steps=400, announce_m=announce_m)
        end = env.unwrapped.network.edges["loop-a"].length_m
        _, info = env.reset(seed=0, options={"route": ["loop-a", "chord"], "s_m": end - 3.0})
        expert = env.unwrapped.route_expert()
        for _ in range(100):
            if info["command"] != "follow":
                assert expert.alternatives(info["pos"], info["yaw"])  # offered from then on
                break
            assert expert.alternatives(info["pos"], info["yaw"]) == []
            *_, info = env.step(expert.act(info["pos"], info["yaw"]))
        env.close()
        assert info["command"] == "left" and info["edge"] == "loop-a"
        return end - info["edge_s"]

    assert 1.4 <= first_told(1.5) <= 1.5  # the default (ANNOUNCE_M)
    assert 0.4 <= first_told(0.5) <= 0.5
    with pytest.raises(ValueError, match="announce_m must be in"):
        make("chord", announce_m=0.0)


def test_the_expert_says_what_every_other_command_would_do_at_a_decision() -> None:
    env = make("chord", max_steps=400)
    end = env.unwrapped.network.edges["loop-a"].length_m
    _, info = env.reset(seed=0, options={"route": ["loop-a", "chord"], "s_m": end - 3.0})
    expert = env.unwrapped.route_expert()
    told = []  # (command given, its action, the alternatives) at each step
    for _ in range(130):
        action = expert.act(info["pos"], info["yaw"])
        told.append((info["command"], action, expert.alternatives(info["pos"], info["yaw"])))
        *_, info = env.step(action)
    assert told[0][0] == "follow" and told[0][2] == []  # 3 m before: nothing to choose yet
    deciding = [(command, action, alts) for command, action, alts in told if alts]
    assert len(deciding) >= 10 and {command for command, _, _ in deciding} == {"left"}
    # the one other way is straight on: one alternative, and it steers right of the chord's
    straight = [COMMANDS.index("straight")]
    assert all([index for index, _ in alts] == straight for *_, alts in deciding)
    # (the two labels part only 0.3 m before the junction, where the lookahead reaches it)
    gaps = [alts[0][1][0] - action[0] for _, action, alts in deciding]
    assert max(gaps) > 0.5 and min(gaps) > -0.01
    assert told[-1][2] == []  # past the split: the branch taken is known
    env.close()


@pytest.mark.parametrize("network, junction", [("chord", "loop-a"), ("dock", "loop")])
def test_off_loop_share_sets_how_often_random_routes_leave_the_loop(network, junction) -> None:
    off_loop = {"chord": "chord", "dock": "dock"}[network]
    for share, expected in ((1.0, {off_loop}), (0.0, None)):
        env = make(network, junction_starts=1.0, off_loop_share=share)
        planned = set()
        for seed in range(6):
            _, info = env.reset(seed=seed)
            assert info["edge"] == junction
            planned.add(env.unwrapped.next_edge)
        if expected:
            assert planned == expected
        else:
            assert off_loop not in planned and len(planned) == 1
        assert env.unwrapped.network.junctions[junction].off_loop == off_loop
        env.close()
    with pytest.raises(ValueError, match="off_loop_share must be in"):
        make("chord", off_loop_share=1.5)


def test_random_routes_take_either_way_without_an_off_loop_share() -> None:
    env = make("chord", junction_starts=1.0)
    planned = set()
    for seed in range(12):
        env.reset(seed=seed)
        planned.add(env.unwrapped.next_edge)
    assert planned == {"chord", "loop-b"}
    env.close()
