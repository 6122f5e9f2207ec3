"""Fig. 4 for round colonies: the (s, g) phase diagram in radial geometry beside the planar one.

The same sweep in both geometries with equal settings (the default mesh on
[0, 2000], the h0max = 20 initial cap, stop when arrested), so
that a cell's change of regime, the ratio of the colony's dR/dt to the planar
front speed and the ratio of the arrested radius to the arrested planar front
are differences of geometry only.  :func:`phase_sweeps` runs both,
:func:`build` keeps them over a ``geometry`` dimension with the arrest boundary
g_c(s) of each geometry by continuation (:func:`osmofilm.run.boundaries.phase_boundary`
seeded in that geometry), :func:`draw` shows the two diagrams with both boundaries,
the speed ratio and the arrested-size ratio.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model.parameters import Parameters
from ...run.boundaries import phase_boundary
from ...run.config import Domain, MeshSettings, OutputSettings, RunConfig, StopRules
from ..domains import DEFAULT_DOMAIN, domain_attrs, domain_choice, with_domain
from ..sweeps import SweepSettings, sweep
from . import fig4, fig4_boundary
from .style import G_LABEL, REGIME_STYLE, S_LABEL, V_LABEL, edges, pyplot, regime_legend

__all__ = ["build", "draw", "phase_axes", "phase_settings", "phase_sweeps", "GEOMETRIES"]

NAME = "fig4-radial"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 4 (round colonies)"
DESCRIPTION = "(s, g) phase diagram of round colonies (radial geometry) against the planar one"

#: The geometries of the dataset, the radial one first (the planar one is the reference).
GEOMETRIES = ("radial", "planar")
#: Domain length (units of L) of both geometries.
LENGTH = 2000.0


#: The axes of the diagram: Fig. 4's own (the same cells in both geometries).
phase_axes = fig4.phase_axes


def phase_settings(quick: bool, geometry: str) -> SweepSettings:
    """The sweep settings of one geometry: the default mesh on [0, 2000].

    Parameters
    ----------
    quick : bool
        Runs to 3e7 (quick) or 1.5e8 (units of T).
    geometry : {'radial', 'planar'}
        The geometry of every point.

    Returns
    -------
    SweepSettings
        Equal in both geometries but for ``config.domain.geometry`` (so their
        points have different keys in a store).

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_radial import phase_settings
    >>> radial = phase_settings(True, "radial")
    >>> radial.t_end, radial.config.domain, radial.config.mesh.strategy
    (30000000.0, Domain(length=2000.0, geometry='radial'), 'auto')
    >>> phase_settings(True, "planar").config.mesh == radial.config.mesh
    True
    """
    return SweepSettings(
        t_end=3e7 if quick else 1.5e8,
        config=RunConfig(
            domain=Domain(LENGTH, geometry),
            mesh=MeshSettings(),
            output=OutputSettings(count=60),
            stop=StopRules(when_arrested=True),
        ),
    )


def phase_sweeps(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
):
    """Both geometries' sweeps over the same axes, on the named ``domain`` (its
    length the disc radius in radial geometry).

    Parameters
    ----------
    quick, store, workers, progress, domain, run_sweep :
        As for :func:`build`.

    Returns
    -------
    dict of str to xarray.Dataset
        ``{"radial": ..., "planar": ...}``, each a sweep result over
        (softness, growth_rate).

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_radial import phase_sweeps
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> sweeps = phase_sweeps(True, "store", run_sweep=synthetic_sweep)
    >>> sorted(sweeps), dict(sweeps["radial"].speed.sizes)
    (['planar', 'radial'], {'softness': 5, 'growth_rate': 5})
    >>> sweeps = phase_sweeps(True, "store", domain="centred-2000", run_sweep=synthetic_sweep)
    >>> sweeps["radial"].attrs["config_domain"]
    '{"length": 1000.0, "geometry": "radial"}'
    """
    softness, growth = phase_axes(quick)
    return {
        geometry: run_sweep(
            Parameters(),
            store=store,
            settings=with_domain(phase_settings(quick, geometry), domain),
            workers=workers,
            progress=progress,
            softness=softness,
            growth_rate=growth,
        )
        for geometry in GEOMETRIES
    }


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
    boundary=phase_boundary,
):
    """Run the diagram in both geometries and keep what the figure shows.

    Parameters
    ----------
    quick : bool
        5 x 5 points to t = 3e7 (minutes on 2 workers) instead of Fig. 4's 10 x 8
        to 1.5e8.
    store : path
        The sweeps' store folder (the points of both geometries).
    workers : int
        Local worker processes.
    progress : bool
        Show the sweeps' progress.
    domain : str
        A named domain choice of :data:`osmofilm.study.domains.DOMAINS` (its
        length is the disc radius of the round colonies).
    run_sweep : callable
        :func:`~osmofilm.study.sweeps.driver.sweep`, or a stand-in with its
        arguments such as :func:`~osmofilm.study.sweeps.synthetic.synthetic_sweep`.
    boundary : callable
        :func:`~osmofilm.run.boundaries.phase_boundary`, or a stand-in with its
        call ``boundary(softness, domain=Domain(...))`` returning
        ``growth_rate_critical``, ``front_critical`` and ``status`` over ``softness``.

    Returns
    -------
    xarray.Dataset
        Over (geometry, boundary_softness): ``growth_rate_critical`` (1/T, the default
        drop's boundary g_c: the last fold of the chain of stable sheets),
        ``front_critical`` (L) and ``boundary_status``.  Over (geometry, softness,
        growth_rate): ``speed``, ``speed_error`` (L/T; dR/dt of the colony radius in radial
        geometry), ``regime``, ``status``, ``t_final`` (T), ``front_final`` (L: the colony
        radius or the planar front); ``h`` (h_a) over (geometry, softness, growth_rate,
        profile_x); over (softness, growth_rate): ``speed_ratio`` (radial / planar, where
        both spread) and ``size_ratio`` (final radius / final planar front, where neither
        spreads: arrested or still undecided at ``t_final``). Attributes ``grid_geometry =
        'radial'``, ``reference_geometry = 'planar'``, ``config_domain_<geometry>`` (each
        sweep's domain block), ``domain`` and ``domain_description``.

    Examples
    --------
    >>> from osmofilm.study.figures import fig4_radial
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_boundary as flat
    >>> ds = fig4_radial.build(True, "store", run_sweep=synthetic_sweep, boundary=flat)
    >>> ds.geometry.values.tolist(), ds.h.dims
    (['radial', 'planar'], ('geometry', 'softness', 'growth_rate', 'profile_x'))
    >>> ds.growth_rate_critical.sel(geometry="radial").values[0]
    np.float64(1.1e-06)
    >>> ds.attrs["grid_geometry"], ds.attrs["config_domain_radial"]
    ('radial', '{"length": 2000.0, "geometry": "radial"}')
    """
    sweeps = phase_sweeps(quick, store, workers, progress, domain=domain, run_sweep=run_sweep)
    per_geometry = []
    for geometry in GEOMETRIES:
        sw = sweeps[geometry]
        part = xr.Dataset(
            coords={
                "softness": sw.softness,
                "growth_rate": sw.growth_rate,
                "profile_x": sw.profile_x,
            }
        )
        for var in ("speed", "speed_error", "regime", "status", "t_final"):
            part[var] = sw[var]
        part["front_final"] = sw.final_front_position
        part["h"] = sw.final_h
        per_geometry.append(part)
    ds = xr.concat(per_geometry, dim=xr.DataArray(list(GEOMETRIES), dims="geometry"))
    ds = ds.assign_coords(geometry=("geometry", list(GEOMETRIES)))
    regime = ds.regime.astype(str)
    radial, planar = (ds.sel(geometry=g, drop=True) for g in GEOMETRIES)
    r_regime, p_regime = (regime.sel(geometry=g, drop=True) for g in GEOMETRIES)
    both_spread = (r_regime == "spreading") & (p_regime == "spreading")
    neither_spreads = (r_regime != "spreading") & (p_regime != "spreading")
    ds["speed_ratio"] = (radial.speed / planar.speed).where(both_spread)
    ds["size_ratio"] = (radial.front_final / planar.front_final).where(neither_spreads)
    s_b = fig4_boundary.boundary_softness(quick)
    found = {g: boundary(s_b, domain=domain_choice(domain, g)) for g in GEOMETRIES}
    ds = ds.assign_coords(boundary_softness=("boundary_softness", s_b, {"units": "1"}))
    for var, unit in (("growth_rate_critical", "1/T"), ("front_critical", "L")):
        ds[var] = (
            ("geometry", "boundary_softness"),
            np.array([np.asarray(found[g][var].values, float) for g in GEOMETRIES]),
            {"units": unit},
        )
    ds["growth_rate_critical"].attrs["long_name"] = "g_c: boundary of the default drop"
    ds["boundary_status"] = (
        ("geometry", "boundary_softness"),
        np.array([np.asarray(found[g].status.values).astype(str) for g in GEOMETRIES]),
    )
    ds["speed_ratio"].attrs = {
        "long_name": "dR/dt of the colony / planar front speed",
        "units": "1",
    }
    ds["size_ratio"].attrs = {
        "long_name": "final colony radius / final planar front (neither spreading, at t_final)",
        "units": "1",
    }
    ds.attrs.update(
        grid_geometry="radial",
        reference_geometry="planar",
        **{f"config_domain_{g}": sweeps[g].attrs.get("config_domain", "") for g in GEOMETRIES},
        note="speed: late-window slope of the front position (L/T; dR/dt in radial "
        "geometry), meaningful where regime == 'spreading'",
        **domain_attrs(domain),
    )
    return ds


def _diagram(ax, ds, geometry, vmax):
    softness, growth = ds.softness.values, ds.growth_rate.values
    part = ds.sel(geometry=geometry)
    regime = part.regime.values.astype(str)
    v = np.where(regime == "spreading", part.speed.values, np.nan)
    im = ax.pcolormesh(
        edges(softness, True),
        edges(growth, True),
        v.T,
        shading="flat",
        cmap="Blues",
        vmin=0,
        vmax=vmax,
    )
    S, G = np.meshgrid(softness, growth)
    for name in ("arrested", "undecided", "failed"):
        sel = regime.T == name
        if sel.any():
            ax.plot(S[sel], G[sel], ms=7, **REGIME_STYLE[name])
    other = ds.regime.sel(geometry=[g for g in GEOMETRIES if g != geometry][0]).values.astype(str)
    changed = regime.T != other.T
    if changed.any():
        ax.plot(S[changed], G[changed], "o", ms=13, mfc="none", mec="C3", mew=1.5)
    ax.set(xscale="log", yscale="log", xlabel=S_LABEL, ylabel=G_LABEL)
    regime_legend(ax, regime[regime != "spreading"], loc="upper right", framealpha=0.9)
    if "growth_rate_critical" in ds:  # both boundaries: this geometry's solid
        for other_geometry in GEOMETRIES:
            gc = ds.growth_rate_critical.sel(geometry=other_geometry).values
            ok = np.isfinite(gc)
            ax.plot(
                ds.boundary_softness.values[ok],
                gc[ok],
                "-" if other_geometry == geometry else "--",
                color="C3" if other_geometry == "radial" else "k",
                lw=1.8,
                label=f"g_c(s), {other_geometry}",
            )
    return im


def draw(ds: xr.Dataset):
    """(a) the round colonies' diagram, (b) the planar one, (c) dR/dt over the planar
    speed, (d) final radius over the final planar front where neither spreads.

    Red rings in (a) and (b) mark cells whose regime differs between the geometries;
    the lines are the arrest boundaries g_c(s) by continuation (red: round
    colonies, black: planar films; solid the panel's own geometry).

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig4-radial file).

    Returns
    -------
    matplotlib.figure.Figure
        Four panels with two colour bars (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig4_radial
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_boundary as flat
    >>> fig = fig4_radial.draw(
    ...     fig4_radial.build(True, "store", run_sweep=synthetic_sweep, boundary=flat))
    >>> [ax.get_title()[:3] for ax in fig.axes if ax.get_title()]
    ['(a)', '(b)', '(c)', '(d)']
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(13, 10))
    regime = ds.regime.values.astype(str)
    spreading_speeds = np.where(regime == "spreading", ds.speed.values, np.nan)
    vmax = float(np.nanmax(spreading_speeds)) if np.isfinite(spreading_speeds).any() else 1.0
    for ax, geometry, title in (
        (axes[0, 0], "radial", "(a) round colonies: colour = dR/dt"),
        (axes[0, 1], "planar", "(b) planar films: colour = v"),
    ):
        im = _diagram(ax, ds, geometry, vmax)
        ax.set_title(title + " where spreading; red ring: regime differs", fontsize=10)
        fig.colorbar(im, ax=ax, label=V_LABEL)
    softness, growth = ds.softness.values, ds.growth_rate.values
    colours = plt.cm.plasma(np.linspace(0, 0.85, growth.size))
    for ax, var, title, ylabel in (
        (axes[1, 0], "speed_ratio", "(c) dR/dt / planar v (both spreading)", "speed ratio"),
        (axes[1, 1], "size_ratio", "(d) final R / planar front (neither spreading)", "size ratio"),
    ):
        values = ds[var].values
        for j, g in enumerate(growth):
            if np.isfinite(values[:, j]).any():
                ax.plot(softness, values[:, j], "o-", color=colours[j], label=f"g = {g:.2g}")
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set(xscale="log", xlabel=S_LABEL, ylabel=ylabel, title=title)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(
        f"Fig. 4 for round colonies ({ds.attrs.get('resolution', '')}): radial against planar, "
        "equal settings",
        y=1.0,
    )
    fig.tight_layout()
    return fig
