"""A mesh that moves with the front: node positions x_i(t) carried by a band centre c(t).

The nodes are the equidistribution points of a spacing pattern that is fine
(``fine_spacing``) within ``band`` of the centre c, graded by at most ``growth``
per cell to ``max_spacing`` outside (``behind_spacing`` behind the centre, x < c)::

    spacing(x; c) = min(max_spacing, fine_spacing + (growth - 1) max(|x - c| - band, 0))
    x_i(c): int_0^{x_i} dx / spacing(x; c) = (i / N) int_0^L dx / spacing(x; c)

with a fixed number of cells N, both ends fixed (x_0 = 0, x_N = L).  The map is
written in closed form (the integral of 1/spacing is piecewise linear and
logarithmic), so the nodes and their velocities ``w_i = (dx_i/dc) c'(t)`` cost a
few array operations per time.  Moving c translates the pattern.  With
``behind_spacing = max_spacing`` the nodes in the coarse far field stay where they
are (w = 0 where the spacing is ``max_spacing``), the nodes inside the fine band
travel at c' (1 - fine_spacing/max_spacing) and nodes enter the band ahead and
leave it behind at one per ``max_spacing`` travelled; a coarser
``behind_spacing`` slows that drift through the band further (see
:class:`BandMapping`).  So the contact line stays on the same few cells over a
whole run and IDA sees a nearly stationary solution.  N is the cell count of the
pattern away from the ends; with the band near an end the cells are finer than
the pattern asks.

The centre follows the front through :class:`BandMotion`: c'(t) is piecewise
constant or a decaying power of the time (fitted to the front by
:class:`BandController` with ``plan='power'``), joined by smooth (C1) ramps,
re-planned from the measured front only forward in time, so the DAE residual
stays continuous and IDA never restarts.
Units: lengths in L, times in T.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..defaults import BAND, BEHIND_SPACING, DOMAIN_LENGTH, FINE_SPACING, GROWTH, MAX_SPACING
from ..model.grid import Grid, cell_geometry
from ..model.parameters import require_positive

__all__ = [
    "BandMapping",
    "BandMotion",
    "MovingMesh",
    "BandPlacementError",
    "far_spacing",
    "side_count",
    "FAR_FIELDS",
    "BAND_PLANS",
]

#: Values of ``BandMapping.far_field``: 'fixed' (the far field keeps ``max_spacing``,
#: the nodes drift through the band) or 'stretch' (the cells ahead of the centre
#: keep their number, the far field ahead takes up the change of length).
FAR_FIELDS = ("fixed", "stretch")

#: Values of ``BandController.plan``: 'constant' (c' piecewise constant between
#: re-plans) or 'power' (c' decays like a power of the time fitted to the front).
BAND_PLANS = ("constant", "power")


class BandPlacementError(ValueError):
    """The band pattern cannot be laid out around a centre c (e.g. c outside the domain).

    Raised by :meth:`MovingMesh.at`, :meth:`MovingMesh.grid` and the frames of
    :class:`~osmofilm.solve.geometry.MovingGeometry` in place of the bare ValueError
    of the mapping (:func:`far_spacing`), so that a run can tell a band that has
    lost its front from other failures and say so.

    Parameters
    ----------
    centre : float
        The band centre asked for (units of L).
    time : float
        The time it was asked for (units of T).
    length : float
        The domain length (units of L).
    reason : str
        What the mapping reported.

    Attributes
    ----------
    centre, time, length, reason :
        As given.

    Examples
    --------
    >>> from osmofilm.solve.mesh import BandMapping, BandMotion, BandPlacementError, MovingMesh
    >>> mapping = BandMapping(length=300.0, fine_spacing=0.5, band=10.0, far_field="stretch")
    >>> mesh = MovingMesh(mapping, BandMotion(centre=60.0, speed=-0.1, target=-0.1))
    >>> try:
    ...     mesh.grid(700.0)  # the centre has run to c = -10
    ... except BandPlacementError as exc:
    ...     print(round(exc.centre, 6), exc.time)
    -10.0 700.0
    """

    def __init__(self, centre: float, time: float, length: float, reason: str):
        self.centre, self.time, self.length, self.reason = (
            float(centre),
            float(time),
            float(length),
            reason,
        )
        super().__init__(
            f"the moving band cannot be laid out at centre c = {self.centre:.6g} "
            f"(t = {self.time:.6g}) on [0, {self.length:g}]: {reason}"
        )


@dataclass(frozen=True)
class BandMapping:
    """The node positions of the moving-band pattern as a function of its centre c.

    A frozen dataclass; the attributes are also the constructor's keyword
    arguments.  :meth:`nodes` places ``cells + 1`` nodes for a centre c (the
    map in closed form, see the module docstring), :meth:`node_shift` gives
    their derivatives dx_i/dc, :meth:`cells` the cell count N a run keeps.

    Attributes
    ----------
    length : float
        Domain [0, length] (units of L), > 0.  Default 2000.
    fine_spacing, band, max_spacing, growth : float
        As in :func:`osmofilm.model.grid.refined_grid` (units of L, growth
        dimensionless in (1, 1.5]; ``max_spacing`` ahead of the front).
        Defaults 0.25, 30, 4, 1.05.
    behind_spacing : float
        Largest spacing behind the front (towards x = 0, inside the film), >=
        max_spacing (units of L).  Default 4.  Node i drifts backwards through the
        band at c' fine_spacing ((1 - i/N) / s_0 + (i/N) / s_L), with s_0 and s_L
        the pattern's spacings at x = 0 and x = L, so a coarse flat film interior
        keeps the contact line on its cells longer (and saves unknowns).

    Raises
    ------
    ValueError
        Non-positive length, spacings or band, ``growth`` outside (1, 1.5],
        ``max_spacing < fine_spacing`` or ``behind_spacing < max_spacing``.

    Examples
    --------
    >>> from osmofilm.solve.mesh import BandMapping
    >>> mapping = BandMapping(length=300.0, fine_spacing=0.5, band=10.0, behind_spacing=8.0)
    >>> cells = mapping.cells()  # N, fixed for a run
    >>> for centre in (60.0, 150.0):
    ...     x = mapping.nodes(centre, cells)
    ...     middle = 0.5 * (x[1:] + x[:-1])
    ...     fine = middle[np.diff(x) < 0.5 + 1e-9]  # where the fine spacing is
    ...     print(x.size == cells + 1, x[0], x[-1], round(0.5 * (fine.min() + fine.max())))
    True 0.0 300.0 60
    True 0.0 300.0 150
    >>> x = mapping.nodes(150.0, cells)
    >>> shift = mapping.node_shift(x, 150.0)  # dx_i/dc: w_i = shift_i c'(t)
    >>> numeric = (mapping.nodes(150.0 + 1e-4, cells) - mapping.nodes(150.0 - 1e-4, cells)) / 2e-4
    >>> bool(np.allclose(shift, numeric, atol=1e-7)), float(shift[0]), float(shift[-1])
    (True, 0.0, 0.0)
    """

    length: float = DOMAIN_LENGTH
    fine_spacing: float = FINE_SPACING
    band: float = BAND
    max_spacing: float = MAX_SPACING
    growth: float = GROWTH
    behind_spacing: float = BEHIND_SPACING
    far_field: str = "fixed"

    def __post_init__(self) -> None:
        if self.far_field not in FAR_FIELDS:
            raise ValueError(f"far_field must be one of {FAR_FIELDS}, got {self.far_field!r}")
        for name in ("length", "fine_spacing", "band", "max_spacing"):
            require_positive(name, getattr(self, name))
        if not (1.0 < self.growth <= 1.5):
            raise ValueError(f"growth must be in (1, 1.5], got {self.growth!r}")
        if self.max_spacing < self.fine_spacing:
            raise ValueError(
                f"max_spacing ({self.max_spacing}) must be >= fine_spacing ({self.fine_spacing})"
            )
        if not self.behind_spacing >= self.max_spacing:
            raise ValueError(
                f"behind_spacing ({self.behind_spacing}) must be >= max_spacing "
                f"({self.max_spacing})"
            )

    # -- the pattern -----------------------------------------------------------------
    @property
    def _slope(self) -> float:
        return self.growth - 1.0

    @property
    def stretch(self) -> bool:
        """Whether the far fields stretch (``far_field == 'stretch'``)."""
        return self.far_field == "stretch"

    def _top(self, u, behind, ahead):
        """The far-field spacing on the side of u (behind the front for u < 0)."""
        behind = self.behind_spacing if behind is None else behind
        return np.where(u < 0, behind, self.max_spacing if ahead is None else ahead)

    def density(self, u, behind=None, ahead=None):
        """1/spacing at distance u = x - c from the centre (cells per unit length).

        ``behind``, ``ahead``: the far-field spacings (units of L; default
        ``behind_spacing`` and ``max_spacing``); below ``fine_spacing`` the side is
        uniform at that spacing (as in :func:`side_count`).
        """
        a, top = np.abs(u), self._top(u, behind, ahead)
        d = np.maximum(a - self.band, 0.0)
        graded = 1.0 / np.minimum(top, self.fine_spacing + self._slope * d)
        regular = np.where(a <= self.band, 1.0 / self.fine_spacing, graded)
        return np.where(top < self.fine_spacing, 1.0 / top, regular)

    def count(self, u, behind=None, ahead=None):
        """G(u) = int_0^u density: the signed number of cells between c and c + u."""
        a, top = np.abs(u), self._top(u, behind, ahead)
        graded_length = np.maximum(top - self.fine_spacing, 0.0) / self._slope
        fine = np.minimum(a, self.band) / self.fine_spacing
        d = np.maximum(a - self.band, 0.0)
        graded = (
            np.log1p(self._slope * np.minimum(d, graded_length) / self.fine_spacing) / self._slope
        )
        coarse = np.maximum(d - graded_length, 0.0) / top
        regular = fine + graded + coarse
        return np.sign(u) * np.where(top < self.fine_spacing, a / top, regular)

    def inverse_count(self, g, behind=None, ahead=None):
        """The u with count(u) = g."""
        a, top = np.abs(g), self._top(g, behind, ahead)
        graded_length = np.maximum(top - self.fine_spacing, 0.0) / self._slope
        graded_count = np.log1p(self._slope * graded_length / self.fine_spacing) / self._slope
        fine_cells = self.band / self.fine_spacing
        rest = np.maximum(a - fine_cells, 0.0)
        graded = np.minimum(rest, graded_count)
        d = self.fine_spacing * np.expm1(self._slope * graded) / self._slope
        d = d + np.maximum(rest - graded_count, 0.0) * top
        regular = np.minimum(a, fine_cells) * self.fine_spacing + d
        return np.sign(g) * np.where(top < self.fine_spacing, a * top, regular)

    def plateau(self, u, behind=None, ahead=None):
        """Length (units of L) of the far field between c and c + u (on either side)."""
        a, top = np.abs(u), self._top(u, behind, ahead)
        graded_length = np.maximum(top - self.fine_spacing, 0.0) / self._slope
        regular = np.maximum(a - self.band - graded_length, 0.0)
        return np.where(top < self.fine_spacing, a, regular)

    def behind_cells(self) -> int:
        """K: the cells behind the centre of a stretching far field, at all times.

        One more than a side as long as the domain holds without a far field
        (fine band, then graded to x = 0), so that the far field behind can
        stretch up to any centre in the domain.
        """
        reach = self.fine_spacing + self._slope * max(self.length - self.band, 0.0)
        full = side_count(self.length, self.fine_spacing, self.band, self._slope, reach)
        return int(math.ceil(full)) + 1

    def far_spacings(self, centre: float, cells: int) -> tuple[float, float]:
        """The far-field spacings (behind, ahead) of the band at ``centre`` (units of L).

        ``(behind_spacing, max_spacing)`` for ``far_field='fixed'``; for
        'stretch' the spacings that leave :meth:`behind_cells` cells behind the
        centre and the other ``cells - behind_cells()`` ahead of it
        (:func:`far_spacing`).
        """
        if not self.stretch:
            return self.behind_spacing, self.max_spacing
        behind = self.behind_cells()
        args = (self.fine_spacing, self.band, self._slope)
        return (
            far_spacing(centre, behind, *args, self.behind_spacing),
            far_spacing(self.length - centre, cells - behind, *args, self.max_spacing),
        )

    def cells(self, centre: float | None = None) -> int:
        """N: the cell count a run keeps.

        'fixed' far field: the largest cell count of the pattern over centres in
        the domain.  'stretch': :meth:`behind_cells` and the cells of the pattern
        ahead of ``centre`` (the band centre at the start, units of L; required),
        at least one more than a side without far field needs to reach the end
        from a band half-width behind ``centre``: the band may retreat while the
        drop contracts, and a side with fewer cells could not stretch (on short
        domains with a steep grading; on long ones the pattern's count is larger).
        """
        if self.stretch:
            if centre is None:
                raise ValueError("a stretching far field needs the start centre for its cells")
            ahead = float(self.count(self.length - centre))
            retreat = self.length - max(centre - self.band, 0.0)
            reach = self.fine_spacing + self._slope * max(retreat - self.band, 0.0)
            graded = side_count(retreat, self.fine_spacing, self.band, self._slope, reach) + 1
            return self.behind_cells() + max(4, int(math.ceil(max(ahead, graded))))
        centres = np.linspace(0.0, self.length, 401)
        totals = self.count(self.length - centres) - self.count(-centres)
        return max(4, int(math.ceil(totals.max())))

    # -- nodes and velocities ---------------------------------------------------------
    def nodes(self, centre: float, cells: int) -> np.ndarray:
        """x_i (i = 0..cells) for the band centred at ``centre``, shape (cells + 1,)."""
        behind, ahead = self.far_spacings(centre, cells)
        index = np.arange(cells + 1)
        if self.stretch:
            g = index - float(self.behind_cells())
        else:
            left = self.count(-centre, behind, ahead)
            right = self.count(self.length - centre, behind, ahead)
            g = left + (index / cells) * (right - left)
        x = centre + self.inverse_count(g, behind, ahead)
        x[0], x[-1] = 0.0, self.length
        return x

    def node_shift(self, x: np.ndarray, centre: float) -> np.ndarray:
        """dx_i/dc at the nodes ``x`` of :meth:`nodes`: w_i = node_shift * c'(t).

        With stretching far fields, node i sits at ``c + G^-1(i - K; T(c))`` with
        both far-field spacings T following c: the band and the graded zones
        translate (dx/dc = 1), a far-field node moves by
        ``1 - (P_i / P_end) rho_end / rho_i``, P the far-field length between the
        centre and the node or the domain end, rho the densities there.
        """
        cells = x.size - 1
        behind, ahead = self.far_spacings(centre, cells)
        u = x - centre
        rho = self.density(u, behind, ahead)
        rho_left = self.density(-centre, behind, ahead)
        rho_right = self.density(self.length - centre, behind, ahead)
        if self.stretch:
            far = self.plateau(u, behind, ahead)
            end_left = float(self.plateau(-centre, behind, ahead))
            end_right = float(self.plateau(self.length - centre, behind, ahead))
            left = far * rho_left / end_left if end_left > 0 else 0.0 * far
            right = far * rho_right / end_right if end_right > 0 else 0.0 * far
            shift = 1.0 - np.where(u < 0, left, right) / rho
        else:
            fraction = np.arange(cells + 1) / cells
            shift = 1.0 - (rho_left - fraction * (rho_left - rho_right)) / rho
        shift[0] = shift[-1] = 0.0
        return shift

    def codes(self) -> np.ndarray:
        """The mapping for the compiled frame (:func:`osmofilm.solve.kernels.frame_kernel`):
        length, fine_spacing, band, growth - 1, behind_spacing, max_spacing, 1.0
        for stretching far fields (0.0 fixed), :meth:`behind_cells`; shape (8,)."""
        return np.array(
            [
                self.length,
                self.fine_spacing,
                self.band,
                self._slope,
                self.behind_spacing,
                self.max_spacing,
                1.0 if self.stretch else 0.0,
                float(self.behind_cells()),
            ]
        )

    def as_dict(self) -> dict:
        """All settings by name; ``BandMapping(**d)`` rebuilds it."""
        return {
            "length": self.length,
            "fine_spacing": self.fine_spacing,
            "band": self.band,
            "max_spacing": self.max_spacing,
            "growth": self.growth,
            "behind_spacing": self.behind_spacing,
            "far_field": self.far_field,
        }


# -- one side of the pattern, scalar (also compiled by numba: osmofilm.solve.kernels) --
# a >= 0 is the distance from the centre, g >= 0 a cell count, top the far-field
# spacing of the side: the fine band, then spacings growing by ``slope`` per unit
# length up to ``top``; a top below the fine spacing makes the whole side uniform
# at spacing top (a stretching far field with more cells than the pattern needs).
def side_count(a, fine, band, slope, top):
    """Cells between the centre and distance ``a`` >= 0 on a side (dimensionless).

    ``a``, ``band``, ``fine``, ``top`` in units of L, ``slope`` = growth - 1.

    Examples
    --------
    >>> from osmofilm.solve.mesh import side_count
    >>> side_count(10.0, 0.5, 10.0, 0.05, 4.0), side_count(10.0, 0.5, 10.0, 0.05, 0.25)
    (20.0, 40.0)
    """
    if top < fine:
        return a / top
    if a <= band:
        return a / fine
    d = a - band
    graded_length = (top - fine) / slope
    if d <= graded_length:
        return band / fine + math.log1p(slope * d / fine) / slope
    return (
        band / fine + math.log1p(slope * graded_length / fine) / slope + (d - graded_length) / top
    )


def side_inverse(g, fine, band, slope, top):
    """The distance (units of L) with ``side_count`` = g >= 0.

    Examples
    --------
    >>> from osmofilm.solve.mesh import side_count, side_inverse
    >>> round(side_count(side_inverse(123.4, 0.25, 30.0, 0.05, 4.0), 0.25, 30.0, 0.05, 4.0), 9)
    123.4
    """
    if top < fine:
        return g * top
    fine_cells = band / fine
    if g <= fine_cells:
        return g * fine
    rest = g - fine_cells
    graded_length = (top - fine) / slope
    graded_count = math.log1p(slope * graded_length / fine) / slope
    if rest <= graded_count:
        return band + fine * math.expm1(slope * rest) / slope
    return band + graded_length + (rest - graded_count) * top


def side_density(a, fine, band, slope, top):
    """1/spacing (1/L) at distance ``a`` >= 0 on a side.

    Examples
    --------
    >>> from osmofilm.solve.mesh import side_density
    >>> side_density(5.0, 0.25, 30.0, 0.05, 4.0), side_density(500.0, 0.25, 30.0, 0.05, 4.0)
    (4.0, 0.25)
    """
    if top < fine:
        return 1.0 / top
    if a <= band:
        return 1.0 / fine
    return 1.0 / min(top, fine + slope * (a - band))


def side_plateau(a, fine, band, slope, top):
    """Length (units of L) of the far field between the centre and distance ``a``.

    Examples
    --------
    >>> from osmofilm.solve.mesh import side_plateau
    >>> side_plateau(500.0, 0.25, 30.0, 0.05, 4.0)  # band 30, graded 75
    395.0
    """
    if top < fine:
        return a
    return max(a - band - (top - fine) / slope, 0.0)


def far_spacing(length, count, fine, band, slope, guess):
    """The far-field spacing T with ``side_count(length, ..., T) = count``.

    A stretching far field: ``count`` cells fill the ``length`` between the band
    centre and the domain end, the far field takes up what the band and the
    graded zone leave.  The count decreases with T (d count / d ln T =
    -plateau / T); Newton's method on ln T from ``guess``, safeguarded by
    bisection.

    Parameters
    ----------
    length : float
        Distance from the centre to the domain end (units of L), > 0.
    count : float
        Cells to place there (dimensionless): more than a side without far field
        (band, then graded to the end) holds.
    fine, band, slope, guess : float
        Fine spacing, band half-width (units of L), growth - 1, and a first guess
        of T (units of L).

    Returns
    -------
    float
        T (units of L), to a relative 1e-15.

    Raises
    ------
    ValueError
        If no T gives ``count`` cells.

    Examples
    --------
    >>> from osmofilm.solve.mesh import far_spacing, side_count
    >>> T = far_spacing(1000.0, 400.0, 0.25, 30.0, 0.05, 4.0)
    >>> round(T, 4), round(side_count(1000.0, 0.25, 30.0, 0.05, T), 9)
    (3.9858, 400.0)
    >>> round(far_spacing(40.0, 200.0, 0.25, 30.0, 0.05, 4.0), 12)  # finer than the band
    0.2
    """
    if not (length > 0 and count > 0):
        raise ValueError("a stretching far field needs a positive length and count")
    high = fine + slope * max(length - band, 0.0)  # from here on: no far field
    if not count > side_count(length, fine, band, slope, high):
        raise ValueError("the stretching far field has more length than its cells can cover")
    low = length / count  # a uniform side of that many cells: at least count cells
    if low < fine:
        return low
    top = min(max(guess, low), high)
    for _ in range(200):
        value = side_count(length, fine, band, slope, top) - count
        if value > 0:
            low = top  # too many cells: coarser
        else:
            high = top
        plateau = side_plateau(length, fine, band, slope, top)
        step = value * top / plateau if plateau > 0 else 0.0  # Newton in ln T
        new = top * math.exp(min(max(step, -1.0), 1.0))
        if not (low < new < high):
            new = 0.5 * (low + high)
        if abs(new - top) <= 1e-15 * top:
            return new
        top = new
    return top


def _ramp(s):
    """Smoothstep 3 s^2 - 2 s^3 on [0, 1] (1 beyond) and its integral from 0."""
    s = max(s, 0.0)
    if s >= 1.0:
        return 1.0, 0.5 + (s - 1.0)
    return s * s * (3.0 - 2.0 * s), s**3 - 0.5 * s**4


_GAUSS = np.polynomial.legendre.leggauss(12)


def _decay_integral(dt, decay, scale):
    """int_0^dt (1 + tau / scale)^-decay dtau (units of T)."""
    if abs(decay - 1.0) < 1e-12:
        return scale * math.log1p(dt / scale)
    return scale * ((1.0 + dt / scale) ** (1.0 - decay) - 1.0) / (1.0 - decay)


def _decay_ramp_integral(a, ramp, decay, scale):
    """int_0^a (1 + tau / scale)^-decay S(tau / ramp) dtau for 0 <= a <= ramp.

    12-point Gauss-Legendre: the integrand is a cubic times a smooth power.
    """
    if a <= 0.0:
        return 0.0
    nodes, weights = _GAUSS
    tau = 0.5 * a * (nodes + 1.0)
    u = tau / ramp
    smooth = u * u * (3.0 - 2.0 * u)
    return 0.5 * a * float(np.dot(weights, smooth * (1.0 + tau / scale) ** -decay))


@dataclass
class BandMotion:
    """The band centre c(t): c' piecewise constant (or a decaying power), joined by C1 ramps.

    Each plan starts at ``start`` from the centre and speed the previous plan
    had there and ramps the speed to ``target`` over ``ramp`` (smoothstep), so
    c and c' are continuous for all t.  :meth:`replan` only changes c(t) for
    t > start: what IDA has already integrated stays consistent.  The
    attributes below are the current plan and the constructor's arguments, in
    this order; :attr:`previous` keeps up to 16 earlier plans for times before
    ``start``.

    Attributes
    ----------
    start : float
        Time the current plan starts (units of T).  Default 0.
    centre : float
        c(start) (units of L).  Default 0.
    speed : float
        c'(start) (units of L/T).  Default 0.
    target : float
        The speed reached at ``start + ramp`` and kept after it (units of L/T).
        Default 0.
    ramp : float
        Duration of the smoothstep from ``speed`` to ``target`` (units of T),
        > 0.  Default 1.
    decay : float
        Exponent of the decay of the plan's speed (dimensionless, >= 0): c'(t) is
        the ramped speed times ``(1 + (t - start) / scale)^-decay``, so a plan
        can keep pace with a decelerating front.  Default 0 (constant speeds).
    scale : float
        Time scale of that decay (units of T), > 0.  Default 1.

    Examples
    --------
    >>> from osmofilm.solve.mesh import BandMotion
    >>> motion = BandMotion(start=0.0, centre=60.0, speed=0.0, target=0.01, ramp=100.0)
    >>> motion.position(0.0), motion.position(50.0), motion.position(200.0)  # (c, c')
    ((60.0, 0.0), (60.09375, 0.005), (61.5, 0.01))
    >>> before = motion.position(150.0)
    >>> motion.replan(150.0, target=0.0, ramp=100.0)  # stop again, from t = 150 on
    >>> motion.position(150.0) == before, motion.position(300.0)
    (True, (61.5, 0.0))
    >>> motion.position(100.0)  # earlier times keep the earlier plan
    (60.5, 0.01)

    A speed that decays like (t + 100)^-0.5 after t = 300, reached in a smooth ramp:

    >>> motion.replan(300.0, target=0.01, ramp=100.0, decay=0.5, scale=400.0)
    >>> motion.position(300.0) == (61.5, 0.0), round(motion.position(1500.0)[1], 6)
    (True, 0.005)
    """

    start: float = 0.0
    centre: float = 0.0
    speed: float = 0.0
    target: float = 0.0
    ramp: float = 1.0
    decay: float = 0.0
    scale: float = 1.0
    #: Earlier plans (start, centre, speed, target, ramp, decay, scale), newest last,
    #: at most 16.
    #: Output times are interpolated behind the integrator, which may already have
    #: re-planned.
    previous: list = field(default_factory=list, repr=False)

    def _plan(self, t: float) -> tuple:
        plan = (self.start, self.centre, self.speed, self.target, self.ramp, self.decay, self.scale)
        for earlier in reversed(self.previous):
            if t >= plan[0]:
                break
            plan = earlier
        return plan

    def position(self, t: float) -> tuple[float, float]:
        """(c(t), c'(t)) from the plan in force at time t."""
        start, centre, speed, target, ramp, decay, scale = self._plan(t)
        dt = max(t - start, 0.0)
        change = target - speed
        s_val, s_int = _ramp(dt / ramp)
        if decay == 0.0:
            return centre + speed * dt + change * ramp * s_int, speed + change * s_val
        # c'(t) = D(t) (speed + change S(dt / ramp)), D = (1 + dt / scale)^-decay
        factor = (1.0 + dt / scale) ** -decay
        ramped = _decay_ramp_integral(min(dt, ramp), ramp, decay, scale)
        moved = speed * _decay_integral(dt, decay, scale) + change * ramped
        if dt > ramp:
            moved += change * (
                _decay_integral(dt, decay, scale) - _decay_integral(ramp, decay, scale)
            )
        return centre + moved, factor * (speed + change * s_val)

    def replan(
        self, t: float, target: float, ramp: float, decay: float = 0.0, scale: float = 1.0
    ) -> None:
        """From time t on, ramp the speed from its current value to ``target``.

        With ``decay`` > 0 both the current speed and ``target`` are multiplied by
        ``(1 + (t' - t) / scale)^-decay`` at later times t' (``scale`` in units of
        T): a speed that decays like a power of the time.
        """
        self.previous.append(self._plan(math.inf))
        del self.previous[:-16]
        self.centre, self.speed = self.position(t)
        self.start, self.target, self.ramp = float(t), float(target), float(ramp)
        self.decay, self.scale = float(decay), float(scale)

    def plan_at(self, t: float) -> "BandMotion":
        """The plan in force at time t, as a motion of its own (for checkpoints)."""
        return BandMotion(*self._plan(t))

    def as_dict(self) -> dict:
        """The current plan by name (without ``previous``); ``BandMotion(**d)`` rebuilds it."""
        return {
            "start": self.start,
            "centre": self.centre,
            "speed": self.speed,
            "target": self.target,
            "ramp": self.ramp,
            **({"decay": self.decay, "scale": self.scale} if self.decay else {}),
        }


@dataclass
class MovingMesh:
    """Nodes x_i(t) and velocities w_i(t) of the moving-band mesh.

    The nodes at time t are ``mapping.nodes(c(t), cells)`` with c(t) from
    ``motion``; their velocities are ``w_i = mapping.node_shift(x, c) c'(t)``.
    The attributes are the constructor's arguments.

    Attributes
    ----------
    mapping : BandMapping
        The node pattern as a function of the band centre.
    motion : BandMotion
        The band centre c(t) (re-planned by a :class:`BandController` during a run).
    cells : int
        Number of cells N (nodes N + 1), fixed for the whole run; 0 (the
        default) means ``mapping.cells()``.
    geometry : {'planar', 'radial'}
        Geometry of the cells (see :mod:`osmofilm.model.grid`).  Default 'planar'.
    compiled : bool or None
        Whether the frames the DAE reads at every new time
        (:meth:`osmofilm.solve.geometry.MovingGeometry.at`) come from the compiled
        :func:`osmofilm.solve.kernels.frame_kernel` (True) or from :meth:`at`
        (False, numpy); None (the default): compiled if numba is installed.

    Examples
    --------
    >>> from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh
    >>> mesh = MovingMesh(BandMapping(length=300.0, fine_spacing=0.5, band=10.0),
    ...                   BandMotion(centre=60.0, speed=0.01, target=0.01))
    >>> for t in (0.0, 5000.0):  # the band moves from c = 60 to c = 110
    ...     cells, w = mesh.at(t)  # light Cells and node velocities (units of L/T)
    ...     grid = mesh.grid(t)    # the same nodes as a validated Grid
    ...     print(cells.size == grid.size == mesh.cells + 1, grid.settings["centre"],
    ...           round(float(grid.min_spacing), 2), float(w[0]), float(w[-1]))
    True 60.0 0.47 0.0 0.0
    True 110.0 0.49 0.0 0.0
    >>> cells, w = mesh.at(5000.0)
    >>> bool(np.allclose(cells.volumes, mesh.grid(5000.0).volumes)), bool(w.max() < 0.01)
    (True, True)
    """

    mapping: BandMapping
    motion: BandMotion
    cells: int = 0
    geometry: str = "planar"
    compiled: bool | None = None
    _cache: tuple = field(default=(None, None), repr=False)

    def __post_init__(self) -> None:
        if self.cells <= 0:
            self.cells = self.mapping.cells(self.motion.position(self.motion.start)[0])

    def at(self, t: float) -> tuple["Cells", np.ndarray]:
        """(cells, node velocities) at time t; cached for the last t asked.

        The residual asks for this at every new time, so it is a light
        :class:`Cells` rather than a validated :class:`~osmofilm.model.grid.Grid`.
        """
        if self._cache[0] == t:
            return self._cache[1]
        centre, speed = self.motion.position(t)
        x = self.nodes(centre, t)
        velocity = self.mapping.node_shift(x, centre) * speed
        value = (Cells(x, self.geometry), velocity)
        self._cache = (t, value)
        return value

    def grid(self, t: float) -> Grid:
        """The mesh at time t as a :class:`~osmofilm.model.grid.Grid` (for output)."""
        centre, _ = self.motion.position(t)
        return Grid(
            self.nodes(centre, t),
            settings={"kind": "moving", **self.mapping.as_dict(), "centre": float(centre)},
            geometry=self.geometry,
        )

    def nodes(self, centre: float, t: float) -> np.ndarray:
        """The nodes for the band at ``centre`` (units of L), asked for at time ``t``
        (units of T); raises :class:`BandPlacementError` where the mapping cannot
        lay its cells out."""
        try:
            return self.mapping.nodes(centre, self.cells)
        except ValueError as exc:
            raise BandPlacementError(centre, t, self.mapping.length, str(exc)) from exc


class Cells:
    """Node positions with the volumes, face areas and spacings the operators use.

    The attributes of :class:`~osmofilm.model.grid.Grid` that the residual reads,
    computed the same way but without validation, read-only flags or
    ``settings``: what :meth:`MovingMesh.at` returns at every new time.

    Parameters
    ----------
    nodes : ndarray, shape (N,)
        Strictly increasing node positions (units of L); kept, not copied.
    geometry : {'planar', 'radial'}
        As for :class:`~osmofilm.model.grid.Grid` (volumes and face areas from
        :func:`osmofilm.model.grid.cell_geometry`).

    Attributes
    ----------
    nodes, geometry :
        As given.
    size : int
        N.
    spacing, inverse_spacing : ndarray, shape (N - 1,)
        Interval lengths (units of L) and their inverses.
    volumes, inverse_volumes : ndarray, shape (N,)
        Control volumes (units of L, or L^2 radial) and their inverses.
    face_areas : ndarray, shape (N - 1,)
        1 (planar) or 2 pi r at the face radii (radial, units of L).
    face_weights : ndarray, shape (N - 1,)
        ``inverse_spacing * face_areas``.

    Examples
    --------
    >>> from osmofilm.model.grid import Grid
    >>> from osmofilm.solve.mesh import Cells
    >>> nodes = np.array([0.0, 1.0, 3.0, 4.0])
    >>> Cells(nodes, "planar").volumes.tolist()
    [0.5, 1.5, 1.5, 0.5]
    >>> disc, grid = Cells(nodes, "radial"), Grid(nodes, geometry="radial")
    >>> bool(np.allclose(disc.volumes, grid.volumes)), bool(np.allclose(disc.face_areas,
    ...                                                                 grid.face_areas))
    (True, True)
    """

    __slots__ = (
        "nodes",
        "geometry",
        "size",
        "spacing",
        "inverse_spacing",
        "volumes",
        "inverse_volumes",
        "face_areas",
        "face_weights",
    )

    def __init__(self, nodes: np.ndarray, geometry: str):
        self.nodes, self.geometry, self.size = nodes, geometry, nodes.size
        spacing, volumes, self.face_areas = cell_geometry(nodes, geometry)
        self.spacing, self.inverse_spacing = spacing, 1.0 / spacing
        self.volumes, self.inverse_volumes = volumes, 1.0 / volumes
        # x 1 is exact: planar cells share the array.
        planar = geometry == "planar"
        self.face_weights = (
            self.inverse_spacing if planar else self.inverse_spacing * self.face_areas
        )


@dataclass
class BandController:
    """Keeps the band centre on the front by re-planning :class:`BandMotion`.

    At each check the front speed is fitted over the recent ``window`` fraction of
    the elapsed time; the new target speed is that speed plus the offset of the
    front from the centre divided by ``relax * (t + t0)``, reached over a ramp of
    ``ramp * (t + t0)``.  A re-plan happens only when the front is, or at the
    planned speed would within that horizon be, more than ``tolerance * band``
    away from the centre, so c(t) changes rarely and smoothly; the time scales
    grow with t because the front decelerates on the scale of the elapsed time.
    While a ramp is under way no new one is planned unless the front is more
    than half a band from the centre and still moving away from it.  After
    the first re-plan, a front that would move less than ``tolerance * band``
    over the horizon has stopped: the band is brought to rest and kept there
    while the front stays within twice that of the centre.  Until its first
    re-plan the centre stays where it started while the front is less than
    ``hold * band`` ahead of it and less than half a band behind: a drop that
    first contracts and swells back in place (the start of an active run)
    keeps a mesh at rest.  The attributes are also the constructor's arguments.

    Attributes
    ----------
    band : float
        Half-width of the fine band (units of L).  Default 30.
    window : float
        Fraction of the elapsed time (t + t0) over which the front speed is
        fitted (dimensionless).  Default 0.3.
    relax : float
        Horizon ``relax * (t + t0)`` over which an offset is made up
        (dimensionless).  Default 0.2.
    ramp : float
        Ramp duration ``ramp * (t + t0)`` of a new plan (dimensionless).
        Default 0.05.
    tolerance : float
        Offset, as a fraction of ``band``, that triggers a re-plan
        (dimensionless).  Default 0.125.
    t0 : float
        Time offset of the scales above (units of T).  Default 1e3.
    hold : float
        Before the first re-plan, the lead of the front over the centre, as a
        fraction of ``band``, below which the centre stays at rest
        (dimensionless, in [0, 0.5); 0: no hold, the centre follows the front
        from the start).  Default 0.05.
    plan : {'constant', 'power'}
        'constant' (the default): the rules above, piecewise-constant speeds.
        'power': keep pace with the front instead of re-centring it.  The front
        is fitted over the window as a quadratic in ln(t + t0), which gives its
        speed v at t and the exponent p of its decay, v ~ (t + t0)^-p (clipped
        to [0, ``max_decay``]); the plan's speed then decays with that exponent.
        A re-plan happens when the front would drift more than ``pace * band``
        from the band over the horizon (both at their present plans), or is more
        than ``offset_limit * band`` from the centre; the new speed is
        ``v + offset / (offset_relax * (t + t0))``, so offsets are made up slowly
        (every cell the front crosses costs IDA steps).  ``pace`` replaces
        ``tolerance`` in the stop rule; the hold and the ramp rule are as above.
    pace : float
        'power': the drift, as a fraction of ``band``, that triggers a re-plan
        (dimensionless).  Default 0.02.
    offset_limit : float
        'power': the offset, as a fraction of ``band``, that triggers a re-plan
        (dimensionless).  Default 0.25.
    offset_relax : float
        'power': offsets are made up over ``offset_relax * (t + t0)``
        (dimensionless).  Default 3.
    max_decay : float
        'power': the largest decay exponent fitted (dimensionless).  Default 2.
    times, fronts : list of float
        The recent checks: times (units of T) and front positions (units of L).
    replans : int
        Re-plans made so far.

    Examples
    --------
    A front moving at 0.02 L/T, checked every 10 T:

    >>> from osmofilm.solve.mesh import BandController, BandMotion
    >>> controller = BandController(band=10.0, t0=10.0)
    >>> motion = BandMotion(centre=50.0)
    >>> for t in range(10, 2000, 10):
    ...     replanned = controller.update(motion, float(t), 50.0 + 0.02 * t)
    >>> centre, speed = motion.position(2000.0)
    >>> controller.replans > 0, abs(centre - 90.0) < controller.tolerance * controller.band
    (True, True)
    >>> round(speed, 2)  # the front speed
    0.02

    A front whose speed decays like (t + 10)^-0.5, followed with ``plan='power'``:

    >>> controller = BandController(band=10.0, t0=10.0, hold=0.0, plan="power")
    >>> motion = BandMotion(centre=50.0)
    >>> for t in np.geomspace(10.0, 1e6, 2000):
    ...     replanned = controller.update(motion, float(t), 50.0 + 0.1 * np.sqrt(t + 10.0))
    >>> centre, speed = motion.position(1e6)
    >>> bool(abs(50.0 + 0.1 * np.sqrt(1e6 + 10.0) - centre) < 0.25 * controller.band)
    True
    >>> round(motion.decay, 2), bool(abs(speed / (0.05 / np.sqrt(1e6 + 10.0)) - 1) < 0.05)
    (0.5, True)
    """

    band: float = BAND
    window: float = 0.3
    relax: float = 0.2
    ramp: float = 0.05
    tolerance: float = 0.125
    t0: float = 1e3
    hold: float = 0.05
    plan: str = "constant"
    pace: float = 0.02
    offset_limit: float = 0.25
    offset_relax: float = 3.0
    max_decay: float = 2.0
    times: list = field(default_factory=list)
    fronts: list = field(default_factory=list)
    replans: int = 0

    def _ahead(self, motion, t, front, speed, decay) -> float:
        """The offset front - centre over the horizon, both at their present plans."""
        scale = t + self.t0
        horizon = self.relax * scale
        if self.plan != "power":
            return front - motion.position(t)[0] + (speed - motion.target) * horizon
        future = front + speed * _decay_integral(horizon, decay, scale)
        return future - motion.position(t + horizon)[0]

    def update(self, motion: BandMotion, t: float, front: float) -> bool:
        """Record the front at time t; re-plan ``motion`` if needed (True if it did)."""
        if not math.isfinite(front):
            return False
        self.times.append(t)
        self.fronts.append(front)
        times = np.asarray(self.times)
        recent = times >= t - self.window * (t + self.t0)
        if np.count_nonzero(recent) < 3 or np.ptp(times[recent]) <= 0:
            return False  # too little history to estimate the front speed
        centre, _ = motion.position(t)
        held = self.hold > 0 and self.replans == 0
        if held and -0.5 * self.band < front - centre < self.hold * self.band:
            return False  # the drop contracts or swells in place: keep the mesh at rest
        scale = t + self.t0
        horizon = self.relax * scale
        offset = front - centre
        decay = 0.0
        if self.plan == "power" and np.count_nonzero(recent) >= 5:
            # The front as a quadratic in tau = ln(t + t0) over the window: for
            # x - x0 ~ (t + t0)^(1 - decay), d2x/dtau2 = (1 - decay) dx/dtau, a ratio
            # taken at the window's middle (where the fit is best); the speed at t.
            tau = np.log(times[recent] + self.t0)
            middle = float(tau.mean())
            c2, c1, _ = np.polyfit(tau - middle, np.asarray(self.fronts)[recent], 2)
            speed = float(c1 + 2.0 * c2 * (math.log(scale) - middle)) / scale
            if c1 != 0.0:
                decay = min(max(1.0 - 2.0 * float(c2) / float(c1), 0.0), self.max_decay)
        else:
            speed = float(np.polyfit(times[recent], np.asarray(self.fronts)[recent], 1)[0])
        # Leave the plan alone while the front stays well inside the band now and over
        # the horizon at the planned speed: every re-plan is a kink in c'' that costs
        # IDA a few short steps.
        slack = (self.pace if self.plan == "power" else self.tolerance) * self.band
        # A front that would move less than the slack over the horizon has (nearly)
        # stopped: stop the band near it and leave it there (following the last
        # creep back and forth moves the cells under a contact line at rest).
        stopped = self.replans > 0 and abs(speed) * horizon < slack and abs(offset) < 2 * slack
        if stopped:
            planned = motion.position(t)[1] if self.plan == "power" else motion.target
            if abs(planned) * horizon < slack:
                return False
            target = 0.0
        elif self.plan == "power":
            # Keep pace with the front rather than re-centre it: the band moves the
            # front across its cells only by the drift between the two speeds.
            drift = self._ahead(motion, t, front, speed, decay) - offset
            if abs(offset) < self.offset_limit * self.band and abs(drift) < slack:
                return False
            target = speed + offset / (self.offset_relax * scale)
        elif abs(offset) < slack and abs(self._ahead(motion, t, front, speed, decay)) < slack:
            return False
        else:
            target = speed + offset / horizon
        # Let a ramp finish before planning the next one (a ramp restarted every check
        # never gets off its flat start), unless the front is leaving the band: more
        # than half a band away and still moving away from the centre.
        ramp = self.ramp * scale
        if t < motion.start + motion.ramp:
            leaving = (speed - motion.position(t)[1]) * offset > 0
            if abs(offset) < 0.5 * self.band or not leaving:
                return False
            # A ramp replaced while under way ends when it would have: a new full
            # ramp at every check would start flat every time and the speed would
            # never leave its present value (the band ran out of the domain behind
            # a cap it should have turned back to).
            ramp = motion.start + motion.ramp - t
        if stopped:
            decay = 0.0
        motion.replan(t, target, ramp, decay=decay, scale=scale)
        self.replans += 1
        # Keep the history short: only the fitting window is ever used.
        keep = times >= t - 2 * self.window * scale
        self.times = list(times[keep])
        self.fronts = list(np.asarray(self.fronts)[keep])
        return True
