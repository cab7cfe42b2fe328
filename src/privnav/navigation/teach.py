"""A map taught by one drive: the hashes a person's drive recorded, cut into edges by their
marks and named by the graph they wrote. No simulator, no ground truth: numpy and yaml only.

The recording (:class:`~privnav.deploy.parts.MapRecorder` writes it) holds, per frame, the
camera's hash, the person's steering and throttle, and their marks: ``junction`` where one edge
ends and the next begins, ``place NAME`` beside a place, ``end`` where the drive's mapping
stops. The graph file says what was driven::

    speed_m_s: 0.6                 # the taught speed: metres come from the frame count
    metres: frames                 # or throttle: speed_m_s is the speed at full throttle, and a
                                   # frame's metres are speed_m_s x its throttle / fps
    edges:                         # each edge once: its successors and the command to each
      loop-a: {loop-b: straight, chord: left}
      loop-b: {loop-a: follow}
      chord: {loop-a: follow}
    drive: [loop-a, loop-b, loop-a, chord]   # the edges in the order driven, junction to junction

The drive starts where its first edge starts (at a junction, or at a dead end's far end). An
edge driven again later in the drive is passed through, not mapped twice (its first pass is
its map). The map's steering is the person's (the navigator's map prior); so is its steering
toward each branch of a decision, from the pass of the drive that took that branch. Further recordings of the same drive (``passes``: the person drives it again, off to
one side or wandering) become the map's side passes: each map frame takes the frame of each
pass at the same fraction of its edge, and the navigator matches a place by the mean over its
passes. Their offsets are unknown (``side_m`` 0.0).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.navigation.map import NetworkMap, Place

DRIVE_FORMAT = "privnav-drive-1"
"""The recording's format (its header's ``format``)."""
MARKS = ("junction", "end")
"""The marks besides ``place NAME``."""
METRES = ("frames", "throttle")
"""How a taught drive's metres are counted (the graph's ``metres``)."""


def read_recording(path: str | Path) -> tuple[dict[str, Any], dict[str, NDArray[Any]]]:
    """A recording's header and arrays (``hashes``, ``angle``, ``throttle``).

    Raises:
        ValueError: not a recording, or one that holds camera frames (a hash of another shape
            than its spec gives, a raw hash, or any image array).
    """
    from privnav.hashes import make_hash
    from privnav.waypoints.mapfile import read_map_file

    header, arrays = read_map_file(path, DRIVE_FORMAT)  # the map files' format, another kind
    image_hash = make_hash(header["hash"])
    extra = sorted(set(arrays) - {"hashes", "angle", "throttle"})
    hashes = arrays.get("hashes")
    if extra or not image_hash.is_private or hashes is None:
        raise ValueError(
            f"{path} holds {extra or 'no hashes' if hashes is None else 'a raw-frame hash'}: a "
            "recording keeps the camera's private hashes only; record it again with MapRecorder"
        )
    height, width = header["camera_height_px"], header["camera_width_px"]
    expected = image_hash.output_shape(height, width)
    if hashes.dtype != np.uint8 or hashes.shape[1:] != expected:
        raise ValueError(
            f"{path}: its {hashes.dtype} rows of {hashes.shape[1:]} are not {header['hash']} "
            f"hashes of {height}x{width} frames {expected}: frames, or another camera"
        )
    return header, arrays


def _segments(marks: list[tuple[int, str]], n_frames: int, drive: list[str]) -> list[range]:
    """The recording's frames cut at its ``junction`` marks, up to ``end``: one range an edge of
    ``drive``."""
    cuts = sorted(frame for frame, mark in marks if mark == "junction")
    ends = [frame for frame, mark in marks if mark == "end"]
    if len(ends) > 1:
        raise ValueError(
            f"the recording has {len(ends)} 'end' marks (frames {ends}): keep one, where the "
            "mapping drive stops"
        )
    stop = ends[0] if ends else n_frames
    cuts = [c for c in cuts if c < stop]
    if len(cuts) != len(drive) - 1:
        raise ValueError(
            f"the recording has {len(cuts)} junction marks; the graph's drive of {len(drive)} "
            f"edges ({' > '.join(drive)}) needs {len(drive) - 1}: re-drive it, marking each "
            "junction once as the car reaches it (or fix the graph's drive)"
        )
    bounds = [0, *cuts, stop]
    segments = [range(a, b) for a, b in itertools.pairwise(bounds)]
    for name, frames in zip(drive, segments, strict=True):
        if len(frames) < 2:
            raise ValueError(
                f"edge {name!r} holds {len(frames)} frame(s) between its marks: a junction "
                "marked twice? re-drive it with one mark at each junction"
            )
    return segments


def _check_graph(graph: Mapping[str, Any]) -> tuple[dict[str, dict[str, str]], list[str], float]:
    from privnav.sim.network import COMMANDS

    if graph.get("metres", "frames") not in METRES:
        raise ValueError(f"graph: metres must be one of {METRES}; got {graph.get('metres')!r}")

    edges = {
        str(k): {str(s): str(c) for s, c in (v or {}).items()} for k, v in graph["edges"].items()
    }
    drive = [str(e) for e in graph["drive"]]
    speed = float(graph["speed_m_s"])
    if not speed > 0:
        raise ValueError(f"graph: speed_m_s must be > 0 m/s; got {speed!r}")
    for name, successors in edges.items():
        for successor, command in successors.items():
            if successor not in edges:
                raise ValueError(f"graph: edge {name!r} leads to {successor!r}, which has no entry")
            if command not in COMMANDS:
                raise ValueError(
                    f"graph: edge {name!r} to {successor!r}: command must be one of {COMMANDS}; "
                    f"got {command!r}"
                )
        commands = list(successors.values())
        if len(successors) > 1 and (len(set(commands)) < len(commands) or "follow" in commands):
            raise ValueError(
                f"graph: the junction at the end of {name!r} must name each way by its own turn "
                f"(left, right, straight); got {successors}"
            )
        if len(successors) == 1 and commands != ["follow"]:
            raise ValueError(
                f"graph: the junction at the end of {name!r} has one way only ({successors}): "
                "a junction needs two ways, or that way's command is follow"
            )
    missing = [name for name in edges if name not in drive]
    if missing:
        raise ValueError(f"graph: edge(s) {missing} never driven: drive them and add them to drive")
    for a, b in itertools.pairwise(drive):
        if b not in edges.get(a, {}):
            raise ValueError(
                f"graph: the drive goes from {a!r} to {b!r}, which the graph does not join: "
                "the graph and the marks disagree"
            )
    return edges, drive, speed


def _cut(
    recording: str | Path, drive: list[str], names: list[str]
) -> tuple[dict[str, Any], dict[str, NDArray[Any]], list[tuple[int, str]], list[range]]:
    """A recording's header, arrays and marks, and the frames of each edge of the drive."""
    header, arrays = read_recording(recording)
    marks = [(int(frame), str(mark)) for frame, mark in header["marks"]]
    for frame, mark in marks:
        if mark not in MARKS and not mark.startswith("place "):
            raise ValueError(f"mark {mark!r} at frame {frame}: expected {MARKS} or 'place NAME'")
    return header, arrays, marks, _segments(marks, len(arrays["hashes"]), drive)


def _first(segments: list[range], drive: list[str], names: list[str]) -> dict[str, range]:
    """Each edge's frames on its first pass (its map)."""
    return {name: segments[drive.index(name)] for name in names}


def _metres(graph: Mapping[str, Any], header: dict[str, Any], throttle: NDArray[Any]) -> Any:
    """Each frame's metres driven (to the next frame), by the graph's ``metres``."""
    frame_m = float(graph["speed_m_s"]) / float(header["fps"])
    if graph.get("metres", "frames") == "throttle":
        return frame_m * np.clip(np.asarray(throttle, np.float64), 0.0, 1.0)
    return np.full(len(throttle), frame_m)


def _along(metres: Any, frames: range) -> Any:
    """Metres along the edge of each of ``frames`` (the first at 0)."""
    steps = metres[frames.start : frames.stop]
    return np.concatenate([[0.0], np.cumsum(steps[:-1])])


def map_from_drive(
    recording: str | Path, graph: Mapping[str, Any], passes: Sequence[str | Path] = ()
) -> NetworkMap:
    """The map of a taught drive (see the module docstring), with ``passes`` (recordings of the
    same drive again) as its side passes.

    Raises:
        ValueError: a recording with frames in it; marks that do not cut the drive into its
            edges (missing or duplicated); an edge of the graph never driven; a junction with
            one way; a drive the graph does not join; a place marked twice; a pass of another
            hash or camera. Each message says what to re-drive or fix.
    """
    edges, drive, _ = _check_graph(graph)
    names = list(edges)
    header, arrays, marks, segments = _cut(recording, drive, names)
    first = _first(segments, drive, names)
    metres = _metres(graph, header, arrays["throttle"])
    keep, edge_index, s_m = [], [], []
    for k, name in enumerate(names):
        keep += list(first[name])
        edge_index += [k] * len(first[name])
        s_m += list(_along(metres, first[name]))
    places = _places(marks, first, metres, names)
    mapped = {
        name: {
            "length_m": round(float(metres[first[name].start : first[name].stop].sum()), 4),
            "successors": list(edges[name]),
            "commands": dict(edges[name]) if len(edges[name]) > 1 else {},
        }
        for name in names
    }
    side = [_side_pass(p, graph, header, drive, names, first, metres) for p in passes]
    steering = np.asarray(arrays["angle"], np.float32)
    branch = _branch_steering(edges, drive, segments, first, metres, steering)
    return NetworkMap(
        hash=header["hash"],
        hashes=arrays["hashes"][keep],
        edge_index=np.asarray(edge_index, np.int64),
        s_m=np.asarray(s_m, np.float64),
        edges=mapped,
        places=tuple(places),
        room={"taught": Path(recording).name},
        network="taught",
        steering=steering[keep],
        branch_steering=branch,
        side_m=(0.0,) * len(side),
        side_hashes=np.stack(side) if side else None,
    )


def _places(
    marks: list[tuple[int, str]], first: dict[str, range], metres: Any, names: list[str]
) -> list[Place]:
    places: list[Place] = []
    for frame, mark in marks:
        if not mark.startswith("place "):
            continue
        name = mark[len("place ") :].strip()
        if any(p.name == name for p in places):
            raise ValueError(f"place {name!r} is marked twice: keep one mark a place")
        for edge in names:
            on = first[edge]
            if frame in on:
                places.append(Place(name, edge, float(_along(metres, on)[frame - on.start])))
                break
        else:
            raise ValueError(
                f"place {name!r} (frame {frame}) lies on no edge's first pass: mark it while "
                "mapping that edge"
            )
    return places


def _branch_steering(
    edges: dict[str, dict[str, str]],
    drive: list[str],
    segments: list[range],
    first: dict[str, range],
    metres: Any,
    steering: NDArray[np.float32],
) -> NDArray[np.float32]:
    """Per map frame and command, the person's steering, as the simulator's maps hold the
    expert's (:attr:`NetworkMap.branch_steering`): the map's own, but over the last
    :data:`~privnav.navigation.mapping.TAIL_M` of a decision edge toward the branch each command
    names (from a pass of the drive that took that branch, aligned by the metres to the
    junction), and over each branch's first :data:`~privnav.sim.network.HOLD_M` as on the
    commanded branch. A branch the drive never took from there keeps the map's steering."""
    from privnav.navigation.mapping import TAIL_M
    from privnav.sim.network import COMMANDS, HOLD_M

    names = list(edges)
    along = {name: _along(metres, first[name]) for name in names}
    own = {name: steering[first[name].start : first[name].stop] for name in names}
    columns = {name: np.repeat(own[name][:, None], len(COMMANDS), 1) for name in names}
    for name, successors in edges.items():
        if len(successors) < 2:
            continue
        to_end = along[name][-1] - along[name]
        tail = to_end <= TAIL_M
        for successor, command in successors.items():
            column = COMMANDS.index(command)
            taken = [
                segments[p]
                for p in range(len(drive) - 1)
                if drive[p] == name and drive[p + 1] == successor
            ]
            if taken:  # the first pass that took this branch, by metres to the junction
                on = taken[0]
                pass_along = _along(metres, on)
                pass_to_end = pass_along[-1] - pass_along
                columns[name][tail, column] = np.interp(
                    -to_end[tail], -pass_to_end, steering[on.start : on.stop]
                )
            for sibling in successors:  # just past the junction, on either branch
                head = along[sibling] < HOLD_M
                columns[sibling][head, column] = np.interp(
                    along[sibling][head], along[successor], own[successor]
                )
    return np.concatenate([columns[name] for name in names]).astype(np.float32)


def _side_pass(
    recording: str | Path,
    graph: Mapping[str, Any],
    header: dict[str, Any],
    drive: list[str],
    names: list[str],
    first: dict[str, range],
    metres: Any,
) -> NDArray[np.uint8]:
    """A pass's hash for every map frame: its frame at the same fraction of the edge."""
    pass_header, arrays, _, pass_segments = _cut(recording, drive, names)
    pass_first = _first(pass_segments, drive, names)
    for key in ("hash", "camera_height_px", "camera_width_px"):
        if pass_header[key] != header[key]:
            raise ValueError(
                f"pass {recording}: its {key} {pass_header[key]!r} is not the drive's "
                f"{header[key]!r}: record every pass with the same camera and hash"
            )
    pass_metres = _metres(graph, pass_header, arrays["throttle"])
    rows = []
    for name in names:
        at = _along(metres, first[name])
        on = _along(pass_metres, pass_first[name])
        fraction = at / max(at[-1], 1e-9)
        nearest = np.abs(on[None] / max(on[-1], 1e-9) - fraction[:, None]).argmin(axis=1)
        rows.append(arrays["hashes"][pass_first[name].start + nearest])
    return np.concatenate(rows)


def load_graph(path: str | Path) -> dict[str, Any]:
    """A graph file (YAML: ``speed_m_s``, ``edges``, ``drive``).

    Raises:
        ValueError: a missing key (names it).
    """
    import yaml

    graph = yaml.safe_load(Path(path).read_text()) or {}
    missing = [key for key in ("speed_m_s", "edges", "drive") if key not in graph]
    if missing:
        raise ValueError(f"{path}: the graph needs {missing} (see privnav.navigation.teach)")
    return dict(graph)


__all__ = ["DRIVE_FORMAT", "MARKS", "METRES", "load_graph", "map_from_drive", "read_recording"]
