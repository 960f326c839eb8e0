"""results/benchmarks/ch4_2d.csv from results/ch4/dirichlet_2d.nc (times, iterations, memory)."""
from nlsph.ch4.dirichlet2d.experiments import write_benchmark
from nlsph.io import open_result

write_benchmark(open_result(snakemake.input[0]), snakemake.output[0])
