"""A local process pool with a time limit: every job in a process of its own, killable.

:func:`run_processes` starts each job in a new process (fork on Linux), at most
``workers`` at a time, polls them, kills one that exceeds the time limit and
reports each end with the process's exit code.  A process of its own per job is
what lets a stuck or crashing point be killed without touching the others;
``concurrent.futures`` cannot kill a running task (and a crashed worker breaks
its whole pool), loky has no per-task time limit, and pebble, which can, was
measured against this loop in ``benchmarks/studies/pool_choice.py``.
"""

from __future__ import annotations

import ctypes
import multiprocessing as mp
import os
import signal
import sys
import threading
import time
from typing import Callable, Hashable, Iterable

__all__ = ["run_processes"]

#: prctl(2) option: the signal a process gets when its parent ends (Linux).
_PR_SET_PDEATHSIG = 1


def _end_with_parent(parent: int) -> None:
    """Make this worker end when its parent process ends, however the parent ends
    (SIGKILL included): on Linux the kernel sends it SIGKILL (prctl PR_SET_PDEATHSIG);
    everywhere a watchdog thread kills it once its parent is gone.  Otherwise a
    killed sweep would leave its workers computing, its store lock freed, and a rerun
    would compute their points a second time."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no prctl
            pass

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGKILL)

    if os.getppid() != parent:  # the parent ended before the death signal was set
        os.kill(os.getpid(), signal.SIGKILL)
    threading.Thread(target=watch, name="osmofilm-parent-watch", daemon=True).start()


def _child(target, args, parent: int, report) -> None:
    """A worker process: Ctrl-C goes to the parent, which ends the workers itself;
    SIGTERM kills it (the parent's SIGTERM handler is not inherited); it ends with its
    parent; an exception of ``target`` is reported to the parent (type and message)
    before the process exits with code 1."""

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _end_with_parent(parent)
    try:
        target(*args)
    except Exception as exc:
        try:
            report.send((type(exc).__name__, str(exc)[:4000]))  # short: never blocks
        except Exception:  # pragma: no cover - e.g. an unpicklable message
            pass
        raise


def run_processes(
    target: Callable,
    jobs: Iterable[tuple[Hashable, tuple]],
    workers: int = 1,
    time_limit: float | None = None,
    ended: Callable | None = None,
    changed: Callable | None = None,
    poll: float = 0.05,
) -> None:
    """Run ``target(*args)`` for every ``(key, args)`` of ``jobs``, each in a new process.

    Parameters
    ----------
    target : callable
        Run in the worker process; it reports its result itself (e.g. by writing
        a file), only the exit code comes back.
    jobs : iterable of (key, tuple)
        A key for the callbacks and the arguments of ``target``; started in order.
    workers : int
        Processes that run at once (>= 1).
    time_limit : float, optional
        Wall-clock seconds per job; a process over it is killed (SIGKILL).
    ended : callable, optional
        ``ended(key, exitcode, seconds, error)`` when a job's process has ended:
        ``exitcode`` is that of the process (negative: killed by that signal)
        or None when it was killed at the time limit; ``seconds`` is its wall
        time; ``error`` is ``(type name, message)`` of the exception ``target``
        raised, or None.
    changed : callable, optional
        ``changed(pending, running_elapsed)`` after every start and end: the
        number of jobs not started and the wall seconds of those running.
    poll : float
        Seconds between looks at the running processes.

    Notes
    -----
    Interrupted (Ctrl-C, or an exception from a callback), no job is started
    any more and the running processes are ended (SIGTERM, then SIGKILL after
    5 s) before the exception propagates.  A worker ends with this process however
    it ends (SIGKILL included; on Linux by the kernel's parent-death signal).

    Examples
    --------
    Three jobs, one of which exits with code 3 and one that would sleep a minute:

    >>> import os
    >>> import time
    >>> from osmofilm.study.sweeps.pool import run_processes
    >>> def job(seconds, code):
    ...     time.sleep(seconds)
    ...     if code == 1:
    ...         raise OSError("disk full")
    ...     os._exit(code)
    >>> ends = {}
    >>> run_processes(job, [("ok", (0.0, 0)), ("bad", (0.0, 3)), ("stuck", (60.0, 0))],
    ...               workers=2, time_limit=1.0,
    ...               ended=lambda key, code, seconds, error: ends.update({key: code}))
    >>> ends["ok"], ends["bad"], ends["stuck"]  # None: killed at the time limit
    (0, 3, None)
    >>> import contextlib, io
    >>> with contextlib.redirect_stderr(io.StringIO()):  # the worker's traceback
    ...     run_processes(job, [("raises", (0.0, 1))],
    ...                   ended=lambda key, code, seconds, error: ends.update({key: error}))
    >>> ends["raises"]
    ('OSError', 'disk full')
    """

    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    pending = list(jobs)
    running: dict = {}

    def show():
        if changed is not None:
            now = time.monotonic()
            changed(len(pending), [now - started for _, started, _ in running.values()])

    show()
    try:
        while pending or running:
            while pending and len(running) < workers:
                key, args = pending.pop(0)
                reader, writer = ctx.Pipe(duplex=False)
                proc = ctx.Process(
                    target=_child, args=(target, args, os.getpid(), writer), daemon=True
                )
                proc.start()
                writer.close()  # the child's end
                running[key] = (proc, time.monotonic(), reader)
                show()
            time.sleep(poll)
            for key in list(running):
                proc, started, reader = running[key]
                over = time_limit is not None and time.monotonic() - started > time_limit
                if proc.is_alive() and not over:
                    continue
                if over and proc.is_alive():
                    proc.kill()
                    proc.join()
                    code = None
                else:
                    proc.join()
                    code = proc.exitcode
                error = None
                try:
                    if reader.poll():
                        error = tuple(reader.recv())
                except (EOFError, OSError):
                    pass
                reader.close()
                del running[key]
                if ended is not None:
                    ended(key, code, time.monotonic() - started, error)
                show()
    finally:
        # Interrupted (or an error): start nothing more and end the running workers;
        # what they would have reported is lost, the caller decides what that means.
        for proc, _, _ in running.values():
            if proc.is_alive():
                proc.terminate()
        for proc, _, reader in running.values():
            proc.join(timeout=5)
            if proc.is_alive():
                proc.kill()
                proc.join()
            reader.close()
