"""The figure of a single run: profiles at six times and observables over time.

:func:`draw_run` is what ``osmofilm plot run.nc`` draws for a result with profiles,
:func:`draw_series` what it draws for observables without profiles (e.g. the
convergence runs in ``data/convergence``).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model.parameters import parameters_of
from ...model.physics import osmotic_flux
from ..analysis import observables
from .style import T_LABEL, X_LABEL, pyplot

__all__ = ["draw_run", "draw_series"]


def _params_title(ds) -> str:
    p = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    return (
        f"s = {p.get('softness', float('nan')):g}, g = {p.get('growth_rate', float('nan')):g}, "
        f"phi_eq = {p.get('phi_eq', float('nan')):g}"
    )


def draw_run(ds: xr.Dataset):
    """A run with profiles over (time, x): a 2 x 3 panel figure.

    Film surface and substrate, biomass and osmotic flux at six times, then the
    front position, heights, and volume and biomass over time.

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` (or
        :func:`osmofilm.load <osmofilm.io.results.load>`); ``osmotic_flux`` is
        computed from ``pressure`` and ``phi`` where the file does not keep it.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import osmofilm
    >>> from osmofilm.study.figures.run import draw_run
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300)
    >>> fig = draw_run(ds)
    >>> len(fig.axes), fig.axes[1].get_title()
    (6, 'biomass Psi')
    >>> matplotlib.pyplot.close(fig)
    """

    plt = pyplot()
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
    for c, k in zip(colours, pick):
        axes[0, 0].plot(ds.x, ds.h[k] + ds.xi[k], color=c, label=f"t = {times[k]:.3g}")
        axes[0, 0].plot(ds.x, ds.xi[k], "--", color=c, lw=0.8)
        axes[0, 1].plot(ds.x, ds.psi[k], color=c)
        axes[0, 2].plot(ds.x, j_o[k], color=c)
    axes[0, 0].set(
        xlim=(0, xmax),
        xlabel=X_LABEL,
        ylabel="height / h_a",
        title="film surface h + xi (solid), substrate xi (dashed)",
    )
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].set(xlim=(0, xmax), xlabel=X_LABEL, ylabel="Psi / h_a", title="biomass Psi")
    axes[0, 2].axhline(0, color="grey", lw=0.5)
    axes[0, 2].set(
        xlim=(0, xmax), xlabel=X_LABEL, ylabel="j_o / (h_a/T)", title="osmotic flux into the film"
    )
    _time_panels(axes[1], obs)
    fig.suptitle(f"{_params_title(ds)} ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig


def _time_panels(axes, obs):
    """r(t); h_max and ridge height; V and int Psi, on log time axes."""
    t = obs.time.values
    late = t > 0
    axes[0].plot(t[late], obs.front_position.values[late], "C0")
    axes[0].set(
        xscale="log",
        xlabel=T_LABEL,
        ylabel="front position r / L",
        title="front (inflection point of h)",
    )
    axes[1].plot(t[late], obs.h_max.values[late], "C0", label="h_max")
    axes[1].plot(t[late], obs.ridge_height.values[late], "C3", label="ridge height Δξ")
    axes[1].set(xscale="log", xlabel=T_LABEL, ylabel="height / h_a", title="heights")
    axes[1].legend(fontsize=7)
    if "volume" in obs and "biomass" in obs:
        axes[2].plot(t[late], obs.volume.values[late], "C0", label="V = ∫h dx")
        axes[2].plot(t[late], obs.biomass.values[late], "C2", label="∫Psi dx")
        axes[2].set(
            xscale="log", xlabel=T_LABEL, ylabel="volume / (h_a L)", title="volume and biomass"
        )
        axes[2].legend(fontsize=7)
    elif "contact_angle" in obs:
        axes[2].plot(t[late], obs.contact_angle.values[late], "C1")
        axes[2].set(xscale="log", xlabel=T_LABEL, ylabel="θ_h / (h_a/L)", title="contact angle")


def draw_series(ds: xr.Dataset):
    """Observables over time without profiles (e.g. the convergence runs): r(t),
    h_max and ridge height, and volume and biomass (or the contact angle).

    Parameters
    ----------
    ds : xarray.Dataset
        Observables over ``time`` (:func:`osmofilm.observables
        <osmofilm.study.analysis.observables>`): ``front_position``, ``h_max``,
        ``ridge_height`` and ``volume`` and ``biomass`` or ``contact_angle``.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import osmofilm
    >>> from osmofilm.study.figures.run import draw_series
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300)
    >>> fig = draw_series(osmofilm.observables(ds))
    >>> [ax.get_title() for ax in fig.axes]
    ['front (inflection point of h)', 'heights', 'volume and biomass']
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    _time_panels(axes, ds)
    fig.suptitle(f"{_params_title(ds)} ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig
