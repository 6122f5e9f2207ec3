"""The sweep's local pool against concurrent.futures, loky and pebble (issue #20).

    pip install pebble loky   # not osmofilm dependencies
    python benchmarks/studies/pool_choice.py
    python benchmarks/studies/pool_choice.py --quick   # ours and concurrent.futures only

Every executor runs the same three batches with 2 workers, one fresh process per
job where it offers that (ours, pebble; concurrent.futures and loky reuse theirs):

1. overhead: 20 jobs that sleep 0.1 s (ideal wall time 1.0 s);
2. stuck: three 0.2 s jobs and one that sleeps 60 s, with a 1 s time limit:
   wall time until every job is accounted for, and whether the stuck process is
   still alive afterwards;
3. crash: a job that exits with code 3 and one that SIGKILLs itself among two
   good ones: do the good ones finish, and is the exit code reported?

The adapters below are what osmofilm would need to give ``sweep`` the same
callbacks (``ended(key, exitcode, seconds)``, ``changed(pending, elapsed)``) as
``osmofilm.study.sweeps.pool.run_processes``; their line counts are printed.
concurrent.futures and loky cannot kill one running task: their adapters give up
waiting at the limit (``exitcode`` None) and leave the process running.

Result (results/pool_choice.txt): only ours and pebble kill the stuck job and
keep going past a crash with its exit code; concurrent.futures and loky leave
the stuck process running and a crash breaks the whole pool.  pebble would
replace 55 lines with a 33-line adapter (it does not say when a task starts, so
the ETA's running times need polling anyway) and is slower per fresh process
(2.2 s against 1.6 s for 20 jobs): not worth a runtime dependency, so the
sweep keeps its own loop.
"""

import concurrent.futures as cf
import inspect
import multiprocessing as mp
import os
import signal
import time

from _harness import quick_flag

from osmofilm.study.sweeps.pool import _child, run_processes

FORK = mp.get_context("fork")


STUCK_PID = "/tmp/osmofilm-pool-choice-stuck.pid"


def job(seconds, code=None):
    if seconds > 10:  # the stuck job: leave its pid to see whether it was killed
        with open(STUCK_PID, "w") as fh:
            fh.write(str(os.getpid()))
    time.sleep(seconds)
    if code == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
    if code is not None:
        os._exit(code)
    return os.getpid()


def pebble_processes(target, jobs, workers=1, time_limit=None, ended=None, changed=None):
    import pebble

    pending, running = list(jobs), {}
    with pebble.ProcessPool(max_workers=workers, max_tasks=1, context=FORK) as pool:
        futures = {
            pool.schedule(_child, args=(target, args), timeout=time_limit): key
            for key, args in pending
        }
        try:
            while futures:
                done, _ = cf.wait(futures, timeout=0.05, return_when=cf.FIRST_COMPLETED)
                now = time.monotonic()
                for f in futures:  # pebble does not say when a task started
                    if f.running() and f not in running:
                        running[f] = now
                for f in done:
                    key = futures.pop(f)
                    try:
                        f.result()
                        code = 0
                    except pebble.ProcessExpired as exc:
                        code = exc.exitcode
                    except cf.TimeoutError:
                        code = None
                    if ended is not None:
                        ended(key, code, now - running.pop(f, now))
                if changed is not None:
                    waiting = sum(1 for f in futures if f not in running)
                    changed(waiting, [now - t for t in running.values()])
        except BaseException:
            pool.stop()
            raise


def futures_processes(executor, target, jobs, time_limit=None, ended=None):
    # No way to kill one running task: wait for it at most time_limit, then give up.
    started = time.monotonic()
    futures = {executor.submit(target, *args): key for key, args in jobs}
    for f in cf.as_completed(futures, timeout=None if time_limit is None else 3 * time_limit):
        try:
            f.result(timeout=0)
            code = 0
        except cf.process.BrokenProcessPool:
            code = "broken pool"
        except Exception as exc:
            code = type(exc).__name__
        if ended is not None:
            ended(futures[f], code, time.monotonic() - started)


def measure(name, runner):
    out = {}
    # 1. overhead
    t0 = time.monotonic()
    runner([(k, (0.1,)) for k in range(20)], None, lambda *a: None)
    out["overhead"] = time.monotonic() - t0
    # 2. stuck
    ends = {}
    t0 = time.monotonic()
    try:
        runner(
            [("a", (0.2,)), ("stuck", (60.0,)), ("b", (0.2,)), ("c", (0.2,))],
            1.0,
            lambda key, code, s: ends.update({key: code}),
        )
    except Exception as exc:
        ends["error"] = type(exc).__name__
    out["stuck_wall"] = time.monotonic() - t0
    out["stuck_ends"] = ends
    time.sleep(0.5)
    try:
        pid = int(open(STUCK_PID).read())
        os.kill(pid, 0)
        os.kill(pid, signal.SIGKILL)
        out["left_running"] = 1
    except (OSError, ValueError):
        out["left_running"] = 0
    if os.path.exists(STUCK_PID):
        os.remove(STUCK_PID)
    # 3. crash
    ends = {}
    try:
        runner(
            [("a", (0.2,)), ("exit3", (0.1, 3)), ("sigkill", (0.1, "kill")), ("b", (0.2,))],
            None,
            lambda key, code, s: ends.update({key: code}),
        )
    except Exception as exc:
        ends["error"] = type(exc).__name__
    out["crash_ends"] = ends
    print(
        f"{name:34s} overhead {out['overhead']:5.2f} s | stuck: {out['stuck_wall']:5.2f} s, "
        f"stuck process {'still running' if out['left_running'] else 'killed'}, ends {out['stuck_ends']} | "
        f"crash: {out['crash_ends']}",
        flush=True,
    )


def ours(jobs, limit, ended):
    run_processes(job, jobs, workers=2, time_limit=limit, ended=ended)


def pebble_runner(jobs, limit, ended):
    pebble_processes(job, jobs, workers=2, time_limit=limit, ended=ended)


def cf_runner(jobs, limit, ended):
    # Reused workers: max_tasks_per_child=1 needs spawn or forkserver, whose every
    # process imports osmofilm again (about 2 s each on this machine).
    ex = cf.ProcessPoolExecutor(max_workers=2, mp_context=FORK)
    try:
        futures_processes(ex, job, jobs, limit, ended)
    except cf.TimeoutError:
        ended("stuck", None, float("nan"))
    finally:
        ex.shutdown(wait=False, cancel_futures=True)

    # (the stuck task keeps its worker: shutdown(wait=False) does not end it)


def loky_runner(jobs, limit, ended):
    import loky

    ex = loky.get_reusable_executor(max_workers=2, reuse=False)
    try:
        futures_processes(ex, job, jobs, limit, ended)
    except cf.TimeoutError:
        ended("stuck", None, float("nan"))


if __name__ == "__main__" and quick_flag():  # without pebble and loky
    measure("osmofilm run_processes (ours)", ours)
    measure("concurrent.futures (fork)", cf_runner)
elif __name__ == "__main__":
    import loky
    import pebble

    print(f"pebble {pebble.__version__}, loky {loky.__version__}, 2 workers, fork")
    ours_code = len(inspect.getsource(run_processes).splitlines())
    ours_code -= len(run_processes.__doc__.splitlines()) + 1
    lines = {
        "osmofilm run_processes (without docstring)": ours_code,
        "pebble adapter": len(inspect.getsource(pebble_processes).splitlines()),
    }
    print("lines of code:", lines)
    measure("osmofilm run_processes (ours)", ours)
    measure("pebble ProcessPool(max_tasks=1)", pebble_runner)
    measure("concurrent.futures (fork)", cf_runner)
    measure("loky reusable executor", loky_runner)
