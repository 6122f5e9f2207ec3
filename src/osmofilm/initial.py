"""Initial states: the film (h, Psi) and substrate (xi) on the nodes of a grid."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .grid import Grid
from .parameters import Parameters, require_positive
from .physics import equilibrium_contact_angle

__all__ = ["State", "parabolic_drop", "drop_radius"]


@dataclass(frozen=True, eq=False)
class State:
    """Film height h, biomass Psi and substrate displacement xi, each shape (N,)."""

    h: np.ndarray
    psi: np.ndarray
    xi: np.ndarray

    def __post_init__(self) -> None:
        for name in ("h", "psi", "xi"):
            arr = np.array(getattr(self, name), dtype=float)
            if arr.ndim != 1:
                raise ValueError(f"initial {name} must be a 1-D array, got shape {arr.shape}")
            if not np.all(np.isfinite(arr)):
                i = int(np.argmax(~np.isfinite(arr)))
                raise ValueError(f"initial {name} must be finite; {name}[{i}] = {arr[i]!r}")
            object.__setattr__(self, name, arr)
        if not (self.h.shape == self.psi.shape == self.xi.shape):
            raise ValueError(f"initial h, psi, xi must have one shape, got {self.h.shape}, "
                             f"{self.psi.shape}, {self.xi.shape}")
        if np.any(self.h <= 0):
            i = int(np.argmax(self.h <= 0))
            raise ValueError(f"initial h must be > 0 everywhere; h[{i}] = {self.h[i]!r}")
        phi = self.psi / self.h
        bad = (phi <= 0) | (phi >= 1)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ValueError(f"initial phi = psi/h must lie in (0, 1); phi[{i}] = {phi[i]!r} "
                             f"(psi = {self.psi[i]!r}, h = {self.h[i]!r})")

    def check_grid(self, grid: Grid) -> None:
        if self.h.size != grid.size:
            raise ValueError(f"initial state has {self.h.size} points but the grid has "
                             f"{grid.size} nodes")


def drop_radius(h0max: float) -> float:
    """Where the parabola h0max - theta_eq^2 x^2 / (4 h0max) meets the adsorption layer h = 1."""
    theta = equilibrium_contact_angle()
    return 2.0 * math.sqrt(h0max * (h0max - 1.0)) / theta


def parabolic_drop(grid: Grid, params: Parameters | None = None, h0max: float = 20.0,
                   smoothing: float = 0.2) -> State:
    """The initial drop of the SI: h0 = h0max - theta_eq^2 x^2 / (4 h0max) on the layer h = 1.

    The floor at h = 1 is smoothed over ``smoothing`` height units (a softplus) so
    that the curvature is resolved; Psi0 = phi_eq h0 and xi0 = 0.

    Parameters
    ----------
    grid : Grid
        Nodes x (units of L), mirror end at x = 0.
    params : Parameters, optional
        Supplies phi_eq (default Parameters()).
    h0max : float
        Apex height (units of h_a), > 1.
    smoothing : float
        Height range (units of h_a) over which the cap joins the layer, > 0.
    """
    params = params or Parameters()
    if not (isinstance(h0max, (int, float)) and math.isfinite(h0max) and h0max > 1.0):
        raise ValueError(f"h0max must be a finite number > 1 (the adsorption layer), got {h0max!r}")
    require_positive("smoothing", smoothing)
    theta = equilibrium_contact_angle()
    x = grid.nodes
    cap = h0max - theta**2 * x**2 / (4.0 * h0max) - 1.0
    h = 1.0 + smoothing * np.logaddexp(0.0, cap / smoothing)
    return State(h=h, psi=params.phi_eq * h, xi=np.zeros_like(h))
