# taskgrasp: `make reproduce` runs the main job, `make test` runs the tests.
# Both first create/refresh the local virtual environment .venv from pyproject.toml and the
# pinned versions in requirements.lock, so on a fresh machine they are all the set-up.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
MLFLOW_DB := $(CURDIR)/mlruns/mlflow.db

.PHONY: venv system-packages test reproduce reproduce-quick report ui lint lock clean-outputs

$(STAMP): pyproject.toml requirements.lock
	@$(PYTHON) -c 'import sys; assert sys.version_info >= (3, 11), "taskgrasp needs Python >= 3.11, found " + sys.version' 
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --constraint requirements.lock --editable '.[dev]'
	@touch $(STAMP)

venv: $(STAMP)

# The layer contract (pyproject.toml [tool.importlinter], ARCHITECTURE.md) first: an upward
# import between packages fails the run before the tests start. The tests then run in
# parallel (pytest-xdist): one worker per core, at most 4 (an experiment test starts up to 2
# processes of its own). worksteal gives each worker one contiguous half of the tests, so a
# module's shared fixtures (simulations, plans) are mostly computed once, and moves tests to a
# worker that runs out. Serially: make test PYTEST_ARGS='-p no:xdist'.
PYTEST_ARGS ?= -n auto --maxprocesses=4 --dist worksteal
test: $(STAMP) system-packages
	$(BIN)/lint-imports
	TASKGRASP_REQUIRE_BROWSER=1 TASKGRASP_REQUIRE_CLUSTER=1 $(BIN)/python -m pytest $(PYTEST_ARGS)

# Debian packages the tests need, installed when absent (as root, or with sudo): chromium and
# chromium-driver for the survey's browser test, postgresql for the tracking server's tests
# (they start a cluster of their own with its binaries). Nothing is downloaded at test time.
system-packages:
	@missing=""; \
	command -v chromium >/dev/null || missing="$$missing chromium"; \
	command -v chromedriver >/dev/null || missing="$$missing chromium-driver"; \
	ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1 || missing="$$missing postgresql"; \
	if [ -z "$$missing" ]; then :; \
	elif command -v apt-get >/dev/null; then \
		echo "installing Debian's$$missing for the tests"; \
		SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
		$$SUDO apt-get install -y -q $$missing >/dev/null 2>&1 || \
		{ $$SUDO apt-get update -q >/dev/null && \
		  $$SUDO apt-get install -y -q $$missing >/dev/null; }; \
	else echo "taskgrasp: error: the tests need$$missing (Debian package names); install them" >&2; \
		exit 2; fi

# The experiments of the main job, in order (make reproduce and make reproduce-quick run them all).
MAIN_JOB := glove_summary benchmark_datasets coverage_curves benchmark_wrench motion_effort \
	benchmark_kinematics object_library grasp_renders benchmark_sim task_models \
	twc_recorded_comparison force_motion_lfd recognition_cv benchmark_recognition \
	benchmark_planner planner_comparison survey_analysis task_vs_epsilon cone_discretisation uncertainty \
	task_execution lift_success benchmark_objects
DEFAULT_DATASETS := glove_trajectories object_set thumb_placements twc tms
# SKIP_UNCHANGED=1: an experiment whose newest finished run has the same fingerprint (config,
# code, package versions, named files, dataset digests) is not run again (one line names it).
SKIP_FLAG := $(if $(filter-out 0,$(SKIP_UNCHANGED)),skip_unchanged=true)

# The main job on the embedded defaults: build the default datasets (or verify them when
# they exist), run the default experiments, then rebuild the report from the MLflow runs.
# Each experiment is started directly, as `taskgrasp run NAME` does (one Python start-up fewer).
reproduce: $(STAMP)
	$(BIN)/taskgrasp datasets build $(DEFAULT_DATASETS) --exist-ok
	@set -e; for name in $(MAIN_JOB); do \
		echo "$(BIN)/python -m experiments.$$name $(SKIP_FLAG)"; \
		$(BIN)/python -m experiments.$$name $(SKIP_FLAG); \
	done
	$(BIN)/python -m reports.build

# A smoke run of every experiment of the main job with small inputs (profile=quick: fewer
# seeds, trials, candidates, folds, objects). Its runs go to mlruns/quick/mlflow.db tagged
# taskgrasp.profile=quick, its report to reports/out/quick/; the main report never shows them.
reproduce-quick: $(STAMP)
	$(BIN)/taskgrasp datasets build $(DEFAULT_DATASETS) --exist-ok
	@set -e; for name in $(MAIN_JOB); do \
		echo "$(BIN)/python -m experiments.$$name profile=quick $(SKIP_FLAG)"; \
		$(BIN)/python -m experiments.$$name profile=quick $(SKIP_FLAG); \
	done
	$(BIN)/python -m reports.build --profile quick

report: $(STAMP)
	$(BIN)/python -m reports.build

ui: $(STAMP)
	$(BIN)/mlflow ui --backend-store-uri sqlite:///$(MLFLOW_DB) --port 5000

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

# Re-pin the dependency versions after changing pyproject.toml.
lock: $(STAMP)
	$(BIN)/python -m pip freeze --exclude-editable | grep -v '^taskgrasp' > requirements.lock

clean-outputs:
	rm -rf outputs multirun reports/out
