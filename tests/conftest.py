from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")
if os.environ.get("PYTEST_XDIST_WORKER"):
    # `make test` runs one pytest worker per core (pytest-xdist): each worker's torch then uses
    # one thread, or two workers' torch thread pools fight over the two cores (measured: the
    # privacy attacks took 2x longer)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
