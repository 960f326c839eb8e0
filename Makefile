# Two commands on a fresh machine: `make figures` and `make test`.  `make help` lists all.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= 2
# the whole configuration of a run: `make figures CONFIG=my.yaml` (no fallback to config.yaml)
CONFIG ?= config/config.yaml

.PHONY: help env figures quick test test-slow lint benchmark review report readme clean test-slurm

help:  ## this list
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | expand -t 16

env: $(STAMP)  ## create .venv from pyproject.toml (pinned versions)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

figures: $(STAMP)  ## bring results/ and figures/ up to date for CONFIG (default: the paper sizes)
	$(BIN)/python -m nlsph.pipeline.config $(CONFIG)   # its errors name file and line (Snakemake's do not)
	$(BIN)/snakemake -j$(CORES) --configfile $(CONFIG)

quick: $(STAMP)  ## the quick config into build/quick (seconds; what the tests run)
	$(BIN)/snakemake -j$(CORES) --configfile config/quick.yaml --directory build/quick

test: $(STAMP)  ## the test suite (fast tier and the quick DAG end to end)
	$(BIN)/python -m pytest

test-slow: $(STAMP)  ## the slow tier of the test suite
	$(BIN)/python -m pytest -m slow

# Opt-in, not in .ci/run: needs root on Debian 12 and ~20 min (whole quick config); workflow/notes/slurm.md
test-slurm: $(STAMP)  ## a one-node SLURM cluster here runs the quick config via profiles/slurm; must equal a local run
	bash workflow/slurm/test_slurm.sh

lint: $(STAMP)  ## ruff, snakefmt --check and snakemake --lint
	$(BIN)/ruff check src tests workflow/scripts
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/python workflow/scripts/lint.py

# REPEATS rounds of every run (median and range reported); `make benchmark REPEATS=1` for a look
REPEATS ?= 3
benchmark: $(STAMP)  ## wall time of whole runs (DAG, quick; empty and warm numba cache) and chapters, REPEATS=3 rounds (results/benchmarks/wall_time.csv, ~20 min)
	$(BIN)/python workflow/scripts/benchmark.py --repeats $(REPEATS)
	$(BIN)/python -m nlsph.ch4.dirichlet1d.benchmark

# `make review`: the quick config against the archive, on the levels both have;
# `make review EXPERIMENTS="model1_fixed dirichlet_2d"`: those experiments at full size;
# `make review A=old/results B=results`: two archives, nothing computed.
review: $(STAMP)  ## compare a fresh run (quick, or EXPERIMENTS at full size) or archive B with archive A
ifdef A
	$(BIN)/python -m nlsph.publish.review $(A) $(or $(B),results)
else ifdef EXPERIMENTS
	$(BIN)/snakemake -j$(CORES) --configfile config/config.yaml --directory build/review-full $(EXPERIMENTS)
	$(BIN)/python -m nlsph.publish.review results build/review-full/results --experiments $(EXPERIMENTS)
else
	$(BIN)/snakemake -j$(CORES) --configfile config/quick.yaml --directory build/review
	$(BIN)/python -m nlsph.publish.review results build/review/results
endif

report: $(STAMP)  ## report.html from the archive (recomputes nothing)
	$(BIN)/snakemake --configfile $(CONFIG) --report report.html

readme: $(STAMP)  ## rewrite the README's generated blocks from results/ (--check: make test)
	$(BIN)/python workflow/scripts/update_readme.py

clean:  ## remove build/ (quick runs, benchmarks) and Snakemake's .snakemake/ state; results/ stays
	rm -rf build .snakemake
