# Two commands on a fresh machine: `make figures` and `make test`.  `make help` lists all.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= 2
# the whole configuration of a run: `make figures CONFIG=my.yaml` (no fallback to config.yaml)
CONFIG ?= config/config.yaml

.PHONY: help env lock figures quick test test-slow lint benchmark review report report-screenshot readme clean test-slurm

# times in braces are those of `make benchmark` (results/benchmarks/wall_time.csv, 2 cores)
help:  ## this list
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | $(PYTHON) workflow/scripts/help_times.py | expand -t 16

env: $(STAMP)  ## create .venv from requirements.lock (every package at its locked version and hash)

# every package from the lock, hash-checked; then the project itself, whose dependencies
# the lock already holds
$(STAMP): requirements.lock pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $(STAMP)

# uv, in a venv of its own (build/lock-tools), resolves the lock; nothing in .venv changes
UV_VERSION := 0.13.8
lock: $(STAMP)  ## re-resolve requirements.lock, requirements-slurm.lock and workflow/envs/nlsph.yaml (newest versions pyproject.toml and requirements.in allow)
	test -x build/lock-tools/bin/uv || { $(PYTHON) -m venv build/lock-tools && \
	    build/lock-tools/bin/python -m pip install --quiet uv==$(UV_VERSION); }
	$(BIN)/python workflow/scripts/lock.py --uv build/lock-tools/bin/uv

figures: $(STAMP)  ## bring results/ and figures/ up to date for CONFIG (default: the paper sizes; the whole DAG on 2 cores: {all-warm}, {all-cold} with an empty numba cache)
	$(BIN)/python -m nlsph.pipeline.config $(CONFIG)   # its errors name file and line (Snakemake's do not)
	$(BIN)/snakemake -j$(CORES) --configfile $(CONFIG)

quick: $(STAMP)  ## the quick config into build/quick ({quick-warm}, {quick-cold} with an empty numba cache; what the tests run)
	$(BIN)/snakemake -j$(CORES) --configfile config/quick.yaml --directory build/quick

test: $(STAMP)  ## the test suite (fast tier and the quick DAG end to end)
	$(BIN)/python -m pytest

test-slow: $(STAMP)  ## the slow tier of the test suite
	$(BIN)/python -m pytest -m slow

# Opt-in, not in .ci/run: needs root on Debian 12 and ~20 min (whole quick config); any checkout path
# (sockets and state go to a private tmpfs at SLURM_TEST_STATE, default /run/nlsph-test-slurm); docs/cluster.md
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

report-screenshot: report  ## report.html's first screen in headless Chromium (build/report-first-screen.png)
	$(BIN)/python workflow/scripts/report_screenshot.py report.html build/report-first-screen.png

readme: $(STAMP)  ## rewrite the generated tables and values of README.md and docs/*.md from results/ (make test checks them)
	$(BIN)/python workflow/scripts/update_readme.py

clean:  ## remove build/ (quick runs, benchmarks) and Snakemake's .snakemake/ state; results/ stays
	rm -rf build .snakemake
