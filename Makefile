# privnav: `make demo` (main job) and `make test` each set up .venv from nothing first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
CORE := $(VENV)/.core-stamp
STAMP := $(VENV)/.installed-stamp
# donkeycar 5.3 pins numpy < 2: its vehicle-loop test runs in an environment of its own
DONKEY := .venv-donkey
DONKEY_STAMP := $(DONKEY)/.installed-stamp
export MUJOCO_GL ?= egl

.PHONY: setup demo reproduce test lint typecheck unit bench clean

setup: $(STAMP)

# torch pinned in the same resolve as privnav: an unpinned resolve would pull a multi-GB CUDA
# build. The demo and the reproduction need privnav alone; the tests add the extras (export,
# Ray, Optuna, baselines) in one resolve of their own, with or without the demo's before it
# (privnav's editable wheel is built once per pip call: two calls built it twice). pip is
# upgraded first: the venv's own (23.2) took 49 s over the tests' install, the newest 26 s.
# pip would compile every installed file to bytecode on one core (18,089 files); instead the
# commands below run with bytecode writing on, so the first import of a module compiles it once
# for every later process, and the many files nothing imports are never compiled. (With
# PYTHONDONTWRITEBYTECODE set and no bytecode, torch took 4.4-5.4 s to import instead of 2.5 s,
# every time.)
unexport PYTHONDONTWRITEBYTECODE

$(CORE): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --no-compile "torch==2.13.0" -e .
	touch $(CORE)

$(STAMP): pyproject.toml
	[ -x $(BIN)/python ] || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --no-compile "torch==2.13.0" -e ".[dev]"
	touch $(CORE) $(STAMP)

demo: $(CORE)
	$(BIN)/privnav demo

# the README's headline table: the shipped driver through the navigation test protocol
reproduce: $(CORE)
	$(BIN)/privnav reproduce navigation

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks tools
	$(BIN)/ruff format --check src tests benchmarks tools

typecheck: $(STAMP)
	$(BIN)/mypy src

# one worker per core; a test file runs in one worker, so its module fixtures are built once
unit: $(STAMP) $(DONKEY_STAMP)
	PRIVNAV_DONKEY_PYTHON=$(abspath $(DONKEY))/bin/python $(BIN)/pytest -m "not slow" -n 2 --dist loadfile --durations 15

# the two environments install side by side, and lint and types run beside the tests
test:
	$(MAKE) -j2 lint typecheck unit

$(DONKEY_STAMP):
	$(PYTHON) -m venv $(DONKEY)
	$(DONKEY)/bin/python -m pip install --quiet "donkeycar==5.3.0" "onnx>=1.17" "onnxruntime>=1.20" "networkx>=3.2"
	touch $(DONKEY_STAMP)

bench: $(STAMP)
	$(BIN)/python benchmarks/hashes.py
	$(BIN)/python benchmarks/env.py

clean:
	rm -rf $(VENV) $(DONKEY) .pytest_cache .mypy_cache .ruff_cache
