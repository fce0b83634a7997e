# gazesim: two commands from a fresh clone (see README "Quickstart").
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

## run: set up and run the main job (the cup-seriation scenario, all four conditions, one process per core)
run: $(STAMP)
	$(BIN)/gazesim run cup-seriation --workers 0

## test: set up and run the test suite (one worker per core, at most 4; a test file stays on one worker)
test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --maxprocesses 4 --dist loadfile

## bench: run every benchmark (JSON lines on stdout)
bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(BIN)/python $$b; done

clean:
	rm -rf $(VENV) runs
