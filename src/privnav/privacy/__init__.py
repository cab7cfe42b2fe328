"""Measure privacy: what an attacker who holds only hashes can rebuild (issue: privacy table).

``dataset`` renders raw frames of many rooms (the only raw frames privnav ever writes, for
attacks only); ``protocol`` says what an attack gets and how it is judged; ``inversion``,
``retrieval`` and ``detectors`` are the attacks; ``measure`` builds the table with its
no-information and non-private references, ``table`` writes it.

Importing this package loads neither torch nor MuJoCo: :func:`measure_privacy` and
:func:`generate_dataset` load them when called.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from privnav.privacy.dataset import DatasetConfig, generate_dataset
from privnav.privacy.protocol import AttackConfig, AttackDidNotTrain, paired_auc, roc_auc
from privnav.privacy.split import load_dataset

if TYPE_CHECKING:
    from privnav.privacy.measure import DEFAULT_HASHES, measure_privacy

_LAZY = {"DEFAULT_HASHES": "privnav.privacy.measure", "measure_privacy": "privnav.privacy.measure"}


def __getattr__(name: str) -> Any:
    """The table's entry points, imported on first use (the attacks bring torch)."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "DEFAULT_HASHES",
    "AttackConfig",
    "AttackDidNotTrain",
    "DatasetConfig",
    "generate_dataset",
    "load_dataset",
    "measure_privacy",
    "paired_auc",
    "roc_auc",
]
