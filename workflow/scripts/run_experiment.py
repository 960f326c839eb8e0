"""Run one experiment: `run(cfg)` of params.module, written atomically with provenance."""
import logging
import sys

from nlsph.io import run_experiment

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, filemode="w",
                    format="%(asctime)s %(levelname)s %(message)s")
sys.stderr = open(snakemake.log[0], "a")
out = run_experiment(snakemake.params.module, dict(snakemake.params.cfg), snakemake.output[0],
                     experiment=snakemake.rule, inputs=list(snakemake.input))
logging.info("wrote %s", out)
