"""Make a map from one lap, drive query laps under other conditions, score every matcher.

``privnav waypoints map`` / ``eval`` / ``table`` call :func:`build_map`, :func:`evaluate_map`
and :func:`waypoint_table`. Every query lap is driven by the privileged expert (the question is
where the robot is, not whether it can drive), from another start than the map lap.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from privnav.config import merge
from privnav.hashes import make_hash
from privnav.waypoints.mapping import DriveSpec, Lap, PlaceMap, drive_lap, load_map, save_map
from privnav.waypoints.matchers import MATCHERS
from privnav.waypoints.places import Waypoint, derive_waypoints, load_waypoints
from privnav.waypoints.recognise import (
    Localisation,
    localisation_scores,
    localise,
    waypoint_scores,
)

logger = logging.getLogger(__name__)

THUMBNAIL = "none:height=16,width=16"
"""The raw-frame baseline: a 16x16 thumbnail through the same matchers (not private)."""
RAW = "none"
"""The full grey frame, for the ORB bag-of-words baseline (not private)."""
ORB_LABEL = "ORB bag of words (raw 120x160 frames)"
EMBEDDING_LABEL = "+ learned embedding"


@dataclasses.dataclass(frozen=True)
class QueryCondition:
    name: str
    drive: DriveSpec
    scene: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    """Scene overrides of this condition (light, walkers)."""


def _light(factor: float) -> dict[str, Any]:
    from privnav.sim.scene import LightConfig

    return {"light": LightConfig().scaled(factor)}


OTHER_START = 0.37
CONDITIONS: tuple[QueryCondition, ...] = (
    QueryCondition("map lap", DriveSpec()),
    QueryCondition("other start", DriveSpec(start=OTHER_START)),
    QueryCondition("offset +0.1 m", DriveSpec(start=OTHER_START, offset_m=0.1)),
    QueryCondition("offset -0.1 m", DriveSpec(start=OTHER_START, offset_m=-0.1)),
    QueryCondition("slow (0.7x)", DriveSpec(start=OTHER_START, throttle=0.42)),
    QueryCondition("fast (1.3x)", DriveSpec(start=OTHER_START, throttle=0.78)),
    QueryCondition("dim", DriveSpec(start=OTHER_START), _light(0.5)),
    QueryCondition("bright", DriveSpec(start=OTHER_START), _light(1.5)),
    QueryCondition("people walking", DriveSpec(start=OTHER_START), {"walkers": 4}),
)
"""Query laps: the map lap itself (a sanity check: recall 1), then other starts, lines, speeds,
light and people. Lighting assumes the preset's default light."""


def build_map(
    hash: str,
    room: Mapping[str, Any] | None = None,
    drive: DriveSpec | None = None,
    waypoints_file: str | Path | None = None,
) -> PlaceMap:
    """Drive the reference lap with the expert and keep its hashes and arc lengths.

    Args:
        hash: the camera's hash spec.
        room: ``RoomLoopConfig`` fields of the room (``preset``, ``scene``).
        drive: the reference lap (default: from the start line, on the centreline, 1 m/s).
        waypoints_file: the user's own waypoints (YAML) instead of the derived ones.

    Raises:
        RuntimeError: the expert did not close the lap.
    """
    from privnav.config import from_mapping
    from privnav.envs import RoomLoopConfig
    from privnav.sim import Track

    spec = make_hash(hash).spec
    room = dict(room or {})
    scene = from_mapping(RoomLoopConfig, room, "room").scene_config()
    track = Track(scene.track)
    lap = drive_lap(spec, room, drive)
    if not lap.completed:
        raise RuntimeError(f"build_map: the reference lap did not close ({len(lap.s_m)} frames)")
    waypoints: Sequence[Waypoint] = (
        load_waypoints(waypoints_file, track.length_m)
        if waypoints_file is not None
        else derive_waypoints(scene, track)
    )
    return PlaceMap(spec, lap.hashes, lap.s_m, track.length_m, tuple(waypoints), room)


def _query_room(place_map: PlaceMap, condition: QueryCondition) -> dict[str, Any]:
    room = dict(place_map.room)
    if condition.scene:
        room["scene"] = merge(dict(room.get("scene") or {}), dict(condition.scene))
    return room


@dataclasses.dataclass(frozen=True)
class MapEvaluation:
    """What :func:`evaluate_map` measured: the JSON-ready scores, and for figures each
    (condition, matcher)'s localisation and each condition's query lap."""

    result: dict[str, Any]
    localisations: dict[tuple[str, str], Localisation]
    laps: dict[str, Lap]


def evaluate_map(
    place_map: PlaceMap,
    conditions: Sequence[QueryCondition] = CONDITIONS,
    matchers: Sequence[str] = MATCHERS,
    features: Any = None,
    label: str | None = None,
) -> MapEvaluation:
    """Drive each condition's query lap and score each matcher on it.

    ``features``: what the matchers compare (default: the standardised hash; :class:`OrbBow`
    for the ORB baseline on a raw-frame map); ``label``: the input's name in the table.

    Its ``result`` is ``{"hash", "conditions": [{"name", "frames", "matchers": {name:
    scores}}], ...}`` with localisation scores (recall@1 within 0.25/0.5 m, median error, recall
    at 100 % precision) and per-waypoint detection.
    """
    rows: list[dict[str, Any]] = []
    localisations: dict[tuple[str, str], Localisation] = {}
    laps: dict[str, Lap] = {}
    for condition in conditions:
        lap: Lap = drive_lap(place_map.hash, _query_room(place_map, condition), condition.drive)
        laps[condition.name] = lap
        entry: dict[str, Any] = {
            "name": condition.name,
            "frames": len(lap.s_m),
            "lap_completed": lap.completed,
            "max_abs_cte_m": round(float(np.max(np.abs(lap.cte_m))), 3),
            "matchers": {},
        }
        for matcher in matchers:
            start = time.perf_counter()
            found = localise(place_map, lap, matcher, features)
            per_frame_ms = 1000 * (time.perf_counter() - start) / len(lap.s_m)
            waypoints = waypoint_scores(place_map, found)
            detected = [w for w in waypoints if w["detected"]]
            precisions = [w["precision"] for w in waypoints if w["precision"] is not None]
            entry["matchers"][matcher] = {
                **localisation_scores(found),
                "waypoints_detected": f"{len(detected)}/{len(waypoints)}",
                "min_waypoint_precision": min(precisions) if precisions else None,
                "median_delay_m": (
                    round(float(np.median([w["delay_m"] for w in detected])), 3)
                    if detected
                    else None
                ),
                "waypoints": waypoints,
                "ms_per_frame": round(per_frame_ms, 3),
            }
            localisations[(condition.name, matcher)] = found
        rows.append(entry)
    result = {
        "hash": place_map.hash,
        "input": label or place_map.hash,
        "private": make_hash(place_map.hash).is_private,
        "map_frames": len(place_map.s_m),
        "track_length_m": round(place_map.track_length_m, 3),
        "waypoints": [dataclasses.asdict(w) for w in place_map.waypoints],
        "conditions": rows,
    }
    return MapEvaluation(result, localisations, laps)


def evaluate_into(
    place_map: PlaceMap, out: str | Path, matchers: Sequence[str] = MATCHERS
) -> dict[str, Any]:
    """:func:`evaluate_map` on every condition, written into ``out``: ``waypoints.json``,
    ``waypoints.md`` and the figures (``privnav waypoints eval``).

    Raises:
        FileExistsError: ``out`` already holds ``waypoints.json``.
    """
    from privnav.waypoints.figures import write_figures

    out = Path(out)
    if (out / "waypoints.json").exists():
        raise FileExistsError(f"{out} already holds waypoints.json; choose another --out")
    start = time.time()
    evaluation = evaluate_map(place_map, matchers=matchers)
    write_figures(out, place_map, evaluation.localisations, evaluation.laps)
    table = {"results": [evaluation.result], "wall_time_s": round(time.time() - start, 1)}
    _write(out, "waypoints.json", table)
    (out / "waypoints.md").write_text(waypoints_markdown(table))
    return evaluation.result


OTHER_ROOMS_DRIVE = DriveSpec(start=OTHER_START, offset_m=0.1, throttle=0.7)
"""The query lap in each other room: another start, line and speed than its map lap."""


def other_rooms(
    hash: str,
    n_rooms: int = 5,
    matchers: Sequence[str] = MATCHERS,
    features_for: Any = None,
) -> dict[str, Any]:
    """Each of the first ``n_rooms`` test rooms (``privnav.sim.rooms``) gets its own map lap and
    one query lap (:data:`OTHER_ROOMS_DRIVE`): does the method, not one room, localise?

    Returns per matcher the mean recall@1 within 0.5 m with a 95 % bootstrap interval over
    rooms, and each room's scores. ``features_for``: map → features (the ORB baseline).
    """
    from privnav.config import to_mapping
    from privnav.evaluation.stats import bootstrap_ci
    from privnav.sim.rooms import random_scene, room_ids

    per_room: dict[str, list[dict[str, float]]] = {m: [] for m in matchers}
    ids = room_ids("test", n_rooms)
    for room_id in ids:
        room = {"scene": to_mapping(random_scene(room_id))}
        place_map = build_map(hash, room)
        features = features_for(place_map) if features_for is not None else None
        lap = drive_lap(place_map.hash, room, OTHER_ROOMS_DRIVE)
        for matcher in matchers:
            per_room[matcher].append(
                {
                    "room": room_id,
                    **localisation_scores(localise(place_map, lap, matcher, features)),
                }
            )
    summary = {}
    for matcher, rows in per_room.items():
        recall = np.array([r["recall@1_0.5m"] for r in rows])
        summary[matcher] = {
            "recall@1_0.5m": bootstrap_ci(recall).to_json(),
            "rooms": rows,
        }
    return {"rooms": ids, "drive": dataclasses.asdict(OTHER_ROOMS_DRIVE), "matchers": summary}


def _orb_features(place_map: PlaceMap) -> Any:
    from privnav.waypoints.matchers import OrbBow

    return OrbBow(place_map.hashes)


def _write(out: Path, name: str, data: Any) -> None:
    (out / name).write_text(json.dumps(data, indent=2) + "\n")


def waypoint_table(
    hashes: Sequence[str],
    out: str | Path,
    room: Mapping[str, Any] | None = None,
    conditions: Sequence[QueryCondition] = CONDITIONS,
    matchers: Sequence[str] = MATCHERS,
    baselines: bool = True,
    n_other_rooms: int = 5,
    embedding: Sequence[str] = (),
) -> dict[str, Any]:
    """Map and evaluate every hash in one room, and (``baselines``) the raw-frame baselines: the
    16x16 thumbnail through the same matchers and ORB with a bag of words; writes
    ``waypoints.json``, ``waypoints.md``, each hash's map (``maps/``; the baselines' maps hold
    raw pixels and are not written) and figures (``figures/<input>/``) into ``out``. Each input
    is also mapped and queried in ``n_other_rooms`` test rooms (:func:`other_rooms`; 0: not).
    The hashes in ``embedding`` are evaluated a second time through a learned embedding
    trained on training rooms (:mod:`privnav.waypoints.embedding`).

    Raises:
        FileExistsError: ``out`` already holds a table (results are never overwritten).
    """
    from privnav.waypoints.figures import write_figures

    out = Path(out)
    if (out / "waypoints.json").exists():
        raise FileExistsError(f"{out} already holds waypoints.json; choose another --out")
    inputs: list[tuple[str, str]] = [(make_hash(h).spec, "") for h in hashes]  # fail early
    inputs += [(make_hash(h).spec, EMBEDDING_LABEL) for h in embedding]
    if baselines:
        inputs += [(make_hash(THUMBNAIL).spec, ""), (make_hash(RAW).spec, ORB_LABEL)]
    (out / "maps").mkdir(parents=True, exist_ok=True)
    start = time.time()
    results = []
    embeddings: dict[str, Any] = {}
    for spec, label in inputs:
        if label == EMBEDDING_LABEL:
            from privnav.waypoints.embedding import train_embedding

            embeddings[spec], summary = train_embedding(spec)
            logger.info("embedding for %s trained: %s", spec, summary)
        name = (
            f"{spec} {label}"
            if label == EMBEDDING_LABEL
            else label.split(" (")[0]
            if label
            else spec
        )
        safe = (
            name.replace(":", "_")
            .replace(",", "_")
            .replace("=", "")
            .replace(" ", "-")
            .replace("+", "")
        )
        path = out / "maps" / f"{safe}.npz"
        place_map = load_map(path) if path.exists() else build_map(spec, room)
        private = make_hash(spec).is_private
        if private and label != EMBEDDING_LABEL and not path.exists():
            save_map(place_map, path)
        features_for: Any = None
        if label == ORB_LABEL:
            features_for = _orb_features
        elif label == EMBEDDING_LABEL:
            features_for = embeddings[spec].features_for
        features = features_for(place_map) if features_for is not None else None
        shown = f"`{spec}` {label}" if label == EMBEDDING_LABEL else label or None
        evaluation = evaluate_map(place_map, conditions, matchers, features, shown)
        result = evaluation.result
        if label == EMBEDDING_LABEL:
            result["embedding"] = summary
        result["map_file"] = str(path.relative_to(out)) if private else None
        if n_other_rooms:
            result["other_rooms"] = other_rooms(spec, n_other_rooms, matchers, features_for)
        results.append(result)
        figures, hash_features = out / "figures" / safe, features is None
        write_figures(figures, place_map, evaluation.localisations, evaluation.laps, hash_features)
        logger.info("%s done", name)
    table = {"results": results, "wall_time_s": round(time.time() - start, 1)}
    _write(out, "waypoints.json", table)
    (out / "waypoints.md").write_text(waypoints_markdown(table))
    return table


def _label(result: Mapping[str, Any]) -> str:
    name = result.get("input", result["hash"])
    shown = f"`{name}`" if name == result["hash"] else name
    return shown if result.get("private", True) else f"{shown} (raw, not private)"


def waypoints_markdown(table: Mapping[str, Any]) -> str:
    """Matcher × hash × condition: recall@1 at 0.5 m (and 0.25 m), recall at 100 % precision,
    waypoints detected, their worst precision."""
    lines = [
        "# Where am I on the loop? Place recognition from hashes",
        "",
        "Map: one expert lap from the start line on the centreline; queries: one expert lap per "
        "condition from another start (the map lap itself first, as a check). recall@1: share of "
        "query frames whose best match lies within 0.5 m (0.25 m) along the loop; R@P100: recall "
        "at 100 % precision (thresholding the match confidence); waypoints: detected / all, "
        f"worst per-waypoint precision. Wall time {table['wall_time_s'] / 60:.1f} min.",
        "",
        "| input | matcher | condition | recall@1 0.5 m | 0.25 m | median error m | R@P100 | "
        "waypoints | worst precision | ms/frame |",
        "|---|---|---|---:|---:|---:|---:|---|---:|---:|",
    ]
    for result in table["results"]:
        for condition in result["conditions"]:
            for matcher, s in condition["matchers"].items():
                worst = s["min_waypoint_precision"]
                lines.append(
                    f"| {_label(result)} | {matcher} | {condition['name']} | "
                    f"{s['recall@1_0.5m']:.3f} | {s['recall@1_0.25m']:.3f} | "
                    f"{s['median_error_m']:.2f} | {s['recall_at_100%_precision_0.5m']:.3f} | "
                    f"{s['waypoints_detected']} | {'–' if worst is None else f'{worst:.2f}'} | "
                    f"{s['ms_per_frame']:.2f} |"
                )
    with_rooms = [r for r in table["results"] if "other_rooms" in r]
    if with_rooms:
        rooms = with_rooms[0]["other_rooms"]
        lines += [
            "",
            f"## Other rooms, each with its own map ({len(rooms['rooms'])} test rooms)",
            "",
            "Each room: one map lap, one query lap from another start, 0.1 m off the centre line, "
            "at 1.2x the speed. recall@1 within 0.5 m, mean over rooms [95 % bootstrap interval].",
            "",
            "| input | " + " | ".join(rooms["matchers"]) + " |",
            "|---|" + "---|" * len(rooms["matchers"]),
        ]
        for r in with_rooms:
            cells = []
            for scores in r["other_rooms"]["matchers"].values():
                ci = scores["recall@1_0.5m"]
                cells.append(f"{ci['estimate']:.3f} [{ci['low']:.3f}, {ci['high']:.3f}]")
            lines.append(f"| {_label(r)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
