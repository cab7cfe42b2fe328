"""The thesis comparison end to end: train every hash (and raw frames), evaluate, follow up, report.

An experiment folder ``runs/<name>/`` holds one run folder per (hash, seed), ``logs/`` (one log
per run) and ``report.md``. Runs already finished (trained and evaluated) are skipped;
interrupted ones resume. Each run trains and evaluates in a worker process of its own
(:func:`privnav.training.train.train`, :func:`privnav.evaluation.evaluate.evaluate_run`), as many at once as
``parallel`` says (0: one per CPU core), while this process prints one progress line per run.

Two backends run the workers: ``local`` (a process pool on this machine, the default) and
``ray`` (every run a Ray Tune trial, on a local Ray instance or an existing cluster; see
:mod:`privnav.experiments.ray_backend`). Both read and write the same run folders, so they resume each
other's sweeps and feed the same report. What an experiment is, and what one run of it does, is
:mod:`privnav.experiments.experiment_plan`.
"""

from __future__ import annotations

import concurrent.futures
import logging
import multiprocessing
import os
import time
from pathlib import Path

import yaml

from privnav.config import from_mapping, to_mapping
from privnav.experiments.experiment_plan import (
    ExperimentConfig,
    PlannedRun,
    Reporter,
    failure,
    is_done,
    load_experiment,
    progress_report,
    result_line,
    run_one,
)
from privnav.training.runs import read_json, write_json

logger = logging.getLogger(__name__)


WORKER_PRELOAD = (
    "torch",
    "torch._dynamo",
    "stable_baselines3",
    "mujoco",
    "privnav.experiments.experiment_plan",
)
"""Modules the local backend's fork server imports before it forks a worker for each run
(``torch._dynamo``: a torch optimiser's first step imports it, 1.4 s a run)."""

BACKENDS = ("local", "ray")
"""Where the runs of an experiment execute: this machine's process pool, or Ray Tune."""


def _execute_local(
    plan: list[PlannedRun],
    config: ExperimentConfig,
    root: Path,
    report: Reporter,
    report_every_s: float = 30.0,
) -> None:
    """Run ``plan`` in worker processes, reporting one progress line per active run; a run
    that is already done reports its result from its files, with no process started for it."""
    finished = [is_done(p, config.suite, config.eval_checkpoints) for p in plan]
    for planned in (p for p, f in zip(plan, finished, strict=True) if f):
        report(result_line(planned, read_json(planned.folder, "eval.json")))
    plan = [p for p, f in zip(plan, finished, strict=True) if not f]
    if not plan:
        return
    workers = max(1, min(config.parallel or os.cpu_count() or 1, len(plan)))
    logs = root / "logs"
    logs.mkdir(exist_ok=True)
    report(f"running {len(plan)} run(s), {workers} at a time; logs in {logs}")
    # a fresh process per run, never reused for a second run (a reused worker kept what its
    # earlier runs had allocated -- compiled rooms, renderers, the DAgger data -- and two of them
    # reached 7-8 GB each until the OOM killer ended one). Each is forked from a server that has
    # imported the heavy libraries once and done nothing else, so a run does not spend seconds
    # importing torch again.
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(WORKER_PRELOAD))
    start = time.time()
    with concurrent.futures.ProcessPoolExecutor(
        workers, mp_context=context, max_tasks_per_child=1
    ) as pool:
        futures = {
            pool.submit(
                run_one,
                p,
                config.n_starts,
                config.eval_max_steps,
                config.suite,
                logs / f"{p.label}.log",
                config.eval_checkpoints,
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
        from privnav.experiments.ray_backend import execute_ray

        execute_ray(plan, config, root, report, address=address)
    else:
        _execute_local(plan, config, root, report)


def _rank_key(folder: Path) -> tuple[float, int, float]:
    from privnav.experiments.report import final_mean_reward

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
    from privnav.experiments.report import write_report
    from privnav.training.model import policy_kwargs_for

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


__all__ = ["BACKENDS", "ExperimentConfig", "load_experiment", "run_experiment"]
