"""The paper's figures as named, documented studies.

Each scenario runs its simulations (through :func:`osmofilm.study.sweeps.sweep`, so
points are parallel, resumable and shared between scenarios with equal
settings), reduces them to the quantities the figure shows, and writes one
netCDF dataset ``<name>.nc``; :mod:`osmofilm.study.plot` draws the figure from it.
Every scenario has a ``quick`` resolution (minutes on 2 cores) and a ``full``
one (the paper's parameter ranges).
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from ..defaults import SCENARIO_OUT
from ..io.results import save
from ..model import physics
from ..model.parameters import Parameters, Scales
from ..run.config import MeshSettings
from ..run.driver import default_times, simulate
from ..study.analysis import classify, observables, spreading_speed
from ..study.sweeps import SweepSettings, sweep
from ..version import __version__

__all__ = ["SCENARIOS", "Scenario", "run_scenario", "fit_power_law"]


@dataclass(frozen=True)
class Scenario:
    """One of the paper's figures as a study: its name, what it shows and how to
    compute its dataset.

    The scenarios are the values of :data:`SCENARIOS`; run one with
    :func:`run_scenario` (or ``osmofilm scenario <name>``) and draw it with
    :func:`osmofilm.study.plot.plot_file`.

    Attributes
    ----------
    name : str
        Key in :data:`SCENARIOS` and stem of the output file (``fig2``, ``fig3``,
        ``fig4``, ``figS3``, ``fig5``, ``fig6``).
    figure : str
        The figures of the paper (and its SI) it reproduces, e.g. ``"Fig. 3, S2"``.
    description : str
        One line on what is computed.
    build : callable
        ``build(quick, out, workers, progress) -> xarray.Dataset``: runs the
        simulations (sweeps keep their points in ``out/store/quick`` or
        ``out/store/full``) and reduces them to the figure's quantities.

    Examples
    --------
    >>> from osmofilm.study.scenarios import SCENARIOS, Scenario
    >>> sorted(SCENARIOS)
    ['fig2', 'fig3', 'fig4', 'fig5', 'fig6', 'figS3']
    >>> fig3 = SCENARIOS["fig3"]
    >>> isinstance(fig3, Scenario), fig3.figure
    (True, 'Fig. 3, S2')
    >>> fig3.description
    'time evolution at s = 1e4 for g = 1.3e-6 (arrest) and g = 5.3e-6 (spreading)'
    """

    name: str
    figure: str
    description: str
    build: Callable[[bool, Path, int, bool], xr.Dataset]


def _store(out: Path, quick: bool) -> Path:
    return out / "store" / ("quick" if quick else "full")


def fit_power_law(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(exponent, prefactor) of the least-squares fit y = a x^b in log-log space.

    Used for the scaling regimes of the ridge height with softness (fig2).

    Parameters
    ----------
    x, y : numpy.ndarray, shape (K,)
        Samples; pairs with a non-finite or non-positive entry are left out.

    Returns
    -------
    tuple of float
        (b, a), in the units y / x^b; (NaN, NaN) with fewer than 2 usable pairs.

    Examples
    --------
    >>> import numpy as np
    >>> from osmofilm.study.scenarios import fit_power_law
    >>> s = np.array([1e1, 1e2, 1e3, np.nan, 0.0])  # the last two are left out
    >>> b, a = fit_power_law(s, 3.0 * s**0.5)
    >>> round(b, 6), round(a, 6)
    (0.5, 3.0)
    >>> fit_power_law(np.array([1.0]), np.array([2.0]))
    (nan, nan)
    """
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if np.count_nonzero(ok) < 2:
        return float("nan"), float("nan")
    b, loga = np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)
    return float(b), float(np.exp(loga))


# -- Fig. 2 and S1 -----------------------------------------------------------------
PASSIVE_REGIMES = {"rigid": (0.0, 1.0), "soft": (10.0, 1e4), "very_soft": (1e5, math.inf)}


def _fig2(quick: bool, out: Path, workers: int, progress: bool) -> xr.Dataset:
    softness = (
        np.array([1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7])
        if quick
        else np.logspace(-2, 7, 19)
    )
    settings = SweepSettings(
        t_end=1e7,
        h0max=100.0,
        fine_spacing=0.5 if quick else 0.25,
        stop_when_arrested=False,
        outputs=30,
    )
    sw = sweep(
        Parameters(growth_rate=0.0),
        store=_store(out, quick),
        settings=settings,
        workers=workers,
        progress=progress,
        softness=softness,
    )
    ds = xr.Dataset(coords={"softness": sw.softness, "profile_x": sw.profile_x})
    ds["ridge_height"] = sw.final_ridge_height
    ds["volume"] = sw.final_volume
    ds["volume_initial"] = sw.volume.isel(sample_time=0)
    ds["contact_angle"] = sw.final_contact_angle
    ds["h"] = sw.final_h
    ds["xi"] = sw.final_xi
    ds["status"] = sw.status
    s, ridge = sw.softness.values, ds["ridge_height"].values
    fits = {}
    for regime, (lo, hi) in PASSIVE_REGIMES.items():
        sel = (s >= lo) & (s <= hi)
        fits[regime] = fit_power_law(s[sel], ridge[sel])
        ds.attrs[f"exponent_{regime}"] = fits[regime][0]
        ds.attrs[f"prefactor_{regime}"] = fits[regime][1]
    # Transition softness: where neighbouring power laws cross.
    for a, b in (("rigid", "soft"), ("soft", "very_soft")):
        (ea, pa), (eb, pb) = fits[a], fits[b]
        ds.attrs[f"transition_{a}_{b}"] = (
            float(np.exp(np.log(pb / pa) / (ea - eb)))
            if np.isfinite(ea + eb) and ea != eb
            else float("nan")
        )
    ds.attrs["time"] = float(sw.sample_time[-1])
    ds.attrs["note"] = (
        "passive drops (g = 0), h0max = 100 on [0, 2000], observables at "
        "t = 1e7 (quasi-equilibrium); ridge height depends on the domain "
        "for s >~ 1e6"
    )
    return ds


# -- Fig. 3 and S2 -----------------------------------------------------------------
FIG3_TIMES = {
    "arrest": [0, 5.49e6, 1.37e7, 3.16e7, 4.44e8],
    "spread": [0, 1.3e6, 3.1e6, 1e7, 3e7, 5e7, 7e7, 9e7],
}


def _fig3(quick: bool, out: Path, workers: int, progress: bool) -> xr.Dataset:

    runs = {"arrest": 1.3e-6, "spread": 5.3e-6}
    t_end = {"arrest": 1e8 if quick else 4.44e8, "spread": 3e7 if quick else 9e7}
    ds = xr.Dataset()
    for name, g in runs.items():
        snaps = [t for t in FIG3_TIMES[name] if t <= t_end[name]]
        times = np.union1d(default_times(t_end[name], 60), snaps[1:])
        run = simulate(
            Parameters(softness=1e4, growth_rate=g),
            t_end[name],
            times=times,
            mesh=MeshSettings(fine_spacing=0.5 if quick else 0.25),
        )
        obs = observables(run)
        dim = f"time_{name}"
        for var in (
            "front_position",
            "volume",
            "biomass",
            "h_max",
            "ridge_height",
            "contact_angle",
        ):
            ds[f"{var}_{name}"] = (dim, obs[var].values, dict(obs[var].attrs))
        ds = ds.assign_coords({dim: (dim, obs.time.values, {"units": "T"})})
        snap = run.sel(time=snaps, method="nearest")
        xdim = f"x_{name}"
        ds = ds.assign_coords(
            {
                xdim: (xdim, run.x.values, {"units": "L"}),
                f"snapshot_{name}": (f"snapshot_{name}", snap.time.values),
            }
        )
        for var in ("h", "xi", "psi"):
            ds[f"{var}_{name}"] = (
                (f"snapshot_{name}", xdim),
                snap[var].values,
                dict(run[var].attrs),
            )
        fit = spreading_speed(obs)
        ds.attrs[f"regime_{name}"] = classify(obs)
        ds.attrs[f"speed_{name}"] = fit.speed
        ds.attrs[f"speed_error_{name}"] = fit.error
        ds.attrs[f"front_final_{name}"] = float(obs.front_position[-1])
        ds.attrs[f"h_max_final_{name}"] = float(obs.h_max[-1])
        ds.attrs[f"wall_time_s_{name}"] = float(run.attrs["stats_wall_time_s"])
        ds.attrs[f"steps_{name}"] = int(run.attrs["stats_steps"])
        ds.attrs[f"regrids_{name}"] = int(run.attrs["stats_regrids"])
    ds.attrs["note"] = "s = 1e4 from the h0max = 20 drop on [0, 2000]"
    return ds


# -- Fig. 4 and S3 -----------------------------------------------------------------
def _phase_axes():
    # The quick and the full diagram share the axes; they differ in how long they run.
    softness = np.logspace(-2, 7, 10)
    growth = np.array([5e-7, 1e-6, 1.3e-6, 2e-6, 3e-6, 5.3e-6, 8e-6, 1.2e-5])
    return softness, growth


def _phase_settings(quick: bool) -> SweepSettings:
    # Fine spacing 0.5 keeps 80 points affordable; its speeds are 0.4-0.9 % off the
    # converged ones in the s = 1e4 case (benchmarks/convergence/REPORT.md).  The full
    # diagram runs 5x longer to tell arrest from spreading.
    return SweepSettings(
        t_end=3e7 if quick else 1.5e8, fine_spacing=0.5, stop_when_arrested=True, outputs=60
    )


def _phase_sweep(quick, out, workers, progress):
    softness, growth = _phase_axes()
    return sweep(
        Parameters(),
        store=_store(out, quick),
        settings=_phase_settings(quick),
        workers=workers,
        progress=progress,
        softness=softness,
        growth_rate=growth,
    )


def _fig4(quick: bool, out: Path, workers: int, progress: bool) -> xr.Dataset:
    sw = _phase_sweep(quick, out, workers, progress)
    ds = xr.Dataset(
        coords={"softness": sw.softness, "growth_rate": sw.growth_rate, "profile_x": sw.profile_x}
    )
    for var in ("speed", "speed_error", "regime", "status", "t_final"):
        ds[var] = sw[var]
    ds["front_final"] = sw.final_front_position
    ds["osmotic_flux"] = sw.final_osmotic_flux
    ds["h"] = sw.final_h
    ds.attrs["note"] = (
        "speed: late-window slope of the front position (L/T), meaningful "
        "where regime == 'spreading'"
    )
    return ds


def _figS3(quick: bool, out: Path, workers: int, progress: bool) -> xr.Dataset:
    sw = _phase_sweep(quick, out, workers, progress)
    # "xi at the far end" is only the undisturbed level while the front is far
    # from it: take the last sample with the front in the inner 3/4 of the domain.
    length = _phase_settings(quick).length
    ridge = sw.ridge_height.values
    inner = np.isfinite(ridge) & (sw.front_position.values < 0.75 * length)
    last = inner.shape[-1] - 1 - np.argmax(inner[..., ::-1], axis=-1)
    picked = np.take_along_axis(ridge, last[..., None], axis=-1)[..., 0]
    picked = np.where(inner.any(axis=-1), picked, np.nan)
    when = np.where(inner.any(axis=-1), sw.sample_time.values[last], np.nan)
    dims = ("softness", "growth_rate")
    ds = xr.Dataset(
        {
            "ridge_height": (dims, picked, {"long_name": "wetting ridge height", "units": "h_a"}),
            "ridge_time": (dims, when, {"long_name": "time of that sample", "units": "T"}),
            "regime": sw.regime,
        },
        coords={"softness": sw.softness, "growth_rate": sw.growth_rate},
    )
    ds.attrs["note"] = (
        "wetting ridge height max(xi) - xi(2000) at the last sample with the "
        "front in the inner 3/4 of the domain"
    )
    return ds


# -- Fig. 5 ---------------------------------------------------------------------------
def _fig5(quick: bool, out: Path, workers: int, progress: bool) -> xr.Dataset:
    softness = (
        np.array([1e2, 1e3, 9e3, 1e5]) if quick else np.array([1e1, 1e2, 1e3, 3e3, 9e3, 3e4, 1e5])
    )
    settings = SweepSettings(
        t_end=2e8 if quick else 5e8,
        fine_spacing=0.5 if quick else 0.25,
        stop_when_arrested=True,
        outputs=60,
        profile_spacing=0.25,
    )
    sw = sweep(
        Parameters(growth_rate=1.3e-6),
        store=_store(out, quick),
        settings=settings,
        workers=workers,
        progress=progress,
        softness=softness,
    )
    p = Parameters(growth_rate=1.3e-6)
    phi = sw.final_phi
    entropic, _ = physics.osmotic_pressure_parts(0.0, phi, p)
    total = sw.final_osmotic_flux / p.osmotic_mobility
    ds = xr.Dataset(coords={"softness": sw.softness, "profile_x": sw.profile_x})
    ds["osmotic_pressure_difference"] = total
    ds["osmotic_pressure_entropic"] = entropic
    ds["osmotic_pressure_interface"] = total - entropic
    ds["h"] = sw.final_h
    ds["front_position"] = sw.final_front_position
    ds["at_front"] = sw.final_osmotic_pressure_difference
    ds["regime"] = sw.regime
    ds.attrs["note"] = "g = 1.3e-6; profiles at the end of each run (arrest where reached)"
    return ds


# -- Fig. 6 ---------------------------------------------------------------------------
#: G' at phi_eq = 0.5 (Pa) of the plotted paths (one common reference).
HYDROGEL_REF = {"fixed_phi_eq": 1e4, "linear": 1e4, "power_3": 1e4}
HYDROGEL_REF_SCAN = (2e3, 5e3, 1e4, 2e4, 5e4)

HYDROGEL_PATHS = {
    "fixed_phi_eq": "G' varied at phi_eq = 0.5 (PAA, cross-linker)",
    "linear": "G' proportional to phi_eq (PAA concentration)",
    "power_3": "G' proportional to phi_eq^3 (agar)",
}


def _fig6(quick: bool, out: Path, workers: int, progress: bool) -> xr.Dataset:
    # Integer powers of ten, so that the phi_eq = 0.5 row is shared with fig4.
    phi_eq = np.array([0.3, 0.4, 0.5, 0.6, 0.7])
    softness = np.logspace(2, 5, 4) if quick else np.logspace(1, 6, 6)
    settings = _phase_settings(quick)
    sw = sweep(
        Parameters(growth_rate=5.3e-6),
        store=_store(out, quick),
        settings=settings,
        workers=workers,
        progress=progress,
        phi_eq=phi_eq,
        softness=softness,
    )
    scales = Scales()
    speed = sw.speed.where(sw.regime == "spreading")
    ds = xr.Dataset(coords={"phi_eq": sw.phi_eq, "softness": sw.softness})
    ds["speed"] = speed
    ds["regime"] = sw.regime
    ds["shear_modulus"] = (
        "softness",
        scales.shear_modulus(sw.softness.values),
        {"units": "Pa", "long_name": "G' = (s G') / s"},
    )
    ds["speed_si"] = speed * scales.velocity * 1e6 * 60
    ds["speed_si"].attrs = {"units": "um/min", "long_name": "spreading speed"}
    # The three hydrogel paths through the (phi_eq, G') plane, G'_ref = 5 kPa at phi_eq = 0.5.
    # Each hydrogel path passes through G'_ref at phi_eq = 0.5.  Where it lies
    # decides the trend (the speed depends strongly on G' only on soft gels,
    # G' <~ 2e4 Pa, while phi_eq always slows spreading), so the trend of every
    # path is tabulated for several G'_ref; the plotted paths use HYDROGEL_REF.
    phi_ref = 0.5
    phi_path = np.linspace(phi_eq.min(), phi_eq.max(), 41)
    log_s = np.log10(sw.softness.values)
    table = ds["speed_si"].values  # (phi_eq, softness)
    moduli_range = scales.shear_modulus(np.array([softness.max(), softness.min()]))

    def path(name, g_ref):
        if name == "fixed_phi_eq":
            span = np.geomspace(
                max(g_ref / 30, moduli_range[0]), min(g_ref * 30, moduli_range[1]), 41
            )
            return np.full_like(phi_path, phi_ref), span
        exponent = {"linear": 1.0, "power_3": 3.0}[name]
        return phi_path, g_ref * (phi_path / phi_ref) ** exponent

    ds = ds.assign_coords(path_point=np.arange(41))
    for name in HYDROGEL_PATHS:
        for g_ref in HYDROGEL_REF_SCAN:
            phis, moduli = path(name, g_ref)
            v = _bilinear(phi_eq, log_s, table, phis, np.log10(scales.softness(moduli)))
            finite = np.isfinite(v)
            ds.attrs[f"trend_{name}_at_{g_ref:.0f}Pa"] = _trend(moduli[finite], v[finite])
        phis, moduli = path(name, HYDROGEL_REF[name])
        v = _bilinear(phi_eq, log_s, table, phis, np.log10(scales.softness(moduli)))
        ds[f"{name}_modulus"] = ("path_point", moduli, {"units": "Pa"})
        ds[f"{name}_phi_eq"] = ("path_point", phis)
        ds[f"{name}_speed"] = (
            "path_point",
            v,
            {"units": "um/min", "long_name": HYDROGEL_PATHS[name]},
        )
        finite = np.isfinite(v)
        ds.attrs[f"trend_{name}"] = _trend(moduli[finite], v[finite])
        ds.attrs[f"reference_modulus_{name}"] = HYDROGEL_REF[name]
    ds.attrs["calibration"] = (
        f"s G' = {scales.softness_modulus:.3g} Pa, L/T = {scales.velocity * 1e3:.3g} mm/s (paper)"
    )
    ds.attrs["note"] = "g = 5.3e-6; speed only where the film spreads"
    return ds


def _bilinear(xs, ys, table, x, y):
    """Bilinear interpolation of table[i, j] at (xs[i], ys[j]); NaN outside or on NaN cells."""
    from scipy.interpolate import RegularGridInterpolator

    f = RegularGridInterpolator((xs, ys), table, bounds_error=False, fill_value=np.nan)
    return f(np.column_stack([x, y]))


def _trend(x: np.ndarray, v: np.ndarray) -> str:
    """'rising', 'falling' or 'non-monotonic' (an interior maximum beyond 2 %)."""
    if v.size < 3:
        return "undetermined"
    order = np.argsort(x)
    v = v[order]
    k = int(np.argmax(v))
    if 0 < k < v.size - 1 and v[k] > 1.02 * max(v[0], v[-1]):
        return "non-monotonic"
    return "rising" if v[-1] > v[0] else "falling"


#: The scenarios by name (fig2, fig3, fig4, figS3, fig5, fig6), see :class:`Scenario`.
SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in [
        Scenario(
            "fig2",
            "Fig. 2, S1",
            "passive equilibria: profiles, ridge height and volume vs s "
            "with fitted exponents per regime",
            _fig2,
        ),
        Scenario(
            "fig3",
            "Fig. 3, S2",
            "time evolution at s = 1e4 for g = 1.3e-6 (arrest) and g = 5.3e-6 (spreading)",
            _fig3,
        ),
        Scenario(
            "fig4", "Fig. 4", "(s, g) phase diagram of the spreading speed; v(s); j_o(x)", _fig4
        ),
        Scenario(
            "figS3",
            "Fig. S3",
            "ridge height of active films vs s and g (shares fig4's runs)",
            _figS3,
        ),
        Scenario(
            "fig5",
            "Fig. 5",
            "osmotic pressure difference and its parts across the contact line at g = 1.3e-6",
            _fig5,
        ),
        Scenario(
            "fig6",
            "Fig. 6",
            "(phi_eq, s) phase diagram at g = 5.3e-6, mapped to G'; three hydrogel scenarios",
            _fig6,
        ),
    ]
}


def run_scenario(
    name: str, quick: bool = True, out=SCENARIO_OUT, workers: int = 2, progress: bool = True
) -> tuple[xr.Dataset, Path]:
    """Run scenario ``name`` and write ``out/<name>-<quick|full>.nc``; returns (dataset, path).

    Sweeps keep their points in ``out/store/<quick|full>``, so an interrupted
    scenario resumes and scenarios with equal settings share runs (fig4 and
    figS3 share all of them).  ``quick`` takes minutes on 2 cores; ``full``
    covers the paper's parameter ranges and takes far longer.

    Parameters
    ----------
    name : str
        A key of :data:`SCENARIOS`: 'fig2', 'fig3', 'fig4', 'figS3', 'fig5' or
        'fig6'.
    quick : bool
        The quick resolution (shorter runs and, for most scenarios, fewer points
        or a coarser fine spacing) instead of the full one.
    out : path
        Output folder (default ``osmofilm-scenarios``).
    workers : int
        Local worker processes of the sweeps.
    progress : bool
        Show the sweeps' progress on stderr.

    Returns
    -------
    dataset : xarray.Dataset
        The figure's data, in the model's units (lengths L, heights h_a, times
        T, speeds L/T, pressures gamma_h h_a / L^2), with attributes
        ``scenario``, ``figure``, ``description``, ``resolution``,
        ``osmofilm_version`` and ``Conventions``:

        - fig2: over (softness): ``ridge_height``, ``volume``,
          ``volume_initial``, ``contact_angle``, ``status``; ``h``, ``xi`` over
          (softness, profile_x); fitted ``exponent_<regime>``,
          ``prefactor_<regime>`` and ``transition_*`` attributes;
        - fig3: for each run ``<r>`` in (arrest, spread): ``front_position_<r>``,
          ``volume_<r>``, ``biomass_<r>``, ``h_max_<r>``, ``ridge_height_<r>``,
          ``contact_angle_<r>`` over ``time_<r>``; ``h_<r>``, ``xi_<r>``,
          ``psi_<r>`` over (``snapshot_<r>``, ``x_<r>``); ``regime_<r>``,
          ``speed_<r>``, ... attributes;
        - fig4: over (softness, growth_rate): ``speed``, ``speed_error``,
          ``regime``, ``status``, ``t_final``, ``front_final``; ``osmotic_flux``
          and ``h`` over (softness, growth_rate, profile_x);
        - figS3: over (softness, growth_rate): ``ridge_height``, ``ridge_time``,
          ``regime``;
        - fig5: over (softness, profile_x): ``osmotic_pressure_difference`` and
          its ``_entropic`` and ``_interface`` parts, ``h``; over (softness):
          ``front_position``, ``at_front``, ``regime``;
        - fig6: over (phi_eq, softness): ``speed``, ``speed_si`` (um/min),
          ``regime``; ``shear_modulus`` (Pa) over (softness); the hydrogel paths
          ``<path>_modulus``, ``<path>_phi_eq``, ``<path>_speed`` over
          (path_point) and ``trend_*`` attributes.
    path : pathlib.Path
        The file written, ``out/<name>-<quick|full>.nc``.

    Raises
    ------
    ValueError
        Unknown ``name`` (with the nearest known one).

    Examples
    --------
    Running a scenario takes minutes even when quick, so only the call is shown
    (skipped here); a misspelt name fails at once:

    >>> from osmofilm.study.scenarios import run_scenario
    >>> ds, path = run_scenario("fig2", quick=True, workers=2)  # doctest: +SKIP
    >>> try:
    ...     run_scenario("Fig3")
    ... except ValueError as exc:
    ...     print(str(exc).split(" (")[0])
    unknown scenario 'Fig3'; did you mean 'fig3'?
    """

    if name not in SCENARIOS:
        close = difflib.get_close_matches(name, SCENARIOS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(f"unknown scenario {name!r}{hint} (known: {', '.join(SCENARIOS)})")
    scenario = SCENARIOS[name]
    out = Path(out)
    ds = scenario.build(quick, out, workers, progress)
    ds.attrs.update(
        scenario=name,
        figure=scenario.figure,
        description=scenario.description,
        resolution="quick" if quick else "full",
        osmofilm_version=__version__,
        Conventions="CF-1.8",
    )
    path = save(ds, out / f"{name}-{'quick' if quick else 'full'}.nc")
    return ds, path
