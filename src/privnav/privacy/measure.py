"""The privacy table: for every hash, how well attacks trained on other rooms do on unseen rooms.

Two references frame each number: the *no-information* baseline (predict the training set's mean
image; AUC 0.5) and a *non-private control* (a 16×16 thumbnail of the frame through the same
attacks). A same-room attacker (trained on half the test rooms' frames, scored on the other
half) is reported as an upper bound.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import logging
import multiprocessing
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from privnav.hashes import THESIS_HASHES, make_hash
from privnav.privacy.attacks import (
    THUMBNAIL_SPEC,
    AttackConfig,
    detector_scores,
    featurise,
    image_scores,
    reconstruct,
    roc_auc,
    targets,
    train_detector,
    train_inverter,
)
from privnav.privacy.dataset import load_dataset

logger = logging.getLogger(__name__)

DEFAULT_HASHES = (
    *(spec for spec in THESIS_HASHES.values() if make_hash(spec).is_private),
    "random-lines:lines=256",
)
"""The thesis hashes (:data:`privnav.hashes.THESIS_HASHES`) and Taras et al.'s random lines."""


def _stats(values: list[float]) -> dict[str, float]:
    return {"mean": round(float(np.mean(values)), 4), "std": round(float(np.std(values)), 4)}


_WORKER: dict[str, Any] = {}


def _init_worker(data_dir: str) -> None:
    """Each worker process loads the dataset once and trains on one core."""
    import torch

    torch.set_num_threads(1)
    data = load_dataset(data_dir)
    _WORKER["data"] = data
    _WORKER["y"] = {split: targets(data[split].frames) for split in ("train", "val", "test")}


def _attack_in_worker(
    spec: str, seeds: tuple[int, ...], config: AttackConfig, same_room: bool
) -> tuple[dict[str, Any], NDArray[np.uint8]]:
    return _attack_one(spec, _WORKER["data"], _WORKER["y"], seeds, config, same_room)


def _attack_one(
    spec: str,
    data: dict[str, Any],
    y: dict[str, NDArray[np.uint8]],
    seeds: tuple[int, ...],
    config: AttackConfig,
    same_room: bool,
) -> tuple[dict[str, Any], NDArray[np.uint8]]:
    x = {split: featurise(spec, data[split].frames) for split in ("train", "val", "test")}
    per_seed, reconstructions = [], []
    for seed in seeds:
        inverter = train_inverter(x["train"], y["train"], x["val"], y["val"], seed, config)
        recon = reconstruct(inverter, x["test"])
        ssim, psnr = image_scores(recon, y["test"])
        detector = train_detector(
            x["train"], data["train"].person, x["val"], data["val"].person, seed, config
        )
        auc = roc_auc(detector_scores(detector, x["test"]), data["test"].person)
        per_seed.append(
            {"seed": seed, "ssim": round(ssim, 4), "psnr": round(psnr, 3), "auc": round(auc, 4)}
        )
        reconstructions.append(recon)
        logger.info("%s seed %d: SSIM %.3f, PSNR %.2f dB, AUC %.3f", spec, seed, ssim, psnr, auc)
    result: dict[str, Any] = {
        "spec": spec,
        "ssim": _stats([r["ssim"] for r in per_seed]),
        "psnr": _stats([r["psnr"] for r in per_seed]),
        "auc": _stats([r["auc"] for r in per_seed]),
        "per_seed": per_seed,
    }
    if same_room:  # upper bound: the attacker has seen the victim's rooms
        fit, held = slice(0, None, 2), slice(1, None, 2)
        inverter = train_inverter(
            x["test"][fit], y["test"][fit], x["val"], y["val"], seeds[0], config
        )
        ssim, psnr = image_scores(reconstruct(inverter, x["test"][held]), y["test"][held])
        result["same_room"] = {"ssim": round(ssim, 4), "psnr": round(psnr, 3)}
    return result, reconstructions[0]


def measure_privacy(
    data_dir: str | Path,
    out: str | Path,
    hashes: tuple[str, ...] = DEFAULT_HASHES,
    seeds: tuple[int, ...] = (0, 1, 2),
    config: AttackConfig | None = None,
    same_room: bool = True,
    workers: int = 0,
    progress: bool = True,
) -> dict[str, Any]:
    """Attack every hash and the references; writes ``privacy.json``, ``privacy.md`` and the
    reconstruction figure into ``out`` (which must not hold a privacy table yet).

    Each input's attacks train in a worker process on one core (``workers``: 0 = one per core);
    one torch process with two threads was 5× slower per epoch here than one with one thread
    when the other core was busy.

    Raises:
        ValueError: an unknown hash spec (before any work), or the raw image given as a hash.
        FileExistsError: ``out`` already holds ``privacy.json``.
        FileNotFoundError: ``data_dir`` holds no dataset.
    """
    specs = [make_hash(s).spec for s in hashes]  # fails early on a bad spec
    if any(not make_hash(s).is_private for s in specs):
        raise ValueError(
            "measure_privacy: 'none' is the raw image, not a hash; the thumbnail control is always included"
        )
    if not seeds:
        raise ValueError("measure_privacy: seeds must not be empty")
    out = Path(out)
    if (out / "privacy.json").exists():
        raise FileExistsError(f"{out} already holds privacy.json; choose another --out")
    config = config or AttackConfig()
    data = load_dataset(data_dir)
    start = time.time()
    y = {split: targets(data[split].frames) for split in ("train", "val", "test")}
    mean_image = np.rint(y["train"].astype(np.float64).mean(axis=0)).astype(np.uint8)
    mean_ssim, mean_psnr = image_scores(np.repeat(mean_image[None], len(y["test"]), 0), y["test"])
    inputs = [*specs, THUMBNAIL_SPEC]
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(inputs)))
    context = multiprocessing.get_context("forkserver")
    with concurrent.futures.ProcessPoolExecutor(
        n_workers, mp_context=context, initializer=_init_worker, initargs=(str(data_dir),)
    ) as pool:
        futures = [
            pool.submit(_attack_in_worker, spec, tuple(seeds), config, same_room) for spec in inputs
        ]
        outcomes = [
            f.result() for f in tqdm(futures, desc="attacking", unit="input", disable=not progress)
        ]
    results, reconstructions = [], {}
    for spec, (result, recon) in zip(inputs, outcomes, strict=True):
        result["role"] = "control" if spec == THUMBNAIL_SPEC else "hash"
        results.append(result)
        reconstructions[spec] = recon
    table = {
        # relative to the table's folder: result files name no machine's absolute paths
        "dataset": os.path.relpath(Path(data_dir).resolve(), out.resolve()),
        "test_rooms": sorted({int(r) for r in data["test"].room}),
        "n_train": len(y["train"]),
        "n_test": len(y["test"]),
        "person_rate_test": round(float(np.mean(data["test"].person)), 3),
        "target_shape": list(y["test"].shape[1:]),
        "seeds": list(seeds),
        "attack": dataclasses.asdict(config),
        "mean_image_baseline": {
            "ssim": round(mean_ssim, 4),
            "psnr": round(mean_psnr, 3),
            "auc": 0.5,
        },
        "results": results,
        "wall_time_s": round(time.time() - start, 1),
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "privacy.json").write_text(json.dumps(table, indent=2) + "\n")
    (out / "privacy.md").write_text(privacy_markdown(table))
    reconstruction_figure(y["test"], mean_image, reconstructions).savefig(
        out / "reconstructions.png", dpi=110
    )
    return table


def privacy_markdown(table: dict[str, Any]) -> str:
    """The table as Markdown, hashes ranked from least to most leaking (SSIM)."""
    base = table["mean_image_baseline"]
    rows = sorted(table["results"], key=lambda r: r["ssim"]["mean"])
    lines = [
        "# Privacy: what an attacker rebuilds from each hash",
        "",
        f"Attacks trained on {table['n_train']} frames of other rooms, scored on {table['n_test']} frames "
        f"of {len(table['test_rooms'])} unseen rooms at {table['target_shape'][0]}x{table['target_shape'][1]} "
        f"pixels; mean ± std over attack seeds {table['seeds']}. Person in view in "
        f"{table['person_rate_test']:.0%} of test frames. Wall time {table['wall_time_s'] / 60:.1f} min.",
        "",
        "| input | SSIM ↓ | PSNR (dB) ↓ | person AUC ↓ | same-room SSIM (upper bound) |",
        "|---|---:|---:|---:|---:|",
        f"| no information (training mean image) | {base['ssim']:.3f} | {base['psnr']:.2f} | 0.500 | |",
    ]
    for r in rows:
        name = f"`{r['spec']}`" + (
            " (non-private control: 16×16 thumbnail)" if r["role"] == "control" else ""
        )
        same = f"{r['same_room']['ssim']:.3f}" if "same_room" in r else ""
        lines.append(
            f"| {name} | {r['ssim']['mean']:.3f} ± {r['ssim']['std']:.3f} | "
            f"{r['psnr']['mean']:.2f} ± {r['psnr']['std']:.2f} | {r['auc']['mean']:.3f} ± {r['auc']['std']:.3f} | {same} |"
        )
    hashes = [r for r in rows if r["role"] == "hash"]
    if hashes:
        lines += [
            "",
            f"Least leaking (SSIM): `{hashes[0]['spec']}`; most: `{hashes[-1]['spec']}`. "
            "Lower is more private; the mean-image row is what an attacker gets with no information.",
        ]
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
