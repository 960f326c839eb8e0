"""One figure: params.module.<params.function>(*datasets) -> Figure, saved as PDF and PNG."""
import importlib

from nlsph.io import open_result
from nlsph.plotting import save, use_style

use_style()
mod = importlib.import_module(snakemake.params.module)
fig = getattr(mod, snakemake.params.function)(*[open_result(p) for p in snakemake.input])
save(fig, snakemake.output.pdf, snakemake.output.png)
