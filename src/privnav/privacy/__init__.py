"""Measure privacy: what an attacker who holds only hashes can rebuild (issue: privacy table).

``dataset`` renders raw frames of many rooms (the only raw frames privnav ever writes, for
attacks only); ``attacks`` trains inversion and person-detection attacks; ``measure`` builds the
table with its no-information and non-private references.
"""

from __future__ import annotations

from privnav.privacy.attacks import AttackConfig, AttackDidNotTrain, paired_auc, roc_auc
from privnav.privacy.dataset import DatasetConfig, generate_dataset, load_dataset
from privnav.privacy.measure import DEFAULT_HASHES, measure_privacy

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
