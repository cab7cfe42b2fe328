"""Road networks: geometry, junction commands, the edge tracker, rooms that draw them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from privnav.sim.network import (
    COMMANDS,
    EDGE_NAMES,
    NETWORKS,
    UNTAPED_HEAD_M,
    Edge,
    RoadNetwork,
    network_of,
)
from privnav.sim.rooms import RoomDistribution, random_scene, room_ids
from privnav.sim.route import EdgeTracker
from privnav.sim.track import Track, TrackConfig


def network(name: str, **track: object) -> RoadNetwork:
    return network_of(Track(TrackConfig(network=name, **track)))  # type: ignore[arg-type]


def test_the_loop_network_is_the_loop() -> None:
    track = Track(TrackConfig())
    net = network_of(track)
    assert list(net.edges) == ["loop"]
    assert net.edges["loop"].length_m == pytest.approx(track.length_m, rel=1e-3)
    assert net.junctions["loop"].commands == {"loop": "follow"}


@pytest.mark.parametrize("clockwise", [False, True])
def test_edges_join_where_their_successors_begin(clockwise: bool) -> None:
    for name in ("chord", "dock", "eight"):
        net = network(name, clockwise=clockwise)
        for edge in net.edges.values():
            for successor in edge.successors:
                gap = np.linalg.norm(edge.points[-1] - net.edges[successor].points[0])
                assert gap < 0.02, (name, edge.name, successor, gap)
                turn = math.remainder(
                    net.edges[successor].headings[0] - edge.headings[-1], 2 * math.pi
                )
                assert abs(turn) < math.radians(10), (name, edge.name, successor)  # no kink


@pytest.mark.parametrize("clockwise", [False, True])
def test_branches_are_drivable_and_fit_the_room(clockwise: bool) -> None:
    for name in ("chord", "dock"):
        net = network(name, clockwise=clockwise)
        if not clockwise:  # (the mirrored default chord runs too near the loop: rooms redraw)
            assert net.check(8.4, 6.6, 0.4) is None
        for edge in net.edges.values():
            heading = np.unwrap(edge.headings[:-1])
            curvature = np.abs(np.diff(heading)) / np.diff(edge.s_m)[:-1]
            assert np.max(curvature) < 1 / 0.6, (name, edge.name)  # the car turns ~0.55 m


def test_junction_commands_name_the_branch_by_its_turn() -> None:
    chord = network("chord")  # anticlockwise: the interior, and the chord, lie to the left
    assert chord.junctions["loop-a"].commands == {"loop-b": "straight", "chord": "left"}
    assert chord.junctions["chord"].commands == {"loop-a": "follow"}  # a merge
    mirrored = network("chord", clockwise=True)
    assert mirrored.junctions["loop-a"].commands["chord"] == "right"
    dock = network("dock")
    assert dock.dead_ends == ["dock"]
    assert dock.junctions["loop"].commands["dock"] == "left"
    eight = network("eight")
    assert eight.junctions["lobe-1"].commands == {"lobe-2": "straight"}  # the crossing
    assert set(COMMANDS) == {"follow", "left", "right", "straight"}


def test_tape_stays_off_the_junction_mouth() -> None:
    net = network("chord")
    edges, _ = net.tape_curves()
    tape = np.vstack(edges)
    # where the chord leaves the loop, its first metre lies inside the loop's lane: no tape there
    mouth = net.edges["chord"].pose_at(0.3)[:2]
    assert np.min(np.linalg.norm(tape - mouth, axis=1)) > net.half_width_m - 0.1
    # and every edge's outer tape away from junctions is there
    far = net.edges["loop-b"].offset_curve(net.half_width_m)[len(net.edges["loop-b"].points) // 2]
    assert np.min(np.linalg.norm(tape - far, axis=1)) < 0.01


def test_an_untaped_branch_leaves_the_road_it_joins_taped_through() -> None:
    """The masking ablation: without the chord's tape, the loop's lines run on through the
    junction's mouth (where the chord's lane cut loop-b's), and no tape lies on the chord."""
    net = network("chord")
    edges, centres = net.tape_curves(untaped=("chord",))
    assert len(edges) == 2 * (len(net.edges) - 1) and len(centres) == len(net.edges) - 1
    tape = np.vstack(edges)
    chord_middle = net.edges["chord"].pose_at(0.5 * net.edges["chord"].length_m)[:2]
    assert np.min(np.linalg.norm(tape - chord_middle, axis=1)) > net.half_width_m
    # loop-b's tape (edges 2 and 3): longer than with the chord taped (the mouth is closed)
    full_edges, _ = net.tape_curves()
    assert sum(map(len, edges[2:4])) > sum(map(len, full_edges[2:4]))
    # another network's edge changes nothing here (a split's rooms share one scene); a typo fails
    assert len(net.tape_curves(untaped=("dock",))[0]) == len(full_edges)
    with pytest.raises(ValueError, match="untaped edges \\['spur'\\] are no network's edges"):
        net.tape_curves(untaped=("spur",))
    # the names untaped_edges accepts are every network's edges, no more
    names = {name for layout in NETWORKS for name in network(layout).edges}
    assert names == set(EDGE_NAMES)


def test_untaping_the_docks_loop_leaves_the_approach_taped() -> None:
    """The dock network's loop is its junction's way on and the way into it: untaped, only the
    stretch past the junction loses its tape, not the metres the car drives to get there."""
    net = network("dock")
    loop, dock = net.edges["loop"], net.edges["dock"]
    edges, centres = net.tape_curves(untaped=("loop",))
    tape = np.vstack(edges + centres)

    def taped(edge: Edge, s_m: float) -> bool:
        return bool(np.min(np.linalg.norm(tape - edge.pose_at(s_m)[:2], axis=1)) < 0.02)

    assert not any(taped(loop, s) for s in (0.5, 1.5, UNTAPED_HEAD_M - 0.2))  # past the junction
    assert all(taped(loop, loop.length_m - d) for d in (5.0, 3.0, 1.5))  # the approach
    assert taped(dock, 0.5 * dock.length_m)


def drive(net: RoadNetwork, tracker: EdgeTracker, path: list[tuple[str, float, float]]) -> None:
    for edge, s_from, s_to in path:
        for s in np.arange(s_from, s_to, 0.04):
            tracker.update(*net.edges[edge].pose_at(float(s))[:2])


def test_the_tracker_follows_the_branch_the_car_takes() -> None:
    net = network("chord")
    end = net.edges["loop-a"].length_m
    for branch in ("chord", "loop-b"):
        tracker = EdgeTracker(net, "loop-a", end - 2.0)
        drive(net, tracker, [("loop-a", end - 2.0, end), (branch, 0.0, 3.0)])
        assert tracker.edge == branch and tracker.committed
        assert tracker.previous_edge == "loop-a" and tracker.junctions_passed == 1


def test_the_tracker_keeps_its_lobe_over_the_crossing() -> None:
    net = network("eight")
    tracker = EdgeTracker(net, "lobe-1", 0.5)
    lobe = net.edges["lobe-1"].length_m
    drive(net, tracker, [("lobe-1", 0.5, lobe), ("lobe-2", 0.0, 1.0)])
    assert tracker.edge == "lobe-2"
    assert tracker.s_m == pytest.approx(1.0, abs=0.1)  # not 0 or the far end of lobe-1


def test_a_dead_end_is_reported() -> None:
    net = network("dock")
    tracker = EdgeTracker(net, "dock", 0.0)
    dock = net.edges["dock"]
    drive(net, tracker, [("dock", 0.0, dock.length_m + 0.1)])
    assert tracker.at_dead_end


def test_shortest_path_and_its_errors() -> None:
    net = network("chord")
    assert net.shortest_path("loop-a", "loop-a") == ["loop-a"]
    assert net.shortest_path("loop-b", "chord") == ["loop-b", "loop-a", "chord"]
    with pytest.raises(ValueError, match="unknown edge 'sofa'"):
        net.shortest_path("loop-a", "sofa")
    with pytest.raises(ValueError, match="network must be one of"):
        TrackConfig(network="maze")


def test_network_rooms_draw_every_kind_and_leave_loop_rooms_unchanged() -> None:
    dist = RoomDistribution(networks=("chord", "dock", "eight"))
    kinds = {random_scene(room, dist=dist).track.network for room in room_ids("train", 12)}
    assert kinds == {"chord", "dock", "eight"}
    plain = random_scene(5)
    assert plain.track.network == "loop"
    assert plain == random_scene(5, dist=RoomDistribution())


def test_a_room_whose_spur_would_lie_inside_the_loops_lane_is_redrawn() -> None:
    dist = RoomDistribution(networks=("chord", "dock", "eight"))
    net = network_of(Track(random_scene(1_000_008, dist=dist).track))  # drew such a spur once
    edge_tapes, centre_tapes = net.tape_curves()
    assert len(centre_tapes) == len(net.edges) and min(map(len, edge_tapes + centre_tapes)) >= 2


def test_nearest_distances_are_numpy_norms_minimum_to_the_bit():
    from privnav.sim.curves import nearest_distances

    rng = np.random.default_rng(1)
    a, b = rng.uniform(-3, 3, (400, 2)), rng.uniform(-3, 3, (250, 2))
    b[:5] = a[:5]  # distance 0 too
    expected = np.min(np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2), axis=1)
    np.testing.assert_array_equal(nearest_distances(a, b), expected)
    assert nearest_distances(a[:1], a[:1])[0] == 0.0
