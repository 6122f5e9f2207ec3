"""The figure of a sweep: its speed over one swept axis (a line) or two (a map)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..analysis import geometry_of
from .style import REGIME_STYLE, V_LABEL, edges, pyplot, regime_legend

__all__ = ["draw_sweep"]


def draw_sweep(ds: xr.Dataset):
    """The speed over the swept axes: a line for one axis, a map for two.

    One axis: spreading points with error bars, undecided ones open at their
    late-window slope, arrested ones at 0.  Two axes (further ones at their first
    value): the speed of spreading points as colour, the other regimes marked.
    A sweep of round colonies (radial geometry, :func:`~osmofilm.study.analysis.geometry_of`)
    says so in its title: the speed is then that of the colony radius, dR/dt.

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.sweep <osmofilm.study.sweeps.driver.sweep>`
        (``swept`` attribute, ``speed``, ``regime``; ``speed_error`` optional).

    Returns
    -------
    matplotlib.figure.Figure
        One panel (not shown, not saved).

    Examples
    --------
    A sweep over one axis (here made up by hand):

    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import xarray as xr
    >>> from osmofilm.study.figures.sweep import draw_sweep
    >>> sweep = xr.Dataset({"speed": ("softness", [0.0, 2e-3]),
    ...                     "regime": ("softness", ["arrested", "spreading"])},
    ...                    coords={"softness": [1e2, 1e4]}, attrs={"swept": "softness"})
    >>> fig = draw_sweep(sweep)
    >>> len(fig.axes), fig.axes[0].get_xscale(), fig.axes[0].get_ylabel()
    (1, 'log', 'speed v / (L/T)')
    >>> matplotlib.pyplot.close(fig)
    >>> radial = sweep.assign_attrs(config_domain='{"length": 1500.0, "geometry": "radial"}')
    >>> fig = draw_sweep(radial)
    >>> fig.axes[0].get_title().endswith("(round colonies: dR/dt)")
    True
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    where = " (round colonies: dR/dt)" if geometry_of(ds) == "radial" else ""
    axes_names = ds.attrs["swept"].split()
    regime = ds.regime.values.astype(str)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    if len(axes_names) == 1:
        a = axes_names[0]
        x = ds[a].values
        speed = ds.speed.values
        err = ds.speed_error.values if "speed_error" in ds else None
        spreading = regime == "spreading"
        ax.errorbar(
            x[spreading],
            speed[spreading],
            yerr=None if err is None else err[spreading],
            color="C0",
            capsize=3,
            **REGIME_STYLE["spreading"],
        )
        for name in ("undecided", "arrested", "failed"):
            sel = regime == name
            if sel.any():
                y = np.where(np.isfinite(speed[sel]), speed[sel], 0.0)
                ax.plot(
                    x[sel], y if name == "undecided" else np.zeros(sel.sum()), **REGIME_STYLE[name]
                )
        ax.set(
            xscale="log" if a == "softness" else "linear",
            xlabel=a,
            ylabel=V_LABEL,
            title="spreading speed (open: undecided, late-window slope; x: arrested, at 0)" + where,
        )
        regime_legend(ax, regime)
    else:
        a, b = axes_names[:2]
        speed = ds.speed.where(ds.regime == "spreading").transpose(b, a, ...).values
        while speed.ndim > 2:
            speed = speed[..., 0]
        im = ax.pcolormesh(
            edges(ds[a].values, a == "softness"),
            edges(ds[b].values, b in ("softness", "growth_rate")),
            speed,
            shading="flat",
            cmap="Blues",
        )
        fig.colorbar(im, ax=ax, label=V_LABEL + " (spreading points)")
        reg = ds.regime.transpose(b, a, ...).values.astype(str)
        while reg.ndim > 2:
            reg = reg[..., 0]
        A, B = np.meshgrid(ds[a].values, ds[b].values)
        for name in ("arrested", "undecided", "failed"):
            sel = reg == name
            if sel.any():
                ax.plot(A[sel], B[sel], **REGIME_STYLE[name])
        ax.set(
            xscale="log" if a == "softness" else "linear",
            yscale="log" if b in ("softness", "growth_rate") else "linear",
            xlabel=a,
            ylabel=b,
            title="spreading speed over the sweep" + where,
        )
        regime_legend(ax, reg)
    fig.tight_layout()
    return fig
