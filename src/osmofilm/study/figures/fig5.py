"""Fig. 5: the osmotic pressure difference and its parts across the contact line.

At g = 1.3e-6 films on several softnesses run until they arrest (or to t_end);
:func:`build` keeps the final profiles of Pi - Pi_s, its entropic and
interfacial parts, h and xi, and the wetting ridge's position; :func:`draw`
overlays them aligned on the wetting ridge, as the paper does.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...io.results import cf_units
from ...model import physics
from ...model.parameters import Parameters
from ...run.config import MeshSettings, OutputSettings, RunConfig, StopRules
from .. import analysis
from ..domains import DEFAULT_DOMAIN, describe_domain, with_domain
from ..sweeps import SweepSettings, sweep
from .style import DPI_LABEL, pyplot

__all__ = ["build", "draw", "GROWTH_RATE", "FULL_T_END", "QUICK_T_END"]

NAME = "fig5"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 5"
DESCRIPTION = "osmotic pressure difference and its parts across the contact line at g = 1.3e-6"

#: The growth rate of every run (units of 1/T).
GROWTH_RATE = 1.3e-6
#: Last time of the quick runs (units of T).
QUICK_T_END = 2e8
#: Last time of the full runs (units of T).  The film on s = 9000 (the paper's
#: stationary contact line) still creeps at t = 5e8 (the former t_end): its
#: front advances by shrinking steps (2.9, 2.0, 1.35 L per 6e7 T between 3e8
#: and 4.8e8, r = 426.6 at 4.8e8), so it ended 'undecided'.  Run on, it arrests
#: at r = 428.8: the arrest test (front within 1e-3 r over the last 2/3 of the
#: run) stops it at t ~ 2.2e9.  Every run stops once it arrests or its front
#: reaches the domain end, so the longer t_end costs only this one run.
FULL_T_END = 3e9


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
):
    """Run films at g = 1.3e-6 on several softnesses and keep their final pressure profiles.

    Parameters
    ----------
    quick : bool
        4 softnesses to t = QUICK_T_END (2e8) instead of 7 to FULL_T_END
        (the same mesh; every run stops once its front is stationary).
    store : path
        The sweep's store folder.
    workers : int
        Local worker processes.
    progress : bool
        Show the sweep's progress.
    domain : str
        A named domain choice of :mod:`osmofilm.study.domains`
        ('half-2000', the default, or 'centred-2000').
    run_sweep : callable
        :func:`~osmofilm.study.sweeps.driver.sweep`, or a stand-in with its
        arguments such as
        :func:`~osmofilm.study.sweeps.synthetic.synthetic_sweep`.

    Returns
    -------
    xarray.Dataset
        Over (softness, profile_x): ``osmotic_pressure_difference`` and its
        ``_entropic`` and ``_interface`` parts (gamma_h h_a / L^2), ``h`` and
        ``xi`` (h_a); over (softness): ``front_position`` and
        ``ridge_position`` (L), ``at_front`` (the difference at the front,
        gamma_h h_a / L^2), ``regime``; attributes ``growth_rate`` (1/T),
        ``domain`` and ``domain_description``.  Model-scale variables carry
        ``units = "1"`` and their ``scale`` (:func:`osmofilm.io.results.cf_units`).

    Examples
    --------
    >>> from osmofilm.study.figures import fig5
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> ds = fig5.build(True, "store", run_sweep=synthetic_sweep)
    >>> ds.osmotic_pressure_difference.dims, ds.attrs["growth_rate"]
    (('softness', 'profile_x'), 1.3e-06)
    >>> ds.ridge_position.dims, ds.attrs["domain"]
    (('softness',), 'half-2000')
    """
    softness = (
        np.array([1e2, 1e3, 9e3, 1e5]) if quick else np.array([1e1, 1e2, 1e3, 3e3, 9e3, 3e4, 1e5])
    )
    settings = SweepSettings(
        t_end=QUICK_T_END if quick else FULL_T_END,
        config=RunConfig(
            mesh=MeshSettings(),
            output=OutputSettings(count=60),
            stop=StopRules(when_arrested=True),
        ),
        profile_spacing=0.25,
    )
    settings = with_domain(settings, domain)
    p = Parameters(growth_rate=GROWTH_RATE)
    sw = run_sweep(
        p,
        store=store,
        settings=settings,
        workers=workers,
        progress=progress,
        softness=softness,
    )
    x = sw.profile_x.values
    # osmotic_pressure_parts works on plain arrays: the dims go back on afterwards.
    dims = ("softness", "profile_x")
    entropic = physics.osmotic_pressure_parts(0.0, sw.final_phi.values, p)[0]
    total = sw.final_osmotic_flux.values / p.osmotic_mobility
    ds = xr.Dataset(coords={"softness": sw.softness.values, "profile_x": x})
    ds["softness"].attrs = {"long_name": "softness s", "units": "1"}
    ds["profile_x"].attrs = {"long_name": "position", **cf_units("L")}
    pressure = cf_units("gamma_h h_a / L^2")
    parts = {
        "osmotic_pressure_difference": (total, "Pi - Pi_s (j_o / Q_o) at the last time"),
        "osmotic_pressure_entropic": (entropic, "entropic part of Pi - Pi_s at the last time"),
        "osmotic_pressure_interface": (
            total - entropic,
            "interfacial part of Pi - Pi_s at the last time",
        ),
    }
    for name, (values, long_name) in parts.items():
        ds[name] = (dims, values, {"long_name": long_name, **pressure})
    ds["h"] = (
        dims,
        sw.final_h.values,
        {"long_name": "film height at the last time", **cf_units("h_a")},
    )
    ds["xi"] = (
        dims,
        sw.final_xi.values,
        {"long_name": "substrate displacement at the last time", **cf_units("h_a")},
    )
    ridge = np.array([analysis.ridge(x, xi)[1] for xi in sw.final_xi.values])
    ds["ridge_position"] = (
        "softness",
        ridge,
        {"long_name": "wetting ridge (max of xi) at the last time", **cf_units("L")},
    )
    ds["front_position"] = (
        "softness",
        sw.final_front_position.values,
        {"long_name": "front position r (inflection point of h) at the last time", **cf_units("L")},
    )
    ds["at_front"] = (
        "softness",
        sw.final_osmotic_pressure_difference.values,
        {"long_name": "Pi - Pi_s at the contact line at the last time", **pressure},
    )
    ds["regime"] = (
        "softness",
        sw.regime.values,
        {"long_name": "spreading, arrested, undecided or failed"},
    )
    ds.attrs["growth_rate"] = GROWTH_RATE
    ds.attrs["domain"] = domain
    ds.attrs["domain_description"] = describe_domain(domain)
    ds.attrs["note"] = (
        f"g = {GROWTH_RATE:g}; profiles at the end of each run (arrest where reached), "
        f"t_end = {settings.t_end:g}"
    )
    return ds


def draw(ds: xr.Dataset):
    """Fig. 5: one panel per quantity: ΔΠ, its entropic and interfacial parts, and h,
    all softnesses overlaid and aligned on the wetting ridge (as in the paper);
    (a) has an inset around the contact line, one legend below the panels serves all four.

    Files without ``ridge_position`` (osmofilm 0.2 and before) are aligned on
    the front r instead, and the figure says so.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig5 file).

    Returns
    -------
    matplotlib.figure.Figure
        Four panels, an inset and a figure legend (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig5
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> fig = fig5.draw(fig5.build(True, "store", run_sweep=synthetic_sweep))
    >>> fig.axes[3].get_title()
    '(d) film height'
    >>> fig.axes[0].get_xlabel()
    '(x − x_ridge) / L'
    >>> matplotlib.pyplot.close(fig)
    """
    from matplotlib.lines import Line2D

    plt = pyplot()
    softness = ds.softness.values
    regime = ds.regime.values.astype(str)
    x = ds.profile_x.values
    on_ridge = "ridge_position" in ds
    anchor = ds.ridge_position.values if on_ridge else ds.front_position.values
    front = ds.front_position.values - anchor
    fig, axes = plt.subplots(1, 4, figsize=(22, 6.0))
    colours = plt.cm.viridis(np.linspace(0, 0.9, softness.size))
    quantities = [
        ("osmotic_pressure_difference", "(a) ΔΠ = Π − Π_s", "ΔΠ " + DPI_LABEL),
        ("osmotic_pressure_entropic", "(b) entropic part ΔΠ_entropic", "ΔΠ_entropic " + DPI_LABEL),
        (
            "osmotic_pressure_interface",
            "(c) interfacial part ΔΠ_interface",
            "ΔΠ_interface " + DPI_LABEL,
        ),
        ("h", "(d) film height", "h / h_a"),
    ]
    window = (-40.0, 20.0)
    zoom = (-4.0, 8.0)
    inset = axes[0].inset_axes([0.64, 0.3, 0.34, 0.6])
    xlabel = "(x − x_ridge) / L" if on_ridge else "(x − r) / L"
    for ax, (name, title, ylabel) in zip(axes, quantities):
        targets = [ax] + ([inset] if name == "osmotic_pressure_difference" else [])
        for k in range(softness.size):
            xs = x - float(anchor[k])
            y = ds[name].values[k]
            style = "-" if regime[k] == "spreading" else "--"
            for target in targets:
                target.plot(xs, y, style, color=colours[k], lw=1.4)
                # The front r (inflection point of h) on each curve.
                target.plot(
                    front[k], np.interp(front[k], xs, y), "o", color=colours[k], ms=4, mfc="white"
                )
        for target, (a, b) in zip(targets, (window, zoom)):
            lo, hi = np.inf, -np.inf
            for k in range(softness.size):
                xs = x - float(anchor[k])
                y = ds[name].values[k]
                sel = (xs >= a) & (xs <= b) & np.isfinite(y)
                if sel.any():
                    lo, hi = min(lo, y[sel].min()), max(hi, y[sel].max())
            if np.isfinite(lo):
                pad = 0.06 * ((hi - lo) or 1.0)
                target.set_ylim(lo - pad, hi + pad)
            target.set_xlim(a, b)
            target.axhline(0, color="grey", lw=0.5)
            target.axvline(0, color="grey", ls="--", lw=0.8)
            target.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
        ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    inset.set_title("around the contact line", fontsize=8)
    inset.tick_params(labelsize=7)
    handles = [
        Line2D(
            [],
            [],
            ls="-" if regime[k] == "spreading" else "--",
            color=colours[k],
            lw=1.4,
            label=f"s = {softness[k]:.3g} ({regime[k]})",
        )
        for k in range(softness.size)
    ]
    handles += [
        Line2D(
            [], [], ls="--", color="grey", lw=0.8, label="wetting ridge" if on_ridge else "front r"
        ),
        Line2D(
            [],
            [],
            ls="",
            marker="o",
            color="k",
            mfc="white",
            ms=4,
            label="front r (inflection of h)",
        ),
    ]
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=min(len(handles), 5),
        fontsize=9,
        frameon=False,
        title="all panels: softness (regime); solid: spreading, dashed: arrested/undecided",
        title_fontsize=9,
    )
    # Files of osmofilm 0.2 and before (data/fig5-*.nc) predate the attribute.
    g = ds.attrs.get("growth_rate", GROWTH_RATE)
    fig.suptitle(
        f"Fig. 5: osmotic pressure difference across the contact line, g = {float(g):.2g} "
        "(final profiles, aligned on the "
        + (
            "wetting ridge (max of ξ), grey dashed line)"
            if on_ridge
            else "front r: this file holds no ridge position)"
        )
    )
    fig.tight_layout(rect=(0, 0.14, 1, 1))
    return fig
