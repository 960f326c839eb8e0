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


# ----------------------------------------------------------------------------- measured here
def fft_pair_s(N, repeats=7):
    """CPU time (median, s) of one FFT pair on the periodic N x N grid, irfft2(rfft2(u) * K),
    as the operator and the preconditioner apply it: the unit of the 2D cost."""
    import time

    import numpy as np

    rng = np.random.default_rng(0)
    u = rng.standard_normal((N, N))
    K = np.fft.rfft2(rng.standard_normal((N, N)))
    ts = []
    for _ in range(repeats):
        t0 = time.process_time()
        np.fft.irfft2(np.fft.rfft2(u) * K, s=(N, N))
        ts.append(time.process_time() - t0)
    return float(np.median(ts))


def _median_cpu(fn, repeats):
    import time

    import numpy as np

    ts = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        ts.append(time.process_time() - t0)
    return float(np.median(ts))


def measure_level(method, delta, h_ratio=4, repeats=5):
    """Cost of one ``dirichlet_2d`` solve on the finer grid (h = delta/(2 h_ratio)), in this
    process: CPU times (time.process_time) of assembly and GMRES, iterations, the CPU time
    of one operator and one preconditioner application and of one FFT pair of the same
    size, all measured here side by side, and the peak resident memory of the process.

    Returns a dict; the ``*_pairs`` entries are times divided by the FFT-pair time.
    ``gmres_s`` is the whole ``solve`` (preconditioner set-up, iterations, final update
    and residual check); ``other_per_iteration_pairs`` is what it spends beyond its
    operator and preconditioner applications, per iteration (mostly classical
    Gram-Schmidt with its second pass, which runs in almost every iteration).  The
    FFT pair is measured before and after the solve and the smaller time kept, so on
    a loaded machine the ratios lean high: compare them within one run.
    """
    import resource
    import time

    import numpy as np

    from . import manufactured as mf
    from .solver import Discretization, warm_up

    warm_up()
    N = int(round(8 * h_ratio / delta))
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20
    pair = fft_pair_s(N)
    t0 = time.process_time()
    D = Discretization(method, delta, N)
    assemble = time.process_time() - t0
    f = mf.source(D.x[:, 0], D.x[:, 1])
    t0 = time.process_time()
    D.solve(f)
    gmres = time.process_time() - t0
    its = D.info["iterations"]
    v = np.random.default_rng(1).standard_normal(D.idx.size)
    t0 = time.process_time()
    M = D.preconditioner()
    setup = time.process_time() - t0
    op = _median_cpu(lambda: D.matvec(v), repeats)
    pc = _median_cpu(lambda: M(v), repeats)
    near = _median_cpu(lambda: D.S @ v, repeats)
    pair2 = fft_pair_s(N)
    pair = min(pair, pair2)
    out = dict(method=method, delta=float(delta), N=N, n_unknowns=int(D.idx.size),
               n_near=int(D.info["n_near"]), nnz_near=int(D.info["nnz_near"]), iterations=int(its),
               fft_pair_s=pair, assemble_s=assemble, gmres_s=gmres,
               per_iteration_s=gmres / its, operator_s=op, precond_s=pc, precond_setup_s=setup,
               near_rows_s=near,
               peak_rss_gib=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20,
               rss_before_assembly_gib=rss0)
    floor = 2 * its * pair                       # one operator + one preconditioner pair per iteration
    # what GMRES spends beyond its operator and preconditioner applications: the set-up,
    # the final update and residual (one more of each, and one operator), Gram-Schmidt
    other = gmres - (its + 1) * pc - (its + 2) * op
    out.update(per_iteration_pairs=out["per_iteration_s"] / pair, operator_pairs=op / pair,
               precond_pairs=pc / pair, near_rows_pairs=near / pair,
               precond_setup_pairs=setup / pair, other_per_iteration_pairs=other / its / pair,
               assemble_pairs=assemble / pair, fft_floor_s=floor,
               gmres_over_floor=gmres / floor, total_over_floor=(assemble + gmres) / floor)
    return out


def _level_in_subprocess(method, delta, h_ratio):
    import json
    import subprocess
    import sys

    code = ("import json, sys; from nlsph.ch4.dirichlet2d.benchmark import measure_level; "
            f"print(json.dumps(measure_level({method!r}, {float(delta)!r}, {int(h_ratio)!r})))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def benchmark(methods=("proposed", "morris", "constant"), deltas=(0.1, 0.05, 0.025), h_ratio=4):
    """``measure_level`` for every (method, delta), each in a fresh process (so that the peak
    memory is that level's), and per method the cost exponent p of (assembly + GMRES) CPU
    time ~ n_unknowns^p, fitted by least squares over the deltas.

    Returns (rows, exponents): a list of dicts and a dict method -> p.
    """
    import numpy as np

    rows = [_level_in_subprocess(m, d, h_ratio) for m in methods for d in deltas]
    p = {}
    for m in methods:
        sel = [r for r in rows if r["method"] == m]
        if len(sel) > 1:
            n = np.log([r["n_unknowns"] for r in sel])
            t = np.log([r["assemble_s"] + r["gmres_s"] for r in sel])
            p[m] = float(np.polyfit(n, t, 1)[0])
    return rows, p


def main(argv=None):
    """``python -m nlsph.ch4.dirichlet2d.benchmark [--deltas ...] [--methods ...]``: the table."""
    import argparse

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--deltas", type=float, nargs="+", default=[0.1, 0.05, 0.025])
    ap.add_argument("--methods", nargs="+", default=["proposed", "morris", "constant"])
    ap.add_argument("--h-ratio", type=int, default=4)
    a = ap.parse_args(argv)
    rows, p = benchmark(a.methods, a.deltas, a.h_ratio)
    head = ("method", "delta", "n_unknowns", "iterations", "fft_pair_s", "per_iteration_pairs",
            "operator_pairs", "precond_pairs", "other_per_iteration_pairs", "assemble_s", "gmres_s",
            "gmres_over_floor", "total_over_floor", "peak_rss_gib")
    print(" | ".join(head))
    for r in rows:
        print(" | ".join(f"{r[h]:.4g}" if isinstance(r[h], float) else str(r[h]) for h in head))
    for m, v in p.items():
        print(f"cost exponent p ({m}, assembly + GMRES CPU ~ n^p): {v:.3f}")


if __name__ == "__main__":
    main()
