"""Made-up sweep results with the layout of real ones, for trying figures without simulations.

:func:`synthetic_sweep` takes the arguments of :func:`~osmofilm.study.sweeps.driver.sweep`
and returns, at once, what a sweep over the same axes would (through the same
:func:`~osmofilm.study.sweeps.combine.combine`), with every point's observables
and profiles made up from simple formulas instead of a simulation.  The
figures' builders accept it in place of ``sweep``; the tests use it to check
them.
"""

from __future__ import annotations

import itertools

import numpy as np
import xarray as xr

from ...model.grid import uniform_grid
from ...model.parameters import Parameters
from ...run.driver import default_times
from ..analysis import classify, spreading_speed
from .combine import combine
from .settings import SweepSettings

__all__ = [
    "synthetic_boundary",
    "synthetic_cases",
    "synthetic_speed_curve",
    "synthetic_sweep",
    "synthetic_point",
]

#: Below this growth rate (units of 1/T) a made-up film is arrested, on any substrate.
ARREST_GROWTH = 1e-6


def synthetic_point(params: Parameters, settings: SweepSettings) -> xr.Dataset:
    """A made-up point record with the variables and attributes of a real one.

    The front starts at x = 50 and moves at ``v = 10 (g - ARREST_GROWTH) /
    (1 + s / 1e4)`` where that is positive (else it stays: arrested); heights,
    angles and pressures follow simple formulas in s and g; the final profiles
    are a cap of height ``h_max`` ending at the final front.  ``regime``,
    ``speed`` and ``speed_error`` are those of
    :func:`~osmofilm.study.analysis.classify` and
    :func:`~osmofilm.study.analysis.spreading_speed` on the made-up front.

    Parameters
    ----------
    params : Parameters
        The point's parameters (only ``softness``, ``growth_rate`` and
        ``phi_eq`` enter the formulas).
    settings : SweepSettings
        Sample times (``t_end``, ``outputs``) and the profile grid (``length``,
        ``profile_spacing``).

    Returns
    -------
    xarray.Dataset
        The layout of :func:`~osmofilm.study.sweeps.point.run_point`: series
        over ``sample_time`` (T), profiles over ``profile_x`` (L), attributes
        ``speed``, ``speed_error``, ``regime``, ``status`` ('completed'),
        ``error``, ``t_final``, ``wall_time_s`` (0).

    Examples
    --------
    >>> from osmofilm.study.sweeps.synthetic import synthetic_point
    >>> settings = osmofilm.SweepSettings(t_end=1e7)
    >>> point = synthetic_point(osmofilm.Parameters(softness=1.0, growth_rate=5.3e-6), settings)
    >>> point.attrs["regime"], round(point.attrs["speed"], 8)
    ('spreading', 4.3e-05)
    >>> synthetic_point(osmofilm.Parameters(growth_rate=5e-7), settings).attrs["regime"]
    'arrested'
    """

    s, g, phi = params.softness, params.growth_rate, params.phi_eq
    t = default_times(settings.t_end, settings.outputs)
    x = uniform_grid(settings.length, settings.profile_spacing).nodes
    v = 10.0 * max(g - ARREST_GROWTH, 0.0) / (1.0 + s / 1e4)
    r = np.minimum(50.0 + v * t, 0.9 * settings.length)
    h_max = 20.0 + 1e6 * g
    ridge = 0.2 * s / (1.0 + s) * np.sqrt(1.0 + s) / (1.0 + s / 1e5)
    dpi = -((1.0 + s) ** -0.5) * (1.0 - phi) * np.ones_like(t)
    series = {
        "front_position": (r, "L"),
        "contact_angle": (0.77 / (1.0 + 1e-3 * v * t), "h_a/L"),
        "ridge_height": (ridge * np.ones_like(t), "h_a"),
        "h_max": (h_max * np.ones_like(t), "h_a"),
        "volume": (h_max * r, "h_a L"),
        "biomass": (0.1 * h_max * r, "h_a L"),
        "osmotic_pressure_difference": (dpi, "gamma_h h_a / L^2"),
        "osmotic_pressure_entropic": (0.5 * dpi, "gamma_h h_a / L^2"),
        "osmotic_pressure_interface": (0.5 * dpi, "gamma_h h_a / L^2"),
    }
    cap = np.clip(1.0 - (x / r[-1]) ** 2, 0.0, None)
    profiles = {
        "final_h": (1.0 + (h_max - 1.0) * cap, "h_a"),
        "final_xi": (ridge * np.exp(-(((x - r[-1]) / 5.0) ** 2)), "h_a"),
        "final_phi": (phi + 0.1 * cap, "1"),
        "final_osmotic_flux": (1e-6 * np.gradient(cap, x), "h_a/T"),
    }
    ds = xr.Dataset(
        {
            **{
                k: ("sample_time", v_, {"long_name": k, "units": u})
                for k, (v_, u) in series.items()
            },
            **{
                k: ("profile_x", v_, {"long_name": k, "units": u})
                for k, (v_, u) in profiles.items()
            },
        },
        coords={"sample_time": t, "profile_x": x},
    )
    obs = ds[["front_position"]].rename(sample_time="time")
    fit = spreading_speed(obs)
    ds.attrs.update(
        speed=fit.speed,
        speed_error=fit.error,
        regime=classify(obs),
        status="completed",
        error="",
        t_final=float(t[-1]),
        wall_time_s=0.0,
    )
    return ds


def synthetic_sweep(
    base_params: Parameters | None = None,
    *,
    settings: SweepSettings | None = None,
    store=None,
    workers=None,
    progress=None,
    **axes,
) -> xr.Dataset:
    """What :func:`~osmofilm.study.sweeps.driver.sweep` would return, made up at once.

    Takes the arguments of ``sweep`` (``store``, ``workers`` and ``progress``
    are ignored: nothing runs, nothing is written) and combines one
    :func:`synthetic_point` per point of the grid spanned by ``axes``.

    Parameters
    ----------
    base_params : Parameters, optional
        Values of the parameters that are not swept.
    settings : SweepSettings, optional
        Run settings (sample times, profile grid).
    store, workers, progress :
        Ignored.
    **axes : sequence of float
        Swept parameters by name.

    Returns
    -------
    xarray.Dataset
        The layout of ``sweep``'s result (dims: the axes, ``sample_time``,
        ``profile_x``).

    Examples
    --------
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> sw = synthetic_sweep(osmofilm.Parameters(), softness=[1e-2, 1e4],
    ...                      growth_rate=[5e-7, 5.3e-6])
    >>> sw.speed.dims, sw.final_h.dims
    (('softness', 'growth_rate'), ('softness', 'growth_rate', 'profile_x'))
    >>> sw.regime.values.tolist()
    [['arrested', 'spreading'], ['arrested', 'spreading']]
    """

    base_params = base_params or Parameters()
    settings = settings or SweepSettings()
    axes = {name: np.atleast_1d(np.asarray(v, dtype=float)) for name, v in axes.items()}
    records = [
        synthetic_point(base_params.replace(**dict(zip(axes, map(float, values)))), settings)
        for values in itertools.product(*axes.values())
    ]
    return combine(axes, records, settings, base_params)


def synthetic_boundary(softness, domain=None, workers: int = 1) -> xr.Dataset:
    """A made-up phase boundary with the variables of
    :func:`~osmofilm.run.boundaries.phase_boundary`'s: g_c = ``ARREST_GROWTH`` on
    planar films and 1.1 times it for round colonies (``domain.geometry ==
    'radial'``), g_arrest_max equal to it and g_front 2 % below (a bistable band),
    caps of 500 L at every fold; three folds (max, min, max) below s = 3e4 and
    above 1e5, one between (two cusps).  ``workers`` is accepted and unused.

    Examples
    --------
    >>> from osmofilm.study.sweeps.synthetic import synthetic_boundary
    >>> synthetic_boundary([1.0, 1e4]).growth_rate_critical.values.tolist()
    [1e-06, 1e-06]
    >>> synthetic_boundary([1.0, 5e4]).fold_type.values.tolist()
    [['max', 'min', 'max'], ['max', '', '']]
    """
    radial = domain is not None and domain.geometry == "radial"
    s = np.asarray(softness, float)
    n = s.size
    g_c = ARREST_GROWTH * (1.1 if radial else 1.0)
    s_shape = (s < 3e4) | (s > 1e5)
    folds = np.where(s_shape[:, None], g_c * np.array([1.0, 0.97, 0.99]), np.nan)
    folds[~s_shape, 0] = g_c
    kinds = np.where(np.isfinite(folds), np.array(["max", "min", "max"]), "")
    return xr.Dataset(
        {
            "growth_rate_critical": ("softness", np.full(n, g_c)),
            "growth_rate_arrest_max": ("softness", np.full(n, g_c)),
            "growth_rate_front_stops": ("softness", np.full(n, 0.98 * g_c)),
            "front_critical": ("softness", np.full(n, 500.0)),
            "front_arrest_max": ("softness", np.full(n, 500.0)),
            "band": ("softness", ["bistable"] * n),
            "status": ("softness", ["ok"] * n),
            "growth_rate_fold": (("softness", "fold"), folds),
            "front_fold": (("softness", "fold"), np.where(np.isfinite(folds), 500.0, np.nan)),
            "fold_type": (("softness", "fold"), kinds),
        },
        coords={"softness": s, "fold": np.arange(3)},
    )


def synthetic_speed_curve(growth_rate: float, softness) -> xr.Dataset:
    """A made-up v(s) with the variables of :func:`~osmofilm.run.continuation.speed_curve`:
    v = 10 g at every softness, status 'reached'.

    Examples
    --------
    >>> from osmofilm.study.sweeps.synthetic import synthetic_speed_curve
    >>> synthetic_speed_curve(1e-6, [1.0, 1e2]).speed.values.round(12).tolist()
    [1e-05, 1e-05]
    """
    speed = np.full(len(softness), 10.0 * growth_rate)
    curve = xr.Dataset(
        {"speed": ("softness", speed)}, coords={"softness": np.asarray(softness, float)}
    )
    return curve.assign_attrs(status="reached")


_SHORT_RUN: list = []


def synthetic_cases(quick: bool, store=None, workers: int = 1, progress: bool = False, **kwargs):
    """The fig4-cases dataset with one short real run standing in for every case.

    Takes the arguments of :func:`osmofilm.study.figures.fig4_cases.build` (its
    ``runner`` and ``steady`` excepted) and returns its dataset in about a
    second: the run (s = 1e3, g = 6e-6, t = 10 on [0, 200]) is made once per
    process, every case is 'undecided' and none is sent to the steady solver.

    Examples
    --------
    >>> from osmofilm.study.sweeps.synthetic import synthetic_cases
    >>> ds = synthetic_cases(True)
    >>> ds.sizes["case"], sorted(set(ds.regime.values.ravel().tolist()))
    (8, ['undecided'])
    """
    from ...run.config import Domain, OutputSettings
    from ...run.driver import simulate
    from ..figures import fig4_cases

    def runner(params, t_end, config):
        if not _SHORT_RUN:
            short = config.replace(domain=Domain(200), output=OutputSettings(count=4))
            _SHORT_RUN.append(
                simulate(Parameters(softness=1e3, growth_rate=6e-6), 10.0, config=short)
            )
        return _SHORT_RUN[0]

    return fig4_cases.build(quick, None, 1, False, runner=runner, **kwargs)
