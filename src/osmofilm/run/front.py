"""Locating the advancing front of a film profile, and judging whether it has stopped.

Kept apart from :mod:`osmofilm.study.analysis` because the integration driver needs it
too (regridding follows the front; a run can stop when the front is stationary).
"""

from __future__ import annotations

import numpy as np

__all__ = ["LAYER_HEIGHT", "front_position", "front_spacing", "stationary_front"]

#: Height of the adsorption layer (units of h_a).
LAYER_HEIGHT = 1.0


def front_position(x: np.ndarray, h: np.ndarray) -> float:
    """Position (units of L) of the inflection point of h at the outermost front.

    Near the outermost place where h falls through half-way between the
    adsorption layer and h_max, the inflection point is where the descent
    -h_x is steepest; it is located sub-grid by the vertex of the parabola
    through -h_x at the three faces around the steepest one.  NaN if there is
    no film (h_max < 1.5).

    In detail: with ``level = 1 + (h_max - 1) / 2``, the steepest descent is
    searched on the faces within ``2 h_max`` of the outermost node with
    ``h >= level``; if the parabola through it and its two neighbours opens
    downwards and has its vertex between them, that vertex is returned,
    otherwise the midpoint of the steepest face.

    Parameters
    ----------
    x : array_like, shape (N,)
        Nodes (units of L), increasing.
    h : array_like, shape (N,)
        Film height on the nodes (units of h_a).

    Returns
    -------
    float
        The front position r (units of L), or NaN if ``h.max() < 1.5``.

    Examples
    --------
    >>> from osmofilm.run.front import front_position
    >>> x = np.linspace(0.0, 300.0, 601)
    >>> h = 1.0 + 9.5 * (1.0 - np.tanh((x - 120.0) / 3.0))  # a front at x = 120
    >>> round(front_position(x, h), 6)
    120.0
    >>> front_position(x, np.ones_like(x))  # only the adsorption layer
    nan
    """
    x, h = np.asarray(x, float), np.asarray(h, float)
    top = h.max()
    if top < LAYER_HEIGHT + 0.5:
        return float("nan")
    level = LAYER_HEIGHT + 0.5 * (top - LAYER_HEIGHT)
    above = np.flatnonzero(h >= level)
    edge = int(above[-1])
    # Search the steepest descent in a neighbourhood of the half-height crossing.
    xf = 0.5 * (x[1:] + x[:-1])
    slope = -np.diff(h) / np.diff(x)
    # A front of height h_max whose steepest slope exceeds 1/2 is narrower than 2 h_max.
    reach = 2.0 * top
    lo = max(0, int(np.searchsorted(xf, x[edge] - reach)))
    hi = min(slope.size, int(np.searchsorted(xf, x[edge] + reach)) + 1)
    k = lo + int(np.argmax(slope[lo:hi]))
    if 0 < k < slope.size - 1:
        x0, x1, x2 = xf[k - 1 : k + 2]
        s0, s1, s2 = slope[k - 1 : k + 2]
        # Vertex of the parabola through the three (x, slope) points.
        denom = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (s1 - s0) + x1 * (s0 - s2) + x0 * (s2 - s1)) / denom
        b = (x2**2 * (s0 - s1) + x1**2 * (s2 - s0) + x0**2 * (s1 - s2)) / denom
        if a < 0:
            vertex = -b / (2 * a)
            if x0 <= vertex <= x2:
                return float(vertex)
    return float(xf[k])


def front_spacing(x: np.ndarray, h: np.ndarray, reach: float = 2.0) -> tuple[float, float]:
    """(front, spacing): the front position and the coarsest grid spacing around it.

    The spacing is the largest of the cells that overlap ``[front - reach, front +
    reach]``, the contact line's width: what decides whether the front can move
    across the cells or sticks to them.

    Parameters
    ----------
    x : array_like, shape (N,)
        Nodes (units of L), increasing.
    h : array_like, shape (N,)
        Film height on the nodes (units of h_a).
    reach : float
        Half-width of the neighbourhood of the front (units of L).  Default 2.

    Returns
    -------
    (float, float)
        The front (:func:`front_position`) and the spacing there (units of L);
        (NaN, NaN) without a film.

    Examples
    --------
    >>> from osmofilm.run.front import front_spacing
    >>> x = np.linspace(0.0, 300.0, 76)  # spacing 4
    >>> h = 1.0 + 9.5 * (1.0 - np.tanh((x - 120.0) / 3.0))
    >>> front, spacing = front_spacing(x, h)
    >>> abs(front - 120.0) < 2.0, spacing
    (True, 4.0)
    >>> front_spacing(x, np.ones_like(x))
    (nan, nan)
    """
    x = np.asarray(x, float)
    front = front_position(x, h)
    if not np.isfinite(front):
        return float("nan"), float("nan")
    lo = max(int(np.searchsorted(x, front - reach, side="right")) - 1, 0)
    hi = min(int(np.searchsorted(x, front + reach, side="left")), x.size - 1)
    return front, float(np.diff(x[lo : max(hi, lo + 1) + 1]).max())


def stationary_front(times, fronts, tolerance: float = 1e-3, min_time: float = 1e6) -> bool:
    """Whether the front has stopped, judged over a window as long as 2/3 of the elapsed time.

    True if the last time ``t`` is at least ``min_time`` and every front position
    recorded in ``[t/3, t]`` lies within ``tolerance * r(t)`` of ``r(t)``.  A
    window comparable to the elapsed time is needed because arresting fronts
    creep for ~1e8 time units before they settle; a short window calls a creeping
    front arrested.

    False as well when there are fewer than 3 samples, fewer than 3 in the
    window, the first of them later than ``t/2``, or ``r(t)`` is not finite.

    Parameters
    ----------
    times : array_like, shape (K,)
        Increasing output times (units of T).
    fronts : array_like, shape (K,)
        The front positions at those times (units of L; NaN where there is no
        front).
    tolerance : float
        Allowed deviation relative to ``r(t)`` (dimensionless).  Default 1e-3.
    min_time : float
        Earliest time (units of T) at which a front may be called stationary.
        Default 1e6.

    Returns
    -------
    bool
        Whether the front is stationary.

    Examples
    --------
    >>> from osmofilm.run.front import stationary_front
    >>> t = np.linspace(0.0, 3e6, 31)
    >>> stationary_front(t, np.full(t.size, 120.0))
    True
    >>> stationary_front(t, 100.0 + 1e-5 * t)  # creeping by 20 over the window
    False
    >>> stationary_front(t[:5], np.full(5, 120.0))  # t = 4e5 < min_time
    False
    """
    times = np.asarray(times, dtype=float)
    fronts = np.asarray(fronts, dtype=float)
    if times.size < 3 or times[-1] < min_time or not np.isfinite(fronts[-1]):
        return False
    window = times >= times[-1] / 3.0
    if np.count_nonzero(window) < 3 or times[window][0] > times[-1] / 2.0:
        return False  # too few samples to judge the window
    deviation = np.abs(fronts[window] - fronts[-1])
    return bool(np.all(np.isfinite(deviation)) and deviation.max() <= tolerance * abs(fronts[-1]))
