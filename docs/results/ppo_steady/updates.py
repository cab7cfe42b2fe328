"""How far each PPO update moved the policy, over a whole run: every update's approx KL and clip
fraction from the run's TensorBoard log (SB3 logs one value per rollout).

    python docs/results/ppo_steady/updates.py runs/ppo-steady [--out docs/results/ppo_steady/updates]

Prints, per run and then per variant (runs ``<variant>-s<seed>``): the number of updates, the
median and largest approx KL, the updates above 0.05 and above 0.1, and the step of the largest;
writes ``updates.json`` and ``updates.md`` with ``--out``.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "benchmarks"))
from ppo_diagnosis import tensorboard_scalars  # noqa: E402


def run_row(run: Path) -> dict:
    scalars = tensorboard_scalars(run)
    kl = scalars.get("train/approx_kl", {})
    clip = scalars.get("train/clip_fraction", {})
    steps = sorted(kl)
    values = np.array([kl[s] for s in steps])
    worst = int(np.argmax(values))
    return {
        "run": run.name,
        "updates": len(steps),
        "kl_median": round(float(np.median(values)), 4),
        "kl_max": round(float(values[worst]), 4),
        "kl_max_step": steps[worst],
        "updates_kl_over_0.05": int((values > 0.05).sum()),
        "updates_kl_over_0.1": int((values > 0.1).sum()),
        "clip_median": round(float(np.median([clip[s] for s in steps if s in clip])), 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiments", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    rows = [
        run_row(run)
        for experiment in args.experiments
        for run in sorted(experiment.iterdir())
        if re.fullmatch(r".+-s\d+", run.name) and (run / "tb").is_dir()
    ]
    by_variant: dict[str, list[dict]] = defaultdict(list)
    for row in rows:
        by_variant[re.sub(r"-s\d+$", "", row["run"])].append(row)
    lines = [
        "| run | updates | median KL | largest KL (step) | updates KL > 0.05 | KL > 0.1 | median clip |",
        "|---|---:|---:|---|---:|---:|---:|",
    ]
    for row in rows:
        lines.append(
            f"| {row['run']} | {row['updates']} | {row['kl_median']} | {row['kl_max']} "
            f"({row['kl_max_step']:,}) | {row['updates_kl_over_0.05']} | "
            f"{row['updates_kl_over_0.1']} | {row['clip_median']} |"
        )
    for variant, group in by_variant.items():
        lines.append(
            f"| **{variant}** ({len(group)} seeds) | {sum(r['updates'] for r in group)} | "
            f"{np.median([r['kl_median'] for r in group]):.4f} | "
            f"{max(r['kl_max'] for r in group)} | "
            f"{sum(r['updates_kl_over_0.05'] for r in group)} | "
            f"{sum(r['updates_kl_over_0.1'] for r in group)} | "
            f"{np.median([r['clip_median'] for r in group]):.3f} |"
        )
    table = "\n".join(lines) + "\n"
    print(table)
    if args.out:
        args.out.with_suffix(".md").write_text(table)
        args.out.with_suffix(".json").write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
