"""The thesis comparison end to end: train every hash (and raw frames), evaluate, follow up, report.

An experiment folder ``runs/<name>/`` holds one run folder per (hash, seed), ``logs/`` (one log
per run) and ``report.md``. Runs already finished (trained and evaluated) are skipped;
interrupted ones resume. Each run trains and evaluates in a worker process of its own
(:func:`privnav.train.train`, :func:`privnav.evaluate.evaluate_run`), as many at once as
``parallel`` says (0: one per CPU core), while this process prints one progress line per run.

Two backends run the workers: ``local`` (a process pool on this machine, the default) and
``ray`` (every run a Ray Tune trial, on a local Ray instance or an existing cluster; see
:mod:`privnav.ray_backend`). Both read and write the same run folders, so they resume each
other's sweeps and feed the same report.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import logging
import multiprocessing
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from privnav.config import apply_overrides, from_mapping, load_yaml, merge, to_mapping
from privnav.evaluate import MAX_STEPS, N_STARTS
from privnav.hashes import THESIS_HASHES
from privnav.runs import holds_run, is_evaluated, is_finished, read_json, write_json
from privnav.train_config import TrainConfig

logger = logging.getLogger(__name__)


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
    n_starts: int = N_STARTS
    """Validation starts per run."""
    eval_max_steps: int = MAX_STEPS
    """Time limit of each validation attempt [steps]."""
    suite: str | None = None
    """Also run this evaluation suite on every run (``heldout``, ``quick``; see privnav.suite)."""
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
        from privnav.suite import SUITES

        if self.suite is not None and self.suite not in SUITES:
            raise ValueError(
                f"ExperimentConfig: unknown suite {self.suite!r}; valid suites: {', '.join(SUITES)}"
            )
        for run in self.runs:  # every run's TrainConfig must build, before anything starts
            self.train_config(run, self.seeds[0])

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
        return from_mapping(TrainConfig, merged, f"ExperimentConfig run {run.name!r}")


def load_experiment(path: str | Path, overrides: list[str] | None = None) -> ExperimentConfig:
    """Read an experiment YAML (``runs`` as a list of mappings), with ``key=value`` overrides."""
    data = apply_overrides(load_yaml(path), overrides or [])
    return from_mapping(ExperimentConfig, data, str(path))


BACKENDS = ("local", "ray")
"""Where the runs of an experiment execute: this machine's process pool, or Ray Tune."""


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


def is_done(planned: PlannedRun, suite: str | None) -> bool:
    """Trained, evaluated and (when the experiment has one) measured on the suite."""
    return is_evaluated(planned.folder) and (
        suite is None or (planned.folder / f"suite_{suite}.json").is_file()
    )


def run_one(
    planned: PlannedRun, n_starts: int, eval_max_steps: int, suite: str | None, log: Path
) -> dict[str, Any]:
    """Train (or resume) and evaluate one run; runs in a worker process, logging to ``log``."""
    from privnav.evaluate import evaluate_run
    from privnav.train import train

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
    if suite is not None and not (planned.folder / f"suite_{suite}.json").is_file():
        from privnav.suite import evaluate_suite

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


def _execute_local(
    plan: list[PlannedRun],
    config: ExperimentConfig,
    root: Path,
    report: Reporter,
    report_every_s: float = 30.0,
) -> None:
    """Run ``plan`` in worker processes, reporting one progress line per active run."""
    workers = max(1, min(config.parallel or os.cpu_count() or 1, len(plan)))
    logs = root / "logs"
    logs.mkdir(exist_ok=True)
    report(f"running {len(plan)} run(s), {workers} at a time; logs in {logs}")
    context = multiprocessing.get_context("spawn")  # a fresh interpreter per run, as a CLI call
    start = time.time()
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
        futures = {
            pool.submit(
                run_one,
                p,
                config.n_starts,
                config.eval_max_steps,
                config.suite,
                logs / f"{p.label}.log",
            ): p
            for p in plan
        }
        pending = set(futures)
        while pending:
            done, pending = concurrent.futures.wait(
                pending, timeout=report_every_s, return_when=concurrent.futures.FIRST_COMPLETED
            )
            for future in done:
                planned = futures[future]
                try:
                    result = future.result()
                except Exception as error:
                    raise failure(planned, logs, f"{type(error).__name__}: {error}") from error
                report(result_line(planned, result))
            line = progress_report(plan, [futures[f] for f in pending], start)
            if line is not None:
                report(line)


def _execute(
    plan: list[PlannedRun],
    config: ExperimentConfig,
    root: Path,
    report: Reporter,
    backend: str,
    address: str | None,
) -> None:
    if backend == "ray":
        from privnav.ray_backend import execute_ray

        execute_ray(plan, config, root, report, address=address)
    else:
        _execute_local(plan, config, root, report)


def _rank_key(folder: Path) -> tuple[float, int, float]:
    from privnav.report import final_mean_reward

    result = read_json(folder, "eval.json")
    return (result["mean_coverage"], result["laps_completed"], final_mean_reward(folder))


def run_experiment(
    config: ExperimentConfig,
    out: str | Path = "runs",
    report: Reporter = logger.info,
    backend: str = "local",
    address: str | None = None,
) -> Path:
    """Run (or continue) an experiment; returns its folder, which holds ``report.md``.

    Args:
        config: the experiment.
        out: parent folder of the experiment folder ``out/<name>``.
        report: receives progress lines (one per active run, every 30 s).
        backend: ``local`` (a process pool here) or ``ray`` (Ray Tune trials; needs
            ``privnav[ray]``).
        address: the ray backend's cluster (``auto``, ``ray://host:10001``, ...); None starts a
            local Ray instance. Only with ``backend="ray"``.
    """
    if backend not in BACKENDS:
        raise ValueError(f"run_experiment: backend must be one of {BACKENDS}; got {backend!r}")
    if address is not None and backend != "ray":
        raise ValueError(f"run_experiment: address={address!r} needs backend='ray'")
    from privnav.report import write_report
    from privnav.train import policy_kwargs_for

    root = Path(out) / config.name
    root.mkdir(parents=True, exist_ok=True)
    for run in config.runs:  # the policy network must fit each observation, before anything runs
        policy_kwargs_for(config.train_config(run, config.seeds[0]))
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
    # seed-major: every input gets its first seed before any gets its second, so a sweep cut
    # short still compares them all
    by_seed = sorted(first, key=lambda p: config.seeds.index(p.config.seed))
    _execute(by_seed, config, root, report, backend, address)
    followups: list[PlannedRun] = []
    if config.followup is not None:
        hashed = [run for run in config.runs if config.train_config(run, 0).is_private]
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
        _execute(followups, config, root, report, backend, address)
    previous_wall = read_json(root, "timing.json").get("wall_time_s", 0.0)
    write_json(root / "timing.json", {"wall_time_s": round(previous_wall + time.time() - start, 1)})
    write_report(root, [p.folder for p in first + followups], suite=config.suite)
    return root
