"""Figures. Every function takes data and returns a matplotlib ``Figure``; none shows or saves.

Hash figures use gamma correction (``(n / max) ** gamma``) so that sparse cells, which hold most
of the information, stay visible next to the crowded diagonal (thesis figures 5.3/5.4).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from privnav.hashes import HistogramHash, ImageHash, make_hash, to_grey
from privnav.sim.geometry import MapGeometry

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DEFAULT_GAMMA = 0.3


def new_figure(**kwargs: Any) -> Figure:
    """A matplotlib ``Figure`` (constrained layout), not attached to pyplot: no display, no
    global state. matplotlib loads here, on the first figure, not when this module is imported."""
    from matplotlib.figure import Figure

    return Figure(layout="constrained", **kwargs)


def _gamma(counts: NDArray[np.int64], gamma: float) -> NDArray[np.float64]:
    peak = max(int(counts.max()), 1)
    return (counts / peak) ** gamma


def _channel_names(h: HistogramHash) -> list[str]:
    directions = getattr(h, "directions", ("",))
    named = {
        (1, 1): ["all"],
        (1, 2): ["left", "right"],
        (2, 2): ["top-left", "top-right", "bottom-left", "bottom-right"],
    }
    rows, cols = h.grid
    regions = named.get((rows, cols)) or [f"r{i}c{j}" for i in range(rows) for j in range(cols)]
    return [f"{region} {direction}".strip() for region in regions for direction in directions]


def _draw_hash(axes: Sequence, counts: NDArray[np.int64], h: HistogramHash, gamma: float) -> None:
    names = _channel_names(h)
    for c, ax in enumerate(axes):
        ax.imshow(_gamma(counts[c], gamma), cmap="magma", origin="upper", interpolation="nearest")
        ax.set_title(names[c] if c < len(names) else f"channel {c}", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    if len(axes):
        axes[0].set_ylabel("min bin ↓", fontsize=7)
        axes[0].set_xlabel("max bin →", fontsize=7)


def hash_figure(
    image: NDArray[np.uint8], image_hash: ImageHash | str, gamma: float = DEFAULT_GAMMA
) -> Figure:
    """The grey image beside every channel of its hash.

    Args:
        image: uint8 ``(H, W)`` or RGB ``(H, W, 3)``.
        image_hash: a histogram hash or its spec.
        gamma: display exponent for the counts.

    Raises:
        TypeError: the hash is the raw image (``none``), which has no histogram to draw.
    """
    h = make_hash(image_hash)
    if not isinstance(h, HistogramHash):
        raise TypeError(
            f"hash_figure: {h.spec!r} is not a histogram hash; choose one of the hashes"
        )
    grey = to_grey(image, "hash_figure")
    counts = h.counts(grey)
    n = counts.shape[0]
    cols = min(n, 4)
    rows = int(np.ceil(n / cols))
    fig = new_figure(figsize=(3.0 + 2.2 * cols, 2.4 * rows))
    grid = fig.add_gridspec(rows, cols + 1, width_ratios=[1.6] + [1] * cols)
    ax_image = fig.add_subplot(grid[:, 0])
    ax_image.imshow(grey, cmap="gray", vmin=0, vmax=255)
    ax_image.set_title(f"grey frame {grey.shape[0]}×{grey.shape[1]}", fontsize=8)
    ax_image.axis("off")
    axes = [fig.add_subplot(grid[i // cols, 1 + i % cols]) for i in range(n)]
    _draw_hash(axes, counts, h, gamma)
    fig.suptitle(f"{h.spec}  (γ = {gamma})", fontsize=9)
    return fig


def bin_comparison_figure(
    image: NDArray[np.uint8], base_spec: str, bins: Sequence[int], gamma: float = DEFAULT_GAMMA
) -> Figure:
    """First channel of the same hash at several bin sizes (thesis figure 4.4)."""
    grey = to_grey(image, "bin_comparison_figure")
    base = make_hash(base_spec)
    fig = new_figure(figsize=(2.6 * (len(bins) + 1), 2.8))
    axes = fig.subplots(1, len(bins) + 1)
    axes[0].imshow(grey, cmap="gray", vmin=0, vmax=255)
    axes[0].axis("off")
    axes[0].set_title("grey frame", fontsize=8)
    for ax, b in zip(axes[1:], bins, strict=True):
        h = (
            make_hash(base.spec + f",bin={b}")
            if ":" in base.spec
            else make_hash(f"{base.spec}:bin={b}")
        )
        if not isinstance(h, HistogramHash):
            raise TypeError(f"bin_comparison_figure: {base.spec!r} is not a histogram hash")
        counts = h.counts(grey)
        ax.imshow(_gamma(counts[0], gamma), cmap="magma", interpolation="nearest")
        ax.set_title(f"bin {b}: {h.levels}×{h.levels}", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{base.name}: bin size (γ = {gamma})", fontsize=9)
    return fig


def _draw_map(ax: Any, geometry: MapGeometry) -> None:
    ax.plot(*geometry.walls.T, color="black", lw=2)
    ax.plot(*np.vstack([geometry.left_edge, geometry.left_edge[:1]]).T, color="0.45", lw=1)
    ax.plot(*np.vstack([geometry.right_edge, geometry.right_edge[:1]]).T, color="0.45", lw=1)
    ax.plot(*geometry.centreline[::8].T, color="goldenrod", lw=1, ls="--", label="centreline")
    for name, outline in geometry.obstacles.items():
        ax.fill(*outline.T, color="tab:brown", alpha=0.5)
        centre_x, centre_y = outline.mean(axis=0)
        ax.text(centre_x, centre_y, name, fontsize=7, ha="center", va="center")
    start_x, start_y = geometry.centreline[0]
    ax.plot(start_x, start_y, marker=">", color="green", ms=8, ls="", label="s = 0 (anticlockwise)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def map_figure(
    geometry: MapGeometry,
    trajectories: Sequence[NDArray[np.float64]] = (),
    labels: Sequence[str] | None = None,
    title: str = "",
) -> Figure:
    """Top-down map: walls, lane edges, centreline, furniture, and optional trajectories.

    Args:
        geometry: from :meth:`privnav.sim.RoomSim.map_geometry`.
        trajectories: ``(T, 2)`` positions [m] each (validation runs: thesis figure 5.8).
        labels: a legend entry per trajectory.
    """
    fig = new_figure(figsize=(7.5, 6.0))
    ax = fig.add_subplot()
    _draw_map(ax, geometry)
    for i, trajectory in enumerate(trajectories):
        trajectory = np.asarray(trajectory)
        ax.plot(trajectory[:, 0], trajectory[:, 1], lw=1.2, label=labels[i] if labels else None)
        ax.plot(trajectory[0, 0], trajectory[0, 1], "o", ms=3, color="black")
    ax.set_title(
        title or f"track {geometry.track_length_m:.1f} m, lane {geometry.lane_width_m:.2f} m"
    )
    ax.legend(loc="upper right", fontsize=6)
    return fig


def positions_figure(
    geometry: MapGeometry,
    positions: NDArray[np.float64],
    timesteps: NDArray[np.int64],
    title: str = "",
) -> Figure:
    """Positions visited during training over the map, coloured by timestep (figures 5.7, 5.9)."""
    fig = new_figure(figsize=(7.5, 6.0))
    ax = fig.add_subplot()
    _draw_map(ax, geometry)
    points = ax.scatter(
        positions[:, 0], positions[:, 1], c=timesteps, s=1.5, cmap="viridis", alpha=0.6
    )
    fig.colorbar(points, ax=ax, label="training timestep")
    ax.set_title(title or "positions visited during training")
    ax.legend(loc="upper right", fontsize=7)
    return fig


def training_curves_figure(
    curves: Mapping[str, tuple[NDArray[np.int64], NDArray[np.float64]]],
    ylabel: str,
    window: int = 20,
    title: str = "",
) -> Figure:
    """One line per run: a per-episode metric against timesteps, as a running mean over
    ``window`` episodes (mean episode reward: figures 5.5, 5.10; episode length: 5.6).

    Args:
        curves: run name → (timestep at each episode's end, the episode's value).
    """
    fig = new_figure(figsize=(7.5, 4.2))
    ax = fig.add_subplot()
    for name, (timesteps, values) in curves.items():
        if len(values) == 0:
            continue
        order = np.argsort(timesteps, kind="stable")
        t, v = np.asarray(timesteps)[order], np.asarray(values, dtype=np.float64)[order]
        w = max(1, min(window, len(v)))
        smooth = np.convolve(v, np.ones(w) / w, mode="valid")
        ax.plot(t[w - 1 :], smooth, lw=1.3, label=name)
    ax.set_xlabel("timestep")
    ax.set_ylabel(ylabel)
    ax.set_title(title or f"{ylabel} (running mean over {window} episodes)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return fig


def frames_and_hashes_figure(
    frames: Sequence[NDArray[np.uint8]],
    image_hash: ImageHash | str,
    titles: Sequence[str],
    gamma: float = DEFAULT_GAMMA,
) -> Figure:
    """One row per camera frame: the frame, then each channel of its hash (figures 5.2-5.4)."""
    h = make_hash(image_hash)
    if not isinstance(h, HistogramHash):
        raise TypeError(f"frames_and_hashes_figure: {h.spec!r} is not a histogram hash")
    greys = [to_grey(f, "frames_and_hashes_figure") for f in frames]
    n_channels = h.output_shape(*greys[0].shape)[0]
    fig = new_figure(figsize=(2.6 * (n_channels + 1.4), 2.3 * len(greys)))
    grid = fig.add_gridspec(len(greys), n_channels + 1, width_ratios=[1.5] + [1] * n_channels)
    for row, (grey, title) in enumerate(zip(greys, titles, strict=True)):
        ax = fig.add_subplot(grid[row, 0])
        ax.imshow(grey, cmap="gray", vmin=0, vmax=255)
        ax.set_title(title, fontsize=8)
        ax.axis("off")
        axes = [fig.add_subplot(grid[row, 1 + c]) for c in range(n_channels)]
        _draw_hash(axes, h.counts(grey), h, gamma)
    fig.suptitle(f"camera frames and {h.spec}", fontsize=9)
    return fig


def privacy_utility_figure(
    points: Sequence[Mapping[str, Any]], no_information_psnr: float, room_chance: float
) -> Figure:
    """What attacks recover (inversion PSNR, room re-identification, paired person AUC) against
    navigation coverage, one point per hash.

    Args:
        points: dicts with ``hash``, ``psnr``, ``reid``, ``paired_auc``, ``coverage`` (see
            :func:`privnav.experiments.report.privacy_utility_points`); None marks a failed attack.
        no_information_psnr: PSNR of the training mean image, drawn as a reference line.
        room_chance: re-identification by chance (1 / test rooms).
    """
    fig = new_figure(figsize=(13, 4.2))
    axes = fig.subplots(1, 3)
    panels = (
        ("psnr", no_information_psnr, "inversion PSNR (dB), strongest attack"),
        ("reid", room_chance, "room re-identification top-1"),
        ("paired_auc", 0.5, "paired person AUC"),
    )
    for ax, (key, reference, label) in zip(axes, panels, strict=True):
        for p in points:
            if p[key] is None:
                continue
            ax.scatter(p["coverage"], p[key], s=40)
            ax.annotate(
                str(p["hash"]).split(",segment")[0],
                (p["coverage"], p[key]),
                fontsize=7,
                xytext=(3, 3),
                textcoords="offset points",
            )
        ax.axhline(reference, color="0.5", ls="--", lw=1, label="no information / chance")
        ax.set_xlabel("navigation: mean coverage of the loop")
        ax.set_ylabel(label)
        ax.set_xlim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("privacy (lower is better) against utility (right is better)", fontsize=9)
    return fig


def suite_figure(result: Mapping[str, Any]) -> Figure:
    """Success rate per condition of an evaluation suite, with 95 % intervals, both criteria.

    Args:
        result: a ``suite_<name>.json`` mapping (see :func:`privnav.evaluation.suite.evaluate_suite`).
    """
    conditions = result["conditions"]
    fig = new_figure(figsize=(8.5, 3.8))
    ax = fig.add_subplot()
    x = np.arange(len(conditions))
    for offset, key, label in (
        (-0.18, "success", "thesis criterion (lap, |cte| <= 0.2 m, no hit)"),
        (0.18, "wheels_inside", "every wheel inside the tape"),
    ):
        est = np.array([c[key]["estimate"] for c in conditions])
        low = np.array([c[key]["low"] for c in conditions])
        high = np.array([c[key]["high"] for c in conditions])
        ax.bar(x + offset, est, width=0.34, label=label, alpha=0.85)
        ax.errorbar(x + offset, est, yerr=[est - low, high - est], fmt="none", color="black", lw=1)
    ax.set_xticks(x, [f"{c['name']}\n(n={c['n_attempts']})" for c in conditions], fontsize=7)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (95 % CI)")
    ax.set_title(f"{result.get('run', '')}: suite {result['suite']}", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(axis="y", alpha=0.3)
    return fig
