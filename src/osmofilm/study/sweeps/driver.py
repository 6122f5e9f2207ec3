"""Parameter sweeps: one simulation per point, in parallel, resumable, failure-isolated.

Every point runs in its own worker process (:mod:`~osmofilm.study.sweeps.pool`) or
as a task on a ``dask.distributed`` cluster (:mod:`~osmofilm.study.sweeps.cluster`)
and its result is written to the store folder the moment it finishes, atomically,
under a name derived from the point's parameters and run settings
(:mod:`~osmofilm.study.sweeps.store`).  Starting the same sweep again therefore
only runs the points that have no file yet: an interrupted sweep (Ctrl-C, a
killed parent or worker) resumes where it stopped; the workers end with the
sweep's process however it ends.  A point that fails, crashes or exceeds the
optional per-point time limit is recorded with its status and message (the cause)
and never stops the others; one whose cause passes (over the time limit, its file
not written for a full disk, its worker killed or dead) is run again by a plain
rerun (:data:`~osmofilm.study.sweeps.store.TRANSIENT`), the others with
``retry_failed``.  A record that cannot be written is kept in memory for the
combined result, and the point runs again next time.
"""

from __future__ import annotations

import itertools
import math
import time
import warnings
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from ...io.results import WriteError, WriteWarning, load, remove_leftovers, save, save_or_rescue
from ...model.parameters import Parameters, unknown_parameter_message
from .cluster import run_on_cluster
from .combine import combine
from .point import EXIT_INTERRUPTED, failure_record, run_point, worker
from .pool import run_processes
from .progress import Progress
from .settings import SweepSettings
from .store import lock_store, needs_run, point_name

__all__ = ["sweep", "load_sweep", "SweepInterrupted"]


def _validated_axes(axes: dict) -> dict[str, np.ndarray]:
    if not axes:
        raise ValueError("sweep needs at least one axis, e.g. softness=[1e2, 1e4]")
    out = {}
    for name, values in axes.items():
        if name not in Parameters.names():
            raise ValueError(f"sweep axis: {unknown_parameter_message(name)}")
        arr = np.atleast_1d(np.asarray(values, dtype=float))
        if arr.ndim != 1 or arr.size == 0:
            raise ValueError(f"sweep axis {name!r} must be a non-empty 1-D sequence")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"sweep axis {name!r} must be finite, got {arr.tolist()}")
        if np.unique(arr).size != arr.size:
            raise ValueError(f"sweep axis {name!r} has repeated values: {arr.tolist()}")
        out[name] = arr
    return out


class SweepInterrupted(KeyboardInterrupt):
    """A sweep ended by Ctrl-C or SIGTERM: no new points were started, running
    points were abandoned (their workers terminated, so a restarted sweep runs them
    again) and finished points are kept in ``store``.

    A KeyboardInterrupt, so code that stops on Ctrl-C keeps doing so.

    Parameters
    ----------
    store : pathlib.Path
        The sweep's store folder.
    done, total : int
        Points finished (in this or earlier sessions) and points of the sweep.

    Attributes
    ----------
    store : pathlib.Path
        As given.
    done, total : int
        As given.

    Examples
    --------
    >>> from pathlib import Path
    >>> from osmofilm.study.sweeps import SweepInterrupted
    >>> exc = SweepInterrupted(Path("osmofilm-sweep"), done=3, total=8)
    >>> print(exc)
    sweep interrupted: 3 of 8 points finished in osmofilm-sweep
    >>> isinstance(exc, KeyboardInterrupt), exc.total - exc.done
    (True, 5)
    """

    def __init__(self, store: Path, done: int, total: int):
        super().__init__(f"sweep interrupted: {done} of {total} points finished in {store}")
        self.store, self.done, self.total = store, done, total


def sweep(
    base_params: Parameters | None = None,
    *,
    store="osmofilm-sweep",
    settings: SweepSettings | None = None,
    workers: int = 2,
    client=None,
    time_limit: float | None = None,
    retry_failed: bool = False,
    progress: bool = True,
    _point_runner: Callable | None = None,
    **axes,
) -> xr.Dataset:
    """Run one simulation per point of the grid spanned by ``axes`` and combine them.

    Parameters
    ----------
    base_params : Parameters
        Values of the parameters that are not swept.
    store : path
        Folder that keeps one file per finished point (created if missing).
    settings : SweepSettings
        Run settings shared by all points.
    workers : int
        Local worker processes (ignored when ``client`` is given); every point
        runs in a process of its own, also with ``workers=1``.
    client : dask.distributed.Client or str, optional
        Run the points on this cluster (a Client or a scheduler address) instead.
    time_limit : float, optional
        Wall-clock seconds per point (local workers only); a point over it is
        killed and recorded with status 'timeout'.
    retry_failed : bool
        Run again points whose stored result records a failure.  Without it, the
        points that failed for a passing cause run again all the same
        (:data:`~osmofilm.study.sweeps.store.TRANSIENT`: 'timeout', 'write_failed',
        'worker_died', 'killed', 'interrupted'), those whose simulation failed
        ('error', 'crashed', a failed run) do not.
    progress : bool
        Show a progress bar (points done / running / failed) on stderr.
    **axes : sequence of float
        Swept parameters by name, e.g. ``softness=np.logspace(-2, 7, 19)``.

    Returns
    -------
    xarray.Dataset
        Dims: the axes (in the order given), plus ``sample_time`` and
        ``profile_x``; variables ``speed``, ``speed_error``, ``regime``,
        ``status``, ``error``, the observables over ``sample_time`` (a run that
        stopped between output times has its last sample only in ``final_*``),
        their values at the end of each run (``final_<name>``) and the final
        profiles.  Also written to ``store/sweep.nc`` (or, if that write fails, to a
        rescue copy, with a :class:`~osmofilm.io.results.WriteWarning` saying where;
        ``encoding["source"]`` of the Dataset is the file written).

        In detail, over the axes: ``speed``, ``speed_error`` (L/T),
        ``t_final`` (T), ``wall_time_s`` (s), ``regime`` ('spreading',
        'arrested', 'undecided' or 'failed'), ``status``, ``error`` and
        ``final_<observable>``; over (axes..., sample_time), with
        ``sample_time`` the :func:`~osmofilm.run.driver.default_times` of the
        settings (NaN where a run had stopped): ``front_position`` (L),
        ``contact_angle``, ``ridge_height``, ``h_max`` (h_a), ``volume``,
        ``biomass`` (h_a L) and the osmotic pressure differences; over (axes...,
        profile_x): ``final_h``, ``final_xi``, ``final_phi`` and
        ``final_osmotic_flux``.  Attributes ``swept`` (the axis names),
        ``param_*`` (the parameters not swept), ``sweep_*`` (the effective
        settings) and ``osmofilm_version``.

    Raises
    ------
    ValueError
        No axis, an unknown parameter, an invalid point, ``workers`` < 1, a
        non-positive ``time_limit``, or a store in use by another sweep.
    SweepInterrupted
        Ctrl-C or SIGTERM; finished points are kept and a restart resumes.

    Examples
    --------
    Two softnesses, one point at a time, into a temporary store:

    >>> import tempfile
    >>> quick = osmofilm.SweepSettings(
    ...     t_end=1e3,
    ...     config=osmofilm.RunConfig(
    ...         domain=osmofilm.Domain(300),
    ...         output=osmofilm.OutputSettings(count=8),
    ...         stop=osmofilm.StopRules(when_arrested=False),
    ...     ),
    ... )
    >>> with tempfile.TemporaryDirectory() as store:
    ...     result = osmofilm.sweep(osmofilm.Parameters(growth_rate=5.3e-6), store=store,
    ...                             settings=quick, workers=1, progress=False,
    ...                             softness=[1e2, 1e4])
    >>> result.attrs["swept"], result.softness.values.tolist()
    ('softness', [100.0, 10000.0])
    >>> result.status.values.tolist()
    ['completed', 'completed']
    >>> result.front_position.dims, result.final_h.dims
    (('softness', 'sample_time'), ('softness', 'profile_x'))
    """
    base_params = base_params or Parameters()
    if not isinstance(base_params, Parameters):
        raise ValueError(
            f"base_params must be an osmofilm.Parameters, got {type(base_params).__name__}"
        )
    settings = settings or SweepSettings()
    axes = _validated_axes(axes)
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an int >= 1, got {workers!r}")
    if time_limit is not None and not (math.isfinite(time_limit) and time_limit > 0):
        raise ValueError(f"time_limit must be > 0 seconds, got {time_limit!r}")
    # Every point's parameters are validated before anything runs.
    points = []
    for index in itertools.product(*(range(v.size) for v in axes.values())):
        values = {name: float(axes[name][i]) for name, i in zip(axes, index)}
        try:
            params = base_params.replace(**values)
        except ValueError as exc:
            raise ValueError(f"sweep point {values} is invalid: {exc}") from None
        points.append((index, params))
    store = Path(store)
    store.mkdir(parents=True, exist_ok=True)
    lock = lock_store(store)
    try:
        remove_leftovers(store)  # of point files whose writer was killed
        paths = {index: store / point_name(params, settings) for index, params in points}
        todo = [(i, p) for i, p in points if needs_run(paths[i], retry_failed)]
        bar = Progress(
            total=len(points),
            workers=workers if client is None else max(len(todo), 1),
            enabled=progress,
        )
        runner = _point_runner or worker
        unsaved: dict = {}  # records whose file could not be written
        try:
            if todo:
                if client is not None:
                    _run_dask(client, todo, paths, settings, bar, len(points), unsaved)
                else:
                    _run_local(
                        runner,
                        todo,
                        paths,
                        settings,
                        workers,
                        time_limit,
                        bar,
                        len(points),
                        unsaved,
                    )
        except KeyboardInterrupt:
            bar.close()
            done = sum(1 for i, _ in points if not needs_run(paths[i], retry_failed))
            raise SweepInterrupted(store, done, len(points)) from None
        finally:
            bar.close()
        records = []
        for index, params in points:
            if index in unsaved:
                records.append(unsaved[index])
                continue
            try:
                with xr.open_dataset(paths[index], engine="netcdf4") as ds:
                    records.append(ds.load())
            except (OSError, ValueError) as exc:  # e.g. removed meanwhile
                records.append(
                    failure_record(params, settings, "write_failed", f"no record: {exc}")
                )
        result = combine(axes, records, settings, base_params)
        target = store / "sweep.nc"
        try:
            written, why = save_or_rescue(result, target)
        except WriteError as exc:
            warnings.warn(
                f"the combined sweep could not be written ({exc}); it is only in memory",
                WriteWarning,
                stacklevel=2,
            )
        else:
            result.encoding["source"] = str(written)
            if why is not None:
                warnings.warn(
                    f"could not write {target} ({why}); the combined sweep is in "
                    f"{written.resolve()}",
                    WriteWarning,
                    stacklevel=2,
                )
        if unsaved:
            warnings.warn(
                f"{len(unsaved)} point record(s) could not be written to {store} "
                f"(e.g. {next(iter(unsaved.values())).attrs.get('error', '')}); they are "
                "in the combined result, and a rerun runs those points again",
                WriteWarning,
                stacklevel=2,
            )
    finally:
        lock.release()
    return result


#: Exception types of a dask task whose worker died under it (the task is sound).
_DEAD_WORKER = ("KilledWorker", "CommClosedError", "WorkerDied")


def _exit_record(params, settings, code, time_limit, error=None) -> xr.Dataset:
    """The record of a worker that ended without writing its point: ``code`` its exit
    code (None: killed at the time limit), ``error`` (type name, message) of the
    exception it raised.  The message says the cause; the status says whether a plain
    rerun runs it again (:data:`~osmofilm.study.sweeps.store.TRANSIENT`)."""
    if code is None:
        return failure_record(
            params,
            settings,
            "timeout",
            f"killed after the time limit of {time_limit} s (a rerun runs it again; give "
            "a longer time limit)",
        )
    cause = f": {error[0]}: {error[1]}" if error is not None else ""
    if error is not None and error[0] == "WriteError":
        return failure_record(
            params,
            settings,
            "write_failed",
            f"the point's result could not be written{cause} (a rerun runs it again)",
        )
    status = "killed" if code < 0 else "interrupted" if code == EXIT_INTERRUPTED else "crashed"
    message = f"worker exited with code {code} without writing a result{cause}"
    if status == "killed":
        message += " (killed by a signal; a restarted sweep runs it again)"
    return failure_record(params, settings, status, message)


def _keep(record: xr.Dataset, path: Path, unsaved: dict, index) -> None:
    """Write a point's record, or keep it in ``unsaved`` if that fails (no file: the
    point runs again next time, and its record says why)."""
    try:
        save(record, path)
    except WriteError as exc:
        if record.attrs.get("regime") == "failed":
            record.attrs["error"] = (
                f"{record.attrs.get('error', '')}; its record not written: {exc}"
            )
        unsaved[index] = record
    else:
        unsaved.pop(index, None)


def _run_local(runner, todo, paths, settings, workers, time_limit, bar, total, unsaved) -> None:
    params = dict(todo)
    count = {"done": total - len(todo), "failed": 0}

    def ended(index, code, seconds, error=None):
        if code != 0 or not paths[index].exists():
            record = _exit_record(params[index], settings, code, time_limit, error)
            _keep(record, paths[index], unsaved, index)
            failed = True
        else:
            failed = needs_run(paths[index], retry_failed=True)
        count["done"] += 1
        if failed:
            count["failed"] += 1  # failed, crashed, timed out, killed or not written
        else:
            bar.finished(seconds)

    def changed(pending, running_elapsed):
        bar.show(
            count["done"],
            len(running_elapsed),
            count["failed"],
            pending=pending,
            running_elapsed=running_elapsed,
        )

    jobs = [(index, (p.as_dict(), settings.as_dict(), str(paths[index]))) for index, p in todo]
    run_processes(runner, jobs, workers, time_limit, ended=ended, changed=changed)


def _run_dask(client, todo, paths, settings, bar, total, unsaved) -> None:
    params = dict(todo)
    started = time.monotonic()
    count = {"done": total - len(todo), "failed": 0}

    def ended(index, ds, error):
        if error is not None:
            name = type(error).__name__
            dead = name in _DEAD_WORKER
            ds = failure_record(
                params[index],
                settings,
                "worker_died" if dead else "crashed",
                f"{name}: {error}" + (" (its worker died; a rerun runs it again)" if dead else ""),
            )
        # The client process writes the point files: workers need no shared disk.
        _keep(ds, paths[index], unsaved, index)
        count["done"] += 1
        if ds.attrs.get("regime") == "failed":
            count["failed"] += 1
        else:
            bar.finished(float(ds.attrs.get("wall_time_s", time.monotonic() - started)))
        left = total - count["done"]
        elapsed = [time.monotonic() - started] * left
        bar.show(count["done"], left, count["failed"], pending=0, running_elapsed=elapsed)

    bar.show(count["done"], len(todo), count["failed"])
    jobs = [(index, (p, settings)) for index, p in todo]
    run_on_cluster(client, run_point, jobs, ended)


def load_sweep(path) -> xr.Dataset:
    """Read a combined sweep file (``store/sweep.nc``).

    Parameters
    ----------
    path : path
        The ``sweep.nc`` that :func:`sweep` writes into its store.

    Returns
    -------
    xarray.Dataset
        The dataset :func:`sweep` returned (dims: the axes, ``sample_time``,
        ``profile_x``).

    Raises
    ------
    ValueError
        The file is not osmofilm output, or not a sweep result.

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> quick = osmofilm.SweepSettings(
    ...     t_end=1e3,
    ...     config=osmofilm.RunConfig(
    ...         domain=osmofilm.Domain(300),
    ...         output=osmofilm.OutputSettings(count=8),
    ...         stop=osmofilm.StopRules(when_arrested=False),
    ...     ),
    ... )
    >>> with tempfile.TemporaryDirectory() as store:
    ...     _ = osmofilm.sweep(osmofilm.Parameters(growth_rate=5.3e-6), store=store,
    ...                        settings=quick, workers=1, progress=False, softness=[1e4])
    ...     result = osmofilm.load_sweep(os.path.join(store, "sweep.nc"))
    >>> result.attrs["swept"], result.sizes["softness"], str(result.regime.values[0])
    ('softness', 1, 'undecided')
    """

    ds = load(path)
    if "swept" not in ds.attrs:
        raise ValueError(f"{path} is osmofilm output but not a sweep result")
    return ds
