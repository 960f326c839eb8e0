"""The local job server (nlsph.pipeline.runner.server): a served job behaves like a fresh process."""

from __future__ import annotations

import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

from nlsph.pipeline.runner import client as jobclient, server as jobserver

REPO = Path(__file__).resolve().parents[1]

HELPER = r'''
import os, sys, time
from pathlib import Path

def ok(inputs, output):
    print("hello from", os.getpid(), file=sys.stderr)
    Path(output).write_text(os.environ["MARK"] + " " + " ".join(sys.argv[1:2])[:9] + " "
                            + str("nlsph.ch2" in sys.modules))

def boom(inputs, output):
    raise RuntimeError("deliberate failure")

def draw(inputs, output):
    import numpy as np
    Path(output).write_text(repr(float(np.random.rand())))

def drawing(inputs, output):
    # matplotlib's defaults (not the project's style), mathtext, layout engine, both formats
    import gc
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(layout="constrained")
    ax.loglog([1e-3, 1e-1], [2e-6, 3e-2], "o-", label=r"$\|u_h - u\|_\infty$")
    ax.set_xlabel(r"$\delta$"); ax.legend()
    for fmt in ("png", "pdf"):
        fig.savefig(f"{output}.{fmt}", format=fmt, bbox_inches="tight",
                    metadata={"Software": None} if fmt == "png" else {"CreationDate": None})
    Path(output).write_text(str(gc.get_freeze_count()))

def styled(inputs, output):
    # the project's style, mathtext at the PNGs' 150 dpi: what the server's warm-up draws
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from nlsph.analysis import plotting
    plotting.use_style()
    fig, ax = plt.subplots()
    ax.loglog([1e-3, 1e-1], [2e-6, 3e-2], "s-", label=r"$\|u_\delta - u\|_{\ell^2}$")
    ax.set_xlabel(r"$h$"); ax.set_title(r"Model I, $\bar\delta = 0.2$"); ax.legend()
    plotting.caption(fig, "a caption under the axes")
    plotting.save(fig, f"{output}.pdf", f"{output}.png")
    Path(output).write_text("ok")

def tiny():
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    return fig

def compiled(inputs, output):
    import numba, numpy as np
    @numba.njit
    def harmonic(n):
        s = 0.0
        for k in range(1, n + 1):
            s += 1.0 / k
        return s
    Path(output).write_text(repr(harmonic(10**6)))

def hugepage(inputs, output):
    from numpy._core.multiarray import _get_madvise_hugepage
    Path(output).write_text(f"{_get_madvise_hugepage()} {os.environ.get('NUMPY_MADVISE_HUGEPAGE')}")

def sleepy(inputs, output):
    Path(output + ".started").write_text(str(os.getpid()))
    time.sleep(60)
'''


@pytest.fixture
def server(tmp_path):
    (tmp_path / "helper_mod.py").write_text(HELPER)
    pythonpath = f"{REPO / 'src'}{os.pathsep}{tmp_path}"
    path = jobserver.start(str(tmp_path), pythonpath, str(tmp_path / "server.log"), idle=60)
    assert path and os.path.exists(path)
    yield tmp_path, path, pythonpath
    jobserver.stop(path)
    for _ in range(100):
        if not os.path.exists(path):
            break
        time.sleep(0.05)
    assert not os.path.exists(path), "the server did not exit on stop()"


def run_job(tmp_path, path, pythonpath, function, name, role="summary", **env):
    # role "summary": function(inputs, output); role "figure": function() -> Figure,
    # saved to name.pdf and name.png (a figure request makes the server finish its
    # deferred set-up before the fork)
    outputs = {"out": name} if role == "summary" else {"pdf": f"{name}.pdf", "png": f"{name}.png"}
    spec = {"role": role, "function": f"helper_mod:{function}", "inputs": [],
            "outputs": outputs, "stamp": "s", "stamp_file": f"{name}.json",
            "timing_file": f"{name}.timing.json", "rule": name}
    environ = dict(os.environ, PYTHONPATH=pythonpath, MARK="m1", **env)
    environ[jobserver.ENV] = path
    for v in jobserver.THREAD_VARS:
        environ.setdefault(v, "1")
    with open(tmp_path / f"{name}.log", "w") as err:
        return subprocess.Popen([sys.executable, "-m", "nlsph.pipeline.jobs", json.dumps(spec)],
                                cwd=tmp_path, env=environ, stderr=err)


def test_served_job_runs_in_a_fork_with_the_clients_environment(server):
    tmp_path, path, pythonpath = server
    proc = run_job(tmp_path, path, pythonpath, "ok", "a.txt")
    assert proc.wait(30) == 0
    mark, argv, has_ch2 = (tmp_path / "a.txt").read_text().split()
    assert mark == "m1" and argv == '{"role":'           # environment and sys.argv passed
    assert has_ch2 == "False"                             # project code is not preloaded
    log = (tmp_path / "a.txt.log").read_text()
    served_pid = int(log.split("hello from ")[1].split()[0])
    assert served_pid != proc.pid                          # it ran in the server's child
    stamp = json.loads((tmp_path / "a.txt.json").read_text())
    timing = json.loads((tmp_path / "a.txt.timing.json").read_text())["timing"]
    assert stamp["stamp"] == "s" and timing["startup_s"] < 1.0


def test_failure_propagates_and_leaves_no_stamp(server):
    tmp_path, path, pythonpath = server
    proc = run_job(tmp_path, path, pythonpath, "boom", "b.txt")
    assert proc.wait(30) == 1
    assert "deliberate failure" in (tmp_path / "b.txt.log").read_text()
    assert not (tmp_path / "b.txt.json").exists()


def test_cancelled_client_kills_its_job(server):
    tmp_path, path, pythonpath = server
    proc = run_job(tmp_path, path, pythonpath, "sleepy", "c.txt")
    started = tmp_path / "c.txt.started"
    for _ in range(200):
        if started.exists() and started.read_text():
            break
        time.sleep(0.05)
    child = int(started.read_text())
    proc.send_signal(signal.SIGTERM)
    proc.wait(10)
    for _ in range(100):
        try:
            os.kill(child, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        pytest.fail("the served job survived its cancelled client")


def test_a_childs_pidfd_wakes_the_loop_when_it_exits_and_not_before():
    # the accept loop selects on each child's pidfd: its exit is seen at once, not at
    # the next poll (jobserver._POLL, 20 ms: about 10 ms per job on average)
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(w)
        os.read(r, 1)                     # exit when the parent writes
        os._exit(3)
    os.close(r)
    fd = jobserver._pidfd(pid)
    if fd is None:
        os.write(w, b"x")
        os.waitpid(pid, 0)
        pytest.skip("no pidfd_open here: the loop polls")
    try:
        import select
        assert select.select([fd], [], [], 0.2)[0] == []          # running: not readable
        os.write(w, b"x")
        assert select.select([fd], [], [], 30)[0] == [fd]        # exited: readable
        assert os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]) == 3
    finally:
        os.close(fd)
        os.close(w)


def test_multithreaded_jobs_and_missing_servers_run_locally(tmp_path, monkeypatch):
    monkeypatch.setenv(jobserver.ENV, str(tmp_path / "nope.sock"))
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    assert jobclient.servable() and jobclient.delegate(["x", "{}"]) is None   # no server
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    assert not jobclient.servable()
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    monkeypatch.setenv(jobserver.ENV, "0")
    assert not jobclient.servable()


def test_socket_is_specific_to_checkout_and_environment(tmp_path):
    a = jobserver.socket_path(str(tmp_path), "/x/src")
    assert a == jobserver.socket_path(str(tmp_path), "/x/src")
    assert a != jobserver.socket_path(str(tmp_path), "/y/src")
    assert a != jobserver.socket_path(str(tmp_path / "sub"), "/x/src")


def test_global_generators_are_seeded_per_job(server):
    """Library estimators that draw from NumPy's global generator (scipy's onenormest,
    pyamg) give the same numbers in every run, served or fresh."""
    tmp_path, path, pythonpath = server
    assert run_job(tmp_path, path, pythonpath, "draw", "d1.txt").wait(30) == 0
    assert run_job(tmp_path, path, pythonpath, "draw", "d2.txt").wait(30) == 0
    fresh = run_job(tmp_path, str(tmp_path / "no-server.sock"), pythonpath, "draw", "d3.txt")
    assert fresh.wait(60) == 0
    values = {(tmp_path / f"d{i}.txt").read_text() for i in (1, 2, 3)}
    assert len(values) == 1, values


def test_served_figures_and_compiled_code_equal_a_fresh_process(server):
    """The server's preloaded libraries and warm-ups (numba's contexts, a figure in the
    project's style) leave no trace in what a job computes or draws: served outputs are
    byte-identical to a fresh process'.  A served
    job runs with the server's objects frozen (gc.freeze), a fresh one without."""
    tmp_path, path, pythonpath = server
    log = tmp_path / "server.log"
    assert "deferred set-up done" not in log.read_text()
    # the first figure job is forked only after the server's deferred set-up (matplotlib,
    # the warm-up figure): its start-up counts the wait
    assert run_job(tmp_path, path, pythonpath, "tiny", "tiny", role="figure").wait(60) == 0
    assert "deferred set-up done" in log.read_text()
    assert json.loads((tmp_path / "tiny.timing.json").read_text())["timing"]["startup_s"] > 0.2
    nowhere = str(tmp_path / "no-server.sock")
    for function in ("drawing", "styled", "compiled"):
        assert run_job(tmp_path, path, pythonpath, function, f"{function}-served").wait(60) == 0
        assert run_job(tmp_path, nowhere, pythonpath, function, f"{function}-fresh").wait(120) == 0
    assert int((tmp_path / "drawing-served").read_text()) > 10_000
    assert (tmp_path / "drawing-fresh").read_text() == "0"
    for name in ("drawing.png", "drawing.pdf", "styled.png", "styled.pdf", "compiled"):
        a, _, b = name.partition(".")
        served, fresh = (tmp_path / f"{a}-{kind}{_}{b}" for kind in ("served", "fresh"))
        assert served.read_bytes() == fresh.read_bytes(), name


def test_served_and_fresh_jobs_run_without_numpys_hugepage_advice(server):
    """NumPy's madvise(MADV_HUGEPAGE) is off in a served job (the server imported NumPy
    with it off) as in a fresh one run with the rules' environment (common.smk)."""
    tmp_path, path, pythonpath = server
    env = {jobclient.HUGEPAGE_VAR: jobclient.HUGEPAGE_DEFAULT}
    assert run_job(tmp_path, path, pythonpath, "hugepage", "hp-served", **env).wait(30) == 0
    assert run_job(tmp_path, str(tmp_path / "none.sock"), pythonpath, "hugepage", "hp-fresh", **env).wait(60) == 0
    assert (tmp_path / "hp-served").read_text() == (tmp_path / "hp-fresh").read_text() == "False 0"


def _gone(proc, timeout=30.0) -> bool:
    try:
        proc.wait(timeout)
        return True
    except subprocess.TimeoutExpired:
        return False


def test_a_spawned_server_imports_but_serves_only_when_started(tmp_path):
    # spawn() (during the parse) starts the imports; the socket appears only with start(),
    # and the job runs in the process spawn() made
    (tmp_path / "helper_mod.py").write_text(HELPER)
    pythonpath = f"{REPO / 'src'}{os.pathsep}{tmp_path}"
    jobserver.spawn(str(tmp_path), pythonpath, str(tmp_path / "server.log"), idle=60)
    proc = jobserver._SPAWNED["proc"]
    path = jobserver.socket_path(str(tmp_path), pythonpath)
    time.sleep(2.0)                                     # imports done, waiting for the word
    assert proc.poll() is None and not os.path.exists(path) and not os.path.exists(f"{path}.pid")
    try:
        assert jobserver.start(str(tmp_path), pythonpath, str(tmp_path / "server.log"), idle=60) == path
        assert int(Path(f"{path}.pid").read_text()) == proc.pid and not jobserver._SPAWNED
        job = run_job(tmp_path, path, pythonpath, "ok", "a.txt")
        assert job.wait(30) == 0 and (tmp_path / "a.txt").read_text().startswith("m1")
    finally:
        jobserver.stop(path)
    assert _gone(proc) and not os.path.exists(path)


def test_a_spawned_server_that_is_discarded_leaves_a_running_one_alone(server):
    # a dry run or a cluster run next to a running pipeline: its spawned server exits
    # when discarded, and the pipeline's server keeps its socket, pid file and jobs
    tmp_path, path, pythonpath = server
    pid = Path(f"{path}.pid").read_text()
    jobserver.spawn(str(tmp_path), pythonpath, str(tmp_path / "other.log"), idle=60)
    spawned = jobserver._SPAWNED["proc"]
    time.sleep(1.0)
    jobserver.discard()
    assert _gone(spawned) and not jobserver._SPAWNED
    assert os.path.exists(path) and Path(f"{path}.pid").read_text() == pid
    job = run_job(tmp_path, path, pythonpath, "ok", "b.txt")
    assert job.wait(30) == 0


def test_request_round_trip():
    # the client's message (nlsph.pipeline.runner.client) carries argv, environment and cwd unchanged,
    # including '=' in values, empty fields and non-ASCII text
    argv = ["/x/nlsph/pipeline/jobs.py", json.dumps({"a": "b=c", "é": [1, 2]}), ""]
    env = {"PATH": "/bin:/usr/bin", "EQ": "a=b=c", "EMPTY": "", "UNI": "δ→h²"}
    msg = jobclient.encode_request(argv, env, "/tmp/dir with space", 0.125)
    assert struct.unpack("!I", msg[:4])[0] == len(msg) - 4
    req = jobclient.decode_request(msg[4:])
    assert req == {"argv": argv, "env": env, "cwd": "/tmp/dir with space", "client_start": 0.125}


# ----------------------------------------------------------------------------- faults
def _wait_for(pred, timeout=30.0, step=0.05):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if pred():
            return True
        time.sleep(step)
    return False


def _dead(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    try:                                  # a zombie is dead too
        return Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] == "Z"
    except OSError:
        return True


RUN_SERVER = r'''
import sys
from nlsph.pipeline.runner import server
path = server.start(sys.argv[1], sys.argv[2], sys.argv[3], idle=60)
print(path, flush=True)
sys.stdin.readline()
server.stop(path)
'''


@pytest.mark.slow
def test_two_runs_in_one_directory_have_their_own_servers(tmp_path):
    # two Snakemake runs in one directory (disjoint targets): each has its server; the
    # end of the shorter one stops its own, and the other's jobs go on being served
    (tmp_path / "helper_mod.py").write_text(HELPER)
    pythonpath = f"{REPO / 'src'}{os.pathsep}{tmp_path}"
    env = dict(os.environ, PYTHONPATH=pythonpath)
    runs = [subprocess.Popen([sys.executable, "-c", RUN_SERVER, str(tmp_path), pythonpath,
                              str(tmp_path / f"server{i}.log")], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, text=True, env=env) for i in (0, 1)]
    try:
        paths = [r.stdout.readline().strip() for r in runs]
        assert paths[0] != paths[1] and all(os.path.exists(p) for p in paths)
        long_job = run_job(tmp_path, paths[0], pythonpath, "sleepy", "long.txt")
        assert _wait_for(lambda: (tmp_path / "long.txt.started").exists())
        runs[1].communicate("\n", timeout=30)                      # the shorter run ends
        assert _wait_for(lambda: not os.path.exists(paths[1]))
        assert os.path.exists(paths[0]) and long_job.poll() is None  # the other's job runs on
        job = run_job(tmp_path, paths[0], pythonpath, "ok", "after.txt")
        assert job.wait(30) == 0
        assert (tmp_path / "after.txt.json").exists()
        long_job.terminate()
        long_job.wait(10)
    finally:
        for r in runs:
            if r.poll() is None:
                r.communicate("\n", timeout=30)


def test_sigkill_of_the_server_kills_its_jobs_and_leaves_no_stale_socket(server):
    tmp_path, path, pythonpath = server
    proc = run_job(tmp_path, path, pythonpath, "sleepy", "k.txt")
    started = tmp_path / "k.txt.started"
    assert _wait_for(lambda: started.exists() and started.read_text())
    child = int(started.read_text())
    server_pid = int(Path(f"{path}.pid").read_text())
    os.kill(server_pid, signal.SIGKILL)
    assert _wait_for(lambda: _dead(child), 10), "the served job outlived its server"
    assert proc.wait(10) != 0
    assert "the job server closed the connection" in (tmp_path / "k.txt.log").read_text()
    assert not (tmp_path / "k.txt").exists() and not (tmp_path / "k.txt.json").exists()
    # the killed server could not remove its socket and pid file: the next start does
    assert os.path.exists(path)
    removed = jobserver.remove_stale_sockets(os.path.dirname(path))
    assert path in removed and f"{path}.pid" in removed
    assert not os.path.exists(path) and not os.path.exists(f"{path}.pid")


def test_a_missing_runtime_directory_falls_back_visibly(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path / "gone"))
    path = jobserver.socket_path(str(tmp_path), "x")
    assert os.path.dirname(path) == "/tmp"
    assert f"XDG_RUNTIME_DIR={tmp_path / 'gone'} is not a writable directory" in capsys.readouterr().err
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    assert os.path.dirname(jobserver.socket_path(str(tmp_path), "x")) == str(tmp_path)
    assert capsys.readouterr().err == ""


@pytest.mark.slow
def test_a_server_that_dies_at_start_is_reported_at_once(tmp_path, monkeypatch, capsys):
    # a server that cannot start (here: its socket path is longer than a Unix socket
    # allows) is named in a warning at once, not after the 30-s wait for its socket
    deep = tmp_path / ("d" * 120)
    deep.mkdir()
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(deep))
    t0 = time.monotonic()
    assert jobserver.start(str(tmp_path), str(REPO / "src"), str(tmp_path / "s.log"), idle=5) is None
    assert time.monotonic() - t0 < 20
    assert "the job server exited with status" in capsys.readouterr().err


@pytest.mark.parametrize("served", [False, True])
def test_ctrl_c_of_a_job_leaves_no_traceback_in_its_log(server, served):
    tmp_path, path, pythonpath = server
    name = f"int{int(served)}.txt"
    proc = run_job(tmp_path, path if served else "0", pythonpath, "sleepy", name)
    assert _wait_for(lambda: (tmp_path / f"{name}.started").exists())
    proc.send_signal(signal.SIGINT)
    assert proc.wait(10) == 130
    log = (tmp_path / f"{name}.log").read_text()
    assert "interrupted" in log and "Traceback" not in log and "KeyboardInterrupt" not in log


def test_a_long_job_logs_its_phase_every_period(server):
    tmp_path, path, pythonpath = server
    proc = run_job(tmp_path, path, pythonpath, "sleepy", "hb.txt", NLSPH_HEARTBEAT_S="0.3")
    assert _wait_for(lambda: (tmp_path / "hb.txt.started").exists())
    time.sleep(1.5)
    proc.terminate()
    proc.wait(10)
    beats = [line for line in (tmp_path / "hb.txt.log").read_text().splitlines()
             if "job hb.txt: computing" in line]
    assert len(beats) >= 3, beats
