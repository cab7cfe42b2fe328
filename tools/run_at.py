"""A validated run as it stood at an earlier step count, as a run folder of its own.

    python tools/run_at.py runs/lane-81920/colour-s0 40960 runs/lane-at-40960/colour-s0

A longer recipe holds its shorter self: the same seed and config reproduce the same episodes
whatever the total step count (tests/training/test_determinism.py), so the checkpoint at STEPS
of a longer run is the final model of a run of STEPS. This writes that run: ``model.zip`` (the
checkpoint at STEPS), ``best_model.zip`` (the checkpoint a run of STEPS would have kept: the
last of the best validation scores up to STEPS, as ``BestModelKeeper`` keeps it),
``validation.csv`` up to STEPS, and ``config.yaml`` with ``total_steps: STEPS``. Then
``privnav evaluate OUT --suite validation`` compares the two recipes on the same trainings.
The source run is only read; OUT must not exist.
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
from pathlib import Path

import yaml


def _checkpoint(run: Path, steps: int) -> Path:
    path = run / "checkpoints" / f"model_{steps}_steps.zip"
    if not path.is_file():
        kept = sorted(p.name for p in (run / "checkpoints").glob("model_*_steps.zip"))
        raise FileNotFoundError(f"run_at: {run} has no checkpoint at {steps} steps; it has {kept}")
    return path


def run_at(run: Path, steps: int, out: Path) -> dict[str, object]:
    """Write ``run`` as it stood at ``steps`` into ``out``; returns the provenance written."""
    if out.exists():
        raise FileExistsError(f"run_at: {out} exists; choose another OUT")
    if steps < 1:
        raise ValueError(f"run_at: steps must be >= 1; got {steps!r}")
    with (run / "validation.csv").open() as handle:
        rows = [r for r in csv.DictReader(handle) if int(r["timestep"]) <= steps]
    if not rows:
        raise ValueError(f"run_at: {run} has no validation at or before {steps} steps")
    best_step, best = None, (-1.0, -1.0)
    for row in rows:  # a tie goes to the later model, as the keeper saves it
        score = (float(row["success"]), float(row["mean_coverage"]))
        if score >= best:
            best_step, best = int(row["timestep"]), score
    final, kept = _checkpoint(run, steps), _checkpoint(run, int(best_step))
    config = yaml.safe_load((run / "config.yaml").read_text())
    config["total_steps"] = steps
    out.mkdir(parents=True)
    (out / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    shutil.copy2(final, out / "model.zip")
    shutil.copy2(kept, out / "best_model.zip")
    with (out / "validation.csv").open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    provenance = {"from": str(run), "steps": steps, "best_model_steps": best_step}
    (out / "run_at.json").write_text(json.dumps(provenance, indent=2) + "\n")
    return provenance


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=Path, help="a finished run folder with checkpoints")
    parser.add_argument("steps", type=int, help="the step count to stop it at")
    parser.add_argument("out", type=Path, help="the new run folder (must not exist)")
    args = parser.parse_args()
    print(json.dumps(run_at(args.run, args.steps, args.out)))


if __name__ == "__main__":
    main()
