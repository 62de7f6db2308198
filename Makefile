# Two set-up commands (README): `make demo` runs the main job, `make test` runs the tests.
# Each creates its own virtual environment in .venv with what it needs.
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
OUT    ?= out/report

.PHONY: demo test test-lowest bench docs mutate clean

# uv installs what pip would (the newest versions the index serves), in a fraction of the time
$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
$(BIN)/uv: | $(BIN)/python
	$(BIN)/python -m pip install -q 'uv>=0.4'
INSTALL = $(BIN)/uv pip install -q --python $(BIN)/python

# the whole report: figures (report) and the finite-element section (fem)
$(VENV)/.demo: pyproject.toml | $(BIN)/uv
	$(INSTALL) -e '.[report,fem]'
	touch $@

$(VENV)/.dev: pyproject.toml | $(BIN)/uv
	$(INSTALL) -e '.[dev]'
	touch $@ $(VENV)/.demo

# the FE blocked ramp on to Fig. 6's 200 kPa (--fe-full-ramp): the whole of Fig. 6 predicted
demo: $(VENV)/.demo
	$(BIN)/lssa reproduce -o $(OUT) --overwrite --fe-full-ramp

# the format and lint (ruff: pyproject's [tool.ruff]) first, then the suite
test: $(VENV)/.dev
	$(BIN)/ruff format --check --quiet src tests benchmarks docs
	$(BIN)/ruff check --quiet src tests benchmarks docs
	$(BIN)/python -m pytest -q

# The suite on the lowest versions the declared bounds allow (uv's lowest-direct resolution: numpy
# 1.26, scipy 1.15, felupe 11.3, ...), in an environment of its own; `make test` gets the newest.
# CI runs both.
LOWEST ?= .venv-lowest
$(LOWEST)/.dev: pyproject.toml
	$(PYTHON) -m venv $(LOWEST)
	$(LOWEST)/bin/python -m pip install -q --upgrade pip 'uv>=0.4'
	$(LOWEST)/bin/uv pip install -q --python $(LOWEST)/bin/python --resolution lowest-direct -e '.[dev]'
	touch $@

test-lowest: $(LOWEST)/.dev
	$(LOWEST)/bin/python -m pytest -q

# Every benchmark runs; make bench fails when any missed a target it prints (benchmarks/_timing.py).
bench: $(VENV)/.dev
	status=0; for b in benchmarks/bench_*.py; do $(BIN)/python $$b || status=1; done; exit $$status

# The documentation site (docs/): user guide, examples (run), API and CLI reference, in
# docs/_build/html/index.html. Warnings are errors.
$(VENV)/.docs: pyproject.toml | $(BIN)/uv
	$(INSTALL) -e '.[docs]'
	touch $@ $(VENV)/.demo

docs: $(VENV)/.docs
	$(BIN)/python -m sphinx -b html -W --keep-going docs docs/_build/html

# Mutation testing (docs/testing.md): each module against its own tests, in .mutmut/<module>/;
# each run rewrites its modules' rows of the table in docs/testing.md (with the commit measured).
#   make mutate                          every module in pyproject's [tool.mutmut.modules]
#   make mutate MODULES="geometry force" JOBS=2
MODULES ?=
JOBS    ?= 1
$(VENV)/.mutmut: | $(VENV)/.dev
	$(INSTALL) 'mutmut>=3.8,<4'
	touch $@

mutate: $(VENV)/.dev $(VENV)/.mutmut
	nice $(BIN)/python tests/mutate.py --max-children $(JOBS) $(MODULES)

clean:
	rm -rf $(VENV) $(LOWEST) out .pytest_cache .hypothesis .mutmut
