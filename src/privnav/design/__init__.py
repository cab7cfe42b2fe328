"""Automated hash design: search the camera's hash on the privacy-utility front.

``privnav design CONFIG`` samples hashes of the camera model (feature kind, region grid, row
band, segment, bin, automatic gain) with Optuna's multi-objective TPE sampler and scores each
candidate on three objectives, all on **validation** data:

* utility (maximised): success rate (the thesis criterion) on the validation rooms after a short,
  fixed DAgger budget in the train rooms (:class:`~privnav.training.train_config.TrainConfig` of the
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

from privnav.design.config import (
    OBJECTIVES,
    DesignConfig,
    DesignSpace,
    PrivacyScoring,
    load_design,
    params_of,
    spec_of,
)
from privnav.design.front import pareto_front, write_front
from privnav.design.search import run_design

__all__ = [
    "OBJECTIVES",
    "DesignConfig",
    "DesignSpace",
    "PrivacyScoring",
    "load_design",
    "params_of",
    "pareto_front",
    "run_design",
    "spec_of",
    "write_front",
]
