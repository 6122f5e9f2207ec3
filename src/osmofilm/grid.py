"""Nonuniform 1D grids and conservative second-order finite-volume operators.

Nodes ``x_0 = 0 < x_1 < ... < x_{N-1} = length`` carry the unknowns; each node
owns the control volume between the midpoints of its neighbouring intervals
(half a cell at either end).  Fluxes live on the ``N - 1`` faces between nodes;
the boundary faces carry no flux (mirror / Neumann ends).  Because the
divergence is a difference of face fluxes, ``sum(volumes * divergence(F))`` is
zero to round-off for any face flux: the budgets of h and Psi are exact.

The geometry decides what a volume and a face are.  ``'planar'``: volumes are
lengths (units of L) and faces have area 1.  ``'radial'`` (axisymmetric, x is
the radius r, node 0 at r = 0): a cell is the annulus between its face radii,
volume pi (r_out^2 - r_in^2) (units of L^2), and a face at radius r has the
circumference 2 pi r as its area, so the operators are (1/r) d/dr (r d/dr) as
finite volumes and integrals are int 2 pi r (...) dr.

On a grid that is the image of a smooth mapping of a uniform grid the operators
are second-order accurate; :func:`refined_grid` builds such grids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .parameters import require_positive

__all__ = ["Grid", "refined_grid", "uniform_grid"]


@dataclass(frozen=True, eq=False)
class Grid:
    """A strictly increasing set of nodes on ``[nodes[0], nodes[-1]]``.

    Attributes
    ----------
    nodes : ndarray, shape (N,)
        Node positions (units of L).
    settings : dict
        How the grid was built (kept in output files to reproduce it).
    geometry : {'planar', 'radial'}
        See the module docstring; 'radial' needs ``nodes[0] == 0``.
    """

    nodes: np.ndarray
    settings: dict = field(default_factory=dict)
    geometry: str = "planar"

    def __post_init__(self) -> None:
        nodes = np.array(self.nodes, dtype=float)
        if nodes.ndim != 1 or nodes.size < 3:
            raise ValueError(f"grid nodes must be a 1-D array of at least 3 points, "
                             f"got shape {nodes.shape}")
        if not np.all(np.isfinite(nodes)):
            raise ValueError("grid nodes must be finite")
        steps = np.diff(nodes)
        if np.any(steps <= 0):
            bad = int(np.argmax(steps <= 0))
            raise ValueError(f"grid nodes must be strictly increasing; nodes[{bad}] = "
                             f"{nodes[bad]!r} >= nodes[{bad + 1}] = {nodes[bad + 1]!r}")
        nodes.setflags(write=False)
        object.__setattr__(self, "nodes", nodes)
        spacing = steps
        if self.geometry == "planar":
            volumes = np.empty_like(nodes)
            volumes[1:-1] = 0.5 * (spacing[1:] + spacing[:-1])
            volumes[0] = 0.5 * spacing[0]
            volumes[-1] = 0.5 * spacing[-1]
            face_areas = np.ones(nodes.size - 1)
        elif self.geometry == "radial":
            if nodes[0] != 0.0:
                raise ValueError(f"a radial grid must start at r = 0 (the colony centre), "
                                 f"got nodes[0] = {float(nodes[0])}")
            faces = np.concatenate([[0.0], 0.5 * (nodes[1:] + nodes[:-1]), [nodes[-1]]])
            volumes = np.pi * np.diff(faces**2)
            face_areas = 2.0 * np.pi * faces[1:-1]
        else:
            raise ValueError(f"geometry must be 'planar' or 'radial', got {self.geometry!r}")
        for name, arr in [("spacing", spacing), ("volumes", volumes),
                          ("face_areas", face_areas)]:
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "inverse_spacing", 1.0 / spacing)
        object.__setattr__(self, "inverse_volumes", 1.0 / volumes)

    # -- geometry -----------------------------------------------------------
    @property
    def size(self) -> int:
        """Number of nodes N."""
        return self.nodes.size

    @property
    def length(self) -> float:
        """Domain length nodes[-1] - nodes[0]."""
        return float(self.nodes[-1] - self.nodes[0])

    @property
    def min_spacing(self) -> float:
        return float(self.spacing.min())

    @property
    def max_ratio(self) -> float:
        """Largest ratio of neighbouring spacings (>= 1)."""
        r = self.spacing[1:] / self.spacing[:-1]
        return float(np.max(np.maximum(r, 1.0 / r)))

    # -- operators ------------------------------------------------------------
    def integrate(self, values: np.ndarray) -> np.ndarray:
        """Integral over the domain, ``sum(volumes * values)`` along the last axis."""
        return np.asarray(values) @ self.volumes

    def face_average(self, values: np.ndarray) -> np.ndarray:
        """Arithmetic mean of neighbouring node values, shape (N-1,)."""
        return 0.5 * (values[1:] + values[:-1])

    def face_gradient(self, values: np.ndarray) -> np.ndarray:
        """Difference quotient across each face, shape (N-1,)."""
        return np.diff(values) * self.inverse_spacing

    def divergence(self, flux: np.ndarray) -> np.ndarray:
        """Divergence of a face flux density (N-1,) over the control volumes, zero flux at
        the ends (the flux through a face is the density times the face area)."""
        if self.geometry != "planar":
            flux = flux * self.face_areas
        out = np.empty(self.size)
        out[0] = flux[0]
        out[1:-1] = flux[1:] - flux[:-1]
        out[-1] = -flux[-1]
        out *= self.inverse_volumes
        return out

    def laplacian(self, values: np.ndarray) -> np.ndarray:
        """d^2/dx^2 with zero slope at both ends, shape (N,)."""
        return self.divergence(self.face_gradient(values))

    def laplacian_stencil(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Coefficients (lower, diagonal, upper), each shape (N,), of :meth:`laplacian`.

        ``laplacian(u)[i] = lower[i] u[i-1] + diagonal[i] u[i] + upper[i] u[i+1]``
        (``lower[0]`` and ``upper[-1]`` are zero).
        """
        inv_dx = self.inverse_spacing * self.face_areas
        lower = np.zeros(self.size)
        upper = np.zeros(self.size)
        lower[1:] = inv_dx * self.inverse_volumes[1:]
        upper[:-1] = inv_dx * self.inverse_volumes[:-1]
        return lower, -(lower + upper), upper

    def with_geometry(self, geometry: str) -> "Grid":
        """The same nodes in another geometry ('planar' or 'radial')."""
        return Grid(self.nodes, settings=dict(self.settings), geometry=geometry)

    def describe(self) -> str:
        return (f"{self.geometry} grid, {self.size} nodes on [{self.nodes[0]:g}, {self.nodes[-1]:g}], spacing "
                f"{self.spacing.min():.3g}..{self.spacing.max():.3g}, max ratio {self.max_ratio:.3f}")


def uniform_grid(length: float, spacing: float) -> Grid:
    """Uniform grid on [0, length] with spacing at most ``spacing``."""
    require_positive("length", length)
    require_positive("spacing", spacing)
    n = max(2, int(math.ceil(length / spacing)))
    return Grid(np.linspace(0.0, length, n + 1),
                settings={"kind": "uniform", "length": float(length), "spacing": float(spacing)})


def refined_grid(length: float = 2000.0, centres=(50.0,), fine_spacing: float = 0.25,
                 band: float = 15.0, max_spacing: float = 4.0, growth: float = 1.05) -> Grid:
    """A grid fine near ``centres`` and smoothly graded coarser elsewhere.

    The local spacing is ``min(max_spacing, fine_spacing + (growth - 1) * d(x))``,
    where ``d`` is the distance from the nearest band ``[c - band, c + band]``;
    neighbouring spacings therefore differ by at most a factor ``growth``.
    Nodes are placed at equal increments of ``int dx / spacing(x)``, a smooth
    mapping of a uniform grid, so the operators stay second order.  Halving
    ``fine_spacing``, ``max_spacing`` and ``growth - 1`` together refines the same
    mapping by a factor 2.

    Parameters
    ----------
    length : float
        Domain [0, length] (units of L).
    centres : sequence of float
        Positions that need the fine spacing (contact line, wetting ridge).
    fine_spacing, band, max_spacing : float
        Spacing inside the bands, band half-width and largest spacing (units of L).
    growth : float
        Largest ratio of neighbouring spacings, in (1, 1.5].
    """
    require_positive("length", length)
    require_positive("fine_spacing", fine_spacing)
    require_positive("max_spacing", max_spacing)
    if not (band >= 0 and math.isfinite(band)):
        raise ValueError(f"band must be >= 0 and finite, got {band!r}")
    if not (1.0 < growth <= 1.5):
        raise ValueError(f"growth must be in (1, 1.5], got {growth!r}")
    if max_spacing < fine_spacing:
        raise ValueError(f"max_spacing ({max_spacing!r}) must be >= fine_spacing ({fine_spacing!r})")
    centres = np.atleast_1d(np.asarray(centres, dtype=float))
    if centres.size == 0 or not np.all(np.isfinite(centres)):
        raise ValueError(f"centres must be a non-empty sequence of finite numbers, got {centres!r}")
    # Tabulate the density 1/spacing finely, integrate, and invert the mapping.
    x = np.linspace(0.0, length, int(min(4e6, max(1e4, 8 * length / fine_spacing))) + 1)
    distance = np.min(np.maximum(np.abs(x[:, None] - centres[None, :]) - band, 0.0), axis=1)
    spacing = np.minimum(max_spacing, fine_spacing + (growth - 1.0) * distance)
    density = 1.0 / spacing
    xi = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(x))])
    n_cells = max(2, int(round(xi[-1])))
    nodes = np.interp(np.linspace(0.0, xi[-1], n_cells + 1), xi, x)
    nodes[0], nodes[-1] = 0.0, float(length)
    return Grid(nodes, settings={"kind": "refined", "length": float(length),
                                 "centres": [float(c) for c in centres],
                                 "fine_spacing": float(fine_spacing), "band": float(band),
                                 "max_spacing": float(max_spacing), "growth": float(growth)})
