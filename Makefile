# One virtual environment at .venv; every target sets it up first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test lint bench bench-tuner paper clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,gym,ray,bench]"
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/mazeplan paper --quick --out out/paper

test: $(STAMP)
	$(BIN)/ruff check src tests
	$(BIN)/mypy
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check src tests
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/mazeplan bench solvers
	$(BIN)/mazeplan bench batch

bench-tuner: $(STAMP)
	$(BIN)/mazeplan bench tuner --write-model src/mazeplan/data/tuner_model.json \
		--write-record src/mazeplan/data/tuner_benchmark.json

paper: $(STAMP)
	$(BIN)/mazeplan paper --out out/paper

clean:
	rm -rf $(VENV) out
