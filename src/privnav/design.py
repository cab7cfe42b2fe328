"""Automated hash design: search the camera's hash on the privacy-utility front (issue 18).

``privnav design CONFIG`` samples hashes of the camera model (feature kind, region grid, row
band, segment, bin, automatic gain) with Optuna's multi-objective TPE sampler and scores each
candidate on three objectives, all on **validation** data:

* utility (maximised): success rate (the thesis criterion) on the validation rooms after a short,
  fixed DAgger budget in the train rooms (:class:`~privnav.train_config.TrainConfig` of the
  design's ``train`` section; the run's ``best_model.zip`` is the one validation chose);
* room re-identification (minimised): top-1 of a nearest-neighbour search that names the room
  of half the frames of the privacy dataset's validation rooms from the other half;
* inversion (minimised): what ridge regression, trained on the dataset's training rooms,
  rebuilds of the validation rooms' frames, in dB of PSNR over the mean image.

The paired person AUC (a CNN detector) is measured beside them and reported, not optimised. Test
rooms (driving and privacy) are never read: the front is chosen first, then tested elsewhere.

The design folder ``<out>/<name>/`` holds ``design.yaml``, ``study.db`` (the Optuna study: an
interrupted search resumes where it stopped, a trial cut off mid-way is retried with its own
parameters), the privacy dataset, one run folder per candidate (an interrupted candidate's run
resumes from its last round), ``references.json`` (raw frames, the 16x16 thumbnail and the
thesis hashes scored the same way) and the front: ``front.md``, ``front.json`` and
``front.png``.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import logging
import multiprocessing
import re
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from privnav.config import from_mapping, load_yaml, merge, to_mapping
from privnav.hashes import make_hash

logger = logging.getLogger(__name__)

KINDS = ("hline", "vline", "hvline", "patch", "random-lines")
OBJECTIVES = ("utility", "room_reid", "inversion_db")
"""Names of the three objectives, in the study's order (maximise, minimise, minimise)."""


@dataclasses.dataclass(frozen=True)
class DesignSpace:
    """What the search may choose; every value of a hash spec key it can set."""

    kinds: tuple[str, ...] = KINDS
    grid_rows: tuple[int, int] = (1, 3)
    """Least and most rows of the region grid."""
    grid_cols: tuple[int, int] = (1, 8)
    band_top_pct: tuple[int, ...] = (0, 25, 40, 50, 60)
    """Where the band of rows the hash sees starts [% of the height from the top]."""
    segments: tuple[int, ...] = (4, 8, 16)
    bins: tuple[int, ...] = (4, 8, 16)
    agc: tuple[int, ...] = (0, 1)
    lines_per_cell: int = 64
    """Random lines per grid cell (``random-lines`` only)."""

    def __post_init__(self) -> None:
        unknown = [k for k in self.kinds if k not in KINDS]
        if unknown or not self.kinds:
            raise ValueError(f"DesignSpace: kinds must be among {KINDS}; got {self.kinds!r}")
        for key in ("grid_rows", "grid_cols"):
            low, high = getattr(self, key)
            if not 1 <= low <= high:
                raise ValueError(f"DesignSpace: {key} must be (low, high), 1 <= low <= high")


@dataclasses.dataclass(frozen=True)
class PrivacyScoring:
    """The privacy dataset of the design and the budget of its fast attacks."""

    rooms: tuple[int, int, int] = (12, 6, 1)
    """Train, validation and test rooms of the dataset (the test split is never read here)."""
    frames_per_room: int = 100
    seed: int = 7
    detector_epochs: int = 3
    """Epochs of the person detector behind the paired AUC (reported, not optimised)."""


@dataclasses.dataclass(frozen=True)
class DesignConfig:
    """A hash search: its space, its budget per candidate and how many candidates."""

    name: str = "design"
    trials: int = 40
    """Completed candidates to reach (candidates whose segment does not fit are pruned and do
    not count)."""
    parallel: int = 2
    """Candidates evaluated at once, each in a worker process."""
    seed: int = 0
    """Seeds the sampler (worker ``i`` uses ``seed + i``) and every candidate's training."""
    train: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    """TrainConfig fields of every candidate's run (the short, fixed DAgger budget)."""
    space: DesignSpace = dataclasses.field(default_factory=DesignSpace)
    privacy: PrivacyScoring = dataclasses.field(default_factory=PrivacyScoring)
    enqueue: tuple[str, ...] = ()
    """Hash specs evaluated first, as ordinary trials (they must lie in the space)."""
    references: tuple[str, ...] = ()
    """Specs scored the same way but outside the study (raw frames, thumbnail, thesis hashes)."""

    def __post_init__(self) -> None:
        if self.trials < 1 or self.parallel < 1:
            raise ValueError(
                f"DesignConfig: trials and parallel must be >= 1; got {self.trials}, {self.parallel}"
            )
        self.train_config(self.references[0] if self.references else "hline")  # fails early
        for spec in self.enqueue:
            params_of(spec, self.space)

    def train_config(self, spec: str) -> Any:
        """The candidate's TrainConfig: the design's ``train`` section with this hash."""
        from privnav.train_config import TrainConfig

        base = {"algo": "dagger", "seed": self.seed}
        return from_mapping(
            TrainConfig, merge(base, {**dict(self.train), "hash": spec}), "DesignConfig.train"
        )


def load_design(path: str | Path, overrides: list[str] | None = None) -> DesignConfig:
    """Read a design YAML, with ``key=value`` overrides."""
    from privnav.config import apply_overrides

    data = apply_overrides(load_yaml(path), overrides or [])
    return from_mapping(DesignConfig, data, str(path))


def spec_of(params: Mapping[str, Any], space: DesignSpace) -> str:
    """The hash spec of a trial's parameters."""
    kind = params["kind"]
    keys: dict[str, int] = {
        "bin": int(params["bin"]),
        "grid_rows": int(params["grid_rows"]),
        "grid_cols": int(params["grid_cols"]),
        "band_top_pct": int(params["band_top_pct"]),
        "agc": int(params["agc"]),
    }
    if kind == "random-lines":
        keys["lines"] = space.lines_per_cell
    else:
        keys["segment"] = int(params["segment"])
    return make_hash({"name": kind, **keys}).spec


def params_of(spec: str, space: DesignSpace) -> dict[str, Any]:
    """A spec's trial parameters (for enqueueing a known hash).

    Raises:
        ValueError: the spec is not a hash of the space.
    """
    h = make_hash(spec)
    kind = h.name
    rows, cols = getattr(h, "grid", (1, 1))
    params = {
        "kind": kind,
        "grid_rows": rows,
        "grid_cols": cols,
        "band_top_pct": getattr(h, "band_top_pct", 0),
        "segment": getattr(h, "segment", space.segments[0]),
        "bin": getattr(h, "bin", 0),
        "agc": getattr(h, "agc", 0),
    }
    inside = (
        kind in space.kinds
        and space.grid_rows[0] <= rows <= space.grid_rows[1]
        and space.grid_cols[0] <= cols <= space.grid_cols[1]
        and params["band_top_pct"] in space.band_top_pct
        and getattr(h, "band_bottom_pct", 100) == 100
        and params["segment"] in space.segments
        and params["bin"] in space.bins
        and params["agc"] in space.agc
    )
    if not inside:
        raise ValueError(f"DesignConfig: enqueued hash {spec!r} is not in the search space")
    return params


def suggest(trial: Any, space: DesignSpace) -> dict[str, Any]:
    """Draw a trial's parameters from the space (fixed choices, as TPE needs)."""
    return {
        "kind": trial.suggest_categorical("kind", list(space.kinds)),
        "grid_rows": trial.suggest_int("grid_rows", *space.grid_rows),
        "grid_cols": trial.suggest_int("grid_cols", *space.grid_cols),
        "band_top_pct": trial.suggest_categorical("band_top_pct", list(space.band_top_pct)),
        "segment": trial.suggest_categorical("segment", list(space.segments)),
        "bin": trial.suggest_categorical("bin", list(space.bins)),
        "agc": trial.suggest_categorical("agc", list(space.agc)),
    }


def run_label(spec: str) -> str:
    """A run folder name for a spec: its keys, shortened, safe on any file system."""
    short = spec.replace("grid_rows=", "gr").replace("grid_cols=", "gc")
    short = short.replace("band_top_pct=", "bt").replace("segment=", "k").replace("bin=", "b")
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", short).strip("_")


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
    x = {"train": featurise(spec, train.frames), "val": featurise(spec, val.frames)}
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
        with_person, without = detect(x["val"][pairs]), detect(featurise(spec, val.hidden[pairs]))
        out["person_auc"] = round(paired_auc(with_person, without), 4)
    except AttackDidNotTrain as error:
        out["person_auc"], out["person_failed"] = 0.5, str(error)
    return out


def evaluate_candidate(config: DesignConfig, root: Path, spec: str) -> dict[str, Any]:
    """Train (or resume) the candidate's DAgger run, validate it, attack its hash."""
    from privnav.privacy.dataset import load_dataset
    from privnav.runs import holds_run, is_finished
    from privnav.train import train

    start = time.time()
    run_dir = root / "runs" / run_label(spec)
    train_config = config.train_config(spec)
    if not (holds_run(run_dir) and is_finished(run_dir)):
        train(train_config, run_dir, resume=holds_run(run_dir), progress_bar=False)
    rows = _read_validation(run_dir)
    best = max(rows, key=lambda r: (r["success"], r["mean_coverage"])) if rows else None
    data = load_dataset(root / "privacy-data")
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

    optuna.logging.set_verbosity(optuna.logging.WARNING)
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
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise ImportError('privnav design needs Optuna: pip install "privnav[design]"') from None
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
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(config.parallel, mp_context=context) as pool:
        references = _references(root, config, data, pool, report)
        futures = [
            pool.submit(_search_worker, str(root), data, worker)
            for worker in range(config.parallel)
        ]
        for future in concurrent.futures.as_completed(futures):
            future.result()
    write_front(root, config, references)
    report(f"design {config.name}: {time.time() - start:.0f} s this call; front in {root}/front.md")
    return root


def _references(
    root: Path, config: DesignConfig, data: dict[str, Any], pool: Any, report: Callable[[str], None]
) -> list[dict[str, Any]]:
    path = root / "references.json"
    done = {r["spec"]: r for r in (json.loads(path.read_text()) if path.exists() else [])}
    todo = [make_hash(s).spec for s in config.references if make_hash(s).spec not in done]
    for result in pool.map(_reference_worker, [str(root)] * len(todo), [data] * len(todo), todo):
        done[result["spec"]] = result
        report(f"reference {result['spec']}: utility {result['utility']:.2f}")
        path.write_text(json.dumps(list(done.values()), indent=2) + "\n")
    return [done[make_hash(s).spec] for s in config.references]


def pareto_front(points: list[tuple[float, float, float]]) -> list[bool]:
    """Which points no other point dominates (higher utility, lower re-id and inversion).

    >>> pareto_front([(1.0, 0.5, 1.0), (0.5, 0.5, 1.0), (0.2, 0.1, 1.0)])
    [True, False, True]
    """

    def dominates(a: tuple[float, float, float], b: tuple[float, float, float]) -> bool:
        better_or_equal = a[0] >= b[0] and a[1] <= b[1] and a[2] <= b[2]
        return better_or_equal and a != b

    return [not any(dominates(q, p) for q in points if q is not p) for p in points]


def write_front(
    root: Path, config: DesignConfig, references: list[dict[str, Any]] | None = None
) -> dict[str, Any]:
    """``front.json``, ``front.md`` and ``front.png`` from the study's completed trials."""
    from optuna.trial import TrialState

    study = _study(root, config, 0)
    trials = [t for t in study.trials if t.state == TrialState.COMPLETE]
    rows = [{"trial": t.number, **t.user_attrs} for t in trials]
    on_front = pareto_front([(r["utility"], r["room_reid"], r["inversion_db"]) for r in rows])
    for row, front in zip(rows, on_front, strict=True):
        row["pareto"] = front
    pruned = sum(t.state == TrialState.PRUNED for t in study.trials)
    result = {
        "name": config.name,
        "objectives": list(OBJECTIVES),
        "completed": len(rows),
        "pruned": pruned,
        "candidates": sorted(rows, key=lambda r: (-r["utility"], r["room_reid"])),
        "references": references or [],
        "mean_candidate_wall_s": round(float(np.mean([r["wall_s"] for r in rows])), 1)
        if rows
        else None,
    }
    (root / "front.json").write_text(json.dumps(result, indent=2) + "\n")
    (root / "front.md").write_text(front_markdown(result))
    front_figure(result).savefig(root / "front.png", dpi=110)
    return result


def front_markdown(result: dict[str, Any]) -> str:
    """The candidates and references as a table, the Pareto front first."""
    lines = [
        f"# Hash design `{result['name']}`: {result['completed']} candidates "
        f"({result['pruned']} pruned: a segment that does not fit its cells)",
        "",
        "Utility: validation-room success (thesis criterion) after the design's DAgger budget; "
        "privacy on the privacy dataset's validation rooms: room re-identification top-1 "
        "(lower is more private), ridge inversion in dB over the mean image, paired person AUC "
        "(0.5: the person is invisible). Test rooms were not used.",
        "",
        "| | hash | utility | val coverage | room re-id (chance) | inversion dB | person AUC | min |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for kind, rows in (("ref", result["references"]), ("cand", result["candidates"])):
        for r in rows:
            mark = "reference" if kind == "ref" else ("**front**" if r.get("pareto") else "")
            lines.append(
                f"| {mark} | `{r['spec']}` | {r['utility']:.2f} | {r['val_coverage']:.2f} | "
                f"{r['room_reid']:.2f} ({r['room_reid_chance']:.2f}) | {r['inversion_db']:.2f} | "
                f"{r['person_auc']:.2f} | {r['wall_s'] / 60:.1f} |"
            )
    if result["mean_candidate_wall_s"] is not None:
        mean_min = result["mean_candidate_wall_s"] / 60
        lines += [
            "",
            f"One candidate took {mean_min:.1f} min on average (training, validation, attacks).",
        ]
    return "\n".join(lines) + "\n"


def front_figure(result: dict[str, Any]) -> Any:
    """Utility against room re-identification: every candidate, the front joined, references
    labelled; marker colour is the inversion gain."""
    from privnav.plots import new_figure

    fig = new_figure(figsize=(7.5, 5.0))
    ax = fig.subplots()
    rows = result["candidates"]
    if rows:
        points = ax.scatter(
            [r["room_reid"] for r in rows],
            [r["utility"] for r in rows],
            c=[r["inversion_db"] for r in rows],
            cmap="viridis",
            s=30,
            edgecolors=["black" if r["pareto"] else "none" for r in rows],
        )
        fig.colorbar(points, ax=ax, label="ridge inversion, dB over the mean image")
        front = sorted((r["room_reid"], r["utility"]) for r in rows if r["pareto"])
        ax.plot(*zip(*front, strict=True), color="black", lw=0.8, label="Pareto front")
    for r in result["references"]:
        ax.plot(r["room_reid"], r["utility"], "x", color="tab:red")
        ax.annotate(r["spec"], (r["room_reid"], r["utility"]), fontsize=5)
    if result["references"] or rows:
        chance = (result["references"] or rows)[0]["room_reid_chance"]
        ax.axvline(chance, color="grey", ls=":", lw=0.8, label="re-id chance")
    ax.set_xlabel("room re-identification top-1 (validation rooms; lower = more private)")
    ax.set_ylabel("validation-room success")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(f"hash design {result['name']}: the privacy-utility front")
    ax.legend(fontsize=7, loc="lower right")
    return fig


__all__ = [
    "OBJECTIVES",
    "DesignConfig",
    "DesignSpace",
    "PrivacyScoring",
    "load_design",
    "pareto_front",
    "run_design",
    "spec_of",
    "write_front",
]
