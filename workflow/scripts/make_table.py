"""Rate table of one experiment: params.module.rate_table(ds, cfg) -> DataFrame."""
import importlib

from nlsph.io import open_result
from nlsph.rates import write_table

mod = importlib.import_module(snakemake.params.module)
fn = getattr(mod, snakemake.params.get("function", "rate_table"))
df = fn(*[open_result(p) for p in snakemake.input])
write_table(df, snakemake.output.csv, snakemake.output.md, title=snakemake.params.title)
