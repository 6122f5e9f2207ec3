"""Fig. 5: the osmotic pressure difference and its parts across the contact line.

At g = 1.3e-6 films on several softnesses run until they arrest (or to t_end);
:func:`build` keeps the final profiles of Pi - Pi_s, its entropic and
interfacial parts and h, :func:`draw` overlays them aligned on the front.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model import physics
from ...model.parameters import Parameters
from ...run.config import MeshSettings, OutputSettings, RunConfig, StopRules
from ..sweeps import SweepSettings, sweep
from .style import DPI_LABEL, pyplot

__all__ = ["build", "draw", "GROWTH_RATE"]

NAME = "fig5"
FIGURE = "Fig. 5"
DESCRIPTION = "osmotic pressure difference and its parts across the contact line at g = 1.3e-6"

#: The growth rate of every run (units of 1/T).
GROWTH_RATE = 1.3e-6


def build(quick: bool, store, workers: int = 2, progress: bool = True, *, run_sweep=sweep):
    """Run films at g = 1.3e-6 on several softnesses and keep their final pressure profiles.

    Parameters
    ----------
    quick : bool
        4 softnesses to t = 2e8 instead of 7 to 5e8 (the same mesh).
    store : path
        The sweep's store folder.
    workers : int
        Local worker processes.
    progress : bool
        Show the sweep's progress.
    run_sweep : callable
        :func:`~osmofilm.study.sweeps.driver.sweep`, or a stand-in with its
        arguments such as
        :func:`~osmofilm.study.sweeps.synthetic.synthetic_sweep`.

    Returns
    -------
    xarray.Dataset
        Over (softness, profile_x): ``osmotic_pressure_difference`` and its
        ``_entropic`` and ``_interface`` parts (gamma_h h_a / L^2), ``h``
        (h_a); over (softness): ``front_position`` (L), ``at_front`` (the
        difference at the front), ``regime``; attribute ``growth_rate`` (1/T).

    Examples
    --------
    >>> from osmofilm.study.figures import fig5
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> ds = fig5.build(True, "store", run_sweep=synthetic_sweep)
    >>> ds.osmotic_pressure_difference.dims, ds.attrs["growth_rate"]
    (('softness', 'profile_x'), 1.3e-06)
    """
    softness = (
        np.array([1e2, 1e3, 9e3, 1e5]) if quick else np.array([1e1, 1e2, 1e3, 3e3, 9e3, 3e4, 1e5])
    )
    settings = SweepSettings(
        t_end=2e8 if quick else 5e8,
        config=RunConfig(
            mesh=MeshSettings(),
            output=OutputSettings(count=60),
            stop=StopRules(when_arrested=True),
        ),
        profile_spacing=0.25,
    )
    p = Parameters(growth_rate=GROWTH_RATE)
    sw = run_sweep(
        p,
        store=store,
        settings=settings,
        workers=workers,
        progress=progress,
        softness=softness,
    )
    # osmotic_pressure_parts works on plain arrays: the dims go back on afterwards.
    entropic = sw.final_phi.copy(data=physics.osmotic_pressure_parts(0.0, sw.final_phi, p)[0])
    total = sw.final_osmotic_flux / p.osmotic_mobility
    ds = xr.Dataset(coords={"softness": sw.softness, "profile_x": sw.profile_x})
    units = "gamma_h h_a / L^2"
    parts = {
        "osmotic_pressure_difference": (total, "Pi - Pi_s (j_o / Q_o) at the last time"),
        "osmotic_pressure_entropic": (entropic, "entropic part of Pi - Pi_s at the last time"),
        "osmotic_pressure_interface": (
            total - entropic,
            "interfacial part of Pi - Pi_s at the last time",
        ),
    }
    for name, (values, long_name) in parts.items():
        ds[name] = values.assign_attrs(long_name=long_name, units=units)
    ds["h"] = sw.final_h
    ds["front_position"] = sw.final_front_position
    ds["at_front"] = sw.final_osmotic_pressure_difference
    ds["regime"] = sw.regime
    ds.attrs["growth_rate"] = GROWTH_RATE
    ds.attrs["note"] = (
        f"g = {GROWTH_RATE:g}; profiles at the end of each run (arrest where reached)"
    )
    return ds


def draw(ds: xr.Dataset):
    """Fig. 5: one panel per quantity: ΔΠ, its entropic and interfacial parts, and h,
    all softnesses overlaid and aligned on the front r (the scenario data hold no
    ridge position); (a) has an inset around the contact line.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig5 file).

    Returns
    -------
    matplotlib.figure.Figure
        Four panels and an inset (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig5
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> fig = fig5.draw(fig5.build(True, "store", run_sweep=synthetic_sweep))
    >>> fig.axes[3].get_title()
    '(d) film height'
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    softness = ds.softness.values
    regime = ds.regime.values.astype(str)
    x = ds.profile_x.values
    fig, axes = plt.subplots(1, 4, figsize=(22, 5.4))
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
    for ax, (name, title, ylabel) in zip(axes, quantities):
        targets = [ax] + ([inset] if name == "osmotic_pressure_difference" else [])
        for k in range(softness.size):
            xs = x - float(ds.front_position.values[k])
            y = ds[name].values[k]
            style = "-" if regime[k] == "spreading" else "--"
            for target in targets:
                target.plot(
                    xs,
                    y,
                    style,
                    color=colours[k],
                    lw=1.4,
                    label=f"s = {softness[k]:.3g} ({regime[k]})",
                )
        for target, (a, b) in zip(targets, (window, zoom)):
            lo, hi = np.inf, -np.inf
            for k in range(softness.size):
                xs = x - float(ds.front_position.values[k])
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
        ax.set(xlabel="(x − r) / L", ylabel=ylabel, title=title)
    inset.set_title("around the contact line", fontsize=8)
    inset.tick_params(labelsize=7)
    axes[3].legend(fontsize=8, loc="upper right")
    # Files of osmofilm 0.2 and before (data/fig5-*.nc) predate the attribute.
    g = ds.attrs.get("growth_rate", GROWTH_RATE)
    fig.suptitle(
        f"Fig. 5: osmotic pressure difference across the contact line, g = {float(g):.2g} "
        "(final profiles; solid: spreading, dashed: arrested/undecided; "
        "aligned on the front r, grey dashed line)"
    )
    fig.tight_layout()
    return fig
