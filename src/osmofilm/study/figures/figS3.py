"""Fig. S3: the wetting ridge of active films against softness and growth rate.

Reduces Fig. 4's runs (:func:`~osmofilm.study.figures.fig4.phase_sweep`, so the
two share every point) to the ridge height at the last sample with the front
far from the domain end, and looks for the paper's ridge minimum at the
arrest-to-spreading transition in g (:func:`transition_minimum`); :func:`draw`
adds the passive regimes of Fig. 2, guide lines of their exponents and what is
found at the transitions.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..domains import DEFAULT_DOMAIN, domain_attrs, with_domain
from ..sweeps import sweep
from .fig2 import PASSIVE_REGIMES, regime_ranges
from .fig4 import phase_settings, phase_sweep
from .style import G_LABEL, S_LABEL, pyplot, regime_legend, regime_markers

__all__ = ["build", "draw", "transition_minimum", "GUIDE_EXPONENTS"]

NAME = "figS3"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. S3"
DESCRIPTION = "ridge height of active films vs s and g (shares fig4's runs)"

#: Exponents of the passive ridge height in each regime (the paper's s^1, s^1/2, s^-1).
GUIDE_EXPONENTS = {"rigid": 1.0, "soft": 0.5, "very_soft": -1.0}


def transition_minimum(growth_rate, ridge_height, regime) -> tuple[float, float, float]:
    """Whether the ridge height has a minimum at the arrest-to-spreading transition in g.

    The paper (Fig. S3b) finds "the transition of the arrested to the spreading
    regime (by increasing the growth rate constant g) is marked by a minimum in
    the height of the wetting ridge".  At one softness: the transition is the
    first growth rate from which on every cell spreads, with an arrested one
    below it; a minimum is a cell whose ridge is lower than both neighbours'; it
    marks the transition if it lies within one cell of it (the grid in g is
    coarse).

    Parameters
    ----------
    growth_rate, ridge_height : array_like, shape (G,)
        Increasing growth rates (1/T) and the ridge heights there (h_a).
    regime : array_like of str, shape (G,)
        The cells' classes ('arrested', 'spreading', 'undecided').

    Returns
    -------
    tuple of float
        (g of the transition's first spreading cell, g of the ridge minimum at
        it, its depth: how far the lower neighbour lies above it, relative); NaN
        for what is not found (no transition, or no minimum within a cell of it).

    Examples
    --------
    >>> from osmofilm.study.figures.figS3 import transition_minimum
    >>> g = [1.0, 2.0, 3.0, 4.0, 5.0]
    >>> regime = ["arrested", "undecided", "spreading", "spreading", "spreading"]
    >>> transition_minimum(g, [5.0, 4.8, 4.5, 4.6, 5.0], regime)
    (3.0, 3.0, 0.0222...)
    >>> transition_minimum(g, [4.0, 4.2, 4.5, 4.6, 5.0], regime)  # rises: no minimum
    (3.0, nan, nan)
    """
    g = np.asarray(growth_rate, float)
    ridge = np.asarray(ridge_height, float)
    regime = np.asarray(regime).astype(str)
    nan = float("nan")
    spreading = regime == "spreading"
    if not spreading[-1] or spreading.all():
        return nan, nan, nan
    j = int(np.flatnonzero(~spreading)[-1]) + 1
    if not (regime[:j] == "arrested").any():
        return nan, nan, nan
    inner = np.arange(1, g.size - 1)
    minima = inner[(ridge[inner] < ridge[inner - 1]) & (ridge[inner] < ridge[inner + 1])]
    near = minima[np.abs(minima - j) <= 1]
    if near.size == 0:
        return float(g[j]), nan, nan
    k = int(near[np.argmin(np.abs(near - j))])
    depth = min(ridge[k - 1], ridge[k + 1]) / ridge[k] - 1.0
    return float(g[j]), float(g[k]), float(depth)


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
):
    """Reduce the phase diagram's runs to the ridge height of Fig. S3.

    "xi at the far end" is only the undisturbed level while the front is far
    from it: the ridge height is taken at the last sample with the front in the
    inner 3/4 of the domain.

    Parameters
    ----------
    quick, store, workers, progress, domain, run_sweep :
        As for :func:`osmofilm.study.figures.fig4.build` (the same sweep).

    Returns
    -------
    xarray.Dataset
        Over (softness, growth_rate): ``ridge_height`` (h_a), ``ridge_time``
        (T; NaN where the front was never in the inner 3/4), ``regime``; over
        softness the arrest-to-spreading transition and the ridge minimum at it
        (:func:`transition_minimum`): ``transition_growth_rate``,
        ``ridge_minimum_growth_rate`` (1/T) and ``ridge_minimum_depth`` (1);
        attributes ``regime_range_<regime>`` (the passive regimes' softness
        ranges, for the shading), ``domain`` and ``domain_description``.

    Examples
    --------
    >>> from osmofilm.study.figures import figS3
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> ds = figS3.build(True, "store", run_sweep=synthetic_sweep)
    >>> ds.ridge_height.dims, ds.attrs["regime_range_rigid"].tolist()
    (('softness', 'growth_rate'), [0.0, 1.0])
    """
    sw = phase_sweep(quick, store, workers, progress, domain=domain, run_sweep=run_sweep)
    length = with_domain(phase_settings(quick), domain).length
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
    found = np.array(
        [
            transition_minimum(sw.growth_rate.values, picked[i], sw.regime.values[i])
            for i in range(picked.shape[0])
        ]
    ).reshape(picked.shape[0], 3)
    for k, (var, long_name, unit) in enumerate(
        (
            ("transition_growth_rate", "first g of steady spreading above an arrest", "1/T"),
            ("ridge_minimum_growth_rate", "g of a ridge minimum within a cell of it", "1/T"),
            ("ridge_minimum_depth", "rise of the ridge to its lower neighbour", "1"),
        )
    ):
        ds[var] = ("softness", found[:, k], {"long_name": long_name, "units": unit})
    for name, (lo, hi) in PASSIVE_REGIMES.items():
        ds.attrs[f"regime_range_{name}"] = np.array([lo, hi])
    ds.attrs["note"] = (
        f"wetting ridge height max(xi) - xi({length:g}) at the last sample with the "
        "front in the inner 3/4 of the domain"
    )
    ds.attrs.update(domain_attrs(domain))
    return ds


def _regime_shading(ax, ranges):
    """Shade the fit ranges of the passive scaling regimes."""

    shades = {"rigid": "#efefef", "soft": "#e3eefa", "very_soft": "#fbebe0"}
    lo_ax, hi_ax = ax.get_xlim()
    for name, (lo, hi) in ranges.items():
        a, b = max(lo, lo_ax), min(hi, hi_ax)
        ax.axvspan(a, b, color=shades.get(name, "#f4f4f4"), zorder=0)
        ax.text(
            np.sqrt(a * b),
            0.97,
            name.replace("_", " "),
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=9,
            color="dimgrey",
        )
    ax.set_xlim(lo_ax, hi_ax)


def _minima(ds: xr.Dataset) -> np.ndarray:
    """(transition g, minimum g, depth) per softness, shape (S, 3): stored by
    :func:`build`, or (older files) found again from the ridge heights."""
    names = ("transition_growth_rate", "ridge_minimum_growth_rate", "ridge_minimum_depth")
    if all(n in ds for n in names):
        return np.stack([ds[n].values.astype(float) for n in names], axis=-1)
    g, ridge, regime = ds.growth_rate.values, ds.ridge_height.values, ds.regime.values
    return np.array([transition_minimum(g, ridge[i], regime[i]) for i in range(ridge.shape[0])])


def _mark_minima(ax, ds: xr.Dataset) -> None:
    """Mark the arrest-to-spreading transitions and ridge minima at them on (b), and
    say what is found against the paper's minimum at every transition."""
    softness, growth, ridge = ds.softness.values, ds.growth_rate.values, ds.ridge_height.values
    found = _minima(ds)
    with_transition = np.isfinite(found[:, 0])
    with_minimum = np.isfinite(found[:, 1])
    for i in np.flatnonzero(with_transition):
        j = int(np.argmin(np.abs(growth - found[i, 0])))
        ax.plot(growth[j], ridge[i, j], "|", color="k", ms=14, mew=1.5)
    for i in np.flatnonzero(with_minimum):
        k = int(np.argmin(np.abs(growth - found[i, 1])))
        ax.plot(growth[k], ridge[i, k], "o", mfc="none", mec="k", ms=13, mew=1.2)

    def listed(sel):
        return ", ".join(f"{v:.0e}".replace("e+0", "e") for v in softness[sel]) or "none"

    if not with_transition.any():
        text = "no arrest → spreading transition in the grid"
    elif not with_minimum.any():
        text = (
            "osmofilm: no minimum found at the arrest → spreading transition\n"
            f"(transitions in this grid at s = {listed(with_transition)})"
        )
    else:
        depth = found[with_minimum, 2]
        text = (
            f"osmofilm: ridge minimum (circled) within one cell of the transition (|)\n"
            f"at s = {listed(with_minimum)} ({100 * depth.min():.1f} … {100 * depth.max():.0f} % "
            f"deep); none at s = {listed(with_transition & ~with_minimum)}"
        )
    ax.text(
        0.02,
        0.98,
        "paper: a ridge minimum marks the arrest → spreading transition\n" + text,
        transform=ax.transAxes,
        va="top",
        fontsize=8,
        color="firebrick",
        bbox={"fc": "white", "ec": "none", "alpha": 0.85},
    )


def draw(ds: xr.Dataset):
    """Fig. S3: (a) ridge height vs s per g with the passive scaling regimes and s^1,
    s^1/2, s^-1 guide lines, (b) ridge height vs g per s with the
    arrest-to-spreading transitions and the ridge minima found at them
    (:func:`transition_minimum`, against the paper's); markers by regime.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a figS3 file).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import figS3
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> fig = figS3.draw(figS3.build(True, "store", run_sweep=synthetic_sweep))
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['softness s', 'growth rate g / (1/T)']
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    ranges = regime_ranges(ds)

    fig, axes = plt.subplots(1, 2, figsize=(14, 6.2))
    softness, growth = ds.softness.values, ds.growth_rate.values
    ridge = ds.ridge_height.values  # (softness, growth_rate)
    regime = ds.regime.values.astype(str)
    ax = axes[0]
    colours = plt.cm.plasma(np.linspace(0, 0.85, growth.size))
    for j, g in enumerate(growth):
        ax.plot(softness, ridge[:, j], "-", color=colours[j], lw=1, label=f"g = {g:.2g}")
        regime_markers(ax, softness, ridge[:, j], regime[:, j], colours[j])
    ax.set(xscale="log", yscale="log")
    ax.set_xlim(softness.min() / 2, softness.max() * 2)
    top = np.nanmax(ridge)
    ax.set_ylim(np.nanmin(ridge[ridge > 0]) / 3, top * 8)
    # Guide lines of the passive exponents over each regime's fit range, drawn a
    # factor 2 above the largest ridge height at the regime's first point.
    for name, (lo, hi) in ranges.items():
        b = GUIDE_EXPONENTS[name]
        text = {1.0: "∝ s", 0.5: "∝ s$^{1/2}$", -1.0: "∝ s$^{-1}$"}.get(b, f"∝ s$^{{{b:g}}}$")
        inside = np.flatnonzero((softness >= lo) & (softness <= hi))
        if inside.size == 0:
            continue
        k = inside[0]
        y0 = 2.0 * np.nanmax(ridge[k])
        if not np.isfinite(y0) or y0 <= 0:
            continue
        s0 = softness[k]
        s1 = softness[inside[-1]] if inside.size > 1 else 10 * s0
        xs = np.geomspace(s0, s1, 20)
        ax.plot(xs, y0 * (xs / s0) ** b, "k--", lw=1)
        xm = np.sqrt(s0 * s1)
        ax.text(xm, 1.8 * y0 * (xm / s0) ** b, text, fontsize=10, ha="center", va="bottom")
    _regime_shading(ax, ranges)
    ax.set(
        xlabel=S_LABEL,
        ylabel="ridge height Δξ / h_a",
        title="(a) ridge height vs s (shaded: fit ranges of the passive regimes;\n"
        "dashed: guide lines of the passive exponents)",
    )
    regime_legend(ax, regime)  # marker handles, shown in the legend below
    ax.legend(fontsize=8, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    ax = axes[1]
    colours = plt.cm.viridis(np.linspace(0, 0.9, softness.size))
    for i, s in enumerate(softness):
        ax.plot(growth, ridge[i], "-", color=colours[i], lw=1, label=f"s = {s:.2g}")
        regime_markers(ax, growth, ridge[i], regime[i], colours[i])
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=G_LABEL,
        ylabel="ridge height Δξ / h_a",
        title="(b) ridge height vs g (| : arrest → spreading; ○ : ridge minimum there)",
    )
    top_b = np.nanmax(ridge)
    ax.set_ylim(np.nanmin(ridge[ridge > 0]) / 2, top_b * 12)  # room for the note
    _mark_minima(ax, ds)
    regime_legend(ax, regime)  # marker handles, shown in the legend below
    ax.legend(fontsize=8, ncol=5, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    fig.suptitle(
        "Fig. S3: wetting ridge of active films (last sample with the front in the "
        "inner 3/4 of the domain)"
    )
    fig.tight_layout()
    return fig
