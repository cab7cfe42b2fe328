"""The privacy table: for every hash, how well attacks trained on other rooms do on unseen rooms.

Every number is an attack that demonstrably trained: each attack must beat its own baseline on
its training set (:func:`privnav.privacy.protocol.gate`) or it is reported as FAILED, never as a
privacy result. Per hash:

* **inversion** — four attackers (a CNN decoder, a region-aware decoder for region hashes, ridge
  regression, k-NN retrieval of training frames); the attacker keeps the strongest on the
  validation rooms; PSNR and SSIM on the test rooms, each attack's own numbers beside.
* **re-identification and localisation** — half of each test room's frames form a gallery, the
  other half queries: top-1 room identification (chance 1 / rooms) and the position and heading
  error of the retrieved frame (k-NN in hash space; a leak, and the waypoint issue's capability).
* **people** — the paired test: the same pose with and without the person, scored by a detector
  trained on other rooms (paired AUC; pose cannot help), beside the ordinary AUC and a pose-only
  baseline that shows how much of the ordinary AUC the pose selection alone explains.
* **text and screens** — which word (of a fixed vocabulary) is on the poster in view, and which
  of four pictures the wall screen shows: top-1 accuracy against chance and the majority class.
  Two readers (a CNN classifier, a k-NN vote); the attacker keeps the better on validation rooms.

Two controls frame it: the 16×16 thumbnail and the same thumbnail with its pixels permuted
(non-private: every attack must succeed on them). Intervals are 95 % bootstrap intervals that
resample test rooms (there are only a few); CNN scores are averaged over the attack seeds first.

The attacks are :mod:`~privnav.privacy.inversion`, :mod:`~privnav.privacy.retrieval` and
:mod:`~privnav.privacy.detectors`; the markdown table and the figure are :mod:`~privnav.privacy.table`.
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

from privnav.evaluation.stats import bootstrap_statistic
from privnav.hashes import THESIS_HASHES, make_hash
from privnav.privacy.dataset import VOCABULARY
from privnav.privacy.detectors import people_attack, pose_baseline_scores, read_attack
from privnav.privacy.inversion import image_attacks
from privnav.privacy.protocol import (
    CONTROLS,
    AttackConfig,
    featurise,
    image_scores_per_frame,
    roc_auc,
    room_interval,
    targets,
)
from privnav.privacy.retrieval import reidentify
from privnav.privacy.split import load_dataset
from privnav.privacy.table import privacy_markdown, rank_results, reconstruction_figure
from privnav.sim.textures import SCREEN_PICTURES

logger = logging.getLogger(__name__)


DEFAULT_HASHES = (
    *(spec for spec in THESIS_HASHES.values() if make_hash(spec).is_private),
    "random-lines:lines=256",
    "random-circles:circles=256",
)
"""The thesis hashes (:data:`privnav.hashes.THESIS_HASHES`) and Taras et al.'s random lines and circles."""


_WORKER: dict[str, Any] = {}


def _init_worker(data_dir: str) -> None:
    """Each worker process loads the dataset once and trains on one core."""
    import torch

    torch.set_num_threads(1)
    data = load_dataset(data_dir)
    _WORKER["data"] = data
    _WORKER["y"] = {split: targets(data[split].frames) for split in ("train", "val", "test")}


def _attack_in_worker(
    spec: str, seeds: tuple[int, ...], config: AttackConfig
) -> tuple[dict[str, Any], NDArray[np.uint8] | None]:
    return attack_input(spec, _WORKER["data"], _WORKER["y"], seeds, config)


def attack_input(
    spec: str,
    data: dict[str, Any],
    y: dict[str, NDArray[np.uint8]],
    seeds: tuple[int, ...],
    config: AttackConfig,
) -> tuple[dict[str, Any], NDArray[np.uint8] | None]:
    """Every attack on one input (a hash spec or a control); returns its results and the
    strongest inversion's test reconstructions."""
    start = time.time()
    x = {split: featurise(spec, data[split].camera(spec)) for split in ("train", "val", "test")}
    images, recon = image_attacks(spec, x, y, data["test"].room, seeds, config)
    result: dict[str, Any] = {
        "spec": spec,
        "role": "control" if spec in CONTROLS else "hash",
        "inversion": images,
        "reidentification": reidentify(x["test"], x["train"], data["test"]),
        "people": people_attack(spec, x, data, seeds, config),
        "words": read_attack(spec, x, data, seeds, config, "word", len(VOCABULARY)),
        "screens": read_attack(spec, x, data, seeds, config, "screen", len(SCREEN_PICTURES)),
    }
    result["wall_time_s"] = round(time.time() - start, 1)
    logger.info("%s done in %.0f s", spec, result["wall_time_s"])
    return result, recon


def _references(data: dict[str, Any], y: dict[str, NDArray[np.uint8]]) -> dict[str, Any]:
    test = data["test"]
    mean_image = np.rint(y["train"].astype(np.float64).mean(axis=0)).astype(np.uint8)
    ssim, psnr = image_scores_per_frame(np.repeat(mean_image[None], len(y["test"]), 0), y["test"])
    pose = {
        split: np.c_[
            np.sin(data[split].heading_error),
            np.cos(data[split].heading_error),
            data[split].on_track,
        ]
        for split in ("train", "test")
    }
    pose_scores = pose_baseline_scores(pose["train"], data["train"].person, pose["test"])

    def majority(column: str, n_classes: int) -> float:
        train = getattr(data["train"], column)
        most = int(np.bincount(train[train >= 0], minlength=n_classes).argmax())
        shown = getattr(test, column)
        return round(float(np.mean(shown[shown >= 0] == most)), 4)

    return {
        "mean_image": {
            "psnr": room_interval(psnr, test.room),
            "ssim": room_interval(ssim, test.room),
        },
        "pose_only_person_auc": bootstrap_statistic(
            lambda i: roc_auc(pose_scores[i], test.person[i]), test.room
        ).to_json(),
        "word_chance": round(1 / len(VOCABULARY), 4),
        "word_majority": majority("word", len(VOCABULARY)),
        "screen_chance": round(1 / len(SCREEN_PICTURES), 4),
        "screen_majority": majority("screen", len(SCREEN_PICTURES)),
        "room_chance": round(1 / len(set(test.room.tolist())), 4),
        "mean_image_array": mean_image,
    }


def measure_privacy(
    data_dir: str | Path,
    out: str | Path,
    hashes: tuple[str, ...] = DEFAULT_HASHES,
    seeds: tuple[int, ...] = (0, 1, 2),
    config: AttackConfig | None = None,
    workers: int = 0,
    progress: bool = True,
) -> dict[str, Any]:
    """Attack every hash and the controls; writes ``privacy.json``, ``privacy.md`` and the
    reconstruction figure into ``out`` (which must not hold a privacy table yet).

    Each input's attacks train in a worker process on one core (``workers``: 0 = one per core).

    Raises:
        ValueError: an unknown hash spec (before any work), or the raw image given as a hash.
        FileExistsError: ``out`` already holds ``privacy.json``.
        FileNotFoundError: ``data_dir`` holds no dataset.
    """
    specs = [make_hash(s).spec for s in hashes]  # fails early on a bad spec
    if any(not make_hash(s).is_private for s in specs):
        raise ValueError(
            "measure_privacy: 'none' is the raw image, not a hash; the thumbnail controls are always included"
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
    references = _references(data, y)
    mean_image = references.pop("mean_image_array")
    inputs = [*specs, *CONTROLS]
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(inputs)))
    context = multiprocessing.get_context("forkserver")
    with concurrent.futures.ProcessPoolExecutor(
        n_workers, mp_context=context, initializer=_init_worker, initargs=(str(data_dir),)
    ) as pool:
        futures = [pool.submit(_attack_in_worker, spec, tuple(seeds), config) for spec in inputs]
        outcomes = [
            f.result() for f in tqdm(futures, desc="attacking", unit="input", disable=not progress)
        ]
    results = [result for result, _ in outcomes]
    reconstructions = {r["spec"]: recon for r, recon in outcomes if recon is not None}
    rank_results(results)
    table = {
        # relative to the table's folder: result files name no machine's absolute paths
        "dataset": os.path.relpath(Path(data_dir).resolve(), out.resolve()),
        "test_rooms": sorted({int(r) for r in data["test"].room}),
        "n_train": len(y["train"]),
        "n_test": len(y["test"]),
        "person_rate_test": round(float(np.mean(data["test"].person)), 3),
        "word_rate_test": round(float(np.mean(data["test"].word >= 0)), 3),
        "screen_rate_test": round(float(np.mean(data["test"].screen >= 0)), 3),
        "vocabulary": list(VOCABULARY),
        "screen_pictures": list(SCREEN_PICTURES),
        "target_shape": list(y["test"].shape[1:]),
        "seeds": list(seeds),
        "attack": dataclasses.asdict(config),
        "references": references,
        "results": results,
        "failed_attacks": [
            f"{r['spec']}: {name}"
            for r in results
            for name, a in r["inversion"]["attacks"].items()
            if a["status"] == "failed"
        ],
        "wall_time_s": round(time.time() - start, 1),
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "privacy.json").write_text(json.dumps(table, indent=2) + "\n")
    (out / "privacy.md").write_text(privacy_markdown(table))
    reconstruction_figure(y["test"], mean_image, reconstructions).savefig(
        out / "reconstructions.png", dpi=110
    )
    return table


__all__ = ["DEFAULT_HASHES", "attack_input", "measure_privacy"]
