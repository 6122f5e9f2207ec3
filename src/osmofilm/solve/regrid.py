"""Regridding that follows the front: when to regrid, the new grid, and the transfer.

A spreading film carries its contact line (and the wetting ridge with it) far
beyond where it started, so the fine band of the grid must move along.  The
driver asks :meth:`RegridPolicy.needs_regrid` every few steps; when the front
has moved ``trigger * band`` away from the band centre, a new grid centred on
the front is built and the state is moved onto it by :func:`transfer`, which
keeps int h and int Psi to round-off and h > 0, 0 < phi < 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import BAND, BEHIND_SPACING, FINE_SPACING, GROWTH, MAX_SPACING
from ..model.grid import Grid, refined_grid
from ..model.initial import State
from ..model.parameters import require_positive
from ..model.variants.paper import PHI_EPS

__all__ = ["RegridPolicy", "transfer", "interpolate_conservative"]


@dataclass(frozen=True)
class RegridPolicy:
    """How the moving fine band is laid out and when it moves.

    The band layout of a run's :class:`~osmofilm.run.config.MeshSettings`
    (``MeshSettings.layout()``); the grids are :func:`osmofilm.model.grid.refined_grid`
    with one band centred on the front.

    Attributes
    ----------
    fine_spacing : float
        Spacing in the band around the front (units of L).
    band : float
        Half-width of the fine band (units of L).
    max_spacing, growth : float
        Coarsest spacing (units of L) and largest neighbour ratio (in (1, 1.5])
        outside the band.
    trigger : float
        Regrid once ``|front - centre|`` > trigger * band, in (0, 1).
    check_every : int
        Internal steps between front checks.
    behind_spacing : float
        Moving mesh only (``simulate(mesh='moving')``): the largest spacing behind
        the front, inside the film (units of L; see
        :class:`osmofilm.solve.mesh.BandMapping`).

    Raises
    ------
    ValueError
        Non-positive spacings or band, ``trigger`` outside (0, 1), ``check_every``
        not an int >= 1, or ``trigger * band`` below 4 fine spacings.

    Examples
    --------
    >>> from osmofilm.solve.regrid import RegridPolicy
    >>> policy = RegridPolicy(fine_spacing=0.5)
    >>> grid = policy.grid_for(300.0, centre=50.0)
    >>> round(grid.min_spacing, 2), float(grid.nodes[-1])  # fine around x = 50
    (0.5, 300.0)
    >>> policy.needs_regrid(front=60.0, centre=50.0)  # 10 < trigger * band = 15
    False
    >>> policy.needs_regrid(front=70.0, centre=50.0)
    True
    >>> osmofilm.MeshSettings("regrid", fine_spacing=0.5).layout() == policy
    True
    """

    fine_spacing: float = FINE_SPACING
    band: float = BAND
    max_spacing: float = MAX_SPACING
    growth: float = GROWTH
    trigger: float = 0.5
    check_every: int = 10
    behind_spacing: float = BEHIND_SPACING

    def __post_init__(self) -> None:
        for name in ("fine_spacing", "band", "max_spacing"):
            require_positive(name, getattr(self, name))
        if not (0.0 < self.trigger < 1.0):
            raise ValueError(f"trigger must be in (0, 1), got {self.trigger!r}")
        if not (isinstance(self.check_every, int) and self.check_every >= 1):
            raise ValueError(f"check_every must be an int >= 1, got {self.check_every!r}")
        if self.trigger * self.band < 4 * self.fine_spacing:
            raise ValueError(
                f"trigger * band ({self.trigger * self.band!r}) must exceed "
                f"4 fine spacings ({4 * self.fine_spacing!r})"
            )

    def grid_for(self, length: float, centre: float) -> Grid:
        """The grid refined around ``centre`` on [0, length] (units of L)."""
        return refined_grid(
            length,
            centres=[centre],
            fine_spacing=self.fine_spacing,
            band=self.band,
            max_spacing=self.max_spacing,
            growth=self.growth,
        )

    def needs_regrid(self, front: float, centre: float) -> bool:
        """Whether a finite ``front`` is more than ``trigger * band`` from the band
        ``centre`` (both units of L)."""
        return bool(np.isfinite(front)) and abs(front - centre) > self.trigger * self.band

    def output_grid(self, length: float, centres) -> Grid:
        """One grid that resolves every band used: fine around all ``centres``."""
        return refined_grid(
            length,
            centres=sorted(set(float(c) for c in centres)),
            fine_spacing=self.fine_spacing,
            band=self.band,
            max_spacing=self.max_spacing,
            growth=self.growth,
        )

    def as_dict(self) -> dict:
        """All settings by name (plain floats and ints); ``RegridPolicy(**d)`` rebuilds it."""
        return {
            "fine_spacing": self.fine_spacing,
            "band": self.band,
            "max_spacing": self.max_spacing,
            "growth": self.growth,
            "trigger": self.trigger,
            "check_every": self.check_every,
            "behind_spacing": self.behind_spacing,
        }


def interpolate_conservative(
    old: Grid, new: Grid, values: np.ndarray, multiplicative: bool
) -> np.ndarray:
    """Linear interpolation from ``old`` to ``new`` nodes, corrected to keep the integral.

    The correction is a factor (``multiplicative=True``: keeps the sign, for
    positive fields) or a constant (otherwise); it is of the size of the
    interpolation error, O(dx^2).  The integrals are those of the grids'
    geometry (:meth:`osmofilm.model.grid.Grid.integrate`); both grids should cover the
    same domain (``np.interp`` holds the end values beyond ``old``).

    Parameters
    ----------
    old, new : Grid
        The grid ``values`` live on (M nodes) and the target grid (N nodes).
    values : ndarray, shape (M,)
        Node values on ``old`` (any unit, e.g. h in units of h_a).
    multiplicative : bool
        Correct by a factor (no correction when the interpolated integral is 0)
        rather than by a constant.

    Returns
    -------
    ndarray, shape (N,)
        Values on ``new`` (unit of ``values``) whose integral over ``new``
        equals that of ``values`` over ``old`` to round-off, on planar and
        radial grids.

    Examples
    --------
    >>> from osmofilm.solve.regrid import interpolate_conservative
    >>> old = osmofilm.refined_grid(length=300.0, centres=(50.0,))
    >>> new = osmofilm.refined_grid(length=300.0, centres=(80.0,))
    >>> h = 1.0 + 19.0 * np.maximum(1.0 - (old.nodes / 48.0)**2, 0.0)  # a drop
    >>> moved = interpolate_conservative(old, new, h, multiplicative=True)
    >>> moved.shape == new.nodes.shape, bool(moved.min() > 0)
    (True, True)
    >>> bool(np.isclose(new.integrate(moved), old.integrate(h), rtol=1e-14, atol=0))
    True
    >>> plain = np.interp(new.nodes, old.nodes, h)  # uncorrected: off by O(dx^2)
    >>> bool(abs(new.integrate(plain) - old.integrate(h)) > 1e-6)
    True
    """
    target = old.integrate(values)
    out = np.interp(new.nodes, old.nodes, values)
    got = new.integrate(out)
    if multiplicative:
        if got != 0.0:
            out *= target / got
    else:
        # Spread over the grid's measure: its length, or its area on a radial grid.
        out += (target - got) / new.integrate(np.ones_like(out))
    return out


def transfer(old: Grid, new: Grid, state: State) -> State:
    """Move (h, Psi, xi) from ``old`` to ``new``, keeping int h and int Psi.

    h and Psi are interpolated linearly and rescaled to their old integrals
    (:func:`interpolate_conservative`); Psi is then capped at (1 - PHI_EPS) h
    (:data:`osmofilm.model.variants.paper.PHI_EPS`, the residual's evaluation floor of phi)
    (interpolation can only push phi out of (0, 1) where it is already within
    round-off of the bounds).  xi is not a conserved quantity and is
    interpolated linearly.

    Parameters
    ----------
    old, new : Grid
        The grid of ``state`` (M nodes) and the target grid (N nodes) on the
        same domain.
    state : State
        h, Psi, xi on ``old`` (units of h_a), each shape (M,).

    Returns
    -------
    State
        h, Psi, xi on ``new`` (units of h_a), each shape (N,), with h > 0 and
        0 < phi < 1.

    Examples
    --------
    >>> from osmofilm.solve.regrid import transfer
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> old = osmofilm.refined_grid(length=300.0, centres=(50.0,))
    >>> new = osmofilm.refined_grid(length=300.0, centres=(80.0,))
    >>> state = osmofilm.parabolic_drop(old, params)
    >>> moved = transfer(old, new, state)
    >>> moved.h.size == new.size
    True
    >>> [bool(np.isclose(new.integrate(a), old.integrate(b), rtol=1e-14, atol=0))
    ...  for a, b in ((moved.h, state.h), (moved.psi, state.psi))]  # int h, int Psi kept
    [True, True]
    """
    h = interpolate_conservative(old, new, state.h, multiplicative=True)
    psi = interpolate_conservative(old, new, state.psi, multiplicative=True)
    xi = np.interp(new.nodes, old.nodes, state.xi)
    # A model's further fields are amounts per area (a surfactant's): their integrals kept.
    extra = {
        name: interpolate_conservative(old, new, values, multiplicative=False)
        for name, values in state.extra.items()
    }
    return State(h=h, psi=np.minimum(psi, (1.0 - PHI_EPS) * h), xi=xi, extra=extra)
