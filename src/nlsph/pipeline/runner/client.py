"""The client half of the job server: what ``python -m nlsph.pipeline.jobs`` does before anything else.

A served job's process only hands its command line, environment, working directory and
stdout/stderr to the server (:mod:`nlsph.pipeline.runner.server`) and waits for the exit status.  So
this module imports nothing but what the interpreter has already loaded (``os``,
``sys``) and two C modules (``_socket``, ``struct``): the ``socket`` module (``enum``),
``json`` (``re``) and ``logging`` that ``nlsph.pipeline.jobs`` and ``nlsph.pipeline.runner.server`` use were
30 ms of every job's 40 ms start-up, which the job server's fork (a few ms) made the
largest part of a small job's overhead.

The request is one message: a 4-byte length, then NUL-separated fields (no field of a
command line, an environment or a path can contain NUL)::

    client start (s, CLOCK_MONOTONIC) \\0 cwd \\0 len(argv) \\0 argv[0] \\0 ... \\0 KEY=VALUE \\0 ...

with the client's stdout and stderr passed as file descriptors (``SCM_RIGHTS``).  The
reply is the job's exit status as a 4-byte signed integer.
"""

from __future__ import annotations

import os
import struct
import sys

#: the environment variable naming the socket for the jobs (set by the Snakefile)
ENV = "NLSPH_JOBSERVER"
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")
#: NumPy's transparent-hugepage advice (read when NumPy is imported): every job runs with
#: it off unless the environment sets it.  On this VM a huge-page fault cost far more
#: than the small pages it replaces: the 2D solve at delta = 0.025 spent 3.4 of its
#: 7.4 s in the kernel with it, 0.8 of 5.0 s without (docs/notes/speed.md, section 13).
HUGEPAGE_VAR, HUGEPAGE_DEFAULT = "NUMPY_MADVISE_HUGEPAGE", "0"


def process_age() -> float:
    """Seconds since this process started (Linux ``/proc``; 0 where unavailable)."""
    try:
        with open("/proc/self/stat") as fh:
            start_ticks = float(fh.read().rpartition(")")[2].split()[19])
        with open("/proc/uptime") as fh:
            return max(0.0, float(fh.read().split()[0]) - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return 0.0


def servable() -> bool:
    """Whether this process' job may be handed to the server (one thread, enabled)."""
    path = os.environ.get(ENV, "")
    if path in ("", "0"):
        return False
    return all(os.environ.get(v, "1") == "1" for v in THREAD_VARS)


def encode_request(argv: list[str], env: dict[str, str], cwd: str, client_start: float) -> bytes:
    """The request message, length prefix included (see the module docstring).

    ``client_start``: when the client process started, on the system-wide monotonic
    clock, so that the server can count a job's start-up up to its fork, waits included.
    """
    fields = [repr(client_start), cwd, str(len(argv)), *argv, *(f"{k}={v}" for k, v in env.items())]
    body = b"\0".join(os.fsencode(f) for f in fields)
    return struct.pack("!I", len(body)) + body


def decode_request(body: bytes) -> dict:
    """The fields of a request body: argv, env, cwd and client_start."""
    f = [os.fsdecode(x) for x in body.split(b"\0")]
    n = int(f[2])
    env = dict(kv.split("=", 1) for kv in f[3 + n:])
    return {"client_start": float(f[0]), "cwd": f[1], "argv": f[3:3 + n], "env": env}


def delegate(argv: list[str]) -> int | None:
    """Run the job ``argv`` in the server; its exit status, or None if not served."""
    path = os.environ.get(ENV, "")
    if not servable() or not os.path.exists(path):
        return None
    import _socket

    import time

    msg = encode_request(argv, dict(os.environ), os.getcwd(), time.monotonic() - process_age())
    sock = _socket.socket(_socket.AF_UNIX, _socket.SOCK_STREAM)
    try:
        sock.connect(path)
        sys.stdout.flush()
        sys.stderr.flush()
        sent = sock.sendmsg([msg], [(_socket.SOL_SOCKET, _socket.SCM_RIGHTS, struct.pack("2i", 1, 2))])
        if sent < len(msg):
            sock.sendall(msg[sent:])
    except OSError:
        sock.close()
        return None                      # no server (any more): run the job here
    try:
        data = b""
        while len(data) < 4:
            chunk = sock.recv(4 - len(data))
            if not chunk:                # the server went away mid-job
                print("nlsph.pipeline.runner.server: the job server closed the connection", file=sys.stderr)
                return 1
            data += chunk
    finally:
        sock.close()
    return struct.unpack("!i", data)[0]
