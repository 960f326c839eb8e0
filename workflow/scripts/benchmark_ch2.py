"""Chapter-2 benchmark: wall time per run and ns per particle-neighbour interaction per step."""
from nlsph.ch2.benchmark import benchmark_table

benchmark_table(snakemake.input, snakemake.output[0])
