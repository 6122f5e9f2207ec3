"""Combining the points of a sweep into one Dataset over the swept axes."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ... import version
from ...io.results import cf_units, netcdf_attrs
from ...model.grid import uniform_grid
from ...model.parameters import PARAMETER_INFO, Parameters
from ...run.driver import default_times
from .settings import SweepSettings

__all__ = ["combine"]

#: Attributes of a point kept as variables over the axes: (long_name, units).
SCALARS = {
    "speed": ("late-window front speed", "L/T"),
    "speed_error": ("uncertainty of the front speed", "L/T"),
    "t_final": ("time the run reached", "T"),
    "wall_time_s": ("wall time of the point", "s"),
}
STRINGS = {
    "regime": "spreading, arrested, undecided or failed",
    "status": "how the run ended",
    "error": "error message of a failed point",
}
#: The evidence of :func:`osmofilm.verdict` (points of a sweep with
#: ``SweepSettings.verdict``), kept as variables over the axes: (long_name, units).
VERDICT_SCALARS = {
    "verdict_front": ("the run's last front position", "L"),
    "verdict_speed": ("the run's late front speed", "L/T"),
    "verdict_decelerating": ("1 where the front slows down over the late window", "1"),
    "verdict_steady_front": ("front of the steady state Newton converged to", "L"),
    "verdict_steady_leading_growth_rate": ("its leading growth rate", "1/T"),
    "verdict_steady_residual": ("Newton's scaled residual norm there", "1"),
    "verdict_front_speed": ("speed of the travelling front at (s, g)", "L/T"),
}
VERDICT_STRINGS = {
    "regime_source": "what decided the class: time stepping or steady solver",
    "verdict_stepped": "the class from time stepping alone",
    "verdict_reason": "the rule of osmofilm.verdict that decided",
    "verdict_steady_stability": "stability of the steady state: stable, unstable, marginal",
    "verdict_steady_error": "why the steady solve failed",
    "verdict_front_error": "why the travelling front failed",
}


def _row(ds: xr.Dataset, sample_times: np.ndarray, verdicts: bool = False) -> xr.Dataset:
    """One point as scalars, its series on the sweep's sample times and its profiles."""

    row = xr.Dataset()
    scalars = {**SCALARS, **VERDICT_SCALARS} if verdicts else SCALARS
    strings = {**STRINGS, **VERDICT_STRINGS} if verdicts else STRINGS
    for k in scalars:
        row[k] = float(ds.attrs.get(k, np.nan))
    for k in strings:
        row[k] = str(ds.attrs.get(k, ""))
    series = [n for n in ds.data_vars if ds[n].dims == ("sample_time",)]
    for name in series:
        attrs = dict(ds[name].attrs)
        attrs["long_name"] = attrs.get("long_name", name) + " at the end of the run"
        # The last sample: a run that stopped early ends between output times, so
        # it is not on the sample times below.
        last = float(ds[name].values[-1]) if ds[name].size else np.nan
        row[f"final_{name}"] = ((), last, attrs)
    if series and ds.sizes["sample_time"]:
        # Runs that stopped early hold fewer samples; align on the time values.
        aligned = ds[series].reindex(
            sample_time=sample_times, method="nearest", tolerance=1e-9 * sample_times
        )
        row = row.merge(aligned.drop_vars("sample_time"))
    profiles = [n for n in ds.data_vars if ds[n].dims == ("profile_x",)]
    return row.merge(ds[profiles].drop_vars("profile_x", errors="ignore"))


def _nested(rows: list, shape: tuple) -> list:
    if len(shape) == 1:
        return rows
    step = len(rows) // shape[0]
    return [_nested(rows[i * step : (i + 1) * step], shape[1:]) for i in range(shape[0])]


def combine(
    axes: dict, records: list, settings: SweepSettings, base_params: Parameters
) -> xr.Dataset:
    """The points of a sweep as one Dataset over the swept axes.

    Parameters
    ----------
    axes : dict of str to numpy.ndarray
        The swept parameters and their values, in the order of the dims.
    records : list of xarray.Dataset
        The points' records (:func:`~osmofilm.study.sweeps.point.run_point` or
        :func:`~osmofilm.study.sweeps.point.failure_record`), in the order of
        ``itertools.product`` over ``axes`` (the last axis fastest).
    settings : SweepSettings
        The sweep's run settings (they give ``sample_time`` and ``profile_x``).
    base_params : Parameters
        The parameters not swept (stored as ``param_*`` attributes).

    Returns
    -------
    xarray.Dataset
        The layout :func:`~osmofilm.study.sweeps.driver.sweep` returns: over the
        axes ``speed``, ``speed_error`` (L/T), ``t_final`` (T), ``wall_time_s``
        (s), ``regime``, ``status``, ``error`` and ``final_<observable>`` (the
        last sample of each run); with ``settings.verdict`` also ``regime_source``
        and the evidence of :func:`osmofilm.verdict
        <osmofilm.study.analysis.verdict>` (:data:`VERDICT_SCALARS`,
        :data:`VERDICT_STRINGS`); over (axes..., sample_time) every observable,
        NaN where a run had stopped; over (axes..., profile_x) the final
        profiles.  Points without data (failed) are NaN throughout.

    Examples
    --------
    A point that ran (two samples of a front) and one that failed:

    >>> import xarray as xr
    >>> from osmofilm.study.sweeps.combine import combine
    >>> settings = osmofilm.SweepSettings(
    ...     t_end=1e3,
    ...     config=osmofilm.RunConfig(
    ...         domain=osmofilm.Domain(10),
    ...         output=osmofilm.OutputSettings(count=4),
    ...         stop=osmofilm.StopRules(when_arrested=True),
    ...     ),
    ... )
    >>> t = osmofilm.default_times(1e3, 4)[:2]
    >>> ran = xr.Dataset({"front_position": ("sample_time", [50.0, 51.0], {"units": "L"})},
    ...                  coords={"sample_time": t},
    ...                  attrs={"regime": "undecided", "status": "completed", "speed": 0.1})
    >>> failed = xr.Dataset(attrs={"regime": "failed", "status": "timeout"})
    >>> sw = combine({"softness": np.array([1e2, 1e4])}, [ran, failed], settings,
    ...              osmofilm.Parameters())
    >>> sw.front_position.dims, sw.status.values.tolist()
    (('softness', 'sample_time'), ['completed', 'timeout'])
    >>> sw.final_front_position.values.tolist(), sw.speed.values.tolist()
    ([51.0, nan], [0.1, nan])
    """

    shape = tuple(v.size for v in axes.values())
    sample_times = default_times(settings.t_end, settings.outputs)
    profile_x = uniform_grid(settings.length, settings.profile_spacing).nodes
    rows = [_row(ds, sample_times, settings.verdict) for ds in records]
    out = xr.combine_nested(_nested(rows, shape), concat_dim=list(axes), combine_attrs="override")
    out = out.assign_coords(
        sample_time=("sample_time", sample_times, {"units": "T", "long_name": "time"}),
        profile_x=("profile_x", profile_x, {"units": "L", "long_name": "position"}),
    )
    for name, values in axes.items():
        attrs = dict(
            long_name=f"swept parameter {name}",
            **cf_units(PARAMETER_INFO[name]["unit"].split()[0]),
        )
        out = out.assign_coords({name: (name, values, attrs)})
    out = out.transpose(*axes, ...)
    verdicts = settings.verdict
    scalars = {**SCALARS, **VERDICT_SCALARS} if verdicts else SCALARS
    strings = {**STRINGS, **VERDICT_STRINGS} if verdicts else STRINGS
    for k, (long_name, units) in scalars.items():
        out[k].attrs = {"long_name": long_name, "units": units}
    for k, long_name in strings.items():
        out[k] = out[k].astype(str)
        out[k].attrs = {"long_name": long_name}
    base = dict(base_params.as_dict())
    for name in axes:
        base.pop(name)
    out.attrs = dict(
        title="osmofilm parameter sweep",
        Conventions="CF-1.8",
        osmofilm_version=version.__version__,
        swept=" ".join(axes),
    )
    out.attrs.update(netcdf_attrs(base, prefix="param_"))
    out.attrs.update(settings.attrs())
    return out
