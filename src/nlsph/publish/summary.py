"""The generated summary of every fitted series, and the README blocks made from it.

``python -m nlsph.publish.summary [RESULTS]`` reads every rate table
``RESULTS/tables/<name>.csv`` that has an ``lsq_order`` column and writes
``RESULTS/summary.csv`` and ``RESULTS/summary.md``: one row per fitted series
(chapter, experiment, series, thesis claim, expected order, observed order over all
levels and over the finest three, window, verdict, wall time).

The README quotes results only through generated text, rewritten by
``workflow/scripts/update_readme.py`` from the results (:func:`update_blocks`):

* blocks, ``<!-- BEGIN generated:NAME -->`` ... ``<!-- END generated:NAME -->``
  (the block names are in :func:`render_block`); in a reStructuredText file (the
  report's ``workflow/report/workflow.rst``) the markers are the comment lines
  ``.. BEGIN generated:NAME`` and ``.. END generated:NAME``;
* inline values in the prose, ``<!--v EXPR -->2.03<!--/v-->``: the text between the
  markers is replaced by ``str(eval(EXPR))`` in the namespace of
  :class:`InlineValues` (``order``, ``orders``, ``nc``, ``csv``, ``f``, ``rng``, ...),
  so a number quoted in a sentence is recomputed from the archive like a table.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from nlsph.ch2.labels import EQUATIONS
from nlsph.analysis.rates import lsq_order
from nlsph.publish.review import series_columns, series_label

__all__ = ["COLUMNS", "job", "fitted_series", "build_summary", "write_summary", "summary_markdown",
           "at_a_glance", "render_block", "update_blocks", "main"]

#: Columns of summary.csv, in order.
COLUMNS = ("chapter", "experiment", "series", "claim", "expected_order", "order_all",
           "order_finest3", "n_levels", "window", "verdict", "wall_time_s")
BLOCK_RE = re.compile(r"(<!-- BEGIN generated:(?P<name>[\w.-]+) -->\n)(?P<body>.*?)"
                      r"(<!-- END generated:(?P=name) -->)", re.S)
RST_BLOCK_RE = re.compile(r"(^\.\. BEGIN generated:(?P<name>[\w.-]+)\n\n)(?P<body>.*?)"
                          r"(^\.\. END generated:(?P=name)$)", re.S | re.M)


def _verdict(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "pass" if value else "FAIL"
    text = str(value).strip()
    return {"True": "pass", "False": "FAIL"}.get(text, text or "-")


def _window(low, high) -> str:
    if pd.isna(low) or pd.isna(high):
        return "-"
    return f"[{low:g}, {high:g}]"


def _title(md_path: Path) -> str:
    """The table's title: the first line ``# ...`` of its Markdown copy."""
    try:
        first = md_path.read_text().splitlines()[0]
    except (OSError, IndexError):
        return ""
    return first[1:].strip() if first.startswith("#") else ""


def _chapters(results: Path) -> dict[str, tuple[str, Path]]:
    """experiment -> (chapter, path of its netCDF result)."""
    from nlsph.pipeline.io import result_files

    return {p.stem: (p.parent.name, p) for p in result_files(results)}


def _wall_time(path: Path | None) -> float:
    """The result's wall time, from results/benchmarks/ (nlsph.pipeline.io.wall_time)."""
    from nlsph.pipeline.io import wall_time

    return float("nan") if path is None else wall_time(path)


def fitted_series(table: pd.DataFrame) -> list[dict]:
    """The fitted series of one rate table (rows with an ``lsq_order``).

    Parameters
    ----------
    table : pandas.DataFrame
        A rate table (:func:`nlsph.analysis.rates.series_rows` rows).

    Returns
    -------
    list of dict
        Per series, in table order: ``series`` (``key=value, ...``),
        ``expected_order``, ``order_all`` (the table's least-squares order over the
        series' levels), ``order_finest3`` (least squares over the three finest
        levels, from the table's ``x`` and ``error``; NaN with fewer than three),
        ``n_levels``, ``window`` and ``verdict`` (``pass``/``FAIL``, or the table's
        own word, e.g. ``as measured``).
    """
    if "lsq_order" not in table.columns:
        return []
    df = table[table["lsq_order"].notna()]
    keys = series_columns(df)
    groups = df.groupby(keys, sort=False, dropna=False) if keys else [((), df)]
    out = []
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        g = g.sort_values("level") if "level" in g.columns else g
        x, err = g["x"].to_numpy(float), g["error"].to_numpy(float)
        fine = float(lsq_order(x[-3:], err[-3:])) if len(x) >= 3 else float("nan")
        first = g.iloc[0]
        out.append({
            "series": series_label(dict(zip(keys, key, strict=True))),
            "expected_order": float(first.get("expected_order", np.nan)),
            "order_all": float(first["lsq_order"]),
            "order_finest3": fine,
            "n_levels": len(g),
            "window": _window(first.get("window_low", np.nan), first.get("window_high", np.nan)),
            "verdict": _verdict(first.get("pass", "")),
        })
    return out


def build_summary(results) -> pd.DataFrame:
    """One row per fitted series of every rate table under ``results/tables``.

    Parameters
    ----------
    results : path
        A results directory with ``tables/<name>.csv`` (and ``.md``) and
        ``<chapter>/<name>.nc``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`. ``chapter`` and ``wall_time_s`` (the
        ``wall_time_s`` attribute) come from ``<chapter>/<experiment>.nc`` when it
        exists (empty and NaN otherwise); ``claim`` is the table's title.

    Examples
    --------
    >>> build_summary("results").query("verdict == 'FAIL'")  # doctest: +SKIP
    """
    results = Path(results)
    if not (results / "tables").is_dir():
        raise ValueError(f"{results}/tables does not exist")
    where = _chapters(results)
    rows = []
    for csv in sorted((results / "tables").glob("*.csv")):
        table = pd.read_csv(csv)
        series = fitted_series(table)
        if not series:
            continue
        chapter, nc = where.get(csv.stem, ("", None))
        claim, wall = _title(csv.with_suffix(".md")), _wall_time(nc)
        rows += [{"chapter": chapter, "experiment": csv.stem, "claim": claim,
                  "wall_time_s": wall, **s} for s in series]
    df = pd.DataFrame(rows, columns=list(COLUMNS))
    if len(df):
        df["_order"] = df["chapter"].map(lambda c: (c == "", c))
        df = df.sort_values(["_order", "experiment"], kind="stable").drop(columns="_order")
    return df.reset_index(drop=True)


def _f(v, spec: str) -> str:
    return "" if v is None or (isinstance(v, float) and np.isnan(v)) else format(v, spec)


def summary_markdown(df: pd.DataFrame) -> str:
    """summary.md: the title and one Markdown table row per fitted series."""
    head = ["chapter", "experiment", "series", "claim", "expected", "order (all)",
            "order (finest 3)", "window", "verdict", "wall time (s)"]
    lines = ["# Fitted convergence orders of every series (generated from results/tables)", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in df.itertuples(index=False):
        cells = [r.chapter, r.experiment, r.series, r.claim, _f(r.expected_order, "g"),
                 _f(r.order_all, ".3f"), _f(r.order_finest3, ".3f"), r.window, r.verdict,
                 _f(r.wall_time_s, ".3g")]
        lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n"


def write_summary(results, csv=None, md=None) -> tuple[Path, Path]:
    """Write ``summary.csv`` and ``summary.md`` (default: in ``results``); return both paths."""
    results = Path(results)
    df = build_summary(results)
    csv = Path(csv) if csv is not None else results / "summary.csv"
    md = Path(md) if md is not None else results / "summary.md"
    csv.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv, index=False, float_format="%.6g")
    md.write_text(summary_markdown(df))
    return csv, md


def job(inputs, output) -> None:
    """Pipeline entry (role ``summary``): ``summary.csv``/``.md``/``.html`` beside ``output``
    from the results directory that holds it; ``inputs`` are the tables it depends on."""
    from nlsph.publish.report import write_html

    csv = Path(output)
    write_summary(csv.parent, csv, csv.with_suffix(".md"))
    write_html(pd.read_csv(csv), csv.with_suffix(".html"),
               "Every fitted series of the pipeline: thesis claim, expected and observed order, verdict")


def _range(values, spec: str = ".2f") -> str:
    v = np.asarray([x for x in values if not pd.isna(x)], float)
    if v.size == 0:
        return "-"
    lo, hi = format(v.min(), spec), format(v.max(), spec)
    if lo == hi:
        return lo
    return f"{lo} to {hi}" if v.min() < 0 else f"{lo}–{hi}"


def at_a_glance(df: pd.DataFrame) -> str:
    """A compact Markdown table, one row per experiment: claim, expected and observed
    order ranges, verdicts and wall time."""
    head = ["chapter", "experiment", "thesis claim", "expected", "observed (all levels)",
            "observed (finest 3)", "verdict", "wall time"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (chapter, experiment), g in df.groupby(["chapter", "experiment"], sort=False):
        verdicts = g["verdict"].value_counts()
        n = len(g)
        if verdicts.get("pass", 0) == n:
            verdict = f"all {n} pass" if n > 1 else "pass"
        else:
            verdict = ", ".join(f"{c} {k}" for k, c in verdicts.items()) + f" (of {n})"
        wall = g["wall_time_s"].iloc[0]
        cells = [chapter, f"`{experiment}`", g["claim"].iloc[0],
                 _range(g["expected_order"], "g"), _range(g["order_all"]),
                 _range(g["order_finest3"]), verdict,
                 "" if pd.isna(wall) else f"{wall:.3g} s"]
        lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n"


def _load_summary(results: Path) -> pd.DataFrame:
    path = results / "summary.csv"
    if path.exists():
        df = pd.read_csv(path, keep_default_na=False, na_values=[""])
        for col in ("chapter", "series", "claim", "window", "verdict"):
            df[col] = df[col].fillna("").astype(str)
        return df
    return build_summary(results)


def render_block(name: str, results) -> str:
    """The text of the generated README block ``name``.

    Parameters
    ----------
    name : str
        ``claims`` (the claims ledger, one row per claim, outcome first:
        :func:`nlsph.publish.claims.readme_block`), ``claims-rst`` (the same table in
        reStructuredText for the report's first page), ``results-at-a-glance``
        (:func:`at_a_glance` of ``summary.csv``),
        ``series-<experiment>`` (that experiment's rows of the summary),
        ``wall-times`` (wall time of every experiment, from the result files),
        ``ch2-interactions`` (chapter 2's ns per interaction against the project's speed targets),
        or one of the other blocks that the error below lists.
    results : path
        The results directory (``summary.csv`` is built if absent).

    Returns
    -------
    str
        Markdown ending in a newline.

    Raises
    ------
    ValueError
        For an unknown block name or an experiment without fitted series.
    """
    results = Path(results)
    if name == "claims":
        from nlsph.publish.claims import readme_block

        return readme_block(results)
    if name == "claims-rst":
        from nlsph.publish.claims import rst_block

        return rst_block(results)
    if name == "results-at-a-glance":
        return at_a_glance(_load_summary(results))
    if name.startswith("series-"):
        experiment = name[len("series-"):]
        df = _load_summary(results)
        df = df[df["experiment"] == experiment]
        if df.empty:
            raise ValueError(f"README block {name}: no fitted series of {experiment!r}")
        return "\n".join(summary_markdown(df).splitlines()[2:]) + "\n"
    if name == "wall-times":
        lines = ["| chapter | experiment | wall time (s) |", "|---|---|---|"]
        for experiment, (chapter, nc) in sorted(_chapters(results).items(),
                                                key=lambda kv: (kv[1][0], kv[0])):
            lines.append(f"| {chapter} | `{experiment}` | {_f(_wall_time(nc), '.3g')} |")
        return "\n".join(lines) + "\n"
    if name == "time-to-error":
        return _time_to_error_block(results)
    if name == "stability":
        return _csv_block(results / "tables" / "stability.csv", ["experiment", "case", "verdict"])
    if name == "job-times":
        return _job_times_block(results)
    if name == "pipeline-wall-time":
        return _pipeline_wall_time_block(results)
    if name == "ch2-interactions":
        return _ch2_interactions_block(results)
    raise ValueError(f"unknown README block {name!r} (known: claims, claims-rst, results-at-a-glance, "
                     "series-<experiment>, wall-times, time-to-error, stability, job-times, "
                     "pipeline-wall-time, ch2-interactions)")


def _wall_time_table(results: Path) -> pd.DataFrame:
    """``benchmarks/wall_time.csv`` as written (empty cells stay "", the repeats' times a string)."""
    return pd.read_csv(results / "benchmarks" / "wall_time.csv", keep_default_na=False,
                       dtype={"wall_times_s": str})


def _pipeline_wall_time_block(results: Path) -> str:
    """Whole runs timed from the outside by ``make benchmark`` (benchmarks/wall_time.csv),
    each against the target it has, if any: the median of the repeats decides "met", and
    how many of the runs met it is said beside it."""
    if not (results / "benchmarks" / "wall_time.csv").exists():
        return "(not measured: run `make benchmark`)\n"
    df = _wall_time_table(results)
    lines = ["| run | config | numba cache | wall time (s), median | range (s) | job time (s) "
             "| of it JIT (s) | jobs | target | commit | CPU |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in df.itertuples(index=False):
        times = [float(t) for t in str(getattr(r, "wall_times_s", r.wall_time_s)).split()]
        span = f"{min(times):.1f}–{max(times):.1f} ({len(times)} runs)" if len(times) > 1 else "(1 run)"
        target = ""
        if r.target_s != "":
            t = float(r.target_s)
            met = sum(x <= t for x in times)
            target = f"≤ {t:g} s: {'met' if float(r.wall_time_s) <= t else 'not met'}"
            if len(times) > 1:
                target += f" ({met} of {len(times)} runs)"
        commit = f"{r.commit}{' (dirty)' if str(r.dirty) == 'True' else ''}"
        jit = getattr(r, "job_jit_s", "")         # rows written before the JIT phase existed: none
        jit = f"{float(jit):.1f}" if jit != "" else "-"
        cpu = getattr(r, "cpu", "") or "-"        # rows written before the CPU was recorded: none
        lines.append(f"| {r.run} | `{r.config}` {r.targets} | {r.numba_cache} | {float(r.wall_time_s):.1f} "
                     f"| {span} | {float(r.job_time_s):.1f} | {jit} | {r.jobs} | {target} | {commit} | {cpu} |")
    return "\n".join(lines) + "\n"


#: the project's chapter-2 speed targets per path (ns per particle-neighbour interaction per step):
#: <= 2 on the paths with many neighbours, <= 10 on delta = h^2; none on delta = 4h
CH2_TARGET_NS = {"fixed": 2.0, "sqrt_h": 2.0, "h2": 10.0}
_CH2_EXPERIMENTS = ("model1_fixed", "model1_ac", "model2_fixed", "model2_ac")
_CH2_PATHS = {"fixed": "fixed horizon", "4h": "δ = 4h", "sqrt_h": "δ = √h", "h2": "δ = h²"}


def _ch2_interactions_block(results: Path) -> str:
    """Cost per particle-neighbour interaction of the chapter-2 experiments at their finest
    N (benchmarks/ch2.csv, measured inside the archived jobs), against the project's speed targets."""
    path = results / "benchmarks" / "ch2.csv"
    if not path.exists():
        return "(ch2.csv not computed)\n"
    df = pd.read_csv(path)
    df = df[df["experiment"].isin(_CH2_EXPERIMENTS)].copy()
    df["path"] = df["path"].fillna("fixed") if "path" in df else "fixed"
    lines = ["| model | schemes | path | N | interactions per particle per step "
             "| ns per interaction | target |", "|---|---|---|---|---|---|---|"]
    for (exp, p), g in df.groupby(["experiment", "path"], sort=False):
        fine = g[g["N"] == g["N"].max()].sort_values("scheme")
        model = fine["model"].iloc[0]
        schemes = " / ".join(EQUATIONS[(model, int(k))] for k in fine["scheme"])
        N = int(fine["N"].iloc[0])
        per = float(fine["interactions"].iloc[0]) / (N * float(fine["n_steps"].iloc[0]))
        ns = " / ".join(f"{v:.2f}" for v in fine["ns_per_interaction"])
        t = CH2_TARGET_NS.get(p)
        target = "" if t is None else \
            f"≤ {t:g} ns: {'met' if fine['ns_per_interaction'].max() <= t else 'not met'}"
        lines.append(f"| Model {model} | {schemes} | {_CH2_PATHS.get(p, p)} | {N} | {per:.1f} | {ns} "
                     f"| {target} |")
    return "\n".join(lines) + "\n"



def _time_to_error_block(results: Path) -> str:
    """Per experiment and target error: the cheapest method and its time (time_to_error.csv)."""
    path = results / "tables" / "time_to_error.csv"
    if not path.exists():
        return "(no work-precision results)\n"
    df = pd.read_csv(path)
    lines = ["| experiment | target error | cheapest method | time (s) | methods reaching it |",
             "|---|---|---|---|---|"]
    for (exp, target), g in df.groupby(["experiment", "target_error"], sort=True):
        ok = g.dropna(subset=["time_s"]).sort_values("time_s")
        best = f"{ok.method.iloc[0]} | {ok.time_s.iloc[0]:.3g}" if len(ok) else "not reached | "
        lines.append(f"| `{exp}` | {target:g} | {best} | {len(ok)} of {len(g)} |")
    return "\n".join(lines) + "\n"


def _csv_block(path: Path, columns=None) -> str:
    if not path.exists():
        return f"({path.name} not computed)\n"
    df = pd.read_csv(path)
    cols = [c for c in (columns or df.columns) if c in df.columns]
    df = df[cols]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_f(v, ".3g") if isinstance(v, float) else str(v).replace("|", "\\|")
                                for v in row) + " |"
              for row in df.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def _kind(rule: str, level: bool) -> str:
    return ("figure" if rule.startswith(("fig", "figure_")) else
            "table" if rule.startswith("table_") else
            "summary" if rule in ("summary", "manifest") or rule.startswith("benchmark_") else
            "experiment level" if level else "experiment")


def _job_times_block(results: Path) -> str:
    """Per rule family: jobs, total and median job time (Snakemake ``benchmark:`` files),
    and the median phases each job recorded in its timing file (start-up = interpreter,
    imports and the job's module; JIT = loading or compiling the compiled kernels, for the
    experiments that have them, and their total; compute = the job's own work)."""
    rows = []
    for tsv in sorted((results / "benchmarks").rglob("*.tsv")):
        try:
            t = float(pd.read_csv(tsv, sep="\t")["s"].iloc[-1])
        except (OSError, ValueError, KeyError, IndexError):
            continue
        rel = tsv.relative_to(results / "benchmarks")
        rule = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        rows.append((_kind(rule, len(rel.parts) > 1), rule, t))
    if not rows:
        return "(no benchmark files)\n"
    phases = []
    # the jobs' timing files; an archive of result format 1 kept the phases in the stamps
    for where in ("benchmarks", "stamps"):
        for js in sorted((results / where).rglob("*.json")):
            try:
                timing = json.loads(js.read_text()).get("timing")
            except (OSError, ValueError, AttributeError):
                continue
            if timing:
                rel = js.relative_to(results / where)
                phases.append({"kind": _kind(rel.parts[0], len(rel.parts) > 1), **timing})
        if phases:
            break
    ph = pd.DataFrame(phases)
    df = pd.DataFrame(rows, columns=["kind", "rule", "s"])
    lines = ["| kind | jobs | total job time (s) | median (s) | max (s) | median start-up (s) "
             "| median JIT (s) | total JIT (s) | median compute (s) |", "|---|---|---|---|---|---|---|---|---|"]
    for kind, g in df.groupby("kind"):
        p = ph[ph["kind"] == kind] if len(ph) else ph
        has = (lambda c: len(p) and c in p and p[c].notna().any())
        med = (lambda c: _f(p[c].median(), ".2f") if has(c) else "-")
        jit_total = f"{p['jit_s'].sum():.1f}" if has("jit_s") else "-"
        lines.append(f"| {kind} | {len(g)} | {g.s.sum():.1f} | {g.s.median():.2f} | {g.s.max():.1f} "
                     f"| {med('startup_s')} | {med('jit_s')} | {jit_total} | {med('compute_s')} |")
    return "\n".join(lines) + "\n"


INLINE_RE = re.compile(r"(<!--v (?P<expr>.+?) -->)(?P<body>[^<]*?)(<!--/v-->)")


class InlineValues(dict):
    """The names an inline ``<!--v EXPR -->`` expression may use (all read ``results``).

    ``order(experiment, series, fit="all")``
        the fitted order of the one summary row of ``experiment`` whose series label
        contains every comma-separated ``key=value`` of ``series`` and none of its
        ``key!=value`` (``fit`` is "all" or "finest3");
    ``rows(experiments, series="")``
        the matching rows of the summary (a DataFrame);
    ``orders(experiments, series="", fit="all", spec=".2f")``
        ``"lo–hi"`` over every matching row of the (space-separated) experiments (one
        value if they agree to ``spec``);
    ``seq(values, spec=".2f", sep=" → ")``
        the finite values formatted and joined (successive observed orders, say);
    ``nc(name)``
        the result ``results/<chapter>/<name>.nc`` (or ``.../levels/...``), loaded;
    ``csv(name)``
        ``results/tables/<name>.csv`` as a DataFrame;
    ``at(name, query, column="error", row=-1)``
        one cell of that table: ``column`` of the ``row``-th row matching the pandas
        ``query`` (the last level by default);
    ``bench(run)``
        the row of ``results/benchmarks/wall_time.csv`` (``make benchmark``) for the
        run named ``run`` ("all-warm", "quick-cold", ...), as a pandas Series;
    ``record(path)``
        a JSON record kept in the repository (path relative to the directory holding
        ``results``), e.g. ``docs/notes/slurm-last-run.json``, which ``make
        test-slurm`` writes: runs outside the archive are quoted from their record;
    ``f(x, spec=".3g")``, ``rng(values, spec=".2f")``, ``np``
        formatting helpers and NumPy.
    """

    def __init__(self, results):
        super().__init__()
        self.results = Path(results)
        self._summary = None
        self._nc = {}
        self.update(order=self.order, orders=self.orders, rows=self.rows, nc=self.nc, csv=self.csv, at=self.at,
                    bench=self.bench,
                    record=self.record, f=_f_inline, seq=_seq,
                    rng=_range, np=np, float=float, int=int, len=len, min=min, max=max, abs=abs,
                    getattr=getattr, sum=sum, sorted=sorted)

    @property
    def summary(self) -> pd.DataFrame:
        if self._summary is None:
            self._summary = _load_summary(self.results)
        return self._summary

    def rows(self, experiment: str, series: str = "") -> pd.DataFrame:
        df = self.summary[self.summary["experiment"].isin(experiment.split())]
        for part in filter(None, (p.strip() for p in series.split(","))):
            negate = "!=" in part
            want = part.replace("!=", "=")
            df = df[df["series"].map(lambda s, w=want: w in [q.strip() for q in str(s).split(",")]) != negate]
        if df.empty:
            raise ValueError(f"no summary row of {experiment!r} matches {series!r}")
        return df

    def order(self, experiment: str, series: str = "", fit: str = "all") -> float:
        df = self.rows(experiment, series)
        if len(df) != 1:
            raise ValueError(f"{len(df)} summary rows of {experiment!r} match {series!r} "
                             f"({list(df['series'])}); name one")
        return float(df[f"order_{fit}"].iloc[0])

    def orders(self, experiment: str, series: str = "", fit: str = "all", spec: str = ".2f") -> str:
        return _range(self.rows(experiment, series)[f"order_{fit}"], spec)

    def nc(self, name: str):
        if name not in self._nc:
            from nlsph.pipeline.io import NON_RESULT_DIRS, open_result

            hits = [p for p in self.results.glob(f"*/**/{name}.nc")
                    if p.parts[len(self.results.parts)] not in NON_RESULT_DIRS]
            if len(hits) != 1:
                raise ValueError(f"result {name!r}: {len(hits)} files match under {self.results}")
            self._nc[name] = open_result(hits[0])
        return self._nc[name]

    def csv(self, name: str) -> pd.DataFrame:
        return pd.read_csv(self.results / "tables" / f"{name}.csv")

    def bench(self, run: str) -> pd.Series:
        df = _wall_time_table(self.results)
        df = df[df["run"] == run]
        if len(df) != 1:
            raise ValueError(f"benchmarks/wall_time.csv has {len(df)} rows of run {run!r}")
        return df.iloc[0]

    def record(self, path: str) -> dict:
        import json

        return json.loads((self.results.resolve().parent / path).read_text())

    def at(self, name: str, query: str, column: str = "error", row: int = -1) -> float:
        df = self.csv(name).query(query)
        if df.empty:
            raise ValueError(f"no row of tables/{name}.csv matches {query!r}")
        return float(df[column].iloc[row])


def _f_inline(x, spec: str = ".3g") -> str:
    return format(float(x), spec)


def _seq(values, spec: str = ".2f", sep: str = " → ") -> str:
    return sep.join(format(float(v), spec) for v in np.asarray(values, float).ravel() if np.isfinite(v))


def render_inline(expr: str, values: InlineValues) -> str:
    """``str(eval(expr))`` in ``values``; any failure is a ValueError naming ``expr``."""
    try:
        # the names as globals, so that comprehensions inside an expression see them too
        out = eval(expr, {"__builtins__": {}, **values})  # noqa: S307 (the README's own expressions)
    except Exception as exc:  # noqa: BLE001 -- reported with the expression
        raise ValueError(f"inline value <!--v {expr} -->: {type(exc).__name__}: {exc}") from exc
    return str(out)


def update_blocks(text: str, results) -> str:
    """Return ``text`` with every generated block and inline value rewritten from ``results``.

    Unmatched ``BEGIN``/``END`` (or ``<!--v``/``<!--/v-->``) markers are an error
    (``ValueError``), so a typo in a marker cannot silently freeze a number.
    """
    begins = re.findall(r"<!-- BEGIN generated:([\w.-]+) -->", text)
    ends = re.findall(r"<!-- END generated:([\w.-]+) -->", text)
    found = [m["name"] for m in BLOCK_RE.finditer(text)]
    if sorted(begins) != sorted(found) or sorted(ends) != sorted(found):
        raise ValueError(f"unmatched generated-block markers: BEGIN {begins}, END {ends}")
    n_open, n_close = text.count("<!--v "), text.count("<!--/v-->")
    n_inline = len(INLINE_RE.findall(text))
    if not n_open == n_close == n_inline:
        raise ValueError(f"unmatched inline-value markers: {n_open} '<!--v ', {n_close} '<!--/v-->', "
                         f"{n_inline} well-formed pairs")
    rst_begins = re.findall(r"^\.\. BEGIN generated:([\w.-]+)$", text, re.M)
    rst_ends = re.findall(r"^\.\. END generated:([\w.-]+)$", text, re.M)
    rst_found = [m["name"] for m in RST_BLOCK_RE.finditer(text)]
    if sorted(rst_begins) != sorted(rst_found) or sorted(rst_ends) != sorted(rst_found):
        raise ValueError(f"unmatched generated-block markers: .. BEGIN {rst_begins}, .. END {rst_ends}")
    text = BLOCK_RE.sub(lambda m: m.group(1) + render_block(m["name"], results) + m.group(4), text)
    text = RST_BLOCK_RE.sub(lambda m: m.group(1) + render_block(m["name"], results) + "\n" + m.group(4), text)
    values = InlineValues(results)
    return INLINE_RE.sub(lambda m: m.group(1) + render_inline(m["expr"], values) + m.group(4), text)


def main(argv=None) -> int:
    """Command line: write RESULTS/summary.csv and RESULTS/summary.md."""
    parser = argparse.ArgumentParser(prog="python -m nlsph.publish.summary",
                                     description="Summary of every fitted series.")
    parser.add_argument("results", nargs="?", default="results", type=Path)
    args = parser.parse_args(argv)
    for path in write_summary(args.results):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
