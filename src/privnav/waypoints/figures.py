"""Figures of place recognition: the loop with its waypoints, true vs recognised arc length
along a query lap, the map × query similarity matrix, precision-recall curves."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from privnav.waypoints.mapping import Lap, PlaceMap
from privnav.waypoints.recognise import Localisation, pr_curve


def waypoint_map_figure(place_map: PlaceMap) -> Figure:
    """The room from above with every waypoint marked and named."""
    from privnav.config import from_mapping
    from privnav.envs import RoomLoopConfig
    from privnav.figures.plots import map_figure
    from privnav.sim import Track
    from privnav.sim.geometry import map_geometry

    scene = from_mapping(RoomLoopConfig, dict(place_map.room), "room").scene_config()
    track = Track(scene.track)
    fig = map_figure(map_geometry(scene, track), title="semantic waypoints along the loop")
    ax = fig.axes[0]
    for w in place_map.waypoints:
        x, y, _ = track.pose_at(w.s_m)
        ax.plot(x, y, "o", color="tab:red", ms=5)
        ax.annotate(
            f"{w.name} ({w.s_m:.1f} m)",
            (x, y),
            fontsize=6,
            xytext=(4, 4),
            textcoords="offset points",
        )
    return fig


def trace_figure(place_map: PlaceMap, results: Mapping[str, Localisation], title: str) -> Figure:
    """True and recognised arc length over one query lap, one line per matcher."""
    fig = Figure(figsize=(7.5, 3.6), layout="constrained")
    ax = fig.add_subplot()
    first = next(iter(results.values()))
    ax.plot(first.s_true, color="black", lw=2, label="true")
    for name, r in results.items():
        ax.plot(r.s_hat, ".", ms=2.5, label=f"recognised ({name})")
    for w in place_map.waypoints:
        ax.axhline(w.s_m, color="0.8", lw=0.6)
    ax.set_xlabel("query frame")
    ax.set_ylabel("arc length [m]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    return fig


def similarity_figure(place_map: PlaceMap, query_hashes: np.ndarray, title: str) -> Figure:
    """Cosine similarity of every query frame (columns) to every map place (rows)."""
    from privnav.waypoints.matchers import Features

    features = Features(place_map.hashes)
    sims = features.map @ features(query_hashes).T
    fig = Figure(figsize=(5.5, 4.5), layout="constrained")
    ax = fig.add_subplot()
    image = ax.imshow(sims, aspect="auto", cmap="viridis", origin="lower")
    fig.colorbar(image, ax=ax, label="cosine similarity")
    ax.set_xlabel("query frame")
    ax.set_ylabel("map place")
    ax.set_title(title, fontsize=9)
    return fig


def pr_figure(results: Mapping[str, Localisation], title: str) -> Figure:
    """Precision-recall of accepting a match above a confidence threshold, one curve each."""
    fig = Figure(figsize=(5.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    for name, r in results.items():
        precision, recall = pr_curve(r)
        ax.plot(recall, precision, lw=1.2, label=name)
    ax.set_xlabel("recall (within 0.5 m)")
    ax.set_ylabel("precision")
    ax.set_xlim(0, 1.01)
    ax.set_ylim(0, 1.01)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=6)
    return fig


def write_figures(
    out: Path,
    place_map: PlaceMap,
    localisations: Mapping[tuple[str, str], Localisation],
    laps: Mapping[str, Lap],
    similarity: bool = True,
) -> list[Path]:
    """The figures of one map's evaluation into ``out``; returns their paths.

    ``localisations`` and ``laps`` are a :class:`~privnav.waypoints.evaluate.MapEvaluation`'s:
    each (condition, matcher)'s localisation and each condition's query lap.

    The trace and the similarity matrix show the first query lap that is not the map lap;
    ``similarity=False`` leaves the matrix out (it compares standardised hashes, so it is
    drawn for hash features only).
    """
    out.mkdir(parents=True, exist_ok=True)
    conditions = list(laps)
    matchers = list(dict.fromkeys(m for _, m in localisations))
    query = conditions[1] if len(conditions) > 1 else conditions[0]
    figures = {
        "map.png": waypoint_map_figure(place_map),
        "trace.png": trace_figure(
            place_map,
            {m: localisations[(query, m)] for m in matchers},
            f"{place_map.hash}: query lap '{query}'",
        ),
        "pr.png": pr_figure(
            {f"{c} ({matchers[-1]})": localisations[(c, matchers[-1])] for c in conditions},
            f"{place_map.hash}: precision-recall, {matchers[-1]} matcher",
        ),
    }
    if similarity:
        figures["similarity.png"] = similarity_figure(
            place_map, laps[query].hashes, f"{place_map.hash}: map x query '{query}'"
        )
    paths = []
    for name, fig in figures.items():
        fig.savefig(out / name, dpi=110)
        paths.append(out / name)
    return paths
