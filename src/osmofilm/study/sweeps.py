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

import dataclasses
import hashlib
import itertools
import json
import math
import multiprocessing as mp
import os
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from .. import version
from ..defaults import ACTIVE_H0MAX, DOMAIN_LENGTH, FINE_SPACING
from ..io.results import cf_units, load, netcdf_attrs, save
from ..model.grid import uniform_grid
from ..model.initial import drop_radius, parabolic_drop
from ..model.parameters import (
    PARAMETER_INFO,
    Parameters,
    require_positive,
    unknown_parameter_message,
)
from ..run.config import MeshSettings, StopRules
from ..run.driver import SimulationError, default_times, simulate
from ..solve.kernels import resolve_backend
from ..solve.regrid import RegridPolicy
from ..solve.stepper import SolverSettings
from ..study.analysis import classify, observables, spreading_speed

__all__ = ["sweep", "SweepSettings", "SweepInterrupted", "load_sweep", "point_name", "point_key"]


@dataclass(frozen=True)
class SweepSettings:
    """Run settings shared by all points of a sweep.

    Attributes
    ----------
    t_end : float
        Final time of each run (units of T).
    length, h0max, fine_spacing, rtol, atol :
        As in :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` /
        :func:`osmofilm.parabolic_drop <osmofilm.model.initial.parabolic_drop>`: domain length
        (units of L), apex height of the initial drop (units of h_a, > 1), spacing at the
        front (units of L), IDA tolerances.
    stop_when_arrested : bool
        Stop arrested runs early (saves most of the time of a phase diagram).
    outputs : int
        The ``count`` of :func:`osmofilm.run.driver.default_times` (>= 4): each run
        samples at most 1 + outputs + outputs // 2 times (91 for the default 60).
    profile_spacing : float
        Spacing of the common x grid of the final profiles kept in the result
        (units of L).
    solver : SolverSettings, optional
        IDA settings of every point (residual backend, Jacobian, tolerances),
        passed as ``simulate(solver=...)``; default
        ``SolverSettings(rtol=rtol, atol=atol, atol_potentials=1e4 * atol)``.  When
        given, its tolerances replace ``rtol`` and ``atol``.
    regrid : RegridPolicy, optional
        How the fine band follows the front, passed as ``simulate(mesh=osmofilm.MeshSettings(**....as_dict()))``;
        default ``RegridPolicy(fine_spacing=fine_spacing)``.  When given, its
        ``fine_spacing`` replaces ``fine_spacing``.
    mesh : {'regrid', 'moving'}
        How the band follows the front, passed as ``simulate(mesh=...)``.

    Every setting is part of the key of a point in the store (:func:`point_name`).

    Raises
    ------
    ValueError
        A non-positive length, time, spacing or tolerance, ``outputs`` < 4,
        ``h0max`` <= 1, an unknown ``mesh``, or ``solver`` / ``regrid`` of the
        wrong type.

    Examples
    --------
    >>> import osmofilm
    >>> quick = osmofilm.SweepSettings(t_end=1e3, length=300, outputs=8,
    ...                                stop_when_arrested=False)
    >>> quick.solver_settings().atol_potentials
    0.0001
    >>> quick.regrid_policy().fine_spacing
    0.25
    >>> osmofilm.SweepSettings(**quick.as_dict()) == quick
    True
    >>> coarse = osmofilm.SweepSettings(regrid=osmofilm.RegridPolicy(fine_spacing=0.5))
    >>> coarse.fine_spacing  # the policy's spacing wins
    0.5
    """

    t_end: float = 4e7
    length: float = DOMAIN_LENGTH
    h0max: float = ACTIVE_H0MAX
    fine_spacing: float = FINE_SPACING
    rtol: float = 1e-6
    atol: float = 1e-8
    stop_when_arrested: bool = True
    outputs: int = 60
    profile_spacing: float = 1.0
    solver: SolverSettings | None = None
    regrid: RegridPolicy | None = None
    mesh: str = "regrid"

    def __post_init__(self) -> None:
        if isinstance(self.solver, dict):  # from as_dict(), e.g. in a worker
            object.__setattr__(self, "solver", SolverSettings(**self.solver))
        if isinstance(self.regrid, dict):
            object.__setattr__(self, "regrid", RegridPolicy(**self.regrid))
        if self.solver is not None:
            if not isinstance(self.solver, SolverSettings):
                raise ValueError(
                    f"solver must be an osmofilm.SolverSettings, got {type(self.solver).__name__}"
                )
            object.__setattr__(self, "rtol", self.solver.rtol)
            object.__setattr__(self, "atol", self.solver.atol)
        if self.regrid is not None:
            if not isinstance(self.regrid, RegridPolicy):
                raise ValueError(
                    f"regrid must be an osmofilm.RegridPolicy, got {type(self.regrid).__name__}"
                )
            object.__setattr__(self, "fine_spacing", self.regrid.fine_spacing)
        for name in ("t_end", "length", "h0max", "fine_spacing", "rtol", "atol", "profile_spacing"):
            require_positive(name, getattr(self, name))
        if not (isinstance(self.outputs, int) and self.outputs >= 4):
            raise ValueError(f"outputs must be an int >= 4, got {self.outputs!r}")
        if self.mesh not in ("regrid", "moving"):
            raise ValueError(f"mesh must be 'regrid' or 'moving', got {self.mesh!r}")
        if self.h0max <= 1:
            raise ValueError(f"h0max must be > 1 (the adsorption layer), got {self.h0max!r}")

    def solver_settings(self) -> SolverSettings:
        """The IDA settings every point runs with."""
        return self.solver or SolverSettings(
            rtol=self.rtol, atol=self.atol, atol_potentials=1e4 * self.atol
        )

    def regrid_policy(self) -> RegridPolicy:
        """The regrid policy every point runs with."""
        return self.regrid or RegridPolicy(fine_spacing=self.fine_spacing)

    def as_dict(self) -> dict:
        """All settings as plain values (``solver`` and ``regrid`` as dicts or None);
        ``SweepSettings(**settings.as_dict())`` rebuilds it."""

        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["solver"] = dataclasses.asdict(self.solver) if self.solver is not None else None
        out["regrid"] = self.regrid.as_dict() if self.regrid is not None else None
        return out

    def effective(self) -> dict:
        """Every setting that changes results, with the solver and regrid policy
        actually used and the residual backend it resolves to on this machine."""

        out = self.as_dict()
        solver = self.solver_settings()
        out["solver"] = dataclasses.asdict(solver)
        out["solver"]["residual_backend"] = resolve_backend(solver.residual)
        out["regrid"] = self.regrid_policy().as_dict()
        return out


def point_key(params: Parameters, settings: SweepSettings) -> dict:
    """Everything that changes the result of a point: all parameters, all run,
    solver (with the residual backend actually used) and regrid settings, and the
    osmofilm version.

    Parameters
    ----------
    params : Parameters
        The point's parameters.
    settings : SweepSettings
        The sweep's run settings.

    Returns
    -------
    dict
        ``{"params": Parameters.as_dict(), "settings": SweepSettings.effective(),
        "osmofilm_version": str}``; JSON-serialisable.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.study.sweeps import point_key
    >>> key = point_key(osmofilm.Parameters(softness=1e2), osmofilm.SweepSettings())
    >>> sorted(key)
    ['osmofilm_version', 'params', 'settings']
    >>> key["params"]["softness"], key["settings"]["t_end"]
    (100.0, 40000000.0)
    >>> key["settings"]["solver"]["residual_backend"] in ("numpy", "numba")
    True
    """

    return {
        "params": params.as_dict(),
        "settings": settings.effective(),
        "osmofilm_version": version.__version__,
    }


def point_name(params: Parameters, settings: SweepSettings) -> str:
    """File name of a point: a hash of :func:`point_key`.

    Parameters
    ----------
    params : Parameters
        The point's parameters.
    settings : SweepSettings
        The sweep's run settings.

    Returns
    -------
    str
        ``"point-<16 hex digits>.nc"``: equal for equal parameters, settings,
        residual backend and osmofilm version, so that a restarted sweep finds
        the points it has already run.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.study.sweeps import point_name
    >>> settings = osmofilm.SweepSettings()
    >>> name = point_name(osmofilm.Parameters(softness=1e2), settings)
    >>> name.startswith("point-"), name.endswith(".nc"), len(name)
    (True, True, 25)
    >>> name == point_name(osmofilm.Parameters(softness=1e2), settings)
    True
    >>> name == point_name(osmofilm.Parameters(softness=1e3), settings)
    False
    """
    key = json.dumps(point_key(params, settings), sort_keys=True)
    return "point-" + hashlib.sha1(key.encode()).hexdigest()[:16] + ".nc"


def versions(backend: str | None = None) -> dict[str, str]:
    """Versions of the software a point ran with (numba only if it ran the residual).

    Parameters
    ----------
    backend : {'numpy', 'numba'}, optional
        The residual backend the point used; 'numba' adds numba's version.

    Returns
    -------
    dict
        ``{"osmofilm", "numpy", "scikit_sundae", "xarray"[, "numba"]: version
        string}`` (stored as ``version_*`` attributes of every point).

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.study.sweeps import versions
    >>> found = versions()
    >>> sorted(found)
    ['numpy', 'osmofilm', 'scikit_sundae', 'xarray']
    >>> found["osmofilm"] == osmofilm.__version__
    True
    """
    from importlib import metadata

    out = {"osmofilm": version.__version__, "numpy": np.__version__}
    for name, dist in (("scikit_sundae", "scikit-sundae"), ("xarray", "xarray")):
        try:
            out[name] = metadata.version(dist)
        except metadata.PackageNotFoundError:  # pragma: no cover
            out[name] = "unknown"
    if backend == "numba":
        import numba

        out["numba"] = numba.__version__
    return out


# -- one point ----------------------------------------------------------------------
def run_point(params: Parameters, settings: SweepSettings) -> xr.Dataset:
    """Run one point and reduce it to observables and final profiles (never raises).

    This is what a sweep's worker runs (in its own process) before writing the
    point's file; a failed simulation keeps the output reached, any other
    exception becomes a record with ``regime = 'failed'``.

    Parameters
    ----------
    params : Parameters
        The point's parameters.
    settings : SweepSettings
        Run settings (initial drop, domain, solver, regrid policy, ...).

    Returns
    -------
    xarray.Dataset
        Dims (sample_time, profile_x): the observables over ``sample_time``
        (units of T) ``front_position`` (L), ``contact_angle`` (h_a/L),
        ``ridge_height``, ``h_max`` (h_a), ``volume``, ``biomass`` (h_a L) and
        the osmotic pressure differences at the contact line (gamma_h h_a / L^2);
        the last profiles ``final_h``, ``final_xi``, ``final_phi``,
        ``final_osmotic_flux`` on the uniform ``profile_x`` (L).  Attributes
        ``speed``, ``speed_error`` (L/T), ``speed_steady``, ``regime``,
        ``status``, ``error``, ``t_final`` (T), ``steps``, ``regrids``,
        ``wall_time_s``, ``point_key``, ``param_*``, ``sweep_*``,
        ``residual_backend`` and ``version_*``.  A point that produced no
        data has these attributes only.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.study.sweeps import run_point
    >>> quick = osmofilm.SweepSettings(t_end=1e3, length=300, outputs=8,
    ...                                stop_when_arrested=False)
    >>> point = run_point(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6), quick)
    >>> point.attrs["status"], point.attrs["regime"]  # too short to fit a speed
    ('completed', 'undecided')
    >>> point.front_position.dims, point.sizes["profile_x"]
    (('sample_time',), 301)
    """

    started = time.perf_counter()
    try:
        out = _reduce(params, settings)
    except Exception as exc:  # a point must never take the sweep down
        out = _failure_record(
            params,
            settings,
            "error",
            f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}",
        )
    out.attrs["wall_time_s"] = time.perf_counter() - started
    return out


def _reduce(params: Parameters, settings: SweepSettings) -> xr.Dataset:
    """Simulate one point; keep observables over time and the final profiles."""

    error = ""
    try:
        policy = settings.regrid_policy()
        grid = policy.grid_for(settings.length, drop_radius(settings.h0max))
        ds = simulate(
            params,
            settings.t_end,
            initial=parabolic_drop(grid, params, h0max=settings.h0max),
            times=default_times(settings.t_end, settings.outputs),
            mesh=MeshSettings(settings.mesh, **policy.as_dict()),
            solver=settings.solver_settings(),
            stop=StopRules(when_arrested=settings.stop_when_arrested),
        )
    except SimulationError as exc:
        if isinstance(exc, KeyboardInterrupt):  # SimulationInterrupted: not a result
            raise
        ds, error = exc.dataset, str(exc)
    obs = observables(ds)
    fit = spreading_speed(obs)
    keep = [
        v
        for v in (
            "front_position",
            "contact_angle",
            "ridge_height",
            "h_max",
            "volume",
            "biomass",
            "osmotic_pressure_difference",
            "osmotic_pressure_entropic",
            "osmotic_pressure_interface",
        )
        if v in obs
    ]
    out = obs[keep].rename({"time": "sample_time"})
    x = uniform_grid(settings.length, settings.profile_spacing).nodes
    for name in ("h", "xi", "phi", "osmotic_flux"):
        out[f"final_{name}"] = (
            "profile_x",
            np.interp(x, ds.x.values, ds[name].values[-1]),
            {
                "long_name": f"{ds[name].attrs['long_name']} at the last time",
                "units": ds[name].attrs["units"],
            },
        )
    out = out.assign_coords(profile_x=("profile_x", x, {"long_name": "position", **cf_units("L")}))
    status = ds.attrs["status"]
    out.attrs.update(
        speed=fit.speed,
        speed_error=fit.error,
        speed_steady=int(fit.steady),
        regime=classify(obs) if not error else "failed",
        t_final=float(ds.time[-1]),
        steps=int(ds.attrs["stats_steps"]),
        regrids=int(ds.attrs["stats_regrids"]),
    )
    out.attrs.update(_point_attrs(params, settings, status, error))
    out.attrs["residual_backend"] = str(ds.attrs.get("solver_residual_backend", "numpy"))
    out.attrs.update(
        {f"version_{k}": v for k, v in versions(out.attrs["residual_backend"]).items()}
    )
    return out


def _worker(params_dict: dict, settings_dict: dict, path: str) -> None:
    """Entry point of a worker process: run one point and write its file."""

    params = Parameters(**params_dict)
    settings = SweepSettings(**settings_dict)
    try:
        result = run_point(params, settings)
    except KeyboardInterrupt:  # abandoned: no file, the parent records 'interrupted'
        os._exit(EXIT_INTERRUPTED)
    save(result, path)


def _point_attrs(params: Parameters, settings: SweepSettings, status: str, error: str) -> dict:

    attrs = {
        "status": status,
        "error": error,
        "osmofilm_version": version.__version__,
        "point_key": json.dumps(point_key(params, settings), sort_keys=True),
    }
    attrs.update(netcdf_attrs(params.as_dict(), prefix="param_"))
    attrs.update(netcdf_attrs(settings.effective(), prefix="sweep_"))
    attrs.update({f"version_{k}": v for k, v in versions().items()})
    return attrs


def _failure_record(
    params: Parameters, settings: SweepSettings, status: str, message: str
) -> xr.Dataset:
    """The stored result of a point that produced no data."""
    ds = xr.Dataset()
    ds.attrs.update(
        speed=float("nan"),
        speed_error=float("nan"),
        speed_steady=0,
        regime="failed",
        t_final=float("nan"),
        steps=0,
        regrids=0,
        wall_time_s=float("nan"),
    )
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


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    seconds = int(round(seconds))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


@dataclass
class _Progress:
    """Points done / running / failed and a wall-clock ETA.

    The ETA comes from the mean wall time of the points finished in this session:
    the pending points' share plus what the running ones still need (the mean
    less their elapsed time), spread over the workers.  On a terminal the line is
    a tqdm bar; in a log it is one line per change.
    """

    total: int
    workers: int = 1
    stream: object = field(default_factory=lambda: sys.stderr)
    enabled: bool = True
    durations: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self._bar = None
        self._last = None
        self.interactive = bool(getattr(self.stream, "isatty", lambda: False)())

    def finished(self, seconds: float) -> None:
        """Record the wall time of a point that finished in this session."""
        if math.isfinite(seconds) and seconds >= 0:
            self.durations.append(float(seconds))

    def eta(self, pending: int, running_elapsed) -> float:
        if not self.durations:
            return float("nan")
        mean = sum(self.durations) / len(self.durations)
        left = pending * mean + sum(max(mean - e, 0.0) for e in running_elapsed)
        return left / max(self.workers, 1)

    def text(self, done: int, running: int, failed: int, eta: float) -> str:
        return f"{done}/{self.total} done, {running} running, {failed} failed, ETA {_duration(eta)}"

    def show(
        self, done: int, running: int, failed: int, pending: int = 0, running_elapsed=()
    ) -> None:
        if not self.enabled:
            return
        eta = 0.0 if done >= self.total else self.eta(pending, list(running_elapsed))
        if self.interactive:
            from tqdm import tqdm

            if self._bar is None:
                self._bar = tqdm(
                    total=self.total,
                    initial=done,
                    file=self.stream,
                    desc="sweep",
                    dynamic_ncols=True,
                    leave=True,
                    bar_format="{desc} {bar} {postfix}",
                )
            self._bar.n = done
            self._bar.set_postfix_str(self.text(done, running, failed, eta), refresh=True)
            if done >= self.total:
                self.close()
            return
        key = (done, running, failed)
        if key == self._last:
            return
        self._last = key
        self.stream.write(f"sweep: {self.text(done, running, failed, eta)}\n")
        self.stream.flush()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


def _locked_store(store: Path):
    """An exclusive lock on ``store`` (``store/.lock``): a second sweep into the same
    folder fails at once instead of mixing its points with the running one's."""
    from filelock import FileLock, Timeout

    lock = FileLock(str(store / ".lock"))
    try:
        lock.acquire(timeout=0)
    except Timeout:
        raise ValueError(
            f"the sweep store {store} is in use by another sweep (lock "
            f"{store / '.lock'}); wait for it to finish or give another "
            f"store"
        ) from None
    return lock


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
    >>> import osmofilm
    >>> quick = osmofilm.SweepSettings(t_end=1e3, length=300, outputs=8,
    ...                                stop_when_arrested=False)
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
    lock = _locked_store(store)
    try:
        paths = {index: store / point_name(params, settings) for index, params in points}
        todo = [(i, p) for i, p in points if _needs_run(paths[i], retry_failed)]
        bar = _Progress(
            total=len(points),
            workers=workers if client is None else max(len(todo), 1),
            enabled=progress,
        )
        runner = _point_runner or _worker
        try:
            if todo:
                if client is not None:
                    _run_dask(client, todo, paths, settings, bar, len(points))
                else:
                    _run_local(runner, todo, paths, settings, workers, time_limit, bar, len(points))
        except KeyboardInterrupt:
            bar.close()
            done = sum(1 for i, _ in points if not _needs_run(paths[i], retry_failed))
            raise SweepInterrupted(store, done, len(points)) from None
        finally:
            bar.close()
        result = _combine(axes, points, paths, settings)

        save(result, store / "sweep.nc")
    finally:
        lock.release()
    return result


#: Exit code of a worker whose point was interrupted (it writes no file).
EXIT_INTERRUPTED = 130

#: Statuses of points that did not fail by themselves (killed from outside): a
#: restarted sweep runs them again.
INTERRUPTED = ("killed", "interrupted")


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


def _child(runner, params_dict, settings_dict, path) -> None:
    """A worker process: Ctrl-C goes to the parent, which ends the workers itself;
    SIGTERM kills it (the parent's SIGTERM handler is not inherited)."""

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    runner(params_dict, settings_dict, path)


def _run_local(runner, todo, paths, settings, workers, time_limit, bar, total) -> None:

    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    pending = list(todo)
    running: dict = {}
    failed = 0
    done = total - len(todo)

    def show():
        now = time.monotonic()
        bar.show(
            done,
            len(running),
            failed,
            pending=len(pending),
            running_elapsed=[now - r[2] for r in running.values()],
        )

    show()
    try:
        while pending or running:
            while pending and len(running) < workers:
                index, params = pending.pop(0)
                proc = ctx.Process(
                    target=_child,
                    args=(runner, params.as_dict(), settings.as_dict(), str(paths[index])),
                    daemon=True,
                )
                proc.start()
                running[index] = (proc, params, time.monotonic())
                show()
            time.sleep(0.05)
            for index in list(running):
                proc, params, started = running[index]
                over = time_limit is not None and time.monotonic() - started > time_limit
                if proc.is_alive() and not over:
                    continue
                if over and proc.is_alive():
                    proc.kill()
                    proc.join()
                    save(
                        _failure_record(
                            params,
                            settings,
                            "timeout",
                            f"killed after the time limit of {time_limit} s",
                        ),
                        paths[index],
                    )
                else:
                    proc.join()
                    if not paths[index].exists():
                        code = proc.exitcode
                        status = (
                            "killed"
                            if code is not None and code < 0
                            else "interrupted"
                            if code == EXIT_INTERRUPTED
                            else "crashed"
                        )
                        save(
                            _failure_record(
                                params,
                                settings,
                                status,
                                f"worker exited with code {code} without writing "
                                f"a result"
                                + (
                                    " (killed by a signal; a restarted sweep runs it again)"
                                    if status == "killed"
                                    else ""
                                ),
                            ),
                            paths[index],
                        )
                del running[index]
                done += 1
                if _needs_run(paths[index], retry_failed=True):
                    failed += 1  # failed, crashed, timed out or killed
                else:
                    bar.finished(time.monotonic() - started)
                show()
    finally:
        # Interrupted (or an error): start nothing more and end the running workers;
        # their points have no file, so a restarted sweep runs them again.
        for proc, _, _ in running.values():
            if proc.is_alive():
                proc.terminate()
        for proc, _, _ in running.values():
            proc.join(timeout=5)
            if proc.is_alive():
                proc.kill()
                proc.join()


def _run_dask(client, todo, paths, settings, bar, total) -> None:
    try:
        from dask.distributed import Client, as_completed
    except ImportError as exc:  # pragma: no cover - optional extra
        raise ImportError(
            "running a sweep on a cluster needs the 'dask' extra: pip install 'osmofilm[dask]'"
        ) from exc

    own = isinstance(client, str)
    if own:
        client = Client(client)
    started = time.monotonic()
    futures = {
        client.submit(run_point, params, settings, pure=False): index for index, params in todo
    }
    done, failed = total - len(todo), 0
    bar.show(done, len(futures), failed)
    try:
        for future in as_completed(futures):
            index = futures[future]
            try:
                ds = future.result()
            except Exception as exc:
                params = dict(todo)[index]
                ds = _failure_record(params, settings, "crashed", f"{type(exc).__name__}: {exc}")
            # The client process writes the point files: workers need no shared disk.
            save(ds, paths[index])
            done += 1
            if ds.attrs.get("regime") == "failed":
                failed += 1
            else:
                bar.finished(float(ds.attrs.get("wall_time_s", time.monotonic() - started)))
            left = total - done
            bar.show(
                done, left, failed, pending=0, running_elapsed=[time.monotonic() - started] * left
            )
    except KeyboardInterrupt:
        client.cancel(list(futures))  # pending and running tasks of this sweep
        raise
    finally:
        if own:
            client.close()


def _combine(axes: dict, points, paths, settings: SweepSettings) -> xr.Dataset:

    shape = tuple(v.size for v in axes.values())
    dims = tuple(axes)
    sample_times = default_times(settings.t_end, settings.outputs)
    profile_x = uniform_grid(settings.length, settings.profile_spacing).nodes
    scalars = {
        k: np.full(shape, np.nan) for k in ("speed", "speed_error", "t_final", "wall_time_s")
    }
    strings = {k: np.full(shape, "", dtype=object) for k in ("regime", "status", "error")}
    series, profiles, finals = {}, {}, {}
    for index, _params in points:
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
                ok = pos < sample_times.size
                ok[ok] &= np.isclose(
                    sample_times[pos[ok]], ds["sample_time"].values[ok], rtol=1e-9, atol=0
                )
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
    meta = {
        "speed": ("late-window front speed", "L/T"),
        "speed_error": ("uncertainty of the front speed", "L/T"),
        "t_final": ("time the run reached", "T"),
        "wall_time_s": ("wall time of the point", "s"),
    }
    for k, v in scalars.items():
        out[k] = (dims, v, {"long_name": meta[k][0], "units": meta[k][1]})
    for k, v in strings.items():
        out[k] = (
            dims,
            v.astype(str),
            {
                "long_name": {
                    "regime": "spreading, arrested, undecided or failed",
                    "status": "how the run ended",
                    "error": "error message of a failed point",
                }[k]
            },
        )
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

    for name in axes:
        out[name].attrs.update(
            long_name=f"swept parameter {name}", **cf_units(PARAMETER_INFO[name]["unit"].split()[0])
        )
    base = dict(points[0][1].as_dict())
    for name in axes:
        base.pop(name)
    out.attrs.update(
        title="osmofilm parameter sweep",
        Conventions="CF-1.8",
        osmofilm_version=version.__version__,
        swept=" ".join(axes),
    )
    out.attrs.update(netcdf_attrs(base, prefix="param_"))
    out.attrs.update(netcdf_attrs(settings.effective(), prefix="sweep_"))
    return out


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
    >>> import osmofilm
    >>> quick = osmofilm.SweepSettings(t_end=1e3, length=300, outputs=8,
    ...                                stop_when_arrested=False)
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
