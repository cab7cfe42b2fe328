"""Ray Tune as the sweep engine: every (hash, seed) run of an experiment is one Tune trial.

A trial calls the same :func:`privnav.experiments.experiment.run_one` as the local process pool, so it
writes the same run folder (train, evaluate, suite) and the same report follows. The run
folders are the sweep's state: finished runs are not submitted again, and an interrupted run
continues from its last checkpoint when the sweep is started again, with either backend.
Tune's own files (``<experiment>/ray/``) are logs, never read back.

On a cluster (``address``), every node must see the experiment folder at the same absolute
path (a shared file system) and have privnav installed; the driver prints the same progress
lines, read from the run folders.

Needs the optional extra: ``pip install 'privnav[ray]'``.
"""

from __future__ import annotations

import logging
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from privnav.experiments.experiment_plan import (
    ExperimentConfig,
    PlannedRun,
    Reporter,
    failure,
    is_done,
    progress_report,
    result_line,
    run_one,
)

if TYPE_CHECKING:
    from ray import tune

logger = logging.getLogger(__name__)


def _import_tune() -> Any:
    # Tune's console tables would interleave with privnav's own progress lines; this keeps
    # Tune at verbose=0 quiet (the default output engine ignores it).
    os.environ.setdefault("RAY_AIR_NEW_OUTPUT", "0")
    try:
        from ray import tune
    except ImportError as error:
        raise ImportError(
            "backend 'ray' needs Ray Tune, an optional extra: pip install 'privnav[ray]'"
        ) from error
    return tune


def _trial(
    params: dict[str, str],
    plans: dict[str, PlannedRun],
    n_starts: int,
    eval_max_steps: int,
    suite: str | None,
    logs: str,
    checkpoints: tuple[int, ...] = (),
) -> None:
    """One Tune trial: train (or resume) and evaluate the run named by ``params["label"]``."""
    from ray import tune

    planned = plans[params["label"]]
    log = Path(logs) / f"{planned.label}.log"
    result = run_one(planned, n_starts, eval_max_steps, suite, log, checkpoints)
    tune.report({k: result[k] for k in ("mean_coverage", "laps_completed", "n_starts")})


def _callback(
    tune: Any, plan: list[PlannedRun], report: Reporter, report_every_s: float
) -> tune.Callback:
    """A Tune callback that prints the local backend's lines: results, then progress."""
    by_label = {p.label: p for p in plan}

    class Progress(tune.Callback):
        def __init__(self) -> None:
            self.start = time.time()
            self.last = self.start
            self.finished: set[str] = set()

        def on_trial_result(self, iteration: int, trials: list[Any], trial: Any, result: dict[str, Any], **info: Any) -> None:  # fmt: skip
            label = trial.config["label"]
            self.finished.add(label)
            report(result_line(by_label[label], result))

        def on_step_end(self, iteration: int, trials: list[Any], **info: Any) -> None:
            if time.time() - self.last < report_every_s:
                return
            self.last = time.time()
            pending = [p for p in plan if p.label not in self.finished]
            line = progress_report(plan, pending, self.start)
            if line is not None:
                report(line)

    return Progress()


def execute_ray(
    plan: list[PlannedRun],
    config: ExperimentConfig,
    root: Path,
    report: Reporter,
    address: str | None = None,
    report_every_s: float = 30.0,
) -> None:
    """Run ``plan`` as Ray Tune trials, each asking for ``config.cpus_per_run`` CPUs.

    Args:
        address: an existing Ray cluster (``auto``, ``ray://host:10001``); None starts a local
            Ray instance with this machine's CPUs. Either stays connected for the follow-up
            stage and is shut down when this process exits.
    """
    tune = _import_tune()
    import ray

    root = root.resolve()  # trials run in other processes (other machines), other working dirs
    logs = root / "logs"
    logs.mkdir(exist_ok=True)
    plan = [p for p in plan if not is_done(p, config.suite, config.eval_checkpoints)]
    if not plan:
        return
    plan = [PlannedRun(p.label, p.folder.resolve(), p.config) for p in plan]  # absolute, as logs
    if not ray.is_initialized():
        ray.init(
            address=address,
            include_dashboard=False,
            log_to_driver=False,
            configure_logging=False,
            logging_level=logging.WARNING,
        )
    cpus = {p.label: config.cpus_per_run or p.cpus for p in plan}
    available = ray.cluster_resources().get("CPU", 0.0)
    too_big = {label: n for label, n in cpus.items() if n > available}
    if too_big:
        raise ValueError(
            f"cpus_per_run: the cluster has {available:g} CPUs; runs asking for more would "
            f"never start: {too_big}"
        )
    at_once = config.parallel or None
    report(
        f"running {len(plan)} run(s) as Ray Tune trials "
        f"({', '.join(sorted({f'{n:g}' for n in cpus.values()}))} CPU each, {available:g} CPUs"
        f"{f', at most {at_once} at a time' if at_once else ''}); logs in {logs}"
    )
    trainable = tune.with_parameters(
        _trial,
        plans={p.label: p for p in plan},
        n_starts=config.n_starts,
        eval_max_steps=config.eval_max_steps,
        suite=config.suite,
        logs=str(logs),
        checkpoints=config.eval_checkpoints,
    )
    progress = _callback(tune, plan, report, report_every_s)
    tuner = tune.Tuner(
        tune.with_resources(
            trainable, lambda spec: tune.PlacementGroupFactory([{"CPU": cpus[spec["label"]]}])
        ),
        param_space={"label": tune.grid_search([p.label for p in plan])},
        tune_config=tune.TuneConfig(
            max_concurrent_trials=at_once,
            trial_name_creator=lambda trial: trial.config["label"],
            trial_dirname_creator=lambda trial: trial.config["label"],
        ),
        run_config=tune.RunConfig(
            name=f"{time.strftime('sweep-%Y%m%d-%H%M%S')}-{plan[0].label}",
            storage_path=str(root / "ray"),
            verbose=0,
            callbacks=[progress],
        ),
    )
    results = tuner.fit()
    by_label = {p.label: p for p in plan}
    for result in results:
        if result.error is not None:
            label = result.config["label"]
            raise failure(by_label[label], logs, f"{type(result.error).__name__}: {result.error}")
