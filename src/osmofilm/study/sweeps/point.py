"""One point of a sweep: run its simulation and reduce it to observables and final profiles.

:func:`run_point` never raises for a failed point: what it returns (or
:func:`failure_record` for a point that produced nothing) is the record the
store keeps.  :func:`worker` is what a local worker process runs.
"""

from __future__ import annotations

import json
import os
import time
import traceback

import numpy as np
import xarray as xr

from ... import version
from ...io.results import cf_units, netcdf_attrs, save
from ...model.grid import uniform_grid
from ...model.parameters import Parameters
from ...run.driver import SimulationError, simulate
from ..analysis import classify, observables, spreading_speed, verdict
from .settings import SweepSettings
from .store import point_key, versions

__all__ = ["run_point", "worker", "failure_record", "EXIT_INTERRUPTED"]

#: Exit code of a worker whose point was interrupted (it writes no file).
EXIT_INTERRUPTED = 130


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
        ``residual_backend`` and ``version_*``; with ``settings.verdict``,
        ``regime`` is that of :func:`osmofilm.verdict
        <osmofilm.study.analysis.verdict>` from the run's last state, and its
        evidence is kept as ``verdict_*`` (:meth:`Verdict.as_attrs
        <osmofilm.study.analysis.Verdict.as_attrs>`; ``regime_source`` =
        ``verdict_source``).  A point that produced no data has these attributes
        only.

    Examples
    --------
    >>> from osmofilm.study.sweeps.point import run_point
    >>> quick = osmofilm.SweepSettings(
    ...     t_end=1e3,
    ...     config=osmofilm.RunConfig(
    ...         domain=osmofilm.Domain(300),
    ...         output=osmofilm.OutputSettings(count=8),
    ...         stop=osmofilm.StopRules(when_arrested=False),
    ...     ),
    ... )
    >>> point = run_point(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6), quick)
    >>> point.attrs["status"], point.attrs["regime"]  # too short to fit a speed
    ('completed', 'undecided')
    >>> point.front_position.dims, point.sizes["profile_x"]
    (('sample_time',), 301)
    >>> point.final_h.attrs["units"], point.final_h.attrs["scale"].split(" ")[0]
    ('1', 'h_a')
    """

    started = time.perf_counter()
    try:
        out = _reduce(params, settings)
    except Exception as exc:  # a point must never take the sweep down
        out = failure_record(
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
        ds = simulate(params, settings.t_end, config=settings.run_config(), model=settings.model)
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
                # the model scale travels with units "1" (io.results.cf_units)
                **{k: ds[name].attrs[k] for k in ("units", "scale") if k in ds[name].attrs},
            },
        )
    out = out.assign_coords(profile_x=("profile_x", x, {"long_name": "position", **cf_units("L")}))
    status = ds.attrs["status"]
    regime = classify(obs)
    if settings.verdict and not error:
        judged = verdict(ds, params)
        regime = judged.regime
        out.attrs.update(judged.as_attrs())
        out.attrs["regime_source"] = judged.source
    out.attrs.update(
        speed=fit.speed,
        speed_error=fit.error,
        speed_steady=int(fit.steady),
        regime=regime if not error else "failed",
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


def worker(params_dict: dict, settings_dict: dict, path: str) -> None:
    """What a local worker process runs: :func:`run_point`, then write its file.

    Interrupted (``SimulationInterrupted``, Ctrl-C), the process exits with
    :data:`EXIT_INTERRUPTED` and writes no file, so a restarted sweep runs the
    point again.

    Parameters
    ----------
    params_dict : dict
        ``Parameters.as_dict()`` of the point (plain values cross the process
        boundary).
    settings_dict : dict
        ``SweepSettings.as_dict()`` of the sweep.
    path : str
        The point's file in the store, written atomically.

    Examples
    --------
    >>> from osmofilm.study.sweeps.point import worker
    >>> quick = osmofilm.SweepSettings(
    ...     t_end=1e3,
    ...     config=osmofilm.RunConfig(
    ...         domain=osmofilm.Domain(300),
    ...         output=osmofilm.OutputSettings(count=8),
    ...         stop=osmofilm.StopRules(when_arrested=False),
    ...     ),
    ... )
    >>> worker(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6).as_dict(),
    ...        quick.as_dict(), "point.nc")
    >>> osmofilm.load("point.nc").attrs["status"]
    'completed'
    """

    params = Parameters(**params_dict)
    settings = SweepSettings.from_dict(settings_dict)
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
    attrs.update(settings.attrs())
    attrs.update({f"version_{k}": v for k, v in versions().items()})
    return attrs


def failure_record(
    params: Parameters, settings: SweepSettings, status: str, message: str
) -> xr.Dataset:
    """The stored record of a point that produced no data.

    Parameters
    ----------
    params : Parameters
        The point's parameters.
    settings : SweepSettings
        The sweep's run settings.
    status : str
        How the point ended, e.g. 'error', 'timeout', 'crashed', 'killed',
        'interrupted'.
    message : str
        What went wrong (the record's ``error``).

    Returns
    -------
    xarray.Dataset
        No variables; the attributes of :func:`run_point` with
        ``regime = 'failed'``, NaN speed and times, zero counts.

    Examples
    --------
    >>> from osmofilm.study.sweeps.point import failure_record
    >>> record = failure_record(osmofilm.Parameters(), osmofilm.SweepSettings(), "timeout",
    ...                         "killed after the time limit of 60 s")
    >>> record.attrs["regime"], record.attrs["status"], len(record.data_vars)
    ('failed', 'timeout', 0)
    """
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
