"""What an experiment is and how one run of it goes, shared by both backends.

:class:`ExperimentConfig` (loaded by :func:`load_experiment`), the runs it plans
(:class:`PlannedRun`), :func:`run_one` (train, evaluate, suite: what a worker process or a Ray
trial executes) and the progress lines both backends print. :mod:`privnav.experiments.experiment` runs a
plan on a local process pool and :mod:`privnav.experiments.ray_backend` as Ray Tune trials; both import this
module and neither imports the other.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from privnav.config import apply_overrides, from_mapping, load_yaml, merge
from privnav.evaluation.evaluate import MAX_STEPS, N_STARTS
from privnav.hashes import THESIS_HASHES
from privnav.training.runs import holds_run, is_evaluated, is_finished, read_json
from privnav.training.train_config import TrainConfig


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One entry of the comparison."""

    name: str
    """Short label, used in the run folder name (``<name>-s<seed>``)."""
    hash: str | None = None
    """Hash spec ("none" for raw frames); left out, the thesis hash of that name
    (:data:`privnav.hashes.THESIS_HASHES`: raw, patch, hline, vline, hvline, hvline-2regions,
    hvline-4regions)."""
    steps: int = 0
    """Training steps; 0 takes the experiment's ``steps``."""
    train: dict[str, Any] = dataclasses.field(default_factory=dict)
    """TrainConfig overrides for this run only (e.g. ``features: cifar``). An ``init_from``
    may name its seed: ``runs/lane/raw-s{seed}`` starts each seed from that seed's run."""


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
    n_starts: int = N_STARTS
    """Validation starts per run."""
    eval_max_steps: int = MAX_STEPS
    """Time limit of each validation attempt [steps]."""
    suite: str | None = None
    """Also run this evaluation suite on every run (``heldout``, ``quick``; see privnav.evaluation.suite)."""
    eval_checkpoints: tuple[int, ...] = ()
    """Also evaluate these checkpoints of every run (env steps, multiples of the runs'
    ``checkpoint_every``), as the final model, into ``eval_<steps>.json``: e.g. 75777 in a
    151,552-step run, the checkpoint that stands for a 75k run."""
    cpus_per_run: float = 0.0
    """CPUs each run asks the ray backend for; 0 = what its TrainConfig uses (``n_envs`` env
    processes with ``vec_env: subproc``, else one, and at least ``torch_threads``)."""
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
        if self.cpus_per_run < 0:
            raise ValueError(
                f"ExperimentConfig: cpus_per_run must be >= 0 (0 = from the train config); "
                f"got {self.cpus_per_run}"
            )
        from privnav.evaluation.suite import SUITES

        if self.suite is not None and self.suite not in SUITES:
            raise ValueError(
                f"ExperimentConfig: unknown suite {self.suite!r}; valid suites: {', '.join(SUITES)}"
            )
        for run in self.runs:  # every run's TrainConfig must build, before anything starts
            config = self.train_config(run, self.seeds[0])
            for steps in self.eval_checkpoints:
                every = config.checkpoint_every
                if not (0 < steps <= config.total_steps and every and steps % every == 0):
                    raise ValueError(
                        f"ExperimentConfig: eval_checkpoints must be multiples of "
                        f"checkpoint_every ({every}) within the run's {config.total_steps} steps "
                        f"(run {run.name!r}); got {steps!r}"
                    )

    def train_config(self, run: RunSpec, seed: int, steps: int | None = None) -> TrainConfig:
        if run.hash is None and run.name not in THESIS_HASHES:
            raise ValueError(
                f"ExperimentConfig: run {run.name!r} has no hash; give one, or name a thesis "
                f"run: {', '.join(THESIS_HASHES)}"
            )
        merged = merge(self.train, run.train)
        merged.update(
            {
                "hash": THESIS_HASHES[run.name] if run.hash is None else run.hash,
                "seed": seed,
                "total_steps": steps or run.steps or self.steps,
            }
        )
        if isinstance(merged.get("init_from"), str):
            merged["init_from"] = merged["init_from"].replace("{seed}", str(seed))
        return from_mapping(TrainConfig, merged, f"ExperimentConfig run {run.name!r}")


def load_experiment(path: str | Path, overrides: list[str] | None = None) -> ExperimentConfig:
    """Read an experiment YAML (``runs`` as a list of mappings), with ``key=value`` overrides."""
    data = apply_overrides(load_yaml(path), overrides or [])
    return from_mapping(ExperimentConfig, data, str(path))


@dataclasses.dataclass(frozen=True)
class PlannedRun:
    label: str
    folder: Path
    config: TrainConfig

    @property
    def cpus(self) -> float:
        """CPUs the run keeps busy: its env processes (subproc) or one, and its torch threads."""
        envs = self.config.n_envs if self.config.vec_env == "subproc" else 1
        return float(max(envs, self.config.torch_threads))


def is_done(planned: PlannedRun, suite: str | None, checkpoints: tuple[int, ...] = ()) -> bool:
    """Trained, evaluated (with the ``checkpoints`` asked for) and (when the experiment has
    one) measured on the suite."""
    return (
        is_evaluated(planned.folder)
        and all((planned.folder / f"eval_{steps}.json").is_file() for steps in checkpoints)
        and (suite is None or (planned.folder / f"suite_{suite}.json").is_file())
    )


def run_one(
    planned: PlannedRun,
    n_starts: int,
    eval_max_steps: int,
    suite: str | None,
    log: Path,
    checkpoints: tuple[int, ...] = (),
) -> dict[str, Any]:
    """Train (or resume) and evaluate one run (and its ``checkpoints``: env steps); runs in a
    worker process, logging to ``log``."""
    from privnav.evaluation.evaluate import evaluate_run
    from privnav.training.train import train

    handler = logging.FileHandler(log)
    handler.setFormatter(logging.Formatter("%(asctime)s %(name)s: %(message)s", "%H:%M:%S"))
    logging.basicConfig(level=logging.INFO, handlers=[handler], force=True)
    if not is_finished(planned.folder):
        train(
            planned.config,
            planned.folder,
            resume=holds_run(planned.folder),
            command=f"privnav experiment (run {planned.label})",
        )
    if not is_evaluated(planned.folder):
        evaluate_run(planned.folder, n_starts=n_starts, max_steps=eval_max_steps)
    for steps in checkpoints:
        if not (planned.folder / f"eval_{steps}.json").is_file():
            evaluate_run(
                planned.folder, n_starts=n_starts, max_steps=eval_max_steps, checkpoint=steps
            )
    if suite is not None and not (planned.folder / f"suite_{suite}.json").is_file():
        from privnav.evaluation.suite import evaluate_suite

        evaluate_suite(planned.folder, suite, max_steps=eval_max_steps)
    return read_json(planned.folder, "eval.json")


def _progress_line(planned: PlannedRun) -> str:
    if is_finished(planned.folder):
        return f"  {planned.label}: trained, evaluating"
    progress = read_json(planned.folder, "progress.json")
    if not progress:
        return f"  {planned.label}: starting"
    reward = progress.get("mean_reward")
    return (
        f"  {planned.label}: {progress['steps']}/{progress['total_steps']} steps, "
        f"{progress['steps_per_s']:.0f} steps/s, ETA {progress['eta_s'] / 60:.1f} min, "
        f"mean reward {'-' if reward is None else f'{reward:.1f}'}"
    )


def _remaining_steps(planned: PlannedRun) -> int:
    if is_finished(planned.folder):
        return 0
    done = read_json(planned.folder, "progress.json").get("steps", 0)
    return max(0, planned.config.total_steps - int(done))


Reporter = Callable[[str], None]
"""Where progress lines go: ``logger.info`` by default, ``print`` in the CLI."""


def result_line(planned: PlannedRun, result: dict[str, Any]) -> str:
    """The line printed when a run lands (both backends)."""
    return (
        f"{planned.label}: coverage {result['mean_coverage']:.2f}, "
        f"laps {result['laps_completed']}/{result['n_starts']}"
    )


def failure(planned: PlannedRun, logs: Path, error: object) -> RuntimeError:
    """The error raised when a run fails (both backends): names the run and its log."""
    return RuntimeError(
        f"run {planned.label} failed ({error}); its log: {logs / (planned.label + '.log')}"
    )


def progress_report(plan: list[PlannedRun], pending: list[PlannedRun], start: float) -> str | None:
    """One line of overall ETA and one per active run, from the run folders; None if none runs.

    Reads only files the runs write (``progress.json``, ``training.json``), so it works
    whichever backend (and whichever machine) runs them, as long as the folders are reachable.
    """
    active = [p for p in pending if p.folder.exists()]
    if not pending or not active:
        return None
    remaining = sum(_remaining_steps(p) for p in pending)
    trained = sum(p.config.total_steps for p in plan) - remaining
    elapsed = time.time() - start
    rate = trained / elapsed if elapsed > 0 and trained > 0 else 0.0
    eta = f"{remaining / rate / 60:.0f} min" if rate else "unknown"
    lines = [_progress_line(p) for p in active if not is_evaluated(p.folder)]
    return "\n".join([f"[{elapsed / 60:.1f} min] overall ETA {eta}", *lines])
