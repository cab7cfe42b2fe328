"""Which room properties predict failure: a suite's per-room outcomes against what each room drew.

Every room of the distribution is a deterministic draw (:func:`privnav.sim.rooms.random_scene`),
so its properties can be read back from its id without rendering: the contrast between tape and
floor, the loop's tightest bend, the lane width, the driving direction, the light and the clutter.
:func:`failure_factors` pools the attempts of one or more suite results per room and ranks each
property against the rooms' success rates (Spearman's rho, with a permutation p-value).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.evaluation.stats import average_ranks
from privnav.sim.rooms import random_scene
from privnav.sim.scene import SceneConfig
from privnav.sim.track import Track

PROPERTIES = {
    "edge_tape_contrast": "abs(luma(edge tape) - luma(floor)) / 255",
    "centre_tape_contrast": "abs(luma(centre tape) - luma(floor)) / 255",
    "max_curvature_per_m": "the loop's tightest bend [1/m]",
    "lane_width_m": "lane width [m]",
    "clockwise": "1 for a clockwise loop",
    "headlight": "ambient + diffuse headlight intensity",
    "sun": "directional light intensity",
    "texture_richness": "procedural texture richness (0..1)",
    "n_obstacles": "pieces of furniture",
    "obstacle_clearance_m": "least gap between a lane edge and furniture [m]",
}
"""The properties read back from a room id, and what each measures."""


def _luma(rgb: Iterable[float]) -> float:
    r, g, b = (float(c) for c in rgb)
    return 0.299 * r + 0.587 * g + 0.114 * b


def room_properties(room_id: int, base: SceneConfig | None = None) -> dict[str, float]:
    """The :data:`PROPERTIES` of room ``room_id`` (drawn on ``base``, the default scene if None).

    >>> p = room_properties(2000000)
    >>> sorted(p) == sorted(PROPERTIES) and 0 <= p["edge_tape_contrast"] <= 1
    True
    """
    scene = random_scene(room_id, base)
    track = Track(scene.track)
    floor = _luma(scene.floor_rgb)
    return {
        "edge_tape_contrast": round(abs(_luma(scene.tape_edge_rgb) - floor) / 255, 4),
        "centre_tape_contrast": round(abs(_luma(scene.tape_centre_rgb) - floor) / 255, 4),
        "max_curvature_per_m": round(float(np.max(np.abs(track.curvature))), 4),
        "lane_width_m": scene.track.lane_width_m,
        "clockwise": float(scene.track.clockwise),
        "headlight": round(scene.light.ambient + scene.light.diffuse, 4),
        "sun": round(scene.light.sun, 4),
        "texture_richness": round(scene.texture_richness, 4),
        "n_obstacles": float(scene.n_obstacles),
        "obstacle_clearance_m": round(scene.obstacle_clearance_m, 4),
    }


def spearman(x: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """Spearman's rank correlation (ties averaged); 0 when either side is constant.

    >>> spearman(np.array([1.0, 2.0, 3.0]), np.array([10.0, 30.0, 20.0]))
    0.5
    """
    rx, ry = average_ranks(x), average_ranks(y)
    if rx.std() == 0 or ry.std() == 0:
        return 0.0
    return float(np.corrcoef(rx, ry)[0, 1])


def failure_factors(
    suite_files: Iterable[str | Path],
    condition: str = "test rooms",
    permutations: int = 2000,
    seed: int = 0,
) -> dict[str, Any]:
    """Per room, the success rate over every attempt of ``condition`` in the suite results;
    per property, Spearman's rho with it and a two-sided permutation p-value.

    Raises:
        ValueError: no file holds the condition, or it covers fewer than 3 rooms.
    """
    outcomes: dict[int, list[bool]] = {}
    files = [Path(f) for f in suite_files]
    for path in files:
        result = json.loads(path.read_text())
        for c in result["conditions"]:
            if c["name"] == condition:
                for attempt in c["attempts"]:
                    outcomes.setdefault(int(attempt["room"]), []).append(bool(attempt["success"]))
    if len(outcomes) < 3:
        raise ValueError(
            f"failure_factors: needs a condition {condition!r} over >= 3 rooms; found "
            f"{len(outcomes)} room(s) in {len(files)} file(s)"
        )
    rooms = sorted(outcomes)
    success = np.array([np.mean(outcomes[r]) for r in rooms])
    props = [room_properties(r) for r in rooms]
    rng = np.random.default_rng(seed)
    factors: list[dict[str, Any]] = []
    for name, meaning in PROPERTIES.items():
        values = np.array([p[name] for p in props])
        rho = spearman(values, success)
        null = np.array([spearman(values, rng.permutation(success)) for _ in range(permutations)])
        factors.append(
            {
                "property": name,
                "meaning": meaning,
                "rho": round(rho, 3),
                "p": round(float((np.sum(np.abs(null) >= abs(rho)) + 1) / (permutations + 1)), 4),
                "mean_failing_rooms": _mean(values[success == 0]),
                "mean_lapping_rooms": _mean(values[success == 1]),
            }
        )
    factors.sort(key=lambda f: f["p"])
    return {
        "condition": condition,
        "files": [str(f) for f in files],
        "rooms": [
            {"room": r, "success": round(float(s), 3), **p}
            for r, s, p in zip(rooms, success, props, strict=True)
        ],
        "factors": factors,
    }


def _mean(values: NDArray[np.float64]) -> float | None:
    return round(float(values.mean()), 4) if len(values) else None


def factors_markdown(result: dict[str, Any], title: str) -> str:
    """The factors as a table, the strongest first."""
    lines = [
        f"### {title}: which room properties predict success ({result['condition']}, "
        f"{len(result['rooms'])} rooms)",
        "",
        "| property | Spearman rho with room success | permutation p | mean, rooms never "
        "succeeded | mean, rooms always succeeded |",
        "|---|---:|---:|---:|---:|",
    ]
    for f in result["factors"]:
        fail = "–" if f["mean_failing_rooms"] is None else f"{f['mean_failing_rooms']:.3f}"
        lap = "–" if f["mean_lapping_rooms"] is None else f"{f['mean_lapping_rooms']:.3f}"
        lines.append(
            f"| {f['property']} ({f['meaning']}) | {f['rho']:+.2f} | {f['p']:.3f} | {fail} | {lap} |"
        )
    return "\n".join(lines) + "\n"


__all__ = ["PROPERTIES", "factors_markdown", "failure_factors", "room_properties", "spearman"]
