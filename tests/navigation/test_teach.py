"""A map taught by one drive: recorded by the car part, cut by its marks, named by the graph,
and navigated on in the simulator's room, with no ground truth in the map."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from privnav.deploy import MapRecorder
from privnav.navigation import command_expert, drive_to, make_network_env, reset_options
from privnav.navigation.teach import load_graph, map_from_drive

SMALL = {"camera": {"height_px": 48, "width_px": 64}}
CHORD = {"scene": {**SMALL, "track": {"network": "chord"}}}
DRIVE = ["loop-a", "loop-b", "loop-a", "chord"]


@pytest.fixture(scope="module")
def taught(tmp_path_factory):
    """The expert as the person: loop-a, loop-b, loop-a again, the chord, a junction mark each
    time the car comes onto the next edge, a place mark halfway along the chord, and the end
    mark at the chord's end. Returns the recording, the graph and the place's true metres."""
    folder = tmp_path_factory.mktemp("teach")
    env = make_network_env("hline", CHORD, max_steps=5000)
    obs, info = env.reset(seed=0, options=reset_options(CHORD, route=DRIVE, s_m=0.0))
    network = env.unwrapped.network
    recorder = MapRecorder(folder / "drive.npz", "hline", camera_px=(48, 64))
    expert = command_expert(env)
    edge, passed, speeds, place_s, full = info["edge"], 0, [], None, []
    chord_m = network.edges["chord"].length_m
    for _ in range(5000):
        mark = None
        if info["edge"] != edge:  # the person presses the junction button
            mark, edge, passed = "junction", info["edge"], passed + 1
        if passed == len(DRIVE) - 1 and place_s is None and info["edge_s"] >= chord_m / 2:
            mark, place_s = "place desk", info["edge_s"]
        if passed == len(DRIVE) - 1 and info["edge_s"] >= chord_m - 0.1:
            mark = "end"
        action = expert(obs, info)
        recorder.run(obs["hash"], float(action[0]), float(action[1]), mark)
        speeds.append(info["forward_vel"])
        full.append(info["forward_vel"] / max(float(action[1]), 1e-3))  # speed per throttle
        if mark == "end":
            break
        obs, _, terminated, truncated, info = env.step(action)
        assert not (terminated or truncated)
    junctions = {name: dict(network.junctions[name].commands) for name in network.junctions}
    env.close()
    path = recorder.shutdown()
    graph = {
        "speed_m_s": float(np.median(speeds[20:])),
        "edges": {
            name: junctions.get(name, {})
            if len(network.edges[name].successors) > 1
            else {network.edges[name].successors[0]: "follow"}
            for name in network.edges
        },
        "drive": DRIVE,
        "full_throttle_m_s": float(np.median(full[20:])),
    }
    (folder / "graph.yaml").write_text(yaml.safe_dump(graph))
    return path, folder / "graph.yaml", place_s


def test_a_map_taught_by_one_drive_holds_its_edges_places_and_the_persons_steering(taught):
    path, graph_file, place_s = taught
    network_map = map_from_drive(path, load_graph(graph_file))
    env = make_network_env("hline", CHORD)
    network = env.unwrapped.network
    env.close()
    assert set(network_map.edge_names) == set(network.edges)
    for name in network.edges:  # metres from the frame count at the taught speed
        taught_m, true_m = network_map.edges[name]["length_m"], network.edges[name].length_m
        assert abs(taught_m - true_m) < 0.15 * true_m, (name, taught_m, true_m)
    (desk,) = network_map.places
    assert desk.edge == "chord" and abs(desk.s_m - place_s) < 0.2
    assert network_map.steering is not None and network_map.branch_steering is not None
    # toward the chord, loop-a's last metres steer as the drive's third pass did (it took the
    # chord); toward loop-b, as its first (the map's own)
    from privnav.sim.network import COMMANDS

    commands = network_map.edges["loop-a"]["commands"]
    on = np.flatnonzero(network_map.edge_index == network_map.edge_names.index("loop-a"))
    to_end = network_map.edges["loop-a"]["length_m"] - network_map.s_m[on]
    tail = on[to_end < 1.5]
    chord = network_map.branch_steering[tail, COMMANDS.index(commands["chord"])]
    loop_b = network_map.branch_steering[tail, COMMANDS.index(commands["loop-b"])]
    assert np.allclose(loop_b, network_map.steering[tail])
    gap = np.abs(chord - loop_b)  # the same curve up to the last frames, where the ways part
    assert gap[: len(gap) // 2].max() < 0.05 and gap[-5:].max() > 0.1, gap
    assert network_map.hashes.shape[1:] == (1, 64, 64)  # hashes, never frames
    with np.load(path) as saved:
        assert set(saved.files) == {"header", "hashes", "angle", "throttle"}
        assert json.loads(str(saved["header"]))["contains_raw_frames"] is False


def test_metres_can_come_from_the_throttle_and_a_second_pass_becomes_a_side_pass(taught, tmp_path):
    path, graph_file, place_s = taught
    graph = load_graph(graph_file)
    by_throttle = {**graph, "metres": "throttle", "speed_m_s": graph["full_throttle_m_s"]}
    network_map = map_from_drive(path, by_throttle)
    env = make_network_env("hline", CHORD)
    network = env.unwrapped.network
    env.close()
    for name in network.edges:
        taught_m, true_m = network_map.edges[name]["length_m"], network.edges[name].length_m
        assert abs(taught_m - true_m) < 0.15 * true_m, (name, taught_m, true_m)
    assert abs(network_map.places[0].s_m - place_s) < 0.2
    with pytest.raises(ValueError, match="metres must be one of"):
        map_from_drive(path, {**graph, "metres": "wheels"})

    # the same drive again as a pass: each map frame finds itself at the same fraction
    passed = map_from_drive(path, graph, passes=[path])
    assert passed.side_m == (0.0,) and passed.side_hashes is not None
    assert np.array_equal(passed.side_hashes[0], passed.hashes)
    # a pass whose marks came a frame late still lines up within a frame or two of the edge
    with np.load(path) as data:
        marks = json.loads(str(data["header"]))["marks"]
    late = _rewrite(path, tmp_path / "late.npz", header={"marks": [[f + 1, m] for f, m in marks]})
    shifted = map_from_drive(path, graph, passes=[late])
    assert shifted.side_hashes is not None and shifted.side_hashes.shape == (
        1,
        *passed.hashes.shape,
    )
    other = _rewrite(path, tmp_path / "other.npz", header={"camera_width_px": 80})
    with pytest.raises(ValueError, match=r"camera_width_px 80 is not the drive.s 64"):
        map_from_drive(path, graph, passes=[other])


def test_the_navigator_reaches_a_taught_place_through_the_junction(taught):
    """The car (the command expert obeying the navigator) starts on loop-a and is sent to the
    taught place on the chord: the navigator, on the taught map alone, must command the
    chord's branch at the junction and announce arrival at the place."""
    path, graph_file, _ = taught
    network_map = map_from_drive(path, load_graph(graph_file))
    env = make_network_env("hline", CHORD, max_steps=1500)
    try:
        result = drive_to(env, CHORD, network_map, "desk", command_expert(env), ("loop-a", 0.5))
    finally:
        env.close()
    assert result["driven"] == ["loop-a", "chord"], result["driven"]
    assert result["arrived"] and result["distance_to_goal_m"] <= 0.5, result
    assert result["success"]


def _rewrite(path: Path, out: Path, **changes) -> Path:
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    header = json.loads(str(arrays.pop("header")))
    header.update(changes.pop("header", {}))
    arrays.update(changes)
    np.savez(out, header=np.array(json.dumps(header)), **arrays)
    return out


def test_a_bad_drive_or_graph_says_what_to_redrive_and_writes_nothing(taught, tmp_path):
    path, graph_file, _ = taught
    graph = load_graph(graph_file)
    with np.load(path) as data:
        marks = json.loads(str(data["header"]))["marks"]
    junctions = [m for m in marks if m[1] == "junction"]
    cases = [
        ({"header": {"marks": [m for m in marks if m != junctions[1]]}}, graph, "junction marks"),
        (
            {"header": {"marks": [*marks, [junctions[0][0] + 1, "junction"]]}},
            graph,
            "junction marks",
        ),
        ({}, {**graph, "drive": ["loop-a", "loop-b", "loop-a", "loop-b"]}, "never driven"),
        ({}, {**graph, "edges": {**graph["edges"], "chord": {"loop-a": "left"}}}, "one way only"),
        ({}, {**graph, "drive": ["loop-a", "chord", "loop-b", "loop-a"]}, "does not join"),
        ({"header": {"marks": [*marks, [marks[-1][0] - 3, "place desk"]]}}, graph, "marked twice"),
        ({"hashes": np.zeros((5, 48, 64, 3), np.uint8)}, graph, "frames, or another camera"),
        ({"frames": np.zeros((5, 48, 64, 3), np.uint8)}, graph, "private hashes only"),
        ({"header": {"hash": "none:height=16,width=16"}}, graph, "raw-frame hash"),
    ]
    for k, (changes, bad_graph, message) in enumerate(cases):
        bad = _rewrite(path, tmp_path / f"bad{k}.npz", **changes)
        with pytest.raises(ValueError, match=message):
            map_from_drive(bad, bad_graph)
    with pytest.raises(FileExistsError, match="never overwritten"):
        MapRecorder(path, "hline")
    recorder = MapRecorder(tmp_path / "frames.npz", "hline", camera_px=(48, 64))
    with pytest.raises(ValueError, match="never a frame"):
        recorder.run(np.zeros((48, 64, 3), np.uint8), 0.0, 0.5)


def test_navmap_makes_the_map_from_a_recorded_drive(taught, tmp_path, capsys):
    from privnav.cli import main
    from privnav.navigation import load_network_map

    path, graph_file, _ = taught
    out = tmp_path / "taught.npz"
    args = ["navmap", "--from-drive", str(path), "--graph", str(graph_file), "--out", str(out)]
    assert main([*args, "--pass", str(path)]) == 0
    assert "1 side passes), edges" in capsys.readouterr().out
    assert load_network_map(out).side_hashes is not None
    out.unlink()
    assert main(args) == 0
    assert "places: desk" in capsys.readouterr().out
    assert load_network_map(out).places[0].name == "desk"
    assert main(["navmap", "--from-drive", str(path), "--out", str(tmp_path / "x.npz")]) != 0
    assert "go together" in capsys.readouterr().err
    assert not (tmp_path / "x.npz").exists()
