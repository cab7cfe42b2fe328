"""The privacy-utility front: which candidates no other dominates, as a table and a figure."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from privnav.design.config import OBJECTIVES


def pareto_front(points: list[tuple[float, float, float]]) -> list[bool]:
    """Which points no other point dominates (higher utility, lower re-id and inversion).

    >>> pareto_front([(1.0, 0.5, 1.0), (0.5, 0.5, 1.0), (0.2, 0.1, 1.0)])
    [True, False, True]
    """

    def dominates(a: tuple[float, float, float], b: tuple[float, float, float]) -> bool:
        better_or_equal = a[0] >= b[0] and a[1] <= b[1] and a[2] <= b[2]
        return better_or_equal and a != b

    return [not any(dominates(q, p) for q in points if q is not p) for p in points]


def write_front(
    root: Path,
    name: str,
    rows: list[dict[str, Any]],
    pruned: int = 0,
    references: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """``front.json``, ``front.md`` and ``front.png`` of completed candidates ``rows`` (each
    with ``spec``, the objectives and what :func:`~privnav.design.scoring.evaluate_candidate`
    measured) beside the ``references``."""
    on_front = pareto_front([(r["utility"], r["room_reid"], r["inversion_db"]) for r in rows])
    for row, front in zip(rows, on_front, strict=True):
        row["pareto"] = front
    result = {
        "name": name,
        "objectives": list(OBJECTIVES),
        "completed": len(rows),
        "pruned": pruned,
        "candidates": sorted(rows, key=lambda r: (-r["utility"], r["room_reid"])),
        "references": references or [],
        "mean_candidate_wall_s": round(float(np.mean([r["wall_s"] for r in rows])), 1)
        if rows
        else None,
    }
    (root / "front.json").write_text(json.dumps(result, indent=2) + "\n")
    (root / "front.md").write_text(front_markdown(result))
    front_figure(result).savefig(root / "front.png", dpi=110)
    return result


def front_markdown(result: dict[str, Any]) -> str:
    """The candidates and references as a table, the Pareto front first."""
    lines = [
        f"# Hash design `{result['name']}`: {result['completed']} candidates "
        f"({result['pruned']} pruned: a segment that does not fit its cells)",
        "",
        "Utility: validation-room success (thesis criterion) after the design's DAgger budget; "
        "privacy on the privacy dataset's validation rooms: room re-identification top-1 "
        "(lower is more private), ridge inversion in dB over the mean image, paired person AUC "
        "(0.5: the person is invisible). Test rooms were not used.",
        "",
        "| | hash | utility | val coverage | room re-id (chance) | inversion dB | person AUC | min |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for kind, rows in (("ref", result["references"]), ("cand", result["candidates"])):
        for r in rows:
            mark = "reference" if kind == "ref" else ("**front**" if r.get("pareto") else "")
            lines.append(
                f"| {mark} | `{r['spec']}` | {r['utility']:.2f} | {r['val_coverage']:.2f} | "
                f"{r['room_reid']:.2f} ({r['room_reid_chance']:.2f}) | {r['inversion_db']:.2f} | "
                f"{r['person_auc']:.2f} | {r['wall_s'] / 60:.1f} |"
            )
    if result["mean_candidate_wall_s"] is not None:
        mean_min = result["mean_candidate_wall_s"] / 60
        lines += [
            "",
            f"One candidate took {mean_min:.1f} min on average (training, validation, attacks).",
        ]
    return "\n".join(lines) + "\n"


def front_figure(result: dict[str, Any]) -> Any:
    """Utility against room re-identification: every candidate, the front joined, references
    labelled; marker colour is the inversion gain."""
    from privnav.figures.plots import new_figure

    fig = new_figure(figsize=(7.5, 5.0))
    ax = fig.subplots()
    rows = result["candidates"]
    if rows:
        points = ax.scatter(
            [r["room_reid"] for r in rows],
            [r["utility"] for r in rows],
            c=[r["inversion_db"] for r in rows],
            cmap="viridis",
            s=30,
            edgecolors=["black" if r["pareto"] else "none" for r in rows],
        )
        fig.colorbar(points, ax=ax, label="ridge inversion, dB over the mean image")
        front = sorted((r["room_reid"], r["utility"]) for r in rows if r["pareto"])
        ax.plot(*zip(*front, strict=True), color="black", lw=0.8, label="Pareto front")
    for r in result["references"]:
        ax.plot(r["room_reid"], r["utility"], "x", color="tab:red")
        ax.annotate(r["spec"], (r["room_reid"], r["utility"]), fontsize=5)
    if result["references"] or rows:
        chance = (result["references"] or rows)[0]["room_reid_chance"]
        ax.axvline(chance, color="grey", ls=":", lw=0.8, label="re-id chance")
    ax.set_xlabel("room re-identification top-1 (validation rooms; lower = more private)")
    ax.set_ylabel("validation-room success")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(f"hash design {result['name']}: the privacy-utility front")
    ax.legend(fontsize=7, loc="lower right")
    return fig


__all__ = ["front_figure", "front_markdown", "pareto_front", "write_front"]
