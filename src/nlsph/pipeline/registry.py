"""The pipeline's registry: experiments, tables and figures of every chapter, and the jobs.

Each chapter lists what it has in ``nlsph.<chapter>.registry`` (``CHAPTERS``: one
:class:`Chapter` per config block).  An experiment ``name`` is the module
``<package>.<name>`` exposing ``run(cfg) -> xarray.Dataset`` and ``check(name, cfg)``;
optionally ``levels(cfg) -> {level: level_cfg}``, ``run_level(level_cfg)`` and
``merge(cfg, datasets)`` for one job per level, and ``estimate(cfg) -> {"mem_mb",
"runtime"}`` for the resource guard.  :func:`plan` turns the registry and a config
into concrete :class:`Job` objects; ``workflow/rules/common.smk`` turns those into
rules.  Names are stable: config key = module = rule = ``results/<dir>/<name>.nc``.

Every Snakemake invocation (and every cluster job step) parses the workflow, which
imports the registries and each configured experiment's module for ``check``,
``estimate`` and ``levels``.  Those modules, and what they import at module level, use
only the standard library and NumPy: numba-compiled code, scipy, xarray and pandas are
imported inside the functions that run in the job (``tests/test_parse_imports.py``).
"""

from __future__ import annotations

import hashlib
import importlib
import json
from dataclasses import dataclass, field

from nlsph.pipeline.codehash import RESULT_FORMAT, SRC, closure, code_hash

CHAPTER_REGISTRIES = ("nlsph.ch2.registry", "nlsph.ch3.registry", "nlsph.ch4.registry")
STYLE = SRC / "analysis" / "nlsph.mplstyle"
# What each role's outputs are made with besides the job's own module: the code hash of
# a job covers these and their imports.  The job runner (nlsph.pipeline.jobs, the job
# server, freshness) and the netCDF writer are not science: codehash.EXCLUDED keeps them
# out, and the writer's format enters every hash as io.RESULT_FORMAT instead.
WRITERS = {"run": ["nlsph.pipeline.health", "nlsph.pipeline.metadata"],
           "level": ["nlsph.pipeline.health", "nlsph.pipeline.metadata"],
           "merge": ["nlsph.pipeline.health", "nlsph.pipeline.metadata"],
           "table": ["nlsph.analysis.rates", "nlsph.publish.report"],
           "figure": ["nlsph.analysis.plotting"],
           "summary": []}


@dataclass(frozen=True)
class Table:
    """A table ``results/tables/<name>.{csv,md}`` = ``function(*datasets)`` (a DataFrame)."""

    name: str
    function: str                  # "module:function"
    title: str
    inputs: tuple = ()             # experiments read; () = the owning experiment
    partial: bool = False          # built from those inputs the config has (cross-chapter tables)


@dataclass(frozen=True)
class Figure:
    """A figure ``figures/<name>.{pdf,png}`` = ``function(*datasets)`` (a matplotlib Figure)."""

    name: str
    function: str
    caption: str
    inputs: tuple = ()


@dataclass(frozen=True)
class Summary:
    """A file written by ``function(input_paths, output_path, **cfg)`` from several results;
    ``cfg`` is the chapter block's entry of the summary's name, if it has one (sizes of
    a benchmark of its own: ``ch3.benchmark_ch3``)."""

    name: str
    function: str
    output: str
    inputs: tuple = ()             # () = every experiment of the block


@dataclass(frozen=True)
class Experiment:
    name: str
    tables: tuple = ()
    figures: tuple = ()
    inputs: tuple = ()             # experiments whose results run() reads
    threads: int = 1


@dataclass(frozen=True)
class Chapter:
    """One config block: its experiments package, results folder and schema."""

    block: str
    package: str
    results: str
    schema: str
    title: str
    experiments: tuple
    summaries: tuple = ()


@dataclass
class Job:
    rule: str
    role: str
    block: str
    outputs: dict
    inputs: list
    log: str
    benchmark: str
    spec: dict
    sources: list = field(default_factory=list)
    level: str | None = None
    threads: int = 1
    resources: dict = field(default_factory=dict)
    stamp: str = ""
    # for the HTML report (not part of the stamp: a caption never reruns a job)
    category: str = ""
    subcategory: str = ""
    caption: str = ""
    caption_tables: list = field(default_factory=list)

    @property
    def stamp_file(self) -> str:
        tail = f"{self.rule}/{self.level}" if self.level else self.rule
        return f"results/stamps/{tail}.json"

    @property
    def timing_file(self) -> str:
        """What differs between runs of the job (date, wall times; nlsph.pipeline.jobs),
        beside its Snakemake benchmark file: for a result, ``nlsph.pipeline.io.timing_path``."""
        return self.benchmark.removesuffix(".tsv") + ".json"


#: job logs: with the benchmarks, as their lines carry times (results/ holds nothing
#: else that differs between two runs of the same code)
LOGS = "results/benchmarks/logs"

WORK_PRECISION = ("work_precision_ch2", "work_precision_ch3", "work_precision_ch4_1d", "work_precision_ch4_2d")
# tables across chapters, built from whichever of their inputs the configuration has
GLOBAL_TABLES = (
    Table("work_precision", "nlsph.analysis.workprecision:work_precision_table",
          "Work-precision: error, median time and baseline time per method and level", WORK_PRECISION, True),
    Table("time_to_error", "nlsph.analysis.workprecision:time_to_error_table",
          "Time to reach a target error per method (log-log interpolation), and the cheapest method",
          WORK_PRECISION, True),
)


def global_tables():
    """Tables across chapters (see GLOBAL_TABLES)."""
    return GLOBAL_TABLES


def chapters() -> dict[str, Chapter]:
    """Config block -> Chapter, in pipeline order."""
    out = {}
    for name in CHAPTER_REGISTRIES:
        for ch in importlib.import_module(name).CHAPTERS:
            out[ch.block] = ch
    return out


def experiment_module(chapter: Chapter, name: str):
    return importlib.import_module(f"{chapter.package}.{name}")


def _split(function: str):
    mod, _, fn = function.partition(":")
    return mod, fn


def _hash_for(role: str, modules) -> tuple[str, list[str]]:
    mods = [*WRITERS[role], *modules]
    extra = [STYLE] if role == "figure" else []
    files = [str(p) for p in closure(mods)] + [str(e) for e in extra]
    return code_hash(mods, extra, salt=f"result-format {RESULT_FORMAT}"), files


def plan(config: dict) -> list[Job]:
    """Every job of ``config`` (validated beforehand), in dependency order."""
    chs = chapters()
    located = {}                   # experiment -> (chapter, result path)
    for block, ch in chs.items():
        for e in ch.experiments:
            if e.name in config.get(block, {}):
                located[e.name] = (ch, f"results/{ch.results}/{e.name}.nc")
    jobs: list[Job] = []
    for block, ch in chs.items():
        cfg_block = config.get(block, {})
        for e in ch.experiments:
            if e.name not in cfg_block:
                continue
            cfg = cfg_block[e.name]
            mod = experiment_module(ch, e.name)
            modname = mod.__name__
            result = located[e.name][1]
            inputs = [located[i][1] for i in e.inputs if i in located]
            if hasattr(mod, "levels"):
                code, src = _hash_for("level", [modname])
                parts = []
                for lid, lcfg in mod.levels(cfg).items():
                    out = f"results/{ch.results}/levels/{e.name}/{lid}.nc"
                    parts.append(out)
                    jobs.append(Job(
                        rule=f"{e.name}_level", role="level", block=block, level=lid,
                        outputs={"nc": out}, inputs=[], sources=src, threads=e.threads,
                        log=f"{LOGS}/{e.name}/{lid}.log",
                        benchmark=f"results/benchmarks/{e.name}/{lid}.tsv",
                        resources=estimate(mod, lcfg),
                        spec={"role": "level", "module": modname, "experiment": e.name,
                              "level": lid, "cfg": lcfg, "code": code}))
                code, src = _hash_for("merge", [modname])
                jobs.append(Job(
                    rule=e.name, role="merge", block=block, outputs={"nc": result},
                    inputs=parts, sources=src, log=f"{LOGS}/{e.name}.log",
                    benchmark=f"results/benchmarks/{e.name}.tsv", resources={},
                    spec={"role": "merge", "module": modname, "experiment": e.name,
                          "cfg": cfg, "code": code}))
            else:
                code, src = _hash_for("run", [modname])
                jobs.append(Job(
                    rule=e.name, role="run", block=block, outputs={"nc": result},
                    inputs=inputs, sources=src, threads=e.threads,
                    log=f"{LOGS}/{e.name}.log",
                    benchmark=f"results/benchmarks/{e.name}.tsv",
                    resources=estimate(mod, cfg),
                    spec={"role": "run", "module": modname, "experiment": e.name,
                          "cfg": cfg, "code": code}))
        for e in ch.experiments:
            if e.name not in cfg_block:
                continue
            jobs += _table_jobs(e.tables, located, block, ch.title, e.name, default_input=e.name)
            for f in e.figures:
                ins = f.inputs or (e.name,)
                if all(i in located for i in ins):
                    code, src = _hash_for("figure", [_split(f.function)[0]])
                    outs = {"pdf": f"figures/{f.name}.pdf", "png": f"figures/{f.name}.png"}
                    rule = f"figure_{f.name}" if f.name in located else f.name   # not the experiment's rule
                    owners = [x for x in ch.experiments if x.name in ins]
                    jobs.append(Job(category=ch.title, subcategory=e.name, caption=f.caption,
                                    caption_tables=[f"results/tables/{t.name}.csv" for x in owners
                                                    for t in x.tables],
                        rule=rule, role="figure", block=block, outputs=outs,
                        inputs=[located[i][1] for i in ins], sources=src,
                        log=f"{LOGS}/{rule}.log",
                        benchmark=f"results/benchmarks/{rule}.tsv",
                        spec={"role": "figure", "function": f.function, "caption": f.caption,
                              "code": code}))
        for s in ch.summaries:
            ins = [located[i][1] for i in (s.inputs or [e.name for e in ch.experiments])
                   if i in located]
            if ins:
                code, src = _hash_for("summary", [_split(s.function)[0]])
                jobs.append(Job(
                    rule=s.name, role="summary", block=block, outputs={"out": s.output},
                    inputs=ins, sources=src, log=f"{LOGS}/{s.name}.log",
                    benchmark=f"results/benchmarks/{s.name}.tsv",
                    spec={"role": "summary", "function": s.function, "code": code}
                    | ({"cfg": cfg_block[s.name]} if s.name in cfg_block else {})))
    jobs += _table_jobs(global_tables(), located, "global", "Summaries across chapters", "")
    seen, files = {}, {}
    for j in jobs:
        if j.level is None and seen.setdefault(j.rule, j) is not j:
            raise ValueError(f"registry: two jobs named {j.rule!r} ({seen[j.rule].role} and {j.role})")
        for f in (*j.outputs.values(), j.log, j.benchmark, j.stamp_file, j.timing_file):
            if files.setdefault(f, j) is not j:
                raise ValueError(f"registry: {f} is written by both {files[f].rule} and {j.rule}")
    tables = [j.outputs["csv"] for j in jobs if j.role == "table"]
    results = [o for j in jobs if j.role in ("run", "level", "merge") for o in j.outputs.values()]
    for name, function, outs, ins, caption in (
            ("summary", "nlsph.publish.summary:job",
             {"out": "results/summary.csv", "md": "results/summary.md", "html": "results/summary.html"},
             tables + [p for _, p in located.values()],
             "Every fitted series of the pipeline: chapter, experiment, thesis claim, expected and "
             "observed order (all levels and finest three), window, verdict, wall time."),
            ("claims", "nlsph.publish.claims:job",
             {"out": "results/claims.csv", "md": "results/claims.md", "html": "results/claims.html",
              "series": "results/claims_series.csv"},
             tables,
             "Every numbered result of thesis chapters 2-4 and every question beyond the thesis: what it "
             "states, what tests it and its outcome (holds, holds sharper than stated, refuted, not "
             "measurable, not yet measured; findings for the questions)."),
            ("manifest", "nlsph.pipeline.manifest:job", {"out": "results/MANIFEST.tsv"}, results, "")):
        code, src = _hash_for("summary", [_split(function)[0]])
        jobs.append(Job(rule=name, role="summary", block="global", outputs=outs, inputs=ins, sources=src,
                        log=f"{LOGS}/{name}.log", benchmark=f"results/benchmarks/{name}.tsv",
                        category="Summaries across chapters", subcategory=name, caption=caption,
                        spec={"role": "summary", "function": function, "code": code}))
    return jobs


def _table_jobs(tables, located, block, category, owner, default_input=None):
    """Jobs of ``tables``: each built when its inputs (all, or for a partial table, any) are configured."""
    out = []
    for t in tables:
        ins = t.inputs or (default_input,)
        if t.partial:
            ins = tuple(i for i in ins if i in located)
        if not ins or not all(i in located for i in ins):
            continue
        code, src = _hash_for("table", [_split(t.function)[0]])
        outs = {"csv": f"results/tables/{t.name}.csv", "md": f"results/tables/{t.name}.md",
                "html": f"results/tables/{t.name}.html"}
        out.append(Job(category=category, subcategory=owner or t.name, caption=t.title,
                       caption_tables=[outs["csv"]],
                       rule=f"table_{t.name}", role="table", block=block, outputs=outs,
                       inputs=[located[i][1] for i in ins], sources=src,
                       log=f"{LOGS}/table_{t.name}.log",
                       benchmark=f"results/benchmarks/table_{t.name}.tsv",
                       spec={"role": "table", "function": t.function, "title": t.title, "code": code}))
    return out


def estimate(mod, cfg: dict) -> dict:
    """``mod.estimate(cfg)`` (memory in MB, run time in minutes) or small defaults."""
    est = {"mem_mb": 1000, "runtime": 10}
    if hasattr(mod, "estimate"):
        est.update(mod.estimate(cfg))
    return {k: int(max(1, round(v))) for k, v in est.items()}


def assign_stamps(jobs: list[Job]) -> None:
    """Job stamp = hash of its spec (config, code hash, paths) and of its producers' stamps."""
    producer = {}
    for job in jobs:
        for out in job.outputs.values():
            producer[out] = job
    for job in jobs:                                     # plan() yields producers first
        upstream = [producer[p].stamp for p in job.inputs if p in producer]
        body = {"rule": job.rule, "level": job.level, "spec": job.spec, "outputs": job.outputs,
                "inputs": job.inputs, "upstream": upstream}
        job.stamp = hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()[:20]
        job.spec = {**job.spec, "inputs": job.inputs, "outputs": job.outputs,
                    "stamp": job.stamp, "stamp_file": job.stamp_file, "timing_file": job.timing_file,
                    "rule": job.rule}
