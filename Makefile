# One virtual environment at .venv; every target sets it up first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test lint bench bench-tuner paper results docs notebook figures clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,gym,ray,bench,notebook,docs,dashboard]"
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

# The tuner benchmark on the drawn suites with the shipped model (not retrained: a fit takes minutes), writing the
# record that 'mazeplan paper --quick' shows and Figure 9 takes its test mazes from (hours on 2 cores, estimated).
bench-tuner: $(STAMP)
	$(BIN)/mazeplan bench tuner --read-model src/mazeplan/data/tuner_model.json \
		--write-record src/mazeplan/data/tuner_benchmark.json

paper: $(STAMP)
	$(BIN)/mazeplan paper --out out/paper

# Recompute the committed results the README and the report quote (benchmarks/results/paper_quick and
# paper_full_convergence, each with provenance.json: digests of the code and the model that computed it);
# tests/experiments/test_results.py fails when one is stale. About 2 minutes on 2 cores.
results: $(STAMP)
	$(BIN)/python -m mazeplan.experiments.results

# The documentation site (out/docs/index.html); any Sphinx warning fails the build.
docs: $(STAMP)
	$(BIN)/sphinx-build -q -W --keep-going -b html docs out/docs

# Re-execute examples/notebook.ipynb in place, so that its stored outputs match the code.
notebook: $(STAMP)
	cd examples && ../$(BIN)/python -c "import nbformat; from nbclient import NotebookClient; \
	nb = nbformat.read('notebook.ipynb', as_version=4); NotebookClient(nb, timeout=300).execute(); \
	nbformat.write(nb, 'notebook.ipynb')"

# Redraw the README's images (docs/*.png, with docs/figures.json: checksums of each image and of the code that
# drew it) and re-execute the notebook; tests/experiments/test_docs_figures.py and tests/test_notebook.py fail
# when either is stale.
figures: $(STAMP)
	$(BIN)/python -m mazeplan.experiments.docs_figures docs
	$(MAKE) notebook

clean:
	rm -rf $(VENV) out docs/_generated
