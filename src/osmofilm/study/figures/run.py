"""The figure of a single run: profiles at six times and observables over time.

:func:`draw_run` is what ``osmofilm plot run.nc`` draws for a result with profiles,
:func:`draw_series` what it draws for observables without profiles (e.g. the
convergence runs in ``data/convergence``).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model.parameters import Scales, parameters_of
from ...model.physics import osmotic_flux
from ..analysis import geometry_of, observables
from .style import R_LABEL, T_LABEL, X_LABEL, pyplot

__all__ = ["draw_run", "draw_series", "axis_units"]


def axis_units(si: bool, geometry: str = "planar") -> dict:
    """Factor and axis label of each quantity a run's figure shows.

    Parameters
    ----------
    si : bool
        False: the model's scales (x / L, t / T, heights / h_a); True: SI units with
        the default calibration :class:`~osmofilm.model.parameters.Scales` (lengths
        in um, times in s).
    geometry : {'planar', 'radial'}
        'radial': the coordinate is the radius r, the front the colony radius and
        volumes are over the disc (h_a L^2, or um^3).

    Returns
    -------
    dict of str to (float, str)
        ``{"x", "t", "height", "psi", "flux", "volume", "front", "angle"}`` to
        (factor from the model's units, label).

    Raises
    ------
    ValueError
        An unknown ``geometry``.

    Examples
    --------
    >>> from osmofilm.study.figures.run import axis_units
    >>> axis_units(False)["x"]
    (1.0, 'x / L')
    >>> axis_units(False, "radial")["x"], axis_units(False, "radial")["volume"]
    ((1.0, 'r / L'), (1.0, 'volume / (h_a L²)'))
    >>> factor, label = axis_units(True)["height"]
    >>> round(factor, 6), label
    (0.1, 'height / µm')
    >>> factor, label = axis_units(True, "radial")["volume"]
    >>> round(factor, 4), label
    (0.35, 'volume / µm³')
    """
    if geometry not in ("planar", "radial"):
        raise ValueError(f"geometry must be one of 'planar', 'radial', got {geometry!r}")
    radial = geometry == "radial"
    coordinate = "r" if radial else "x"
    front = "colony radius r" if radial else "front position r"
    if not si:
        return {
            "x": (1.0, R_LABEL if radial else X_LABEL),
            "t": (1.0, T_LABEL),
            "height": (1.0, "height / h_a"),
            "psi": (1.0, "Psi / h_a"),
            "flux": (1.0, "j_o / (h_a/T)"),
            "volume": (1.0, "volume / (h_a L²)" if radial else "volume / (h_a L)"),
            "front": (1.0, f"{front} / L"),
            "angle": (1.0, "θ_h / (h_a/L)"),
        }
    s = Scales()
    um = 1e6
    if radial:
        volume = (s.height * s.length**2 * um**3, "volume / µm³")
    else:
        volume = (s.height * s.length * um**2, "volume / µm² (per unit width)")
    return {
        "x": (s.length * um, f"{coordinate} / µm"),
        "t": (s.time, "t / s"),
        "height": (s.height * um, "height / µm"),
        "psi": (s.height * um, "Psi / µm"),
        "flux": (s.height * um / s.time, "j_o / (µm/s)"),
        "volume": volume,
        "front": (s.length * um, f"{front} / µm"),
        "angle": (s.height / s.length, f"θ_h (slope dh/d{coordinate})"),
    }


def _params_title(ds) -> str:
    p = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    return (
        f"s = {p.get('softness', float('nan')):g}, g = {p.get('growth_rate', float('nan')):g}, "
        f"phi_eq = {p.get('phi_eq', float('nan')):g}"
    )


def draw_run(ds: xr.Dataset, si: bool = False):
    """A run with profiles over (time, x): a 2 x 3 panel figure.

    Film surface and substrate, biomass and osmotic flux at six times, then the
    front position, heights, and volume and biomass over time.

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` (or
        :func:`osmofilm.load <osmofilm.io.results.load>`); ``osmotic_flux`` is
        computed from ``pressure`` and ``phi`` where the file does not keep it.
    si : bool
        Axes in SI units (:func:`axis_units`) instead of the model's scales.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures.run import draw_run
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> fig = draw_run(ds)
    >>> len(fig.axes), fig.axes[1].get_title()
    (6, 'biomass Psi')
    >>> matplotlib.pyplot.close(fig)
    """

    plt = pyplot()
    u = axis_units(si, geometry_of(ds))
    fx, fh, fp, fj = u["x"][0], u["height"][0], u["psi"][0], u["flux"][0]
    obs = observables(ds)
    fig, axes = plt.subplots(2, 3, figsize=(15, 7.5))
    times = ds.time.values
    pick = np.unique(np.linspace(0, times.size - 1, 6).round().astype(int))
    r_max = np.nanmax(obs.front_position.values)
    xmax = min(float(ds.x[-1]), 1.3 * r_max + 50) if np.isfinite(r_max) else float(ds.x[-1])
    colours = plt.cm.viridis(np.linspace(0, 0.9, pick.size))
    if "osmotic_flux" in ds:
        j_o = ds.osmotic_flux.values
    else:  # files keep only the prognostic fields, phi and p by default
        j_o = osmotic_flux(ds.pressure.values, ds.phi.values, parameters_of(ds))
    x = ds.x.values * fx
    ft, t_unit = u["t"][0], u["t"][1].split(" / ")[-1]
    for c, k in zip(colours, pick):
        label = f"t = {times[k] * ft:.3g} {t_unit}"
        axes[0, 0].plot(x, (ds.h[k] + ds.xi[k]) * fh, color=c, label=label)
        axes[0, 0].plot(x, ds.xi[k] * fh, "--", color=c, lw=0.8)
        axes[0, 1].plot(x, ds.psi[k] * fp, color=c)
        axes[0, 2].plot(x, j_o[k] * fj, color=c)
    xlim = (0, xmax * fx)
    axes[0, 0].set(
        xlim=xlim,
        xlabel=u["x"][1],
        ylabel=u["height"][1],
        title="film surface h + xi (solid), substrate xi (dashed)",
    )
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].set(xlim=xlim, xlabel=u["x"][1], ylabel=u["psi"][1], title="biomass Psi")
    axes[0, 2].axhline(0, color="grey", lw=0.5)
    axes[0, 2].set(
        xlim=xlim, xlabel=u["x"][1], ylabel=u["flux"][1], title="osmotic flux into the film"
    )
    _flux_range(axes[0, 2], j_o[pick] * fj, times[pick], ds.x.values <= xmax, ft, t_unit)
    _time_panels(axes[1], obs, u, geometry_of(ds) == "radial")
    fig.suptitle(f"{_params_title(ds)} ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig


#: The flux panel's range is that of the profiles after this fraction of the run.
FLUX_RANGE_AFTER = 1e-2


def _flux_range(ax, flux, times, shown, ft, t_unit) -> None:
    """Set the flux panel's y range to that of the profiles at t >= FLUX_RANGE_AFTER *
    t_last (inside the x range shown), and say so when earlier ones are clipped.

    The first profiles carry the spike of the initial drop's relaxation (t = 0: about
    70 times the fluxes of the growing film), which would flatten every later curve.
    ``flux``: the drawn profiles, shape (K, N); ``times``: theirs (units of T);
    ``shown``: the nodes inside the x range; ``ft``, ``t_unit``: the time axis' factor
    and unit.
    """
    late = times >= FLUX_RANGE_AFTER * times[-1]
    if late.all() or not late.any():
        return
    values = flux[:, shown]
    lo, hi = float(values[late].min()), float(values[late].max())
    lo, hi = min(lo, 0.0), max(hi, 0.0)
    pad = 0.08 * (hi - lo) if hi > lo else 1.0
    if values[~late].min() < lo - pad or values[~late].max() > hi + pad:
        ax.set_ylim(lo - pad, hi + pad)
        first = float(times[late][0]) * ft
        ax.text(
            0.98,
            0.03,
            f"range of t ≥ {first:.3g} {t_unit}; earlier curves clipped",
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=7,
            color="0.3",
        )


def _time_panels(axes, obs, u, radial=False):
    """r(t); h_max and ridge height; V and int Psi, on log time axes (units ``u``);
    ``radial``: r is the colony radius and the integrals are over the disc."""
    ft = u["t"][0]
    t = obs.time.values
    late = t > 0
    tt = t[late] * ft
    axes[0].plot(tt, obs.front_position.values[late] * u["front"][0], "C0")
    axes[0].set(
        xscale="log",
        xlabel=u["t"][1],
        ylabel=u["front"][1],
        title=f"{'colony radius' if radial else 'front'} (inflection point of h)",
    )
    fh = u["height"][0]
    axes[1].plot(tt, obs.h_max.values[late] * fh, "C0", label="h_max")
    axes[1].plot(tt, obs.ridge_height.values[late] * fh, "C3", label="ridge height Δξ")
    axes[1].set(xscale="log", xlabel=u["t"][1], ylabel=u["height"][1], title="heights")
    axes[1].legend(fontsize=7)
    if "volume" in obs and "biomass" in obs:
        fv = u["volume"][0]
        dx = "dA" if radial else "dx"
        axes[2].plot(tt, obs.volume.values[late] * fv, "C0", label=f"V = ∫h {dx}")
        axes[2].plot(tt, obs.biomass.values[late] * fv, "C2", label=f"∫Psi {dx}")
        axes[2].set(
            xscale="log", xlabel=u["t"][1], ylabel=u["volume"][1], title="volume and biomass"
        )
        axes[2].legend(fontsize=7)
    elif "contact_angle" in obs:
        axes[2].plot(tt, obs.contact_angle.values[late] * u["angle"][0], "C1")
        axes[2].set(xscale="log", xlabel=u["t"][1], ylabel=u["angle"][1], title="contact angle")


def draw_series(ds: xr.Dataset, si: bool = False):
    """Observables over time without profiles (e.g. the convergence runs): r(t),
    h_max and ridge height, and volume and biomass (or the contact angle).

    Parameters
    ----------
    ds : xarray.Dataset
        Observables over ``time`` (:func:`osmofilm.observables
        <osmofilm.study.analysis.observables>`): ``front_position``, ``h_max``,
        ``ridge_height`` and ``volume`` and ``biomass`` or ``contact_angle``.
    si : bool
        Axes in SI units (:func:`axis_units`) instead of the model's scales.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures.run import draw_series
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> fig = draw_series(osmofilm.observables(ds))
    >>> [ax.get_title() for ax in fig.axes]
    ['front (inflection point of h)', 'heights', 'volume and biomass']
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    geometry = geometry_of(ds)
    _time_panels(axes, ds, axis_units(si, geometry), geometry == "radial")
    fig.suptitle(f"{_params_title(ds)} ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig
