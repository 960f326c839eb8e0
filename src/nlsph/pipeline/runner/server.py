"""A local job server: a warm process that forks one child per pipeline job.

Every pipeline job is ``python -m nlsph.pipeline.jobs '<spec>'``.  Started fresh, each pays
about 0.6–1.0 s of CPU before its first line of work: the interpreter, NumPy, SciPy,
pandas, xarray, netCDF4, numba, matplotlib.  With ~140 jobs that is most of the quick
configuration's time.  In a local run (``snakemake -j2``) the Snakefile starts this
server once: it begins importing those *third-party* libraries while Snakemake parses
the workflow (:func:`spawn`), and once ``onstart`` knows the run is local it waits on a
Unix socket (:func:`start`).  ``python -m nlsph.pipeline.jobs`` then only connects, hands over its command
line, environment, working directory and its stdout/stderr file descriptors, and
waits; the server forks a child that runs the job exactly as the fresh process would
(same ``nlsph.pipeline.jobs.execute``, output written through the same stderr, exit status
passed back).  A fork costs milliseconds.

What keeps this equivalent to a fresh process:

* No ``nlsph`` module (other than this one and the package's empty ``__init__``) is
  imported by the server, so every job imports the project's code from disk when it
  runs: an edit during a run is seen by the next job, as before.
* Only jobs whose thread variables are all 1 are served (the server runs with one
  BLAS/OpenMP/numba thread); a job that declares more threads runs in its own process.
* The child gets the client's environment (numba's configuration is re-read from it:
  ``NUMBA_CACHE_DIR``), working directory, ``sys.argv`` (so the files' ``history``
  names the real command) and default signal handlers; the job itself seeds the global
  random generators (``nlsph.pipeline.jobs``), so a served job draws what a fresh one draws.  If the client dies (Snakemake cancels a job), the child is killed.
* The socket is specific to the interpreter, ``PYTHONPATH``, working directory and
  Snakemake run (:func:`socket_path`), so another checkout, environment or run (two
  runs in one directory) never reaches it, and the end of one run never stops another
  run's server.  A forked job dies with its server, even one killed by SIGKILL
  (``PR_SET_PDEATHSIG``), and the next :func:`start` removes a killed server's socket
  and pid file (:func:`remove_stale_sockets`).
* What the server sets up before forking is third-party state only: its imports,
  frozen (``gc.freeze``: a job's garbage collector never walks them, so their pages
  stay shared), numba's typing and target contexts (:func:`_warm_up`) and, once it
  serves, matplotlib and its caches (:data:`DEFERRED`: when none of its jobs runs, and
  at the latest before the first figure job).  A test checks that a served figure and
  a served numba result equal a fresh process'.
* Any failure to reach the server makes the client run the job itself.

Measured by the job's timing file (``timing``, results/benchmarks/): ``startup_s`` then covers the client's
start-up plus the fork; ``cpu_s`` and ``max_rss_mb`` are the child's.  Snakemake's
``benchmark:`` files keep the job's wall time (``s``), but their CPU and memory
columns see only the thin client: read the stamps for those.

Disable with ``NLSPH_JOBSERVER=0`` (environment) for a run.
"""

from __future__ import annotations

import gc
import hashlib
import os
import select
import signal
import socket
import struct
import sys
import time
import traceback

# the client half (the job's process: delegate, servable, the request format) is nlsph.pipeline.runner.client
from nlsph.pipeline.runner.client import ENV, HUGEPAGE_DEFAULT, HUGEPAGE_VAR, THREAD_VARS, decode_request

#: third-party modules the server imports before it serves (never nlsph's own): what
#: the experiments use, which are the first jobs of a run
PRELOAD = ("numpy", "scipy.sparse", "scipy.sparse.linalg", "scipy.linalg", "scipy.special",
           "scipy.fft", "scipy.spatial", "scipy.integrate", "scipy.interpolate", "pandas",
           "xarray", "netCDF4", "yaml", "numba", "pyamg")
#: the project's matplotlib style: a data file (no nlsph code), read by _warm_figure
STYLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis", "nlsph.mplstyle")
_MAX_MSG = 1 << 22


def runtime_dir(warn=True) -> str:
    """Where sockets go: ``$XDG_RUNTIME_DIR`` if it is a writable directory, else
    ``/tmp`` (with a warning when ``XDG_RUNTIME_DIR`` is set but unusable)."""
    base = os.environ.get("XDG_RUNTIME_DIR")
    if base and os.path.isdir(base) and os.access(base, os.W_OK | os.X_OK):
        return base
    if base and warn:
        print(f"nlsph: warning: XDG_RUNTIME_DIR={base} is not a writable directory; "
              "the job server's socket goes to /tmp instead", file=sys.stderr, flush=True)
    return "/tmp"


def socket_path(cwd: str | None = None, pythonpath: str | None = None, run: int | None = None) -> str:
    """The socket of the server for this interpreter, ``PYTHONPATH``, directory and run.

    Under ``$XDG_RUNTIME_DIR`` or ``/tmp`` (:func:`runtime_dir`; a Unix socket path must
    be short), named by a hash of what a job's imports depend on and of the Snakemake
    run (``run``: its pid, default this process'), so that two runs in one directory
    (Snakemake's lock allows disjoint targets) never share, or stop, each other's server.
    """
    cwd = os.path.realpath(cwd or os.getcwd())
    pythonpath = os.environ.get("PYTHONPATH", "") if pythonpath is None else pythonpath
    run = os.getpid() if run is None else run
    key = hashlib.sha256("\0".join((sys.executable, pythonpath, cwd)).encode()).hexdigest()[:16]
    return os.path.join(runtime_dir(), f"nlsph-jobs-{os.getuid()}-{key}-{run}.sock")


def remove_stale_sockets(base: str | None = None) -> list[str]:
    """Delete this user's server sockets and pid files whose server is gone (one that
    was killed cannot remove its own); the paths deleted."""
    import glob

    base = base or runtime_dir(warn=False)
    removed = []
    for pidfile in glob.glob(os.path.join(base, f"nlsph-jobs-{os.getuid()}-*.sock.pid")):
        try:
            with open(pidfile) as fh:
                pid = int(fh.read().strip() or 0)
        except (OSError, ValueError):
            pid = 0
        if pid and _alive(pid) and not _zombie(pid):
            continue
        for f in (pidfile[: -len(".pid")], pidfile):
            try:
                os.unlink(f)
                removed.append(f)
            except OSError:
                pass
    return removed


# ----------------------------------------------------------------------------- server
def _recv(conn) -> tuple[dict, list[int]]:
    head, fds, _flags, _addr = socket.recv_fds(conn, 4 + _MAX_MSG, 2)
    if len(head) < 4:
        raise OSError("short request")
    n = struct.unpack("!I", head[:4])[0]
    body = head[4:]
    while len(body) < n:
        chunk = conn.recv(n - len(body))
        if not chunk:
            raise OSError("short request")
        body += chunk
    return decode_request(body), list(fds)


def _die_with_parent(parent: int | None) -> None:
    """Ask the kernel to SIGKILL this process when its parent (the server) dies, even by
    SIGKILL (Linux ``prctl(PR_SET_PDEATHSIG)``); exit now if it already has."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)       # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        pass
    if parent is not None and os.getppid() != parent:
        os._exit(1)


def _child(req: dict, fds: list[int], closing, closing_fds=(), server_pid: int | None = None) -> None:
    """In the forked child: become the job's process and run it (never returns)."""
    code = 1
    try:
        _die_with_parent(server_pid)
        for s in closing:
            s.close()
        for fd in closing_fds:
            os.close(fd)
        for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGCHLD, signal.SIGHUP):
            signal.signal(sig, signal.SIG_DFL)
        os.dup2(fds[0], 1)
        os.dup2(fds[1], 2)
        for fd in fds:
            os.close(fd)
        os.chdir(req["cwd"])
        os.environ.clear()
        os.environ.update(req["env"])
        os.environ.pop(ENV, None)        # a job never delegates further
        sys.argv = list(req["argv"])
        if "numba" in sys.modules:       # its config (NUMBA_CACHE_DIR, ...) is read at import
            sys.modules["numba"].core.config.reload_config()
        from nlsph.pipeline import jobs

        jobs.main(sys.argv[1:], startup_offset=float(req.get("client_age_s", 0.0)))
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    except BaseException:  # noqa: BLE001 -- reported like an uncaught exception
        traceback.print_exc()
        code = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def _preload() -> None:
    import importlib

    for name in PRELOAD:
        try:
            importlib.import_module(name)
        except ImportError:
            pass
    try:
        import xarray

        xarray.backends.list_engines()
    except ImportError:
        pass
    _warm_up()


def _use_agg() -> None:
    import matplotlib

    matplotlib.use("Agg")


def _warm_figure() -> None:
    """Draw, to memory and under the project's style, what a figure job first draws.

    A process's first figure looks up its fonts (``findfont`` scores every installed
    font once per font size), builds the mathtext grammar and compiles matplotlib's
    regular expressions: about 0.05 s a figure job paid for being a fresh fork.
    Measured over the quick configuration's 31 figures, each drawn in a fork of a
    preloaded process: 22.0 s without this, 20.5-20.6 s with it (the same figures
    drawn a second time in the same fork: 19.4 s).  Only caches are filled: rcParams
    are restored (``rc_context``), the figure is closed, and served figures equal a
    fresh process' byte for byte (tests/test_jobserver.py).
    """
    import io

    import matplotlib
    import matplotlib.pyplot as plt

    if not os.path.exists(STYLE):
        return
    with matplotlib.rc_context(fname=STYLE):
        fig, ax = plt.subplots(figsize=(2.0, 1.5))
        ax.plot([1.0, 2.0], [1.0, 3.0], "o-", label=r"$\|u_\delta - u\|_{\ell^2}$")
        ax.set_xlabel(r"$h$")
        ax.set_title("Model I")
        ax.legend()
        fig.text(0.5, 0.0, "caption", ha="center", va="top", fontsize=7, wrap=True)
        fig.savefig(io.BytesIO(), format="png", dpi=150)
        fig.savefig(io.BytesIO(), format="pdf")
        plt.close(fig)


#: set-up the server does after it starts serving, in steps of at most 0.25 s: only
#: figure jobs use matplotlib, and the first of them comes seconds after the first
#: experiment.  A step runs only when no job of the server's is running (so that it never
#: takes a core from a job being timed), and the remaining steps all run before the
#: first figure job is forked, in that job's place (its stamp's ``startup_s`` includes
#: the wait).  A job forked before the steps are done imports what it needs itself, as
#: a fresh process would.
DEFERRED = ("matplotlib", _use_agg, "matplotlib.text", "matplotlib.axes", "matplotlib.figure",
            "matplotlib.pyplot",  # its font cache, too
            # the backends every figure job saves with (backend_pdf imports fontTools)
            "matplotlib.backends.backend_agg", "matplotlib.backends.backend_pdf", _warm_figure)


def _draws(req: dict) -> bool:
    """Whether the request is a figure job (``python -m nlsph.pipeline.jobs '<spec>'``, role figure)."""
    import json

    try:
        return json.loads(req["argv"][-1]).get("role") == "figure"
    except (IndexError, ValueError, AttributeError):
        return False


def _deferred(pending: list, t0: float) -> None:
    """Run the next deferred step, its objects frozen like the preload's (:func:`serve`)."""
    import importlib

    gc.disable()
    try:
        step = pending.pop(0)
        importlib.import_module(step) if isinstance(step, str) else step()
    except Exception:  # noqa: BLE001 -- a missing library only means no head start
        traceback.print_exc()
    finally:
        gc.freeze()
        gc.enable()
    if not pending:
        print(f"nlsph.pipeline.runner.server: deferred set-up done {time.monotonic() - t0:.2f} s after start",
              file=sys.stderr, flush=True)


def _warm_up() -> None:
    """Do once, before any fork, the set-up that numba otherwise does in every job.

    The first compiled (or cache-loaded) function of a process initializes numba's
    typing and target contexts, about 0.25 s; a tiny uncached function does it here,
    on throw-away data.  Every job that calls numba code paid it (the chapter-2
    schemes, the 2D Dirichlet assembly, ...).  Measured over the quick configuration's
    80 experiment and figure jobs, each run twice in a fork of a preloaded process, the
    first run's excess over the second was 14.1 s in all without this and
    :func:`serve`'s ``gc.freeze``, 6.3 s with both (docs/notes/speed.md, section
    13).  Nothing of a job's own is compiled here, and served outputs equal a fresh
    process' byte for byte (tests/test_jobserver.py).

    Figures are warmed up too, but after the server starts serving (:data:`DEFERRED`):
    drawn here, a figure kept the server 0.44 s longer from its first job.  (That
    figure, in matplotlib's default style and at 100 dpi, also made figure jobs no
    faster: 15.63 against 15.65 s.  :func:`_warm_figure` draws in the project's style
    at the PNGs' 150 dpi, since fonts are looked up, and mathtext parsed, per size.)
    """
    try:
        import numba
        import numpy as np

        @numba.njit
        def _sum_sqrt(a):
            s = 0.0
            for i in range(a.shape[0]):
                s += np.sqrt(a[i])
            return s

        _sum_sqrt(np.ones(3))
    except ImportError:
        pass


def serve(path: str, parent: int, idle: float = 600.0, wait: bool = False) -> None:
    """Accept jobs on ``path`` until ``parent`` exits or nothing happened for ``idle`` s.

    ``wait``: after the imports, read one line from stdin and serve only if it is
    ``serve`` (:func:`spawn`); at end of file (the parent closed the pipe or exited)
    return without touching ``path``.  While waiting for that line it goes on with the
    :data:`DEFERRED` steps; what is left of them runs once serving (see there).
    """
    for v in THREAD_VARS:
        os.environ[v] = "1"
    os.environ.setdefault(HUGEPAGE_VAR, HUGEPAGE_DEFAULT)    # as in every job's command (common.smk)
    # What the server imports and warms up is never collected: in the permanent
    # generation, those objects are not traversed by a job's garbage collector, which
    # would otherwise touch (and so copy, after the fork) their pages in every child.
    # Collections are off while importing, so that no freed holes are left in them.
    t0 = time.monotonic()
    gc.disable()
    _preload()
    gc.freeze()
    gc.enable()
    pending = list(DEFERRED)
    if wait:
        # until the word comes (the parse may still run), go on with the deferred steps
        while pending and not select.select([sys.stdin], [], [], 0)[0]:
            _deferred(pending, t0)
        if sys.stdin.readline().strip() != "serve":
            return
    with open(f"{path}.pid", "w") as fh:
        fh.write(str(os.getpid()))
    if os.path.exists(path):
        os.unlink(path)
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    old = os.umask(0o077)
    try:
        listener.bind(path)
    finally:
        os.umask(old)
    listener.listen(64)
    running: dict[int, socket.socket] = {}          # child pid -> its client connection
    exits: dict[int, int] = {}                      # child pid -> its pidfd (readable at exit)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    last = time.monotonic()
    forked = False
    try:
        while not stop:
            # A child's pidfd wakes the loop the moment it exits; the timeout only bounds
            # how late a stop, the parent's exit or an idle server is noticed (and, where
            # there are no pidfds, how late a child's exit is).
            due = pending and forked and not running
            timeout = 0.0 if due else _TICK if len(exits) == len(running) else _POLL
            readable, _, _ = select.select([listener, *running.values(), *exits.values()], [], [], timeout)
            if due and not readable:                   # no job running, none asked: one step
                _deferred(pending, t0)
            for s in readable:
                if s is listener:
                    conn, _ = listener.accept()
                    try:
                        req, fds = _recv(conn)
                    except (OSError, ValueError):
                        conn.close()
                        continue
                    while pending and _draws(req):      # the first figure job: finish the set-up
                        _deferred(pending, t0)
                    # the job's start-up until the fork: the client's, and its waits here
                    req["client_age_s"] = max(0.0, time.monotonic() - req.get("client_start", time.monotonic()))
                    me = os.getpid()
                    pid = os.fork()
                    if pid == 0:
                        _child(req, fds, [listener, conn, *running.values()], list(exits.values()), me)
                    for fd in fds:
                        os.close(fd)
                    running[pid] = conn
                    forked = True
                    pidfd = _pidfd(pid)
                    if pidfd is not None:
                        exits[pid] = pidfd
                elif isinstance(s, socket.socket):      # a client hung up early: cancel
                    for pid, conn in list(running.items()):
                        if conn is s and not conn.recv(1, socket.MSG_PEEK):
                            _kill(pid)
            for pid, conn in list(running.items()):
                done, status = os.waitpid(pid, os.WNOHANG)
                if done:
                    code = os.waitstatus_to_exitcode(status)
                    try:
                        conn.sendall(struct.pack("!i", code if code >= 0 else 128 - code))
                    except OSError:
                        pass
                    conn.close()
                    del running[pid]
                    if pid in exits:
                        os.close(exits.pop(pid))
            if running:
                last = time.monotonic()
            elif time.monotonic() - last > idle or not _alive(parent):
                break
    finally:
        listener.close()
        if os.path.exists(path):
            os.unlink(path)
        for pid in running:
            _kill(pid)


#: the accept loop's wake-up without events (s): stop, parent and idle checks
_TICK = 0.1
#: ... and while a child has no pidfd (its exit is then found by polling)
_POLL = 0.02


def _pidfd(pid: int) -> int | None:
    """A descriptor that becomes readable when child ``pid`` exits (Linux >= 5.3), or None."""
    try:
        return os.pidfd_open(pid)
    except (AttributeError, OSError):
        return None


def _kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        pass


def _zombie(pid: int) -> bool:
    """Whether ``pid`` has exited and waits to be reaped (it serves nothing)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rpartition(")")[2].split()[0] == "Z"
    except (OSError, IndexError):
        return False


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


#: the server :func:`spawn` started during the parse, until :func:`start` or :func:`discard`
_SPAWNED: dict = {}


def _launch(cwd: str, pythonpath: str, log: str, idle: float, wait: bool):
    import subprocess

    path = socket_path(cwd, pythonpath)
    env = dict(os.environ, PYTHONPATH=pythonpath, **{v: "1" for v in THREAD_VARS})
    os.makedirs(os.path.dirname(os.path.join(cwd, log)) or ".", exist_ok=True)
    with open(os.path.join(cwd, log), "ab") as fh:
        proc = subprocess.Popen(
            [sys.executable, "-m", "nlsph.pipeline.runner.server", path, str(os.getpid()), str(idle)] + (["--wait"] if wait else []),
            cwd=cwd, env=env, stdin=subprocess.PIPE if wait else subprocess.DEVNULL, stdout=fh, stderr=fh,
            start_new_session=True)
    return path, proc


def spawn(cwd: str, pythonpath: str, log: str, idle: float = 600.0) -> None:
    """Start a server's imports now (while Snakemake parses), to be put to work by
    :func:`start` once the run is known to be local.  Until then it only imports: it
    neither binds the socket nor writes its pid file, so a dry run next to a running
    pipeline never reaches that pipeline's server.  It exits when its stdin closes
    (:func:`discard`, or this process' exit)."""
    discard()
    path, proc = _launch(cwd, pythonpath, log, idle, wait=True)
    _SPAWNED.update(proc=proc, path=path)


def discard() -> None:
    """Let a server from :func:`spawn` that was not put to work exit."""
    proc = _SPAWNED.pop("proc", None)
    _SPAWNED.clear()
    if proc is not None and proc.stdin is not None:
        try:
            proc.stdin.close()
        except OSError:
            pass


def start(cwd: str, pythonpath: str, log: str, idle: float = 600.0) -> str | None:
    """Start a server for jobs run in ``cwd`` with ``pythonpath`` (from the Snakefile);
    its socket path, or None if it did not come up within 30 s (jobs then start fresh).

    A server from :func:`spawn` for the same socket is put to work instead of a new one.
    """
    path = socket_path(cwd, pythonpath)
    proc = _SPAWNED.pop("proc", None) if _SPAWNED.get("path") == path else None
    discard()
    remove_stale_sockets()
    served = proc is not None and proc.poll() is None
    if served:
        try:
            proc.stdin.write(b"serve\n")
            proc.stdin.flush()
        except OSError:                  # it exited in between
            served = False
    if not served:
        path, proc = _launch(cwd, pythonpath, log, idle, wait=False)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 30:
        if os.path.exists(path):
            return path
        if proc.poll() is not None:      # it died: say so now, not 30 s later
            print(f"nlsph: warning: the job server exited with status {proc.returncode} before serving "
                  f"(see {log}); jobs start their own processes", file=sys.stderr, flush=True)
            return None
        time.sleep(0.05)
    print(f"nlsph: warning: the job server did not come up within 30 s (see {log}); "
          "jobs start their own processes", file=sys.stderr, flush=True)
    return None


def stop(path: str | None) -> None:
    """Ask the server on ``path`` to exit (it also exits when Snakemake does)."""
    if not path or not os.path.exists(path):
        return
    try:
        with open(f"{path}.pid") as fh:
            os.kill(int(fh.read()), signal.SIGTERM)
    except (OSError, ValueError):
        pass


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    path, parent = argv[0], int(argv[1])
    idle = float(argv[2]) if len(argv) > 2 else 600.0
    try:
        serve(path, parent, idle, wait="--wait" in argv[3:])
    finally:
        try:
            with open(f"{path}.pid") as fh:
                mine = fh.read().strip() == str(os.getpid())
            if mine:
                os.unlink(f"{path}.pid")
        except OSError:
            pass


if __name__ == "__main__":
    main()
