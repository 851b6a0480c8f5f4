# hoiforge: `make repro` (set up, then `dvc repro`) and `make test` (set up, then the tests).
# Both are idempotent; a second `make setup` takes seconds.
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.hoiforge-deps
export MUJOCO_GL ?= egl
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)
export HF_HUB_OFFLINE := 1
export TOKENIZERS_PARALLELISM := false

.PHONY: setup system deps model repro test test-fast lint format params bench bench-all lock clean

setup: system deps model

system:
	@bash scripts/setup_system.sh

# --no-cache-dir: the locked torch and its CUDA libraries are ~6 GB; a wheel cache beside the
# venv doubles what the install needs on disk.
$(STAMP): requirements.lock plugins/lerobot_policy_hoiforge/pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --no-cache-dir --upgrade pip
	$(PY) -m pip install -q --no-cache-dir -r requirements.lock
	# lerobot-train / lerobot-eval find the project's policies (flow, hoi_groot) through this
	# LeRobot plugin distribution (docs/policy.md); editable, no dependencies of its own.
	$(PY) -m pip install -q --no-cache-dir --no-deps --no-build-isolation -e plugins/lerobot_policy_hoiforge
	@touch $(STAMP)

deps: $(STAMP)

model: deps
	@$(PY) scripts/fetch_g1.py

repro: setup
	$(VENV)/bin/dvc repro

test: setup
	$(PY) -m pytest -q

test-fast: setup
	$(PY) -m pytest -q -m "not slow"

lint: deps
	$(VENV)/bin/ruff check . && $(VENV)/bin/ruff format --check .

format: deps
	$(VENV)/bin/ruff check --fix . && $(VENV)/bin/ruff format .

params: deps
	$(PY) scripts/compose_params.py

bench: setup
	$(PY) benchmarks/sim_step.py

# Every committed benchmark result on the current code (about an hour; see benchmarks/README.md).
bench-all: setup
	PY=$(PY) benchmarks/run_all.sh

# Re-resolve the pins after editing requirements.in (in a scratch venv, then freeze).
lock:
	rm -rf /tmp/hoiforge-lock && $(PYTHON) -m venv /tmp/hoiforge-lock
	/tmp/hoiforge-lock/bin/pip install -q -r requirements.in
	/tmp/hoiforge-lock/bin/pip freeze > requirements.lock

clean:
	rm -rf artifacts .dvc/tmp .dvc/cache
