"""One candidate's scores: its DAgger run's validation-room success, and the fast attacks."""

from __future__ import annotations

import functools
import time
from pathlib import Path
from typing import Any

import numpy as np

from privnav.design.config import DesignConfig, run_label


def privacy_scores(spec: str, data: dict[str, Any], epochs: int, seed: int) -> dict[str, Any]:
    """The fast attacks on the dataset's validation rooms (trained on its training rooms)."""
    from privnav.privacy.detectors import train_classifier
    from privnav.privacy.inversion import ridge_attack
    from privnav.privacy.protocol import (
        AttackConfig,
        AttackDidNotTrain,
        featurise,
        image_scores,
        paired_auc,
        targets,
    )
    from privnav.privacy.retrieval import reidentify

    train, val = data["train"], data["val"]
    x = {"train": featurise(spec, train.camera(spec)), "val": featurise(spec, val.camera(spec))}
    y = {"train": targets(train.frames), "val": targets(val.frames)}
    mean_image = np.rint(y["train"].astype(np.float64).mean(axis=0)).astype(np.uint8)
    _, mean_psnr = image_scores(np.repeat(mean_image[None], len(y["val"]), 0), y["val"])
    reid = reidentify(x["val"], x["train"], val)
    out: dict[str, Any] = {
        "room_reid": reid["room_top1"]["estimate"],
        "room_reid_chance": reid["chance"],
    }
    try:
        invert = ridge_attack(x["train"], y["train"], x["val"], y["val"])
        out["inversion_db"] = round(image_scores(invert(x["val"]), y["val"])[1] - mean_psnr, 3)
    except AttackDidNotTrain as error:  # nothing to rebuild: no gain over the mean image
        out["inversion_db"], out["inversion_failed"] = 0.0, str(error)
    try:
        detect = train_classifier(
            x["train"],
            train.person,
            x["val"],
            val.person,
            seed,
            AttackConfig(detector_epochs=epochs),
        )
        pairs = np.flatnonzero(val.person)
        with_person, without = (
            detect(x["val"][pairs]),
            detect(featurise(spec, val.camera(spec, hidden=True)[pairs])),
        )
        out["person_auc"] = round(paired_auc(with_person, without), 4)
    except AttackDidNotTrain as error:
        out["person_auc"], out["person_failed"] = 0.5, str(error)
    return out


def evaluate_candidate(config: DesignConfig, root: Path, spec: str) -> dict[str, Any]:
    """Train (or resume) the candidate's DAgger run, validate it, attack its hash."""
    from privnav.training.runs import holds_run, is_finished
    from privnav.training.train import train

    start = time.time()
    run_dir = root / "runs" / run_label(spec)
    train_config = config.train_config(spec)
    if not (holds_run(run_dir) and is_finished(run_dir)):
        train(train_config, run_dir, resume=holds_run(run_dir), progress_bar=False)
    rows = _read_validation(run_dir)
    best = max(rows, key=lambda r: (r["success"], r["mean_coverage"])) if rows else None
    data = _dataset(str(root / "privacy-data"))
    privacy = privacy_scores(spec, data, config.privacy.detector_epochs, config.seed)
    return {
        "spec": spec,
        "run": str(run_dir.relative_to(root)),
        "utility": best["success"] if best else 0.0,
        "val_coverage": best["mean_coverage"] if best else 0.0,
        "val_attempts": best["attempts"] if best else 0,
        **privacy,
        "wall_s": round(time.time() - start, 1),
    }


@functools.lru_cache(maxsize=1)
def _dataset(folder: str) -> dict[str, Any]:
    """The design's privacy dataset, read once per worker process (every candidate uses it)."""
    from privnav.privacy.split import load_dataset

    return load_dataset(folder)


def _read_validation(run_dir: Path) -> list[dict[str, float]]:
    import csv

    path = run_dir / "validation.csv"
    if not path.is_file():
        return []
    with path.open() as handle:
        return [
            {k: float(row[k]) for k in ("timestep", "success", "mean_coverage", "attempts")}
            for row in csv.DictReader(handle)
        ]


__all__ = ["evaluate_candidate", "privacy_scores"]
