"""The privacy table as markdown, the ranking of hashes and the reconstruction figure."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray


def strongest(result: dict[str, Any]) -> dict[str, Any] | None:
    """The strongest inversion attack's numbers (chosen on validation rooms), or None."""
    name = result["inversion"]["strongest"]
    return None if name is None else {"name": name, **result["inversion"]["attacks"][name]}


def rank_results(results: list[dict[str, Any]]) -> None:
    """Rank hashes from most to least leaking by the strongest attack's PSNR; a hash whose
    interval overlaps the one ranked above it shares its rank (ties ranked as ties)."""
    hashes = [r for r in results if r["role"] == "hash"]
    scored = sorted(
        hashes,
        key=lambda r: -(strongest(r) or {"psnr": {"estimate": -math.inf}})["psnr"]["estimate"],
    )
    rank, previous = 0, None
    for i, r in enumerate(scored):
        best = strongest(r)
        if best is None:
            r["rank"] = None
            continue
        if previous is None or best["psnr"]["high"] < previous["psnr"]["low"]:
            rank = i + 1
        r["rank"] = rank
        previous = best


def _metres(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"


def _ci(interval: dict[str, float] | None, digits: int = 2) -> str:
    if not interval:
        return "–"
    return f"{interval['estimate']:.{digits}f} [{interval['low']:.{digits}f}, {interval['high']:.{digits}f}]"


def _reader_cell(result: dict[str, Any]) -> str:
    if result["status"] != "ok":
        return "FAILED"
    return f"{_ci(result['top1'])} ({result['reader']})"


def privacy_markdown(table: dict[str, Any]) -> str:
    """The table as Markdown: PSNR and identification accuracies first, 95 % intervals over rooms."""
    ref = table["references"]
    results = table["results"]
    lines = [
        "# Privacy: what attackers trained on other rooms recover from each hash",
        "",
        f"Attacks trained on {table['n_train']} frames of other rooms, scored on {table['n_test']} frames "
        f"of {len(table['test_rooms'])} unseen rooms; inversion scored at {table['target_shape'][0]}x"
        f"{table['target_shape'][1]} pixels. CNN attacks averaged over seeds {table['seeds']}; "
        "[95 % bootstrap interval over test rooms]. Person in view in "
        f"{table['person_rate_test']:.0%} of test frames, a word poster in {table['word_rate_test']:.0%}, "
        f"the screen in {table.get('screen_rate_test', 0):.0%}. Word and screen readers: the better "
        "of a CNN and a k-NN vote on validation rooms. "
        f"Wall time {table['wall_time_s'] / 60:.1f} min.",
        "",
        "| rank | input | inversion PSNR dB ↓ (strongest attack) | SSIM ↓ | room re-id top-1 ↓ | "
        "position error, room right (m) ↑ | paired person AUC ↓ | person AUC ↓ | word top-1 ↓ | "
        "screen top-1 ↓ |",
        "|---:|---|---|---|---|---:|---|---|---|---|",
        f"| | no information (training mean image; chance) | {_ci(ref['mean_image']['psnr'])} | "
        f"{_ci(ref['mean_image']['ssim'], 3)} | {ref['room_chance']:.2f} | | 0.50 | "
        f"pose only: {_ci(ref['pose_only_person_auc'])} | {ref['word_chance']:.2f} "
        f"(majority {ref['word_majority']:.2f}) | {ref['screen_chance']:.2f} "
        f"(majority {ref['screen_majority']:.2f}) |",
    ]
    order = sorted(results, key=lambda r: (r["role"] == "control", r.get("rank") or 99))
    for r in order:
        best = strongest(r)
        label = f"`{r['spec']}`" + (" (non-private control)" if r["role"] == "control" else "")
        people, words, reid = r["people"], r["words"], r["reidentification"]
        lines.append(
            f"| {r.get('rank') or ''} | {label} | "
            + (f"{_ci(best['psnr'])} ({best['name']})" if best else "**no attack trained**")
            + f" | {_ci(best['ssim'], 3) if best else '–'} | {_ci(reid['room_top1'])} | "
            f"{_metres(reid['median_position_error_same_room_m'])} | "
            + (_ci(people.get("paired_auc")) if people["status"] == "ok" else "FAILED")
            + " | "
            + (_ci(people.get("auc")) if people["status"] == "ok" else "FAILED")
            + " | "
            + _reader_cell(words)
            + " | "
            + _reader_cell(r["screens"])
            + " |"
        )
    lines += [
        "",
        "## Each inversion attack (test PSNR dB; FAILED = did not beat the mean image on its own "
        "training set, so it measures nothing)",
        "",
        "| input | CNN decoder | region decoder | ridge | k-NN retrieval |",
        "|---|---|---|---|---|",
    ]
    for r in order:
        cells = []
        for name in ("cnn", "region", "ridge", "knn"):
            a = r["inversion"]["attacks"].get(name)
            cells.append(
                "–" if a is None else "FAILED" if a["status"] == "failed" else _ci(a["psnr"])
            )
        lines.append(f"| `{r['spec']}` | " + " | ".join(cells) + " |")
    if table["failed_attacks"]:
        lines += ["", f"Failed attacks: {', '.join(table['failed_attacks'])}."]
    return "\n".join(lines) + "\n"


def reconstruction_figure(
    originals: NDArray[np.uint8],
    mean_image: NDArray[np.uint8],
    reconstructions: dict[str, NDArray[np.uint8]],
    n: int = 6,
) -> Any:
    """Originals (top row) above each attack's reconstructions, for ``n`` test frames."""
    from matplotlib.figure import Figure

    picks = np.linspace(0, len(originals) - 1, n).astype(int)
    rows = [
        ("original (32x40)", originals[picks]),
        ("mean image", np.repeat(mean_image[None], n, 0)),
    ]
    rows += [(spec, recon[picks]) for spec, recon in reconstructions.items()]
    fig = Figure(figsize=(1.6 * n + 2.5, 1.35 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), n, squeeze=False)
    for r, (label, images) in enumerate(rows):
        for c in range(n):
            ax = axes[r][c]
            ax.imshow(images[c], cmap="gray", vmin=0, vmax=255)
            ax.set_xticks([])
            ax.set_yticks([])
            if c == 0:
                ax.set_ylabel(label, fontsize=6, rotation=0, ha="right", va="center")
    fig.suptitle("unseen-room test frames and what each attack rebuilds", fontsize=9)
    return fig


__all__ = ["privacy_markdown", "rank_results", "reconstruction_figure", "strongest"]
