# lvla: one entry point for a fresh machine. `make repro` and `make test` set up everything first.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Overlay a profile onto params.yaml first, e.g. `make repro PROFILE=tiny` (rewrites params.yaml).
PROFILE ?=

# Stages run `python ...`: the project venv comes first on PATH.
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)
export MLFLOW_DISABLE_TELEMETRY := true
export PREFECT_SERVER_ANALYTICS_ENABLED := false
export PREFECT_LOGGING_LEVEL := WARNING
export PREFECT_HOME := $(CURDIR)/.prefect
export MUJOCO_GL ?= egl
# Headless OpenGL for MuJoCo: EGL on Mesa's llvmpipe, OSMesa as the fallback (MUJOCO_GL=osmesa).
SYSTEM_PACKAGES := libegl1 libgl1-mesa-dri libosmesa6

.PHONY: setup system-packages repro test lint bench mlflow-ui clean-venv

setup: system-packages $(STAMP) .dvc/.configured

# Debian packages the stages need, installed only when missing (as root, or through sudo).
system-packages:
	@missing=$$(for p in $(SYSTEM_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  sudo=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# The venv is rebuilt when a requirement file changes. Order matters: the local CPU torch wheel
# first (so nothing pulls a CUDA build), then the pinned stack, then rtamt without its antlr4 pin.
$(STAMP): requirements.txt constraints.txt pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -r requirements.txt -c constraints.txt
	$(BIN)/pip install --quiet --no-deps rtamt==0.4.10
	$(BIN)/pip install --quiet --no-deps --no-build-isolation -e .
	$(BIN)/python -c "import torch, rtamt, mlflow, prefect, dvc, _ruamel_yaml, xdist, lvla; assert not torch.version.cuda"
	touch $@

# DVC keeps every cache inside the project and sends no analytics. The site cache is also set as an
# absolute path in the untracked config.local: a queued experiment (`dvc exp run --queue`) runs in a
# temporary copy, where the relative path names no folder and DVC fails with "unable to open database file".
.dvc/.configured: $(STAMP) Makefile
	test -d .dvc || $(BIN)/dvc init --quiet
	$(BIN)/dvc config core.site_cache_dir .dvc/site-cache
	$(BIN)/dvc config --local core.site_cache_dir $(CURDIR)/.dvc/site-cache
	$(BIN)/dvc config core.analytics false
	touch $@

repro: setup
	$(if $(PROFILE),$(BIN)/lvla params apply profiles/$(PROFILE).yaml,)
	$(BIN)/lvla params check
	$(BIN)/dvc repro
	$(BIN)/lvla timings

# Two pytest workers: every test process runs one torch thread (tests/conftest.py), so one worker leaves the second
# core idle. The tiny chain runs once, on the first worker to need it; its copies are shared (tests/e2e/conftest.py).
TEST_WORKERS ?= 2
test: setup
	$(BIN)/python -m pytest -q --durations=30 -n $(TEST_WORKERS) --dist loadgroup

lint: setup
	$(BIN)/ruff check src pipeline tests
	$(BIN)/ruff format --check src pipeline tests

bench: setup
	$(BIN)/lvla bench stl
	$(BIN)/lvla bench crate
	$(BIN)/lvla bench render
	$(BIN)/lvla bench policy
	$(BIN)/lvla bench noop

mlflow-ui: setup
	$(BIN)/mlflow ui --backend-store-uri sqlite:///$(CURDIR)/mlflow.db --host 127.0.0.1 --port 5000 --workers 1

clean-venv:
	rm -rf $(VENV)
