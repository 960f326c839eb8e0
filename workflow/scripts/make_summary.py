"""A summary of result files (benchmarks): params.module.<params.function>(inputs, output)."""
import importlib

mod = importlib.import_module(snakemake.params.module)
getattr(mod, snakemake.params.function)(list(snakemake.input), snakemake.output[0])
