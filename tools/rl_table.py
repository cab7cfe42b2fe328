"""The checkpoint table of RL variants over seeds, from their diagnoses and evaluations.

    python tools/rl_table.py runs/ppo-levers runs/sac [--out docs/results/ppo_levers/table.md]

Reads every run folder ``<variant>-s<seed>`` of the experiment folders given: ``eval.json`` (the
final model's laps from 8 evenly spaced starts in its training room, deterministic, and the
thesis criterion), ``ppo_diagnosis.json`` (``tools/ppo_diagnosis.py``: every checkpoint
driven deterministically and sampled, the Gaussian's std, throttle, KL) and ``training.json``.
Prints one row per variant, over its seeds:

* success: seeds whose final model meets the thesis criterion (every start laps, max |cte| <=
  0.2 m, no collision); laps: the final models' laps over all seeds' starts, with a 95 %
  bootstrap interval that resamples seeds;
* det - sampled: the largest gap, over the seeds diagnosed, between the final model's
  deterministic and sampled laps (of 8), with how many seeds were diagnosed (the diagnosis
  columns below read only those seeds);
* worst drop: the largest fall of deterministic laps (as a fraction of the starts) between
  consecutive checkpoints once a seed has reached 0.5, over seeds;
* std: the policy's std at the end (steering, throttle; env units, mean over seeds); stops: the
  fraction of steps at the first checkpoint (10k in the ablation) whose deterministic throttle
  is 0;
* KL and clip fraction of the last update, and the run's env steps/s;
* with ``--at STEPS``: seeds whose checkpoint at STEPS meets the thesis criterion, from
  ``eval_<STEPS>.json`` (``privnav evaluate RUN --checkpoint STEPS``), e.g. a 150k run's
  checkpoint that holds the final model of a 75k run.

The final models' max |cte| per seed is in the JSON (``max_abs_cte_m``).
"""

from __future__ import annotations

import argparse
import itertools
import json
import re
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from privnav.evaluation.stats import bootstrap_ci


def read(path: Path) -> Any:
    return json.loads(path.read_text()) if path.is_file() else None


def worst_drop(rows: list[dict[str, Any]]) -> float:
    """The largest fall of deterministic lap fraction between consecutive checkpoints, counted
    once the run has reached 0.5."""
    fractions = [r["deterministic"]["laps"] / len(r["deterministic"]["ends"]) for r in rows]
    worst, reached = 0.0, False
    for before, after in itertools.pairwise(fractions):
        reached = reached or before >= 0.5
        if reached:
            worst = max(worst, before - after)
    return worst


def variant_row(name: str, folders: list[Path], at: int | None = None) -> dict[str, Any]:
    evals = [read(f / "eval.json") for f in folders]
    diagnoses = [read(f / "ppo_diagnosis.json") for f in folders]
    trainings = [read(f / "training.json") for f in folders]
    laps, seeds = [], []
    for seed, e in enumerate(evals):
        if e is not None:
            laps += [float(s["lap_completed"]) for s in e["starts"]]
            seeds += [seed] * len(e["starts"])
    row: dict[str, Any] = {
        "variant": name,
        "seeds": len(folders),
        "success": sum(bool(e and e["success"]) for e in evals),
        "laps": bootstrap_ci(laps, seeds).to_json() if laps else None,
        "max_abs_cte_m": [round(e["max_abs_cte_m"], 3) if e else None for e in evals],
    }
    if at is not None:
        earlier = [read(f / f"eval_{at}.json") for f in folders]
        row["at_steps"] = at
        row["success_at"] = sum(bool(e and e["success"]) for e in earlier)
        row["evaluated_at"] = sum(e is not None for e in earlier)
        row["max_abs_cte_m_at"] = [round(e["max_abs_cte_m"], 3) if e else None for e in earlier]
        row["laps_at"] = [e["laps_completed"] if e else None for e in earlier]
    done = [d for d in diagnoses if d]
    row["diagnosed"] = len(done)
    if done:
        finals = [d[-1] for d in done]
        row["det_minus_sampled"] = max(
            abs(f["deterministic"]["laps"] - f["sampled"]["laps"]) for f in finals
        )
        row["final_det_laps"] = [f["deterministic"]["laps"] for f in finals]
        row["final_sampled_laps"] = [f["sampled"]["laps"] for f in finals]
        row["worst_drop"] = max(worst_drop(d) for d in done)
        row["std"] = np.mean([f["std"] for f in finals], axis=0).round(3).tolist()
        first = [d[0]["deterministic"]["throttle_clipped_to_0"] for d in done]
        row["stops_at_first_checkpoint"] = round(float(np.mean(first)), 3)
        row["approx_kl"] = round(float(np.mean([f["approx_kl"] or 0 for f in finals])), 4)
        row["clip_fraction"] = round(float(np.mean([f["clip_fraction"] or 0 for f in finals])), 3)
        row["det_laps_by_checkpoint"] = [[r["deterministic"]["laps"] for r in d] for d in done]
    rates = [t["steps_per_s"] for t in trainings if t]
    row["steps_per_s"] = round(float(np.median(rates)), 1) if rates else None
    return row


def markdown(rows: list[dict[str, Any]]) -> str:
    at = next((r["at_steps"] for r in rows if "at_steps" in r), None)
    lines = [
        "| variant | seeds | "
        + (f"success at {at:,} | " if at is not None else "")
        + "success | final laps [95 % CI] | det - sampled (max; seeds diagnosed) | worst drop "
        "| std (steer, throttle) | stops at 1st checkpoint | KL | clip | steps/s |",
        "|---|---:|"
        + ("---:|" if at is not None else "")
        + "---:|---|---:|---:|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        laps = r["laps"]
        ci = f"{laps['estimate']:.2f} [{laps['low']:.2f}, {laps['high']:.2f}]" if laps else "-"
        std = r.get("std")
        lines.append(
            f"| {r['variant']} | {r['seeds']} | "
            + (f"{r['success_at']}/{r['evaluated_at']} | " if at is not None else "")
            + f"{r['success']}/{r['seeds']} | {ci} | "
            f"{r.get('det_minus_sampled', '-')} ({r['diagnosed']}/{r['seeds']}) | "
            f"{r.get('worst_drop', '-')} | "
            f"{', '.join(f'{s:.2f}' for s in std) if std else '-'} | "
            f"{r.get('stops_at_first_checkpoint', '-')} | {r.get('approx_kl', '-')} | "
            f"{r.get('clip_fraction', '-')} | {r['steps_per_s']} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiments", nargs="+", type=Path, help="experiment folders")
    parser.add_argument("--out", type=Path, default=None, help="write the table here (.md, .json)")
    parser.add_argument(
        "--at",
        type=int,
        default=None,
        metavar="STEPS",
        help="add the success of each seed's checkpoint at STEPS (its eval_STEPS.json)",
    )
    args = parser.parse_args()
    groups: dict[str, list[Path]] = defaultdict(list)
    for experiment in args.experiments:
        plan = experiment / "experiment.yaml"
        if plan.is_file():  # the experiment's own order of variants
            for run in yaml.safe_load(plan.read_text())["runs"]:
                groups.setdefault(run["name"], [])
        for folder in sorted(experiment.iterdir()):
            match = re.fullmatch(r"(.+)-s(\d+)", folder.name)
            if match and (folder / "eval.json").is_file():  # trained and evaluated
                groups[match.group(1)].append(folder)
    rows = [variant_row(name, folders, args.at) for name, folders in groups.items() if folders]
    table = markdown(rows)
    print(table)
    if args.out:
        args.out.write_text(table)
        args.out.with_suffix(".json").write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
