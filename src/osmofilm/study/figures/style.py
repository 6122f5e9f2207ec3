"""What every figure shares: regime markers, axis labels, pyplot, cell edges.

Regimes are marked alike in every figure: filled circles spreading, crosses
arrested, open squares undecided (red triangles failed).  Every axis carries its
quantity and unit in the model's scales (h_a, L, T; pressures in
gamma_h h_a / L^2).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "REGIME_STYLE",
    "pyplot",
    "regime_legend",
    "regime_markers",
    "edges",
    "nearest",
    "short_number",
]

#: Marker styles of the three regimes (and of failed points) in every figure.
REGIME_STYLE = {
    "spreading": dict(marker="o", linestyle="none", mfc="C0", mec="C0"),
    "arrested": dict(marker="x", linestyle="none", mfc="k", mec="k", mew=1.5),
    "undecided": dict(marker="s", linestyle="none", mfc="white", mec="k", mew=1.0),
    "failed": dict(marker="^", linestyle="none", mfc="red", mec="red"),
}

# Axis labels with units (model scales).
X_LABEL = "x / L"
#: The radius axis of an axisymmetric (radial) colony.
R_LABEL = "r / L"
T_LABEL = "t / T"
S_LABEL = "softness s"
G_LABEL = "growth rate g / (1/T)"
V_LABEL = "speed v / (L/T)"
DPI_LABEL = r"$/(\gamma_h h_a / L^2)$"


def pyplot():
    """``matplotlib.pyplot``, with a hint at the 'plot' extra if it is missing.

    The backend is left as it is: a notebook keeps its own, and the command line
    chooses a non-interactive one itself.

    Returns
    -------
    module
        ``matplotlib.pyplot``.

    Raises
    ------
    ImportError
        matplotlib is not installed.

    Examples
    --------
    >>> from osmofilm.study.figures.style import pyplot
    >>> pyplot().__name__
    'matplotlib.pyplot'
    """
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("plotting needs matplotlib: pip install 'osmofilm[plot]'") from exc
    return plt


def regime_legend(ax, regimes, loc="best", fontsize=7, colour=None, **kwargs):
    """Add legend entries for the regime markers that occur in ``regimes``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    regimes : array_like of str
        Regimes shown (any shape); one entry per distinct known regime.
    loc, fontsize, **kwargs :
        Passed to ``ax.legend``.
    colour : colour, optional
        The colour the points were drawn in by :func:`regime_markers` (edges, and the
        faces of spreading and failed points), so that the entries look like them;
        default: the colours of :data:`REGIME_STYLE`.

    Returns
    -------
    matplotlib.legend.Legend or None
        None if no known regime occurs.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures.style import pyplot, regime_legend
    >>> fig, ax = pyplot().subplots()
    >>> legend = regime_legend(ax, [["arrested", "spreading"], ["arrested", "arrested"]])
    >>> [t.get_text() for t in legend.get_texts()]
    ['spreading', 'arrested']
    >>> legend = regime_legend(ax, ["spreading"], colour="k")  # points drawn in black
    >>> legend.get_lines()[0].get_markerfacecolor()
    'k'
    >>> pyplot().close(fig)
    """
    handles = []
    present = set(np.asarray(regimes).ravel().astype(str))
    for name, style in REGIME_STYLE.items():
        if name in present:
            if colour is not None:  # as regime_markers draws them
                style = dict(style, mec=colour)
                if name in ("spreading", "failed"):
                    style["mfc"] = colour
            line = "none" if name == "undecided" else None
            handles.append(ax.plot([], [], color=line, label=name, **style)[0])
    if handles:
        return ax.legend(handles=handles, loc=loc, fontsize=fontsize, **kwargs)
    return None


def regime_markers(ax, x, y, regime, colour, ms=5):
    """Draw the points ``(x, y)`` with the marker of each point's regime in ``colour``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    x, y : numpy.ndarray, shape (K,)
        The points.
    regime : numpy.ndarray of str, shape (K,)
        Each point's regime.
    colour : colour
        Edge colour (and face colour of spreading and failed points).
    ms : float
        Marker size.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures.style import pyplot, regime_markers
    >>> fig, ax = pyplot().subplots()
    >>> regime_markers(ax, np.array([1.0, 2.0]), np.array([3.0, 4.0]),
    ...                np.array(["spreading", "arrested"]), "C1")
    >>> [line.get_marker() for line in ax.get_lines()]
    ['o', 'x']
    >>> pyplot().close(fig)
    """
    for name, style in REGIME_STYLE.items():
        sel = regime == name
        if sel.any():
            st = dict(style, mec=colour)
            if name in ("spreading", "failed"):
                st["mfc"] = colour
            ax.plot(x[sel], y[sel], ms=ms, **st)


def edges(values, log: bool) -> np.ndarray:
    """Cell edges around ``values`` (midpoints, in log space if ``log``) for pcolormesh.

    Parameters
    ----------
    values : array_like, shape (K,)
        Cell centres, increasing (positive if ``log``).
    log : bool
        Midpoints of the logarithms (a log axis) instead of the values.

    Returns
    -------
    numpy.ndarray, shape (K + 1,)
        The edges; the outer ones mirror the inner ones (a single value gets
        edges half a unit, or a factor e^0.5, away).

    Examples
    --------
    >>> from osmofilm.study.figures.style import edges
    >>> edges([1.0, 2.0, 4.0], log=False).tolist()
    [0.5, 1.5, 3.0, 5.0]
    >>> edges([1.0, 100.0], log=True).round(6).tolist()
    [0.1, 10.0, 1000.0]
    """
    v = np.asarray(values, dtype=float)
    u = np.log(v) if log else v
    if u.size == 1:
        e = np.array([u[0] - 0.5, u[0] + 0.5])
    else:
        mid = 0.5 * (u[1:] + u[:-1])
        e = np.concatenate([[2 * u[0] - mid[0]], mid, [2 * u[-1] - mid[-1]]])
    return np.exp(e) if log else e


def nearest(values, target, log=True) -> int:
    """Index of the value nearest to ``target`` (by ratio if ``log``).

    Parameters
    ----------
    values : array_like, shape (K,)
        The stored values (positive if ``log``).
    target : float
        The value wanted.
    log : bool
        Compare ``log(values / target)`` instead of differences.

    Returns
    -------
    int
        The index (the first one on a tie).

    Examples
    --------
    >>> from osmofilm.study.figures.style import nearest
    >>> nearest([1e-2, 1.0, 1e2], 3.0), nearest([1e-2, 1.0, 1e2], 30.0)
    (1, 2)
    """
    values = np.asarray(values, dtype=float)
    d = np.abs(np.log(values / target)) if log else np.abs(values - target)
    return int(np.argmin(d))


def short_number(x: float) -> str:
    """``x`` to two significant digits without the exponent's padding, as in titles.

    Examples
    --------
    >>> from osmofilm.study.figures.style import short_number
    >>> short_number(1e4), short_number(5.3e-6), short_number(0.5)
    ('1e4', '5.3e-6', '0.5')
    """
    return f"{x:.2g}".replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")
