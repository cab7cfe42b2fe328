"""The thesis comparison end to end: train every hash (and raw frames), evaluate, follow up, report.

An experiment folder ``runs/<name>/`` holds one run folder per (hash, seed) and ``report.md``.
Runs already finished (trained and evaluated) are skipped; interrupted ones resume. Runs go in
worker processes, as many at once as ``parallel`` says (0: one per CPU core).
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import logging
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import yaml

from privnav.config import apply_overrides, from_mapping, load_yaml, to_mapping
from privnav.train import TrainConfig, is_finished

logger = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One entry of the comparison."""

    name: str
    """Short label, used in the run folder name (``<name>-s<seed>``)."""
    hash: str | None = None
    """Hash spec, or null for raw frames."""
    steps: int = 0
    """Training steps; 0 takes the experiment's ``steps``."""
    train: dict[str, Any] = dataclasses.field(default_factory=dict)
    """TrainConfig overrides for this run only (e.g. ``features: cifar``)."""


@dataclasses.dataclass(frozen=True)
class FollowUp:
    """Train the best hashes of the first round again, for longer (thesis §5.5.3)."""

    top: int = 2
    """How many hashes (raw frames excluded) to take, ranked by coverage, laps, final reward."""
    steps: int = 150_000


@dataclasses.dataclass(frozen=True)
class ExperimentConfig:
    """A comparison of observations under one training recipe."""

    name: str = "thesis"
    steps: int = 75_000
    """Training steps of each run (thesis: 75,000)."""
    seeds: tuple[int, ...] = (0,)
    parallel: int = 0
    """Runs at once; 0 = one per CPU core."""
    n_starts: int = 8
    """Validation starts per run."""
    eval_max_steps: int = 1500
    """Time limit of each validation attempt [steps]."""
    train: dict[str, Any] = dataclasses.field(default_factory=dict)
    """TrainConfig overrides shared by every run (n_envs, vec_env, features, ppo, env, ...)."""
    runs: tuple[RunSpec, ...] = ()
    followup: FollowUp | None = None

    def __post_init__(self) -> None:
        if not self.runs:
            raise ValueError("ExperimentConfig: runs must list at least one run")
        names = [r.name for r in self.runs]
        if len(set(names)) != len(names):
            raise ValueError(f"ExperimentConfig: run names must be unique; got {names}")
        if not self.seeds:
            raise ValueError("ExperimentConfig: seeds must not be empty")
        for run in self.runs:  # every run's TrainConfig must build, before anything starts
            self.train_config(run, self.seeds[0])

    def train_config(self, run: RunSpec, seed: int, steps: int | None = None) -> TrainConfig:
        merged = _merge(self.train, run.train)
        merged.update(
            {"hash": run.hash, "seed": seed, "total_steps": steps or run.steps or self.steps}
        )
        return from_mapping(TrainConfig, merged, f"ExperimentConfig run {run.name!r}")


def _merge(base: dict[str, Any], extra: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in extra.items():
        out[key] = (
            _merge(out[key], value)
            if isinstance(value, dict) and isinstance(out.get(key), dict)
            else value
        )
    return out


def load_experiment(path: str | Path, overrides: list[str] | None = None) -> ExperimentConfig:
    """Read an experiment YAML (``runs`` as a list of mappings), with ``key=value`` overrides."""
    data = apply_overrides(load_yaml(path), overrides or [])
    return from_mapping(ExperimentConfig, data, str(path))


@dataclasses.dataclass(frozen=True)
class PlannedRun:
    label: str
    folder: Path
    config: TrainConfig


def _run_one(planned: PlannedRun, n_starts: int, eval_max_steps: int) -> dict[str, Any]:
    """Train (or resume) and evaluate one run in child processes; returns its eval summary."""
    folder = planned.folder
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    if not is_finished(folder):
        folder.parent.mkdir(parents=True, exist_ok=True)
        config_file = folder.parent / f".{folder.name}.config.yaml"
        config_file.write_text(yaml.safe_dump(to_mapping(planned.config), sort_keys=False))
        command = [
            sys.executable,
            "-m",
            "privnav.cli",
            "train",
            "--config",
            str(config_file),
            "--out",
            str(folder),
        ]
        if (folder / "config.yaml").is_file():
            command.append("--resume")
        with (folder.parent / f".{folder.name}.log").open("a") as log:
            subprocess.run(command, check=True, stdout=log, stderr=subprocess.STDOUT, env=env)
    if not (folder / "eval.json").is_file():
        command = [
            sys.executable, "-m", "privnav.cli", "evaluate", str(folder),
            "--starts", str(n_starts), "--max-steps", str(eval_max_steps),
        ]  # fmt: skip
        with (folder.parent / f".{folder.name}.log").open("a") as log:
            subprocess.run(command, check=True, stdout=log, stderr=subprocess.STDOUT, env=env)
    result: dict[str, Any] = json.loads((folder / "eval.json").read_text())
    return result


def _execute(plan: list[PlannedRun], config: ExperimentConfig) -> None:
    workers = config.parallel or os.cpu_count() or 1
    workers = max(1, min(workers, len(plan)))
    logger.info("running %d run(s), %d at a time", len(plan), workers)
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {
            pool.submit(_run_one, p, config.n_starts, config.eval_max_steps): p for p in plan
        }
        for future in concurrent.futures.as_completed(futures):
            planned = futures[future]
            try:
                result = future.result()
            except subprocess.CalledProcessError as error:
                raise RuntimeError(
                    f"run {planned.label} failed (exit {error.returncode}); its log: "
                    f"{planned.folder.parent / ('.' + planned.folder.name + '.log')}"
                ) from None
            logger.info(
                "%s: coverage %.2f, laps %d/%d",
                planned.label,
                result["mean_coverage"],
                result["laps_completed"],
                result["n_starts"],
            )


def _rank_key(folder: Path) -> tuple[float, int, float]:
    from privnav.report import final_mean_reward

    result = json.loads((folder / "eval.json").read_text())
    return (result["mean_coverage"], result["laps_completed"], final_mean_reward(folder))


def run_experiment(config: ExperimentConfig, out: str | Path = "runs") -> Path:
    """Run (or continue) an experiment; returns its folder, which holds ``report.md``."""
    from privnav.report import write_report

    root = Path(out) / config.name
    root.mkdir(parents=True, exist_ok=True)
    stored = root / "experiment.yaml"
    if stored.exists():
        previous = from_mapping(ExperimentConfig, yaml.safe_load(stored.read_text()), str(stored))
        if previous != config:
            raise ValueError(
                f"{root} holds experiment {config.name!r} with a different config; "
                "use another name (or delete the folder yourself)"
            )
    else:
        stored.write_text(yaml.safe_dump(to_mapping(config), sort_keys=False))
    start = time.time()
    first = [
        PlannedRun(
            f"{run.name}-s{seed}", root / f"{run.name}-s{seed}", config.train_config(run, seed)
        )
        for run in config.runs
        for seed in config.seeds
    ]
    _execute(first, config)
    followups: list[PlannedRun] = []
    if config.followup is not None:
        hashed = [
            run
            for run in config.runs
            if run.hash not in (None, "none") and not str(run.hash).startswith("none:")
        ]
        ranked = sorted(
            hashed,
            key=lambda run: max(_rank_key(root / f"{run.name}-s{seed}") for seed in config.seeds),
            reverse=True,
        )
        steps = config.followup.steps
        label = f"{steps // 1000}k" if steps % 1000 == 0 else str(steps)
        followups = [
            PlannedRun(
                f"{run.name}-{label}-s{seed}",
                root / f"{run.name}-{label}-s{seed}",
                config.train_config(run, seed, steps=steps),
            )
            for run in ranked[: config.followup.top]
            for seed in config.seeds
        ]
        _execute(followups, config)
    timing = root / "timing.json"
    previous_wall = json.loads(timing.read_text())["wall_time_s"] if timing.exists() else 0.0
    timing.write_text(
        json.dumps({"wall_time_s": round(previous_wall + time.time() - start, 1)}) + "\n"
    )
    write_report(root, [p.folder for p in first + followups])
    return root
