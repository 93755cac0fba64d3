# taskgrasp: `make reproduce` runs the main job, `make test` runs the tests.
# Both first create/refresh the local virtual environment .venv from pyproject.toml and the
# pinned versions in requirements.lock, so on a fresh machine they are all the set-up.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
MLFLOW_DB := $(CURDIR)/mlruns/mlflow.db

.PHONY: venv test reproduce report ui lint lock clean-outputs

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
test: $(STAMP)
	$(BIN)/lint-imports
	$(BIN)/python -m pytest $(PYTEST_ARGS)

# The main job on the embedded defaults: build the default datasets (or verify them when
# they exist), run the default experiments, then rebuild the report from the MLflow runs.
reproduce: $(STAMP)
	$(BIN)/taskgrasp datasets build glove_trajectories object_set thumb_placements twc tms --exist-ok
	$(BIN)/taskgrasp run glove_summary
	$(BIN)/taskgrasp run benchmark_datasets
	$(BIN)/taskgrasp run coverage_curves
	$(BIN)/taskgrasp run benchmark_wrench
	$(BIN)/taskgrasp run motion_effort
	$(BIN)/taskgrasp run benchmark_kinematics
	$(BIN)/taskgrasp run object_library
	$(BIN)/taskgrasp run grasp_renders
	$(BIN)/taskgrasp run benchmark_sim
	$(BIN)/taskgrasp run task_models
	$(BIN)/taskgrasp run twc_recorded_comparison
	$(BIN)/taskgrasp run force_motion_lfd
	$(BIN)/taskgrasp run recognition_cv
	$(BIN)/taskgrasp run benchmark_recognition
	$(BIN)/taskgrasp run benchmark_planner
	$(BIN)/taskgrasp run planner_comparison
	$(BIN)/taskgrasp run task_vs_epsilon
	$(BIN)/taskgrasp run cone_discretisation
	$(BIN)/taskgrasp run uncertainty
	$(BIN)/taskgrasp run task_execution
	$(BIN)/taskgrasp run lift_success
	$(BIN)/taskgrasp run benchmark_objects
	$(BIN)/python -m reports.build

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
