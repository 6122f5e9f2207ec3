"""Fig. 4 with the arrest boundary g_c(s) from continuation over the time-stepped diagram.

Time stepping tells arrest from spreading only after 1e8-1e9 T and leaves cells next
to the boundary 'undecided'.  The boundary itself is a property of the steady
problem: :func:`osmofilm.run.boundaries.phase_boundary` follows the branch of
arrested drops in g through its folds to g_c(s), the default drop's boundary (above
it the drop meets no stable cap and spreads; the ``fig4-regions`` scenario shows
the other two boundaries, g_front and g_arrest_max).  :func:`build` runs Fig. 4's sweep (it
shares its points with ``fig4``) and the boundary, and answers every cell by the
side of g_c(s) it lies on; it also computes the travelling fronts' speeds v(s) at
growth rates of Fig. 4h (:func:`osmofilm.run.continuation.speed_curve`) for the
time-stepped speeds to be read against.  :func:`draw` shows both.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...run.boundaries import phase_boundary
from ...run.continuation import speed_curve
from ..domains import DEFAULT_DOMAIN, domain_attrs, domain_choice
from ..sweeps import sweep
from . import fig4
from .style import G_LABEL, S_LABEL, V_LABEL, pyplot, regime_legend, regime_markers

__all__ = [
    "build",
    "draw",
    "boundary_softness",
    "cell_counts",
    "curve_growth_rates",
    "side_of_boundary",
]

NAME = "fig4-boundary"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 4 (arrest boundary)"
DESCRIPTION = "the arrest boundary g_c(s) by continuation over the time-stepped phase diagram"


def boundary_softness(quick: bool) -> np.ndarray:
    """Softnesses at which g_c is computed: 9 (quick) or 19 log-spaced values (1).

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_boundary import boundary_softness
    >>> [boundary_softness(q).size for q in (True, False)]
    [9, 19]
    """
    return np.logspace(-2, 6, 9) if quick else np.logspace(-2, 7, 19)


def curve_growth_rates(quick: bool) -> np.ndarray:
    """Growth rates of the v(s) curves (1/T): those of Fig. 4's diagram from 1.3e-6
    (the paper's green curve of Fig. 4h) up, every other one in the quick variant.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_boundary import curve_growth_rates
    >>> curve_growth_rates(True).tolist()
    [1.3e-06, 5.3e-06, 1.2e-05]
    """
    if quick:
        return np.array([1.3e-6, 5.3e-6, 1.2e-5])
    return np.array([1.3e-6, 2e-6, 3e-6, 5.3e-6, 8e-6, 1.2e-5])


def side_of_boundary(softness, growth_rate, boundary_s, boundary_g) -> np.ndarray:
    """'spreading' above g_c(s), 'arrested' at or below it, per cell (strings).

    g_c is interpolated linearly in (log s, log g) between the computed softnesses
    (NaN values left out) and held constant beyond them.

    Parameters
    ----------
    softness, growth_rate : array_like, shapes (S,), (G,)
        The cells' axes (1, 1/T).
    boundary_s, boundary_g : array_like, shape (B,)
        Where g_c was computed and its values (1, 1/T).

    Returns
    -------
    numpy.ndarray of str, shape (S, G)

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_boundary import side_of_boundary
    >>> side_of_boundary([1.0, 1e4], [1e-6, 2e-6], [1.0, 1e4], [5e-7, 1.5e-6]).tolist()
    [['spreading', 'spreading'], ['arrested', 'spreading']]
    """
    s, g = np.asarray(softness, float), np.asarray(growth_rate, float)
    bs, bg = np.asarray(boundary_s, float), np.asarray(boundary_g, float)
    ok = np.isfinite(bg) & (bg > 0)
    if not ok.any():
        return np.full((s.size, g.size), "undecided")
    critical = 10 ** np.interp(np.log10(s), np.log10(bs[ok]), np.log10(bg[ok]))
    return np.where(g[None, :] > critical[:, None], "spreading", "arrested")


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
    boundary=phase_boundary,
    curves=speed_curve,
):
    """Fig. 4's time-stepped diagram, the boundary g_c(s), each cell's side of it, and
    the fronts' v(s) at :func:`curve_growth_rates`.

    Parameters
    ----------
    quick, store, workers, progress, domain, run_sweep :
        As for :func:`osmofilm.study.figures.fig4.build` (the same sweep).
    boundary : callable
        :func:`~osmofilm.run.boundaries.phase_boundary`, or a stand-in with its
        call ``boundary(softness, domain=Domain(...))`` (the arrested caps on the
        named domain) returning ``growth_rate_critical`` and ``status`` over
        ``softness``.
    curves : callable
        :func:`~osmofilm.run.continuation.speed_curve`, or a stand-in with its call
        ``curves(growth_rate, softness)`` returning ``speed`` over ``softness`` and a
        ``status`` attribute (travelling fronts live on their own co-moving grid,
        so the domain choice does not enter).

    Returns
    -------
    xarray.Dataset
        Over (softness, growth_rate): ``regime`` and ``speed`` of time stepping,
        ``boundary_regime`` (the side of g_c); over ``boundary_softness``:
        ``growth_rate_critical`` (1/T) and ``boundary_status``; over
        (``curve_growth_rate``, ``boundary_softness``): ``front_speed`` (L/T, the
        travelling front's, NaN where its branch did not reach), with
        ``curve_status`` over ``curve_growth_rate``.  Attributes
        ``agree``, ``disagree`` (cells decided by time stepping whose class the
        boundary confirms or contradicts), ``undecided_answered``, ``domain``
        and ``domain_description``.

    Examples
    --------
    With the synthetic sweep (arrest below g = 1e-6) and stand-ins for the boundary and v(s):

    >>> from osmofilm.study.figures import fig4_boundary
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_boundary as flat
    >>> from osmofilm.study.sweeps.synthetic import synthetic_speed_curve as linear
    >>> ds = fig4_boundary.build(True, "store", run_sweep=synthetic_sweep, boundary=flat,
    ...                          curves=linear)
    >>> a = ds.attrs
    >>> ds.boundary_regime.dims, a["agree"] + a["disagree"] + a["undecided_answered"]
    (('softness', 'growth_rate'), 25)
    >>> ds.front_speed.dims
    ('curve_growth_rate', 'boundary_softness')
    """
    diagram = fig4.build(
        quick, store, workers, progress, domain=domain, run_sweep=run_sweep, cases=None
    )
    s_b = boundary_softness(quick)
    found = boundary(s_b, domain=domain_choice(domain))
    ds = xr.Dataset(
        coords={
            "softness": diagram.softness,
            "growth_rate": diagram.growth_rate,
            "boundary_softness": ("boundary_softness", s_b, {"units": "1"}),
        }
    )
    ds["regime"] = diagram.regime
    ds["speed"] = diagram.speed
    ds["growth_rate_critical"] = (
        "boundary_softness",
        np.asarray(found.growth_rate_critical.values, float),
        {"long_name": "g_c: boundary of the default drop (t -> infinity)", "units": "1/T"},
    )
    ds["boundary_status"] = ("boundary_softness", np.asarray(found.status.values).astype(str))
    side = side_of_boundary(
        ds.softness.values, ds.growth_rate.values, s_b, ds.growth_rate_critical.values
    )
    ds["boundary_regime"] = (("softness", "growth_rate"), side)
    g_curves = curve_growth_rates(quick)
    found_curves = [curves(float(g), s_b) for g in g_curves]
    ds = ds.assign_coords(curve_growth_rate=("curve_growth_rate", g_curves, {"units": "1/T"}))
    ds["front_speed"] = (
        ("curve_growth_rate", "boundary_softness"),
        np.array([np.asarray(c.speed.values, float) for c in found_curves]),
        {"long_name": "speed of the travelling front (continuation in s)", "units": "L/T"},
    )
    ds["curve_status"] = (
        "curve_growth_rate",
        np.array([str(c.attrs.get("status", "")) for c in found_curves]),
    )
    regime = ds.regime.values.astype(str)
    decided = np.isin(regime, ("arrested", "spreading"))
    ds.attrs.update(
        agree=int(np.count_nonzero(decided & (regime == side))),
        disagree=int(np.count_nonzero(decided & (regime != side))),
        undecided_answered=int(np.count_nonzero(regime == "undecided")),
        note="boundary_regime: 'spreading' above g_c(s) (interpolated in log s, log g)",
        **domain_attrs(domain),
    )
    return ds


def cell_counts(attrs) -> str:
    """The line under panel (a)'s title: how the time-stepped cells compare with g_c(s).

    Parameters
    ----------
    attrs : dict
        A fig4-boundary dataset's attributes (``agree``, ``disagree``,
        ``undecided_answered``; '?' for a missing one).

    Returns
    -------
    str

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_boundary import cell_counts
    >>> cell_counts({"agree": 72, "disagree": 0, "undecided_answered": 8})
    "time stepping: 72 cells on g_c's side, 0 off it; 8 undecided, classed by g_c"
    """
    a = {k: attrs.get(k, "?") for k in ("agree", "disagree", "undecided_answered")}
    return (
        f"time stepping: {a['agree']} cells on g_c's side, {a['disagree']} off it; "
        f"{a['undecided_answered']} undecided, classed by g_c"
    )


def draw(ds: xr.Dataset):
    """The time-stepped classes of the cells and the boundary g_c(s) over them.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig4-boundary file).

    Returns
    -------
    matplotlib.figure.Figure
        (a) the classes and g_c(s); (b) v(s) of the travelling fronts with the
        time-stepped speeds (not shown, not saved).  A file without ``front_speed``
        (written before it) gets panel (a) only.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig4_boundary
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_boundary as flat
    >>> from osmofilm.study.sweeps.synthetic import synthetic_speed_curve as linear
    >>> fig = fig4_boundary.draw(fig4_boundary.build(
    ...     True, "store", run_sweep=synthetic_sweep, boundary=flat, curves=linear))
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['softness s', 'softness s']
    >>> fig4_boundary.pyplot().close(fig)
    """
    plt = pyplot()
    curves = "front_speed" in ds
    fig, axes = plt.subplots(
        1, 2 if curves else 1, figsize=(13.0 if curves else 7.0, 5.0), constrained_layout=True
    )
    ax = axes[0] if curves else axes
    softness, growth = ds.softness.values, ds.growth_rate.values
    regime = ds.regime.values.astype(str)
    S, G = np.meshgrid(softness, growth, indexing="ij")
    regime_markers(ax, S.ravel(), G.ravel(), regime.ravel(), "k", ms=7)
    side = ds.boundary_regime.values.astype(str)
    wrong = (regime != side) & np.isin(regime, ("arrested", "spreading"))
    gc = ds.growth_rate_critical.values
    ok = np.isfinite(gc)
    lines = ax.plot(
        ds.boundary_softness.values[ok],
        gc[ok],
        "-",
        color="C3",
        lw=2,
        label="g_c(s): the default drop's boundary",
    )
    if wrong.any():
        lines += ax.plot(
            S[wrong], G[wrong], "o", mfc="none", mec="red", ms=13, label="contradicts g_c"
        )
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=S_LABEL,
        ylabel=G_LABEL,
        ylim=(growth.min() / 2.5, 2.5 * growth.max()),  # room for the legends
    )
    ax.set_title(
        f"(a) the arrest boundary g_c(s) by continuation\n{cell_counts(ds.attrs)}", fontsize=10
    )
    legend = regime_legend(ax, regime, loc="upper left", fontsize=8, colour="k")
    if legend is not None:
        ax.add_artist(legend)
    ax.legend(handles=lines, loc="lower right", fontsize=8)  # the boundary, contradictions
    if curves:
        _draw_speed_curves(axes[1], ds)
    return fig


def _draw_speed_curves(ax, ds: xr.Dataset) -> None:
    """(b): v(s) of the fronts (lines) and the time-stepped speeds (markers)."""
    plt = pyplot()
    g_curves = ds.curve_growth_rate.values
    colours = plt.cm.plasma(np.linspace(0, 0.85, g_curves.size))
    regime = ds.regime.values.astype(str)
    for colour, g, v in zip(colours, g_curves, ds.front_speed.values):
        ax.plot(ds.boundary_softness.values, v, "-", color=colour, label=f"g = {g:.2g}")
        j = np.flatnonzero(np.isclose(ds.growth_rate.values, g, rtol=1e-9))
        if j.size:
            spreading = regime[:, j[0]] == "spreading"
            ax.plot(
                ds.softness.values[spreading],
                ds.speed.values[spreading, j[0]],
                "o",
                color=colour,
                ms=5,
            )
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(
        xscale="log",
        xlabel=S_LABEL,
        ylabel=V_LABEL,
    )
    ax.set_title(
        "(b) front speed v(s)\nlines: travelling fronts (continuation); dots: time stepping",
        fontsize=10,
    )
    ax.legend(fontsize=8)
