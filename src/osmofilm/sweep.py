"""Parameter sweeps: one simulation per point, in parallel, resumable, failure-isolated.

Every point runs in its own worker process (or as a task on a
``dask.distributed`` cluster) and its result is written to the store folder
the moment it finishes, atomically, under a name derived from the point's
parameters and run settings.  Starting the same sweep again therefore only
runs the points that have no file yet: an interrupted sweep (Ctrl-C, a killed
parent or worker) resumes where it stopped.  A point that fails, crashes or
exceeds the optional per-point time limit is recorded with its status and
message and never stops the others.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import multiprocessing as mp
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from .parameters import Parameters, require_positive, unknown_parameter_message

__all__ = ["sweep", "SweepSettings", "load_sweep", "point_name"]


@dataclass(frozen=True)
class SweepSettings:
    """Run settings shared by all points of a sweep.

    Attributes
    ----------
    t_end : float
        Final time of each run (units of T).
    length, h0max, fine_spacing, rtol, atol :
        As in :func:`osmofilm.simulate` / :func:`osmofilm.parabolic_drop`.
    stop_when_arrested : bool
        Stop arrested runs early (saves most of the time of a phase diagram).
    outputs : int
        Output times per run (:func:`osmofilm.integrate.default_times`).
    profile_spacing : float
        Spacing of the common x grid of the final profiles kept in the result.
    """

    t_end: float = 4e7
    length: float = 2000.0
    h0max: float = 20.0
    fine_spacing: float = 0.25
    rtol: float = 1e-6
    atol: float = 1e-8
    stop_when_arrested: bool = True
    outputs: int = 60
    profile_spacing: float = 1.0

    def __post_init__(self) -> None:
        for name in ("t_end", "length", "h0max", "fine_spacing", "rtol", "atol",
                     "profile_spacing"):
            require_positive(name, getattr(self, name))
        if not (isinstance(self.outputs, int) and self.outputs >= 4):
            raise ValueError(f"outputs must be an int >= 4, got {self.outputs!r}")

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def point_name(params: Parameters, settings: SweepSettings) -> str:
    """File name of a point: a hash of every parameter and run setting."""
    key = json.dumps({"params": params.as_dict(), "settings": settings.as_dict()}, sort_keys=True)
    return "point-" + hashlib.sha1(key.encode()).hexdigest()[:16] + ".nc"


# -- one point ----------------------------------------------------------------------
def run_point(params: Parameters, settings: SweepSettings) -> xr.Dataset:
    """Run one point and reduce it to observables and final profiles (never raises)."""

    started = time.perf_counter()
    try:
        out = _reduce(params, settings)
    except Exception as exc:  # a point must never take the sweep down
        out = _failure_record(params, settings, "error",
                              f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}")
    out.attrs["wall_time_s"] = time.perf_counter() - started
    return out


def _reduce(params: Parameters, settings: SweepSettings) -> xr.Dataset:
    """Simulate one point; keep observables over time and the final profiles."""
    from .grid import uniform_grid
    from .initial import drop_radius, parabolic_drop
    from .integrate import SimulationError, default_times, simulate
    from .observables import classify, observables, spreading_speed
    from .regrid import RegridPolicy

    error = ""
    try:
        policy = RegridPolicy(fine_spacing=settings.fine_spacing)
        grid = policy.grid_for(settings.length, drop_radius(settings.h0max))
        ds = simulate(params, settings.t_end,
                      times=default_times(settings.t_end, settings.outputs), grid=grid,
                      initial=parabolic_drop(grid, params, h0max=settings.h0max),
                      rtol=settings.rtol, atol=settings.atol, regrid=policy,
                      stop_when_arrested=settings.stop_when_arrested)
    except SimulationError as exc:
        ds, error = exc.dataset, str(exc)
    obs = observables(ds)
    fit = spreading_speed(obs)
    keep = [v for v in ("front_position", "contact_angle", "ridge_height", "h_max", "volume",
                        "biomass", "osmotic_pressure_difference", "osmotic_pressure_entropic",
                        "osmotic_pressure_interface") if v in obs]
    out = obs[keep].rename({"time": "sample_time"})
    x = uniform_grid(settings.length, settings.profile_spacing).nodes
    for name in ("h", "xi", "phi", "osmotic_flux"):
        out[f"final_{name}"] = ("profile_x", np.interp(x, ds.x.values, ds[name].values[-1]),
                                {"long_name": f"{ds[name].attrs['long_name']} at the last time",
                                 "units": ds[name].attrs["units"]})
    out = out.assign_coords(profile_x=("profile_x", x, {"units": "L"}))
    status = ds.attrs["status"]
    out.attrs.update(speed=fit.speed, speed_error=fit.error, speed_steady=int(fit.steady),
                     regime=classify(obs) if not error else "failed",
                     t_final=float(ds.time[-1]), steps=int(ds.attrs["stats_steps"]),
                     regrids=int(ds.attrs["stats_regrids"]))
    out.attrs.update(_point_attrs(params, settings, status, error))
    return out


def _worker(params_dict: dict, settings_dict: dict, path: str) -> None:
    """Entry point of a worker process: run one point and write its file."""
    from .results import save

    params = Parameters(**params_dict)
    settings = SweepSettings(**settings_dict)
    save(run_point(params, settings), path)


def _point_attrs(params: Parameters, settings: SweepSettings, status: str, error: str) -> dict:
    from . import __version__
    from .results import netcdf_attrs

    attrs = {"status": status, "error": error, "osmofilm_version": __version__}
    attrs.update(netcdf_attrs(params.as_dict(), prefix="param_"))
    attrs.update(netcdf_attrs(settings.as_dict(), prefix="sweep_"))
    return attrs


def _failure_record(params: Parameters, settings: SweepSettings, status: str,
                    message: str) -> xr.Dataset:
    """The stored result of a point that produced no data."""
    ds = xr.Dataset()
    ds.attrs.update(speed=float("nan"), speed_error=float("nan"), speed_steady=0,
                    regime="failed", t_final=float("nan"), steps=0, regrids=0,
                    wall_time_s=float("nan"))
    ds.attrs.update(_point_attrs(params, settings, status, message))
    return ds


# -- the sweep ----------------------------------------------------------------------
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
            raise ValueError(f"sweep axis {name!r} must be finite, got {arr!r}")
        if np.unique(arr).size != arr.size:
            raise ValueError(f"sweep axis {name!r} has repeated values: {arr!r}")
        out[name] = arr
    return out


@dataclass
class _Progress:
    total: int
    stream: object = field(default_factory=lambda: sys.stderr)
    enabled: bool = True

    def show(self, done: int, running: int, failed: int) -> None:
        if not self.enabled:
            return
        width = 30
        filled = int(round(width * done / max(self.total, 1)))
        line = (f"sweep [{'#' * filled}{'.' * (width - filled)}] {done}/{self.total} done, "
                f"{running} running, {failed} failed")
        interactive = getattr(self.stream, "isatty", lambda: False)()
        self.stream.write(("\r" + line) if interactive else (line + "\n"))
        if interactive and done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def sweep(base_params: Parameters | None = None, *, store="osmofilm-sweep",
          settings: SweepSettings | None = None, workers: int = 2, client=None,
          time_limit: float | None = None, retry_failed: bool = False, progress: bool = True,
          _point_runner: Callable | None = None, **axes) -> xr.Dataset:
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
        Local worker processes (ignored when ``client`` is given).
    client : dask.distributed.Client or str, optional
        Run the points on this cluster (a Client or a scheduler address) instead.
    time_limit : float, optional
        Wall-clock seconds per point (local workers only); a point over it is
        killed and recorded with status 'timeout'.
    retry_failed : bool
        Run again points whose stored result records a failure.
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
        profiles.  Also written to ``store/sweep.nc``.
    """
    base_params = base_params or Parameters()
    if not isinstance(base_params, Parameters):
        raise ValueError(f"base_params must be an osmofilm.Parameters, got {type(base_params).__name__}")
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
    paths = {index: store / point_name(params, settings) for index, params in points}
    todo = [(i, p) for i, p in points if _needs_run(paths[i], retry_failed)]
    bar = _Progress(total=len(points), enabled=progress)
    runner = _point_runner or _worker
    if todo:
        if client is not None:
            _run_dask(client, todo, paths, settings, bar, len(points))
        else:
            _run_local(runner, todo, paths, settings, workers, time_limit, bar, len(points))
    result = _combine(axes, points, paths, settings)
    from .results import save

    save(result, store / "sweep.nc")
    return result


#: Statuses of points that did not fail by themselves (killed from outside): a
#: restarted sweep runs them again.
INTERRUPTED = ("killed",)


def _needs_run(path: Path, retry_failed: bool) -> bool:
    if not path.exists():
        return True
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            failed = ds.attrs.get("regime") == "failed"
            interrupted = ds.attrs.get("status") in INTERRUPTED
    except Exception:
        return True  # an unreadable file is as good as none
    return interrupted or (failed and retry_failed)


def _run_local(runner, todo, paths, settings, workers, time_limit, bar, total) -> None:
    from .results import save

    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    pending = list(todo)
    running: dict = {}
    failed = 0
    done = total - len(todo)
    bar.show(done, 0, failed)
    try:
        while pending or running:
            while pending and len(running) < workers:
                index, params = pending.pop(0)
                proc = ctx.Process(target=runner,
                                   args=(params.as_dict(), settings.as_dict(), str(paths[index])),
                                   daemon=True)
                proc.start()
                running[index] = (proc, params, time.monotonic())
            time.sleep(0.05)
            for index in list(running):
                proc, params, started = running[index]
                over = time_limit is not None and time.monotonic() - started > time_limit
                if proc.is_alive() and not over:
                    continue
                if over and proc.is_alive():
                    proc.kill()
                    proc.join()
                    save(_failure_record(params, settings, "timeout",
                                         f"killed after the time limit of {time_limit} s"),
                         paths[index])
                else:
                    proc.join()
                    if not paths[index].exists():
                        code = proc.exitcode
                        status = "killed" if code is not None and code < 0 else "crashed"
                        save(_failure_record(params, settings, status,
                                             f"worker exited with code {code} without writing "
                                             f"a result" + (" (killed by a signal; a restarted "
                                                            "sweep runs it again)"
                                                            if status == "killed" else "")),
                             paths[index])
                del running[index]
                done += 1
                if _needs_run(paths[index], retry_failed=True):
                    failed += 1  # failed, crashed, timed out or killed
                bar.show(done, len(running), failed)
    finally:
        for proc, _, _ in running.values():  # interrupted: leave no orphan workers
            if proc.is_alive():
                proc.kill()
                proc.join()


def _run_dask(client, todo, paths, settings, bar, total) -> None:
    try:
        from dask.distributed import Client, as_completed
    except ImportError as exc:  # pragma: no cover - optional extra
        raise ImportError("running a sweep on a cluster needs the 'dask' extra: "
                          "pip install 'osmofilm[dask]'") from exc
    from .results import save

    if isinstance(client, str):
        client = Client(client)
    futures = {client.submit(run_point, params, settings, pure=False): index
               for index, params in todo}
    done, failed = total - len(todo), 0
    bar.show(done, len(futures), failed)
    for future in as_completed(futures):
        index = futures[future]
        try:
            ds = future.result()
        except Exception as exc:
            params = dict(todo)[index]
            ds = _failure_record(params, settings, "crashed", f"{type(exc).__name__}: {exc}")
        save(ds, paths[index])
        done += 1
        failed += ds.attrs.get("regime") == "failed"
        bar.show(done, total - done, failed)


def _combine(axes: dict, points, paths, settings: SweepSettings) -> xr.Dataset:
    from .integrate import default_times
    from .grid import uniform_grid

    shape = tuple(v.size for v in axes.values())
    dims = tuple(axes)
    sample_times = default_times(settings.t_end, settings.outputs)
    profile_x = uniform_grid(settings.length, settings.profile_spacing).nodes
    scalars = {k: np.full(shape, np.nan) for k in ("speed", "speed_error", "t_final",
                                                   "wall_time_s")}
    strings = {k: np.full(shape, "", dtype=object) for k in ("regime", "status", "error")}
    series, profiles, finals = {}, {}, {}
    for index, params in points:
        with xr.open_dataset(paths[index], engine="netcdf4") as ds:
            ds = ds.load()
        for k in scalars:
            scalars[k][index] = float(ds.attrs.get(k, np.nan))
        for k in strings:
            strings[k][index] = str(ds.attrs.get(k, ""))
        for name in ds.data_vars:
            if ds[name].dims == ("sample_time",):
                arr = series.setdefault(name, np.full(shape + (sample_times.size,), np.nan))
                vals = ds[name].values
                # The last sample (a run that stopped early ends between output times).
                last = finals.setdefault(name, np.full(shape, np.nan))
                last[index] = vals[-1] if vals.size else np.nan
                # Runs that stopped early hold fewer samples; align on the time values.
                pos = np.searchsorted(sample_times, ds["sample_time"].values)
                ok = (pos < sample_times.size)
                ok[ok] &= np.isclose(sample_times[pos[ok]], ds["sample_time"].values[ok],
                                     rtol=1e-9, atol=0)
                arr[index + (slice(None),)][pos[ok]] = vals[ok]
                series.setdefault(name + "__attrs", dict(ds[name].attrs))
            elif ds[name].dims == ("profile_x",):
                arr = profiles.setdefault(name, np.full(shape + (profile_x.size,), np.nan))
                arr[index] = ds[name].values
                profiles.setdefault(name + "__attrs", dict(ds[name].attrs))
    coords = {name: (name, values) for name, values in axes.items()}
    coords["sample_time"] = ("sample_time", sample_times, {"units": "T", "long_name": "time"})
    coords["profile_x"] = ("profile_x", profile_x, {"units": "L", "long_name": "position"})
    out = xr.Dataset(coords=coords)
    meta = {"speed": ("late-window front speed", "L/T"),
            "speed_error": ("uncertainty of the front speed", "L/T"),
            "t_final": ("time the run reached", "T"),
            "wall_time_s": ("wall time of the point", "s")}
    for k, v in scalars.items():
        out[k] = (dims, v, {"long_name": meta[k][0], "units": meta[k][1]})
    for k, v in strings.items():
        out[k] = (dims, v.astype(str), {"long_name": {"regime": "spreading, arrested, undecided or failed",
                                                     "status": "how the run ended",
                                                     "error": "error message of a failed point"}[k]})
    for name, arr in finals.items():
        attrs = dict(series.get(name + "__attrs", {}))
        attrs["long_name"] = attrs.get("long_name", name) + " at the end of the run"
        out[f"final_{name}"] = (dims, arr, attrs)
    for store_ in (series, profiles):
        for name, arr in store_.items():
            if name.endswith("__attrs"):
                continue
            dim = "sample_time" if store_ is series else "profile_x"
            out[name] = (dims + (dim,), arr, store_.get(name + "__attrs", {}))
    from . import __version__
    from .results import netcdf_attrs

    for name in axes:
        out[name].attrs["long_name"] = f"swept parameter {name}"
    base = dict(points[0][1].as_dict())
    for name in axes:
        base.pop(name)
    out.attrs.update(title="osmofilm parameter sweep", Conventions="CF-1.8",
                     osmofilm_version=__version__, swept=" ".join(axes))
    out.attrs.update(netcdf_attrs(base, prefix="param_"))
    out.attrs.update(netcdf_attrs(settings.as_dict(), prefix="sweep_"))
    return out


def load_sweep(path) -> xr.Dataset:
    """Read a combined sweep file (``store/sweep.nc``)."""
    from .results import load

    ds = load(path)
    if "swept" not in ds.attrs:
        raise ValueError(f"{path} is osmofilm output but not a sweep result")
    return ds
