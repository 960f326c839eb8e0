# Two commands on a fresh machine: `make figures` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= 2
CONFIG ?= config/config.yaml

.PHONY: env figures quick test benchmark clean-results

env: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	touch $(STAMP)

figures: $(STAMP)
	$(BIN)/snakemake -j$(CORES) --configfile $(CONFIG)

quick: $(STAMP)
	$(BIN)/snakemake -j$(CORES) --configfile config/quick.yaml --directory build/quick

test: $(STAMP)
	$(BIN)/python -m pytest

benchmark: $(STAMP)
	$(BIN)/python workflow/scripts/benchmark.py
	$(BIN)/python -m nlsph.ch4.dirichlet1d.benchmark
