"""Chapter-3 benchmark: wall time per experiment and symbol evaluations per second."""
from nlsph.ch3.benchmark import benchmark_table

benchmark_table(snakemake.input, snakemake.output[0])
