"""``fingerlike ARGS…`` in a process of its own, as a user runs it, for the tests.

Each run is a child process: its own exit code, stdout and stderr (UTF-8, no terminal),
working folder and module state, killed when it passes ``timeout`` (a hang fails the
test instead of stalling the suite).  Where the system can fork, the child is forked
from the test process, which has already imported Python's start-up, SymPy and the
package: a run then costs what the command does, not the second of start-up a fresh
``python -m fingerlike_cli.cli`` pays (the bad-file corpus alone is 200 runs).  Where it
cannot (Windows), a fresh interpreter runs the module, with this checkout first on
``PYTHONPATH``.  ``tests/test_cli_solve.py`` runs the real interpreter either way, from
other folders, as the installed command is run.
"""

from __future__ import annotations

import os
import selectors
import signal
import subprocess
import sys
import time
import warnings

from .paths import REPO_ROOT

TIMEOUT = 300  # seconds: a guard against hangs, not a speed test


def fingerlike(*args, cwd=None, timeout: float = TIMEOUT) -> subprocess.CompletedProcess:
    """Run the CLI with ``args`` (str() of each) in ``cwd`` (default: the repository)."""
    args = [str(a) for a in args]
    cwd = str(cwd or REPO_ROOT)
    if not hasattr(os, "fork"):
        return _fresh_interpreter(args, cwd, timeout)
    return _forked(args, cwd, timeout)


def _fresh_interpreter(args, cwd, timeout):
    env = dict(os.environ, PYTHONIOENCODING="utf-8",
               PYTHONPATH=os.pathsep.join(filter(None, [str(REPO_ROOT), os.environ.get("PYTHONPATH")])))
    return subprocess.run([sys.executable, "-m", "fingerlike_cli.cli", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, encoding="utf-8", errors="replace",
                          timeout=timeout)


def _warm() -> None:
    """Import once, in this process, what every command's child would import afresh (the
    CLI imports SymPy and the pipeline lazily, for a quick ``--help``)."""
    import fingerlike_cli.api  # noqa: F401
    import fingerlike_cli.check  # noqa: F401
    import fingerlike_cli.solver.torques  # noqa: F401
    import sympy  # noqa: F401


def _forked(args, cwd, timeout):
    from fingerlike_cli.cli import main

    _warm()

    out_read, out_write = os.pipe()
    err_read, err_write = os.pipe()
    with warnings.catch_warnings():  # 3.12+: pytest-xdist's worker has an IO thread; the
        warnings.simplefilter("ignore", DeprecationWarning)  # child touches none of its state
        pid = os.fork()
    if pid == 0:  # the child: never returns into the test
        code = 3
        try:
            os.close(out_read)
            os.close(err_read)
            os.dup2(out_write, 1)
            os.dup2(err_write, 2)
            devnull = os.open(os.devnull, os.O_RDONLY)
            os.dup2(devnull, 0)
            os.chdir(cwd)
            sys.stdin = open(0, encoding="utf-8", closefd=False)
            sys.stdout = open(1, "w", encoding="utf-8", closefd=False)
            sys.stderr = open(2, "w", encoding="utf-8", closefd=False)
            sys.argv = ["fingerlike", *args]
            try:
                main(args, prog_name="fingerlike")
                code = 0
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except BaseException:  # noqa: BLE001 — whatever escapes is a bug the test must see
            import traceback

            traceback.print_exc()
            code = 3
        finally:
            for stream in (sys.stdout, sys.stderr):
                try:
                    stream.flush()
                except Exception:  # noqa: BLE001 — a closed pipe: nothing left to say
                    pass
            os._exit(code)
    os.close(out_write)
    os.close(err_write)
    streams = {out_read: bytearray(), err_read: bytearray()}
    deadline = time.monotonic() + timeout
    with selectors.DefaultSelector() as selector:
        for fd in streams:
            selector.register(fd, selectors.EVENT_READ)
        while selector.get_map():
            left = deadline - time.monotonic()
            if left <= 0:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                for fd in streams:
                    os.close(fd)
                raise subprocess.TimeoutExpired(["fingerlike", *args], timeout)
            for key, _ in selector.select(left):
                chunk = os.read(key.fd, 65536)
                if chunk:
                    streams[key.fd] += chunk
                else:
                    selector.unregister(key.fd)
                    os.close(key.fd)
    _, status = os.waitpid(pid, 0)
    code = os.waitstatus_to_exitcode(status)
    return subprocess.CompletedProcess(["fingerlike", *args], code,
                                       streams[out_read].decode("utf-8", errors="replace"),
                                       streams[err_read].decode("utf-8", errors="replace"))
