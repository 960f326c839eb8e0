"""Chapter-4 2D speed summary from the result file (no recomputation)."""


def write_benchmark(paths, path) -> None:
    """results/benchmarks/ch4_2d.csv from dirichlet_2d.nc (``paths[0]``): wall time,
    iterations, unknowns and memory per (method, delta)."""
    import pandas as pd

    from nlsph.pipeline.io import open_result

    ds = open_result(paths[0])
    rows = []
    for m in ds.method.values:
        for d in ds.delta.values:
            s = ds.sel({"method": m, "delta": d})
            rows.append({"method": str(m), "delta": float(d), "n_unknowns_fine": int(s.n_unknowns),
                         "time_fine_s": float(s.time_s), "time_coarse_s": float(s.time_coarse_s),
                         "assemble_fine_s": float(s.assemble_s), "iterations_fine": int(s.iterations),
                         "iterations_coarse": int(s.iterations_coarse),
                         "unknowns_per_s_fine": float(s.n_unknowns / s.time_s),
                         "peak_rss_gib": float(ds.peak_rss_gib.sel(delta=d))})
    df = pd.DataFrame(rows)
    df.to_csv(path, index=False, float_format="%.6g")
    return df
