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

from ..defaults import DOMAIN_LENGTH, FINE_SPACING, GROWTH, MAX_SPACING
from ..model.parameters import require_positive

__all__ = [
    "Grid",
    "refined_grid",
    "uniform_grid",
    "cell_geometry",
    "face_difference",
    "face_mean",
    "cell_divergence",
    "divergence",
    "laplacian",
]


# -- the operators, written once ------------------------------------------------------
# Plain arithmetic on scalars or equal-shaped arrays, so that numpy calls them on
# whole arrays and numba compiles them into the node loop of osmofilm.solve.kernels.
def face_difference(left, right, weight):
    """(right - left) * weight across a face: a face gradient (weight 1/dx) or the
    flux of a Laplacian (weight A/dx).

    Parameters
    ----------
    left, right : float or ndarray
        Node values left and right of each face (any unit), shape (N - 1,) for
        the faces of a grid (or (..., N - 1)).
    weight : float or ndarray
        Per face: 1/spacing (units of 1/L) or face area / spacing.

    Returns
    -------
    float or ndarray
        The weighted difference, the broadcast shape (unit of the values times
        that of ``weight``).

    Examples
    --------
    >>> from osmofilm.model.grid import face_difference
    >>> face_difference(1.0, 4.0, 0.5)
    1.5
    """
    return (right - left) * weight


def face_mean(left, right):
    """(left + right) / 2 at a face: a node quantity (a mobility, a node velocity) on the face.

    Parameters
    ----------
    left, right : float or ndarray
        Node values left and right of each face (any unit), broadcastable.

    Returns
    -------
    float or ndarray
        The arithmetic mean, the broadcast shape, in the unit of the values.

    Examples
    --------
    >>> from osmofilm.model.grid import face_mean
    >>> face_mean(1.0, 4.0)
    2.5
    """
    return 0.5 * (right + left)


def cell_divergence(inflow, outflow, inverse_volume):
    """(outflow - inflow) / V: the net outflow of a cell per unit volume.

    Parameters
    ----------
    inflow, outflow : float or ndarray
        Flux through the cell's left and right face, times the face area (e.g.
        h_a L / T planar), broadcastable.
    inverse_volume : float or ndarray
        1 / V of the cell (units of 1/L planar, 1/L^2 radial).

    Returns
    -------
    float or ndarray
        The divergence on the node (e.g. h_a / T), the broadcast shape.

    Examples
    --------
    >>> from osmofilm.model.grid import cell_divergence
    >>> cell_divergence(1.0, 3.0, 0.5)
    1.0
    """
    return (outflow - inflow) * inverse_volume


def divergence(face_flux, inverse_volumes):
    """Divergence on the nodes of a face flux (times face area) with no-flux ends.

    :func:`cell_divergence` of every cell, with zero flux through the outer
    faces of the end cells, so ``volumes @ divergence(F)`` is zero to round-off.

    Parameters
    ----------
    face_flux : ndarray, shape (N - 1,)
        Flux times face area on the interior faces (e.g. h_a L / T planar).
    inverse_volumes : ndarray, shape (N,)
        1 / V of the cells.

    Returns
    -------
    ndarray, shape (N,)
        The divergence (unit of ``face_flux`` times that of ``inverse_volumes``).

    Examples
    --------
    >>> from osmofilm.model.grid import divergence
    >>> divergence(np.array([1.0, 3.0]), np.array([2.0, 1.0, 2.0])).tolist()
    [2.0, 2.0, -6.0]
    """
    # The no-flux ends as zero fluxes through the two outer faces (N + 1 faces in all),
    # so that every cell is one call of the same rule.
    closed = np.zeros(face_flux.size + 2)
    closed[1:-1] = face_flux
    return cell_divergence(closed[:-1], closed[1:], inverse_volumes)


def laplacian(values, face_weights, inverse_volumes):
    """Laplacian with zero slope at both ends: :func:`divergence` of the face differences.

    Parameters
    ----------
    values : ndarray, shape (N,)
        Node values (e.g. h + xi in units of h_a).
    face_weights : ndarray, shape (N - 1,)
        Face area / spacing (units of 1/L planar, dimensionless radial).
    inverse_volumes : ndarray, shape (N,)
        1 / V of the cells.

    Returns
    -------
    ndarray, shape (N,)
        The Laplacian on the nodes, in the unit of ``values`` per L^2.

    Examples
    --------
    >>> from osmofilm.model.grid import laplacian
    >>> x = np.arange(5.0)
    >>> laplacian(x**2, np.ones(4), np.array([2.0, 1.0, 1.0, 1.0, 2.0]))[1:-1].tolist()
    [2.0, 2.0, 2.0]
    """
    return divergence(face_difference(values[:-1], values[1:], face_weights), inverse_volumes)


def square_gradient_operators(node: dict, count: int, variable, face_weights, inverse_volumes):
    """The operators of a model's square-gradient energy terms at the nodes.

    For each term k, ``a_k |grad s_k|^2 / 2``: div_k, the node value of
    div(grad s_k) for a constant a_k and of div(a_k grad s_k) (a_k at a face the
    mean of its node values) for a field-dependent one; then, for each
    field-dependent term, sq_k, the node value of ``|grad s_k|^2`` (each adjacent
    face's square weighted by its share of the cell).  They are the exact
    variations of the discrete energy of
    :func:`osmofilm.model.physics.model_free_energy`.

    Parameters
    ----------
    node : dict of str to ndarray, shape (N,)
        The node terms ``s:<k>`` (and ``a:<k>`` of the field-dependent terms).
    count : int
        The number of square-gradient terms.
    variable : tuple of int
        The indices k of those with a field-dependent a_k.
    face_weights : ndarray, shape (N - 1,)
        Face area / spacing.
    inverse_volumes : ndarray, shape (N,)
        1 / V of the cells.

    Returns
    -------
    list of ndarray, shape (N,)
        div_0 ... div_{count-1}, then sq_k for k in ``variable``; units of s per L^2
        (times a) and s^2 per L^2.

    Examples
    --------
    >>> from osmofilm.model.grid import square_gradient_operators
    >>> x = np.arange(5.0)
    >>> node = {"s:0": x**2, "a:0": np.full(5, 2.0)}
    >>> div, sq = square_gradient_operators(node, 1, (0,), np.ones(4), np.ones(5))
    >>> div[1:-1].tolist(), sq[1:-1].tolist()  # 2 (x^2)'' = 4 and the mean of 1, 9, 25, 49
    ([4.0, 4.0, 4.0], [5.0, 17.0, 37.0])
    """
    divs, squares = [], []
    for k in range(count):
        s = node[f"s:{k}"]
        if k not in variable:
            divs.append(laplacian(s, face_weights, inverse_volumes))
            continue
        a = node[f"a:{k}"]
        step = s[1:] - s[:-1]
        divs.append(divergence(0.5 * (a[:-1] + a[1:]) * face_weights * step, inverse_volumes))
        share = 0.5 * face_weights * step * step  # |grad s|^2 A dx / 2 of each face
        total = np.zeros_like(s)
        total[:-1] += share
        total[1:] += share
        squares.append(total * inverse_volumes)
    return divs + squares


def cell_geometry(nodes: np.ndarray, geometry: str):
    """Spacings, control volumes and face areas of the nodes in a geometry.

    Each node owns the cell between the midpoints of its neighbouring intervals
    (half a cell at either end); see the module docstring for the geometries.

    Parameters
    ----------
    nodes : ndarray, shape (N,)
        Strictly increasing node positions (units of L); not validated.
    geometry : {'planar', 'radial'}
        'radial' takes the nodes as radii from r = 0.

    Returns
    -------
    spacing : ndarray, shape (N - 1,)
        ``nodes[i + 1] - nodes[i]`` (units of L).
    volumes : ndarray, shape (N,)
        Cell lengths (units of L) or annulus areas (units of L^2).
    face_areas : ndarray, shape (N - 1,)
        1 (planar) or 2 pi r at the face radii (units of L).

    Raises
    ------
    ValueError
        If ``geometry`` is neither 'planar' nor 'radial'.

    Examples
    --------
    >>> from osmofilm.model.grid import cell_geometry
    >>> spacing, volumes, areas = cell_geometry(np.array([0.0, 1.0, 3.0]), "planar")
    >>> spacing.tolist(), volumes.tolist(), areas.tolist()
    ([1.0, 2.0], [0.5, 1.5, 1.0], [1.0, 1.0])
    >>> _, volumes, _ = cell_geometry(np.array([0.0, 1.0, 2.0]), "radial")
    >>> bool(np.isclose(volumes.sum(), np.pi * 2.0**2))
    True
    """
    spacing = nodes[1:] - nodes[:-1]
    if geometry == "planar":
        volumes = np.empty_like(nodes)
        volumes[1:-1] = 0.5 * (spacing[1:] + spacing[:-1])
        volumes[0] = 0.5 * spacing[0]
        volumes[-1] = 0.5 * spacing[-1]
        face_areas = np.ones(nodes.size - 1)
    elif geometry == "radial":
        faces = np.concatenate([[0.0], 0.5 * (nodes[1:] + nodes[:-1]), [nodes[-1]]])
        volumes = np.pi * np.diff(faces**2)
        face_areas = 2.0 * np.pi * faces[1:-1]
    else:
        raise ValueError(f"geometry must be 'planar' or 'radial', got {geometry!r}")
    return spacing, volumes, face_areas


@dataclass(frozen=True, eq=False)
class Grid:
    """A strictly increasing set of nodes on ``[nodes[0], nodes[-1]]``.

    The constructor takes ``nodes``, ``settings`` and ``geometry``; it validates
    the nodes, stores them as a read-only float array and derives the control
    volumes and face areas of the geometry.  Grids compare by identity
    (``eq=False``).  Build the usual grids with :func:`uniform_grid` and
    :func:`refined_grid`.

    Parameters
    ----------
    nodes : array_like, shape (N,)
        Node positions (units of L), N >= 3, strictly increasing, finite; kept
        as the attribute ``nodes``, a read-only float array.
    settings : dict
        How the grid was built (kept in output files to reproduce it); default
        empty.
    geometry : {'planar', 'radial'}
        See the module docstring; 'radial' needs ``nodes[0] == 0``.  Default
        'planar'.

    Raises
    ------
    ValueError
        If ``nodes`` is not a 1-D array of at least 3 finite, strictly increasing
        points, if ``geometry`` is unknown, or if a radial grid does not start at 0.

    Attributes
    ----------
    spacing : ndarray, shape (N - 1,)
        Interval lengths ``nodes[i + 1] - nodes[i]`` on the faces (units of L).
    volumes : ndarray, shape (N,)
        Control volumes on the nodes: lengths (units of L; half cells at the
        ends) for 'planar', annulus areas pi (r_out^2 - r_in^2) (units of L^2)
        for 'radial'.
    face_areas : ndarray, shape (N - 1,)
        Area of each face: 1 for 'planar', the circumference 2 pi r of the face
        radius (units of L) for 'radial'.
    inverse_spacing : ndarray, shape (N - 1,)
        ``1 / spacing`` (units of 1/L).
    inverse_volumes : ndarray, shape (N,)
        ``1 / volumes``.
    face_weights : ndarray, shape (N - 1,)
        ``inverse_spacing * face_areas``, the weights of the Laplacian's face
        differences (units of 1/L planar, dimensionless radial).

    Examples
    --------
    >>> from osmofilm.model.grid import Grid
    >>> grid = Grid([0.0, 1.0, 3.0])
    >>> grid.volumes.tolist(), grid.spacing.tolist()  # half cells at the ends
    ([0.5, 1.5, 1.0], [1.0, 2.0])
    >>> disc = Grid([0.0, 1.0, 2.0, 3.0], geometry="radial")
    >>> bool(np.isclose(disc.volumes.sum(), np.pi * 3.0**2))  # the disc's area pi R^2
    True
    """

    nodes: np.ndarray
    settings: dict = field(default_factory=dict)
    geometry: str = "planar"

    def __post_init__(self) -> None:
        nodes = np.array(self.nodes, dtype=float)
        if nodes.ndim != 1 or nodes.size < 3:
            raise ValueError(
                f"grid nodes must be a 1-D array of at least 3 points, got shape {nodes.shape}"
            )
        if not np.all(np.isfinite(nodes)):
            raise ValueError("grid nodes must be finite")
        steps = np.diff(nodes)
        if np.any(steps <= 0):
            bad = int(np.argmax(steps <= 0))
            raise ValueError(
                f"grid nodes must be strictly increasing; nodes[{bad}] = "
                f"{nodes[bad]!r} >= nodes[{bad + 1}] = {nodes[bad + 1]!r}"
            )
        nodes.setflags(write=False)
        object.__setattr__(self, "nodes", nodes)
        if self.geometry == "radial" and nodes[0] != 0.0:
            raise ValueError(
                f"a radial grid must start at r = 0 (the colony centre), "
                f"got nodes[0] = {float(nodes[0])}"
            )
        spacing, volumes, face_areas = cell_geometry(nodes, self.geometry)
        for name, arr in [("spacing", spacing), ("volumes", volumes), ("face_areas", face_areas)]:
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "inverse_spacing", 1.0 / spacing)
        object.__setattr__(self, "inverse_volumes", 1.0 / volumes)
        # x 1 is exact: planar grids share the array.
        weights = self.inverse_spacing * face_areas if self.geometry == "radial" else None
        object.__setattr__(
            self, "face_weights", self.inverse_spacing if weights is None else weights
        )

    # -- geometry -----------------------------------------------------------
    @property
    def size(self) -> int:
        """Number of nodes N (an int).

        Examples
        --------
        >>> osmofilm.uniform_grid(10.0, 1.0).size
        11
        """
        return self.nodes.size

    @property
    def length(self) -> float:
        """Domain length nodes[-1] - nodes[0] (a float, units of L).

        Examples
        --------
        >>> osmofilm.refined_grid(length=300.0).length
        300.0
        """
        return float(self.nodes[-1] - self.nodes[0])

    @property
    def min_spacing(self) -> float:
        """Smallest interval between neighbouring nodes (a float, units of L).

        Examples
        --------
        >>> grid = osmofilm.refined_grid(length=300.0, fine_spacing=0.5)
        >>> round(grid.min_spacing, 2)
        0.5
        """
        return float(self.spacing.min())

    @property
    def max_ratio(self) -> float:
        """Largest ratio of neighbouring spacings (a float >= 1, dimensionless).

        Examples
        --------
        >>> osmofilm.uniform_grid(10.0, 1.0).max_ratio
        1.0
        >>> round(osmofilm.refined_grid(length=300.0, growth=1.05).max_ratio, 3)  # exp(0.05)
        1.051
        """
        r = self.spacing[1:] / self.spacing[:-1]
        return float(np.max(np.maximum(r, 1.0 / r)))

    # -- operators ------------------------------------------------------------
    def integrate(self, values: np.ndarray) -> np.ndarray:
        """Integral over the domain, ``sum(volumes * values)`` along the last axis.

        The midpoint rule on the control volumes: exact for a linear function
        on a planar grid; on a radial grid it is ``int 2 pi r u dr``.

        Parameters
        ----------
        values : array_like, shape (..., N)
            Node values (e.g. h in units of h_a), the last axis on the nodes.

        Returns
        -------
        ndarray, shape (...)
            The integral, in the unit of ``values`` times L (planar) or L^2
            (radial); a numpy float for 1-D ``values``.

        Examples
        --------
        >>> grid = osmofilm.uniform_grid(10.0, 1.0)
        >>> float(grid.integrate(grid.nodes))  # int_0^10 x dx
        50.0
        >>> grid.integrate(np.ones((2, grid.size))).tolist()  # one integral per row
        [10.0, 10.0]
        """
        return np.asarray(values) @ self.volumes

    def face_average(self, values: np.ndarray) -> np.ndarray:
        """Arithmetic mean of neighbouring node values, shape (N-1,).

        Parameters
        ----------
        values : ndarray, shape (N,)
            Node values (any unit).

        Returns
        -------
        ndarray, shape (N - 1,)
            ``(values[i] + values[i + 1]) / 2`` on the faces, in the unit of
            ``values``.

        Examples
        --------
        >>> grid = osmofilm.uniform_grid(4.0, 1.0)
        >>> grid.face_average(grid.nodes**2).tolist()
        [0.5, 2.5, 6.5, 12.5]
        """
        return face_mean(values[:-1], values[1:])

    def face_gradient(self, values: np.ndarray) -> np.ndarray:
        """Difference quotient across each face, shape (N-1,).

        Second-order accurate at the face midpoints on a smoothly graded grid.

        Parameters
        ----------
        values : ndarray, shape (..., N)
            Node values (any unit), the last axis on the nodes.

        Returns
        -------
        ndarray, shape (..., N - 1)
            ``(values[i + 1] - values[i]) / spacing[i]`` on the faces, in the unit
            of ``values`` per L.

        Examples
        --------
        >>> grid = osmofilm.uniform_grid(4.0, 1.0)
        >>> grid.face_gradient(grid.nodes**2).tolist()  # 2 x at the face midpoints
        [1.0, 3.0, 5.0, 7.0]
        """
        return face_difference(values[..., :-1], values[..., 1:], self.inverse_spacing)

    def divergence(self, flux: np.ndarray) -> np.ndarray:
        """Divergence of a face flux density (N-1,) over the control volumes, zero flux at
        the ends (the flux through a face is the density times the face area).

        ``(F_{i+1/2} A_{i+1/2} - F_{i-1/2} A_{i-1/2}) / V_i`` with
        ``F_{-1/2} = F_{N-1/2} = 0``, so that ``integrate(divergence(F))`` is zero
        to round-off for any ``F``.

        Parameters
        ----------
        flux : ndarray, shape (N - 1,)
            Flux density on the interior faces (e.g. a volume flux in
            h_a L / T).

        Returns
        -------
        ndarray, shape (N,)
            The divergence on the nodes, in the unit of ``flux`` per L (e.g.
            h_a / T).

        Examples
        --------
        >>> grid = osmofilm.refined_grid(length=200.0, centres=(50.0,), fine_spacing=0.5)
        >>> flux = np.sin(grid.nodes[1:])  # any face flux
        >>> abs(float(grid.integrate(grid.divergence(flux)))) < 1e-12  # conservation
        True
        """
        if self.geometry != "planar":
            flux = flux * self.face_areas
        return divergence(flux, self.inverse_volumes)

    def laplacian(self, values: np.ndarray) -> np.ndarray:
        """d^2/dx^2 with zero slope at both ends, shape (N,).

        ``divergence(face_gradient(values))``: on a 'radial' grid this is
        ``(1/r) d/dr (r du/dr)``.  Second order in the interior on a smoothly
        graded grid; the end values impose the zero slope.

        Parameters
        ----------
        values : ndarray, shape (N,)
            Node values (e.g. h + xi in units of h_a).

        Returns
        -------
        ndarray, shape (N,)
            The Laplacian on the nodes, in the unit of ``values`` per L^2.

        Examples
        --------
        >>> grid = osmofilm.refined_grid(length=200.0, centres=(50.0,), fine_spacing=0.5)
        >>> lap = grid.laplacian(grid.nodes**2)
        >>> np.allclose(lap[:-1], 2.0)  # x^2 has zero slope at x = 0, not at x = 200
        True
        >>> disc = osmofilm.uniform_grid(10.0, 1.0).with_geometry("radial")
        >>> np.allclose(disc.laplacian(disc.nodes**2)[:-1], 4.0)  # (1/r) (r (r^2)')' = 4
        True
        """
        return laplacian(values, self.face_weights, self.inverse_volumes)

    def laplacian_stencil(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Coefficients (lower, diagonal, upper), each shape (N,), of :meth:`laplacian`.

        ``laplacian(u)[i] = lower[i] u[i-1] + diagonal[i] u[i] + upper[i] u[i+1]``
        (``lower[0]`` and ``upper[-1]`` are zero).

        Returns
        -------
        lower, diagonal, upper : ndarray, shape (N,)
            The three diagonals on the nodes (units of 1/L^2); each row sums to
            zero (``diagonal = -(lower + upper)``).

        Examples
        --------
        >>> grid = osmofilm.refined_grid(length=200.0, centres=(50.0,), fine_spacing=0.5)
        >>> lower, diagonal, upper = grid.laplacian_stencil()
        >>> u = np.cos(grid.nodes / 20.0)
        >>> stencil = diagonal * u
        >>> stencil[1:] += lower[1:] * u[:-1]
        >>> stencil[:-1] += upper[:-1] * u[1:]
        >>> np.allclose(stencil, grid.laplacian(u))
        True
        """
        lower = np.zeros(self.size)
        upper = np.zeros(self.size)
        lower[1:] = self.face_weights * self.inverse_volumes[1:]
        upper[:-1] = self.face_weights * self.inverse_volumes[:-1]
        return lower, -(lower + upper), upper

    def with_geometry(self, geometry: str) -> "Grid":
        """The same nodes in another geometry ('planar' or 'radial').

        Parameters
        ----------
        geometry : {'planar', 'radial'}
            The geometry of the new grid ('radial' needs ``nodes[0] == 0``).

        Returns
        -------
        Grid
            A new grid with the same nodes and a copy of ``settings``.

        Examples
        --------
        >>> disc = osmofilm.uniform_grid(10.0, 1.0).with_geometry("radial")
        >>> disc.geometry, bool(np.isclose(disc.volumes.sum(), np.pi * 10.0**2))
        ('radial', True)
        """
        return Grid(self.nodes, settings=dict(self.settings), geometry=geometry)

    def describe(self) -> str:
        """A one-line summary: geometry, node count, extent, spacings, max ratio.

        Returns
        -------
        str
            E.g. ``'planar grid, 11 nodes on [0, 10], spacing 1..1, max ratio
            1.000'`` (spacings in units of L).

        Examples
        --------
        >>> osmofilm.uniform_grid(10.0, 1.0).describe()
        'planar grid, 11 nodes on [0, 10], spacing 1..1, max ratio 1.000'
        """
        return (
            f"{self.geometry} grid, {self.size} nodes on "
            f"[{self.nodes[0]:g}, {self.nodes[-1]:g}], spacing "
            f"{self.spacing.min():.3g}..{self.spacing.max():.3g}, max ratio {self.max_ratio:.3f}"
        )


def uniform_grid(length: float, spacing: float) -> Grid:
    """Uniform grid on [0, length] with spacing at most ``spacing``.

    The number of cells is ``max(2, ceil(length / spacing))``, so the actual
    spacing is ``length / cells <= spacing``.

    Parameters
    ----------
    length : float
        Domain [0, length] (units of L), > 0.
    spacing : float
        Largest allowed node spacing (units of L), > 0.

    Returns
    -------
    Grid
        A planar grid of ``cells + 1`` nodes; ``settings`` records
        ``{'kind': 'uniform', 'length': ..., 'spacing': ...}``.

    Raises
    ------
    ValueError
        If ``length`` or ``spacing`` is not a finite number > 0.

    Examples
    --------
    >>> grid = osmofilm.uniform_grid(10.0, 3.0)
    >>> grid.nodes.tolist()  # 4 cells of 2.5 <= 3
    [0.0, 2.5, 5.0, 7.5, 10.0]
    """
    require_positive("length", length)
    require_positive("spacing", spacing)
    n = max(2, int(math.ceil(length / spacing)))
    return Grid(
        np.linspace(0.0, length, n + 1),
        settings={"kind": "uniform", "length": float(length), "spacing": float(spacing)},
    )


def refined_grid(
    length: float = DOMAIN_LENGTH,
    centres=(50.0,),
    fine_spacing: float = FINE_SPACING,
    band: float = 15.0,
    max_spacing: float = MAX_SPACING,
    growth: float = GROWTH,
) -> Grid:
    """A grid fine near ``centres`` and smoothly graded coarser elsewhere.

    The local spacing is ``min(max_spacing, fine_spacing + (growth - 1) * d(x))``,
    where ``d`` is the distance from the nearest band ``[c - band, c + band]``;
    the spacing increases by ``growth - 1`` per unit distance, so that
    neighbouring spacings differ by at most about the factor
    ``exp(growth - 1)``, i.e. ``growth`` to first order (1.0513 for
    ``growth = 1.05``).  Nodes are placed at equal increments of ``int dx / spacing(x)``, a
    smooth mapping of a uniform grid, so the operators stay second order.
    Halving ``fine_spacing``, ``max_spacing`` and ``growth - 1`` together
    refines the same mapping by a factor 2.

    Parameters
    ----------
    length : float
        Domain [0, length] (units of L), > 0.  Default 2000.
    centres : sequence of float
        Positions that need the fine spacing (contact line, wetting ridge), in
        units of L; non-empty, finite.  Default ``(50.0,)``, near the edge of
        the h0max = 20 drop.
    fine_spacing : float
        Spacing inside the bands (units of L), > 0.  Default 0.25.
    band : float
        Half-width of each band around a centre (units of L), >= 0.  Default 15.
    max_spacing : float
        Largest spacing (units of L), >= fine_spacing.  Default 4.
    growth : float
        Growth factor of neighbouring spacings (dimensionless), in (1, 1.5].
        Default 1.05.

    Returns
    -------
    Grid
        A planar grid from 0 to ``length``; ``settings`` records
        ``kind='refined'`` and all arguments.

    Raises
    ------
    ValueError
        For arguments outside the ranges above.

    Examples
    --------
    >>> grid = osmofilm.refined_grid(length=300.0, centres=(50.0,), fine_spacing=0.5)
    >>> grid.nodes[[0, -1]].tolist()
    [0.0, 300.0]
    >>> round(grid.min_spacing, 2), round(float(grid.spacing.max()), 1)
    (0.5, 8.0)
    >>> round(grid.max_ratio, 3)
    1.051
    """
    require_positive("length", length)
    require_positive("fine_spacing", fine_spacing)
    require_positive("max_spacing", max_spacing)
    if not (band >= 0 and math.isfinite(band)):
        raise ValueError(f"band must be >= 0 and finite, got {band!r}")
    if not (1.0 < growth <= 1.5):
        raise ValueError(f"growth must be in (1, 1.5], got {growth!r}")
    if max_spacing < fine_spacing:
        raise ValueError(
            f"max_spacing ({max_spacing!r}) must be >= fine_spacing ({fine_spacing!r})"
        )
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
    return Grid(
        nodes,
        settings={
            "kind": "refined",
            "length": float(length),
            "centres": [float(c) for c in centres],
            "fine_spacing": float(fine_spacing),
            "band": float(band),
            "max_spacing": float(max_spacing),
            "growth": float(growth),
        },
    )
