"""What a hash search is: its space, the candidates' training budget, the privacy scoring."""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from privnav.config import apply_overrides, from_mapping, load_yaml, merge
from privnav.hashes import make_hash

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
        from privnav.training.train_config import TrainConfig

        base = {"algo": "dagger", "seed": self.seed}
        return from_mapping(
            TrainConfig, merge(base, {**dict(self.train), "hash": spec}), "DesignConfig.train"
        )


def load_design(path: str | Path, overrides: list[str] | None = None) -> DesignConfig:
    """Read a design YAML, with ``key=value`` overrides."""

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


__all__ = [
    "KINDS",
    "OBJECTIVES",
    "DesignConfig",
    "DesignSpace",
    "PrivacyScoring",
    "load_design",
    "params_of",
    "run_label",
    "spec_of",
    "suggest",
]
