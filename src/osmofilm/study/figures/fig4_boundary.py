"""Fig. 4 with the arrest boundary g_c(s) from continuation over the time-stepped diagram.

Time stepping tells arrest from spreading only after 1e8-1e9 T and leaves cells next
to the boundary 'undecided'.  The boundary itself is a property of the steady
problem: :func:`osmofilm.run.continuation.phase_boundary` follows the branch of
arrested drops in g to its fold g_c(s) (beyond it no arrested drop is left, and a
film that starts as a small drop spreads).  :func:`build` runs Fig. 4's sweep (it
shares its points with ``fig4``) and the boundary, and answers every cell by the
side of g_c(s) it lies on; :func:`draw` shows both.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...run.continuation import phase_boundary
from ..sweeps import sweep
from . import fig4
from .style import G_LABEL, S_LABEL, pyplot, regime_legend, regime_markers

__all__ = ["build", "draw", "boundary_softness", "side_of_boundary"]

NAME = "fig4-boundary"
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
    run_sweep=sweep,
    boundary=phase_boundary,
):
    """Fig. 4's time-stepped diagram, the boundary g_c(s), and each cell's side of it.

    Parameters
    ----------
    quick, store, workers, progress, run_sweep :
        As for :func:`osmofilm.study.figures.fig4.build` (the same sweep).
    boundary : callable
        :func:`~osmofilm.run.continuation.phase_boundary`, or a stand-in with its
        call ``boundary(softness)`` returning ``growth_rate_critical`` and ``status``
        over ``softness``.

    Returns
    -------
    xarray.Dataset
        Over (softness, growth_rate): ``regime`` and ``speed`` of time stepping,
        ``boundary_regime`` (the side of g_c); over ``boundary_softness``:
        ``growth_rate_critical`` (1/T) and ``boundary_status``.  Attributes
        ``agree``, ``disagree`` (cells decided by time stepping whose class the
        boundary confirms or contradicts) and ``undecided_answered``.

    Examples
    --------
    With the synthetic sweep (arrest below g = 1e-6) and a stand-in boundary:

    >>> from osmofilm.study.figures import fig4_boundary
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> def flat(softness):
    ...     return xr.Dataset({"growth_rate_critical": ("softness", np.full(len(softness), 1e-6)),
    ...                        "status": ("softness", ["fold"] * len(softness))},
    ...                       coords={"softness": softness})
    >>> ds = fig4_boundary.build(True, "store", run_sweep=synthetic_sweep, boundary=flat)
    >>> a = ds.attrs
    >>> ds.boundary_regime.dims, a["agree"] + a["disagree"] + a["undecided_answered"]
    (('softness', 'growth_rate'), 25)
    """
    diagram = fig4.build(quick, store, workers, progress, run_sweep=run_sweep)
    s_b = boundary_softness(quick)
    found = boundary(s_b)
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
        {"long_name": "arrest boundary: fold of the arrested branch in g", "units": "T-1"},
    )
    ds["boundary_status"] = ("boundary_softness", np.asarray(found.status.values).astype(str))
    side = side_of_boundary(
        ds.softness.values, ds.growth_rate.values, s_b, ds.growth_rate_critical.values
    )
    ds["boundary_regime"] = (("softness", "growth_rate"), side)
    regime = ds.regime.values.astype(str)
    decided = np.isin(regime, ("arrested", "spreading"))
    ds.attrs.update(
        agree=int(np.count_nonzero(decided & (regime == side))),
        disagree=int(np.count_nonzero(decided & (regime != side))),
        undecided_answered=int(np.count_nonzero(regime == "undecided")),
        note="boundary_regime: 'spreading' above g_c(s) (interpolated in log s, log g)",
    )
    return ds


def draw(ds: xr.Dataset):
    """The time-stepped classes of the cells and the boundary g_c(s) over them.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig4-boundary file).

    Returns
    -------
    matplotlib.figure.Figure
        One panel (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig4_boundary
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> def flat(softness):
    ...     return xr.Dataset({"growth_rate_critical": ("softness", np.full(len(softness), 1e-6)),
    ...                        "status": ("softness", ["fold"] * len(softness))},
    ...                       coords={"softness": softness})
    >>> fig = fig4_boundary.draw(
    ...     fig4_boundary.build(True, "store", run_sweep=synthetic_sweep, boundary=flat))
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['softness s']
    >>> fig4_boundary.pyplot().close(fig)
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 5.0), constrained_layout=True)
    softness, growth = ds.softness.values, ds.growth_rate.values
    regime = ds.regime.values.astype(str)
    S, G = np.meshgrid(softness, growth, indexing="ij")
    regime_markers(ax, S.ravel(), G.ravel(), regime.ravel(), "k", ms=7)
    side = ds.boundary_regime.values.astype(str)
    wrong = (regime != side) & np.isin(regime, ("arrested", "spreading"))
    gc = ds.growth_rate_critical.values
    ok = np.isfinite(gc)
    lines = ax.plot(
        ds.boundary_softness.values[ok], gc[ok], "-", color="C3", lw=2, label="g_c(s): fold"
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
        title=(
            f"arrest boundary by continuation: {ds.attrs.get('agree', '?')} cells agree, "
            f"{ds.attrs.get('disagree', '?')} contradict, "
            f"{ds.attrs.get('undecided_answered', '?')} undecided answered"
        ),
    )
    legend = regime_legend(ax, regime, loc="upper left", fontsize=8)
    if legend is not None:
        ax.add_artist(legend)
    ax.legend(handles=lines, loc="lower right", fontsize=8)  # the boundary, contradictions
    return fig
