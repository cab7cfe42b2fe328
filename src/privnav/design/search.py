"""The search itself: an Optuna study in ``study.db``, worker processes, the references."""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import logging
import multiprocessing
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from privnav.config import from_mapping, to_mapping
from privnav.design.config import DesignConfig, params_of, spec_of, suggest
from privnav.design.front import write_front
from privnav.design.scoring import evaluate_candidate
from privnav.hashes import make_hash

logger = logging.getLogger(__name__)

WORKER_PRELOAD = (
    "torch",
    "torch._dynamo",
    "stable_baselines3",
    "mujoco",
    "optuna",
    "privnav.design.scoring",
)
"""Modules the search's fork server imports once, before it forks the worker processes (a
spawned worker spent 4-5 s importing them)."""


def _study(root: Path, config: DesignConfig, worker: int) -> Any:
    """The design's Optuna study in ``study.db``, with worker ``worker``'s sampler."""
    import warnings

    import optuna
    from optuna.storages import RDBStorage, RetryHeartbeatStaleTrialCallback

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with warnings.catch_warnings():  # heartbeats are "experimental" in Optuna 5.1
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        storage = RDBStorage(
            f"sqlite:///{root / 'study.db'}",
            heartbeat_interval=30,
            grace_period=90,  # a trial silent this long was cut off: retried with its parameters
            heartbeat_stale_trial_callback=RetryHeartbeatStaleTrialCallback(max_retry=2),
            engine_kwargs={"connect_args": {"timeout": 60}},
        )
    sampler = optuna.samplers.TPESampler(
        seed=config.seed + worker, multivariate=True, n_startup_trials=10
    )
    return optuna.create_study(
        study_name=config.name,
        storage=storage,
        directions=["maximize", "minimize", "minimize"],
        sampler=sampler,
        load_if_exists=True,
    )


def _search_worker(root: str, config_data: dict[str, Any], worker: int) -> int:
    """One worker process: trials until the study holds ``trials`` completed ones."""
    import optuna
    from optuna.study import MaxTrialsCallback
    from optuna.trial import TrialState

    config = from_mapping(DesignConfig, config_data, "design.yaml")
    folder = Path(root)
    study = _study(folder, config, worker)
    done = sum(t.state == TrialState.COMPLETE for t in study.trials)
    if done >= config.trials:
        return 0

    def objective(trial: Any) -> tuple[float, float, float]:
        params = suggest(trial, config.space)
        try:
            spec = spec_of(params, config.space)
            config.train_config(spec)
            make_hash(spec).output_shape(*_camera(config))  # the segment must fit every cell
        except (ValueError, TypeError) as error:
            trial.set_user_attr("pruned_because", str(error))
            raise optuna.TrialPruned(str(error)) from None
        result = evaluate_candidate(config, folder, spec)
        for key, value in result.items():
            trial.set_user_attr(key, value)
        return result["utility"], result["room_reid"], result["inversion_db"]

    study.optimize(
        objective,
        callbacks=[MaxTrialsCallback(config.trials, states=(TrialState.COMPLETE,))],
        catch=(),
    )
    return worker


def _camera(config: DesignConfig) -> tuple[int, int]:
    camera = config.train_config("hline").env.scene_config().camera
    return camera.height_px, camera.width_px


def _reference_worker(root: str, config_data: dict[str, Any], spec: str) -> dict[str, Any]:
    config = from_mapping(DesignConfig, config_data, "design.yaml")
    return evaluate_candidate(config, Path(root), spec)


def run_design(
    config: DesignConfig,
    out: str | Path = "runs/design",
    report: Callable[[str], None] = logger.info,
) -> Path:
    """Run (or continue) a hash search; returns the design folder, which holds the front.

    Raises:
        ValueError: the folder holds a design of another config.
        ImportError: Optuna is not installed (``pip install "privnav[design]"``).
    """
    import importlib.util

    if importlib.util.find_spec("optuna") is None:
        raise ImportError('privnav design needs Optuna: pip install "privnav[design]"')
    from privnav.privacy.dataset import DatasetConfig, generate_dataset

    root = Path(out) / config.name
    root.mkdir(parents=True, exist_ok=True)
    stored = root / "design.yaml"
    data = to_mapping(config)
    if stored.exists():
        previous = from_mapping(DesignConfig, yaml.safe_load(stored.read_text()), str(stored))
        if dataclasses.replace(previous, trials=config.trials) != config:
            raise ValueError(
                f"{root} holds design {config.name!r} with a different config; use another "
                "name (only the number of trials may change: --set trials=N)"
            )
    stored.write_text(yaml.safe_dump(data, sort_keys=False))
    if not (root / "privacy-data" / "metadata.json").exists():
        height, width = _camera(config)
        generate_dataset(
            root / "privacy-data",
            DatasetConfig(
                rooms=config.privacy.rooms,
                frames_per_room=config.privacy.frames_per_room,
                seed=config.privacy.seed,
                height_px=height,
                width_px=width,
            ),
            progress=False,
        )
    study = _study(root, config, 0)
    if not study.trials:  # a new study: the known hashes go first
        for spec in config.enqueue:
            study.enqueue_trial(params_of(spec, config.space))
    start = time.time()
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(WORKER_PRELOAD))
    with concurrent.futures.ProcessPoolExecutor(config.parallel, mp_context=context) as pool:
        _references(root, config, data, pool, report)
        futures = [
            pool.submit(_search_worker, str(root), data, worker)
            for worker in range(config.parallel)
        ]
        for future in concurrent.futures.as_completed(futures):
            future.result()
    write_current_front(root, config)
    report(f"design {config.name}: {time.time() - start:.0f} s this call; front in {root}/front.md")
    return root


def write_current_front(root: Path, config: DesignConfig) -> dict[str, Any]:
    """The front of the study as it stands (also while a search is running: it only reads the
    study), with the references scored so far."""
    from optuna.trial import TrialState

    study = _study(root, config, 0)
    completed = [t for t in study.trials if t.state == TrialState.COMPLETE]
    pruned = sum(t.state == TrialState.PRUNED for t in study.trials)
    rows = [{"trial": t.number, **t.user_attrs} for t in completed]
    scored = _scored_references(root)
    references = [scored[s] for s in (make_hash(s).spec for s in config.references) if s in scored]
    return write_front(root, config.name, rows, pruned, references)


def _references(
    root: Path, config: DesignConfig, data: dict[str, Any], pool: Any, report: Callable[[str], None]
) -> None:
    """Score the references not yet in ``references.json`` (on the pool), appending each."""
    path = root / "references.json"
    done = _scored_references(root)
    todo = [make_hash(s).spec for s in config.references if make_hash(s).spec not in done]
    for result in pool.map(_reference_worker, [str(root)] * len(todo), [data] * len(todo), todo):
        done[result["spec"]] = result
        report(f"reference {result['spec']}: utility {result['utility']:.2f}")
        path.write_text(json.dumps(list(done.values()), indent=2) + "\n")


def _scored_references(root: Path) -> dict[str, dict[str, Any]]:
    """The references scored so far (``references.json``), by canonical spec."""
    path = root / "references.json"
    return {r["spec"]: r for r in (json.loads(path.read_text()) if path.exists() else [])}


__all__ = ["run_design", "write_current_front"]
