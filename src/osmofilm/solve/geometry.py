"""The geometry of the DAE at time t, one object per kind of mesh behind one interface.

:class:`osmofilm.solve.dae.FilmDAE` asks its geometry for a *frame*, the cells at
time t (:meth:`FixedGeometry.at`, :meth:`MovingGeometry.at`), and leaves to the
frame everything that depends on whether the nodes move:

- ``node_values(content)``: the node value of a conserved field from its unknown
  (on a moving mesh the unknowns are cell contents per start volume, ``u V / V0``,
  so the node value is the unknown times V0/V; on fixed nodes it is the unknown);
- ``cell_sources(source)``: a per-area source as a rate of that unknown (times
  V/V0 on a moving mesh);
- ``inverse_content``: the volumes the face fluxes are divided by (1/V0 moving,
  1/V fixed);
- ``add_mesh_flux`` and ``add_node_following``: the terms of the node velocity w
  (the ALE flux through moving faces, :func:`mesh_flux`, and the node-following
  rate of a relaxing field such as xi, :func:`node_following`);
  nothing on fixed nodes;
- ``packed()``: the same geometry for the compiled residual, as (faces, nodes):
  two stacked arrays, built once on fixed nodes and, on a moving mesh, filled
  at every new time by one call of the compiled
  :func:`osmofilm.solve.kernels.frame_kernel` (nodes, velocities and cells
  together; numpy's :meth:`osmofilm.solve.mesh.MovingMesh.at` without numba), so
  the kernel sees the same array types on either.

A fixed grid is its own frame at every time.  Units: lengths in L, volumes in L
(L^2 radial), velocities in L / T.
"""

from __future__ import annotations

import numpy as np

from ..model.grid import Grid, face_mean
from . import kernels
from .packing import (
    FACE_AREA,
    FACE_INVERSE_SPACING,
    FACE_WEIGHT,
    NODE_INVERSE_CONTENT,
    NODE_INVERSE_VOLUME,
    NODE_POSITION,
    NODE_TO_CELL,
    NODE_TO_NODE,
    NODE_VELOCITY,
)

__all__ = [
    "FixedGeometry",
    "MovingGeometry",
    "MovingFrame",
    "mesh_flux",
    "node_following",
]


def mesh_flux(w_face, u_left, u_right):
    """Flux density of a conserved field through a face moving at w_face (ALE):
    -w (u_left + u_right) / 2; the flux relative to the moving cell is F - w u.

    Parameters
    ----------
    w_face : float or ndarray
        Velocity of each face (units of L / T), shape (N - 1,).
    u_left, u_right : float or ndarray
        The conserved field (e.g. h, units of h_a) at the node left,
        respectively right, of each face, shape (N - 1,).

    Returns
    -------
    float or ndarray
        ``-w u`` at the face (units of the field times L / T), shape (N - 1,).

    Examples
    --------
    >>> from osmofilm.solve.geometry import mesh_flux
    >>> float(mesh_flux(1.0, 1.0, 3.0))
    -2.0
    """
    return -0.5 * w_face * (u_left + u_right)


def node_following(w, u_left, u_right, x_left, x_right):
    """w du/dx at a node moving at w: the rate of u seen by the node minus its rate at fixed x.

    ``du/dt`` at a moving node is ``u_t + w u_x``; a relaxing field (xi) written
    in the node's frame gets ``- w u_x`` in its equation.  The slope is the
    central difference over the neighbours.

    Parameters
    ----------
    w : float or ndarray
        Node velocity (units of L / T), on the interior nodes, shape (N - 2,).
    u_left, u_right : float or ndarray
        The field at the left and right neighbours.
    x_left, x_right : float or ndarray
        Positions of the neighbours (units of L).

    Returns
    -------
    float or ndarray
        ``w (u_right - u_left) / (x_right - x_left)`` (units of the field per T).

    Examples
    --------
    >>> from osmofilm.solve.geometry import node_following
    >>> float(node_following(0.5, 1.0, 2.0, 0.0, 2.0))
    0.25
    """
    return w * ((u_right - u_left) / (x_right - x_left))


def _pack(cells, to_node, to_cell, inverse_content, velocities):
    faces = (cells.inverse_spacing, cells.face_weights, cells.face_areas)
    nodes = (cells.inverse_volumes, to_node, to_cell, inverse_content, velocities, cells.nodes)
    return faces, nodes


class FixedGeometry:
    """Fixed nodes: the cells of one grid at every time, and its own frame.

    Parameters
    ----------
    grid : Grid
        The nodes (N of them, planar or radial).

    Attributes
    ----------
    grid, cells : Grid
        The grid (``cells`` is the frame's name for it).
    moving : bool
        False.
    reference_volumes, inverse_reference_volumes : ndarray, shape (N,)
        The grid's volumes V (units of L, L^2 radial) and their inverses.
    inverse_content : ndarray, shape (N,)
        ``1 / V``, what the face fluxes are divided by.
    velocities : None
        The nodes do not move.

    Examples
    --------
    >>> from osmofilm.solve.geometry import FixedGeometry
    >>> geometry = FixedGeometry(osmofilm.uniform_grid(10.0, 1.0))
    >>> frame = geometry.at(5.0)  # the same cells at every time
    >>> frame is geometry, geometry.grid_at(5.0) is geometry.grid
    (True, True)
    >>> h = np.ones(11)
    >>> frame.node_values(h) is h, frame.cell_sources(h) is h  # unknowns are node values
    (True, True)
    >>> faces, nodes = frame.packed()  # for the compiled residual
    >>> faces.shape, nodes.shape
    ((3, 10), (6, 11))
    """

    moving = False

    def __init__(self, grid: Grid):
        self.grid = self.cells = grid
        self.reference_volumes = grid.volumes
        self.inverse_reference_volumes = self.inverse_content = grid.inverse_volumes
        self.velocities = None
        self._packed = None

    def at(self, t: float) -> "FixedGeometry":
        """The frame at time t (units of T): this object."""
        return self

    def grid_at(self, t: float) -> Grid:
        """The cells at time t as a validated :class:`~osmofilm.model.grid.Grid`: the grid."""
        return self.grid

    def fixed_cells(self) -> Grid:
        """The cells, which do not change in time (what the analytic Jacobian needs)."""
        return self.grid

    def node_values(self, content: np.ndarray) -> np.ndarray:
        """Node values of a conserved field from its unknowns: the unknowns themselves."""
        return content

    def reported_values(self, content: np.ndarray) -> np.ndarray:
        """Node values as fields and front detection report them: the unknowns."""
        return content

    def cell_sources(self, source: np.ndarray) -> np.ndarray:
        """A per-area source as the rate of the unknown: the source itself."""
        return source

    def add_mesh_flux(self, flux, values) -> None:
        """Nothing to add: faces at rest carry no ALE flux."""

    def add_node_following(self, rate, values) -> None:
        """Nothing to add: nodes at rest follow nothing."""

    def packed(self) -> tuple[np.ndarray, np.ndarray]:
        """(faces, nodes) for the compiled residual: the arrays
        :data:`~osmofilm.solve.packing.FACE_ROWS` stacked, shape (3, N - 1), and
        :data:`~osmofilm.solve.packing.NODE_ROWS`, shape (6, N); V0/V and
        V/V0 are 1, w is 0.  Built once."""
        if self._packed is None:
            # Stacked once: two arrays pass to numba faster than tuples of nine.
            ones = np.ones(self.grid.size)
            faces, nodes = _pack(self.grid, ones, ones, self.inverse_content, 0.0 * ones)
            self._packed = (np.array(faces), np.array(nodes))
        return self._packed


class MovingGeometry:
    """Moving nodes: the cells of a moving mesh at time t, as a :class:`MovingFrame`.

    Parameters
    ----------
    mesh : osmofilm.solve.mesh.MovingMesh
        The node positions and velocities at every time.
    grid : Grid
        The mesh at ``start``, whose volumes V0 scale the conserved unknowns.
    start : float
        The time of ``grid`` (units of T).

    Raises
    ------
    ValueError
        If ``grid`` is not the mesh at ``start``.

    Attributes
    ----------
    mesh, grid, start :
        As given.
    moving : bool
        True.
    reference_volumes, inverse_reference_volumes : ndarray, shape (N,)
        The volumes V0 of the cells at ``start`` (units of L, L^2 radial) and
        their inverses.

    Examples
    --------
    >>> from osmofilm.solve.geometry import MovingGeometry
    >>> from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh
    >>> mesh = MovingMesh(BandMapping(length=300.0, fine_spacing=0.5, band=10.0),
    ...                   BandMotion(centre=60.0, speed=0.01, target=0.01))
    >>> geometry = MovingGeometry(mesh, mesh.grid(0.0), start=0.0)
    >>> frame = geometry.at(1000.0)  # the band has moved by 10
    >>> bool(np.allclose(frame.to_node * frame.to_cell, 1.0)), float(frame.velocities.max()) > 0
    (True, True)
    >>> content = np.ones(geometry.grid.size)  # unit contents per start volume
    >>> bool(np.allclose(frame.node_values(content) * frame.cells.volumes,
    ...                  geometry.reference_volumes))
    True
    """

    moving = True

    def __init__(self, mesh, grid: Grid, start: float):
        self.mesh, self.grid, self.start = mesh, grid, float(start)
        grid0 = mesh.grid(self.start)
        if grid0.size != grid.size or not np.allclose(grid0.nodes, grid.nodes, rtol=0, atol=1e-9):
            raise ValueError("grid must be the moving mesh at the start time")
        self.reference_volumes = grid0.volumes
        self.inverse_reference_volumes = grid0.inverse_volumes
        self._last = (None, None)
        compiled = mesh.compiled
        if compiled is None:
            compiled = kernels.numba_available()
        self._frame = None
        if compiled:
            self._frame = kernels.compiled_frame()
            self._codes = mesh.mapping.codes()
            self._radial = mesh.geometry != "planar"

    def at(self, t: float) -> "MovingFrame":
        """The frame at time t (units of T), rebuilt at every new time: by the compiled
        :func:`osmofilm.solve.kernels.frame_kernel` in one call, or from the
        mesh's numpy :meth:`~osmofilm.solve.mesh.MovingMesh.at`."""
        if self._last[0] == t:
            return self._last[1]
        if self._frame is None:
            cells, velocities = self.mesh.at(t)
            frame = MovingFrame(
                cells, velocities, self.reference_volumes, self.inverse_reference_volumes
            )
        else:
            centre, speed = self.mesh.motion.position(t)
            size = self.reference_volumes.size
            faces, nodes = np.empty((4, size - 1)), np.empty((7, size))
            try:
                self._frame(
                    centre,
                    speed,
                    self._codes,
                    self._radial,
                    self.reference_volumes,
                    self.inverse_reference_volumes,
                    faces,
                    nodes,
                )
            except ValueError as exc:  # the compiled far_spacing's bare ValueError
                from .mesh import BandPlacementError

                raise BandPlacementError(centre, t, self.mesh.mapping.length, str(exc)) from exc
            frame = MovingFrame.from_packed(
                faces, nodes, self.mesh.geometry, self.reference_volumes
            )
        self._last = (t, frame)
        return frame

    def grid_at(self, t: float) -> Grid:
        """The cells at time t as a validated :class:`~osmofilm.model.grid.Grid`."""
        return self.mesh.grid(t)

    def fixed_cells(self) -> Grid:
        """Raises NotImplementedError: the cells move."""
        raise NotImplementedError(
            "the analytic Jacobian is for fixed grids; the moving "
            "mesh uses IDA's banded difference quotients"
        )


class MovingFrame:
    """The cells of a moving mesh at one time, with the interface of :class:`FixedGeometry`.

    Parameters
    ----------
    cells : osmofilm.solve.mesh.Cells
        The cells at time t (N nodes).
    velocities : ndarray, shape (N,)
        Node velocities w (units of L / T), zero at both ends.
    reference_volumes, inverse_reference_volumes : ndarray, shape (N,)
        V0 at the start time and 1/V0.

    Attributes
    ----------
    cells, velocities :
        As given.
    to_node, to_cell : ndarray, shape (N,)
        V0 / V and V / V0 (dimensionless), V the current volumes.
    inverse_content : ndarray, shape (N,)
        ``1 / V0``: the unknowns are contents per start volume.

    Examples
    --------
    >>> from osmofilm.solve.geometry import MovingFrame
    >>> from osmofilm.solve.mesh import Cells
    >>> cells = Cells(np.array([0.0, 1.0, 2.0, 3.0]), "planar")  # volumes 0.5, 1, 1, 0.5
    >>> v0 = np.array([0.5, 2.0, 0.5, 0.5])
    >>> frame = MovingFrame(cells, np.array([0.0, 0.1, 0.1, 0.0]), v0, 1.0 / v0)
    >>> frame.to_node.tolist(), frame.node_values(np.ones(4)).tolist()
    ([1.0, 2.0, 0.5, 1.0], [1.0, 2.0, 0.5, 1.0])
    >>> rate = np.zeros(4)
    >>> frame.add_node_following(rate, np.array([0.0, 1.0, 3.0, 6.0]))  # slopes 1.5, 2.5
    >>> np.round(rate, 12).tolist()
    [0.0, 0.15, 0.25, 0.0]
    """

    moving = True

    def __init__(self, cells, velocities, reference_volumes, inverse_reference_volumes):
        self.cells, self.velocities = cells, velocities
        self.reference_volumes = reference_volumes
        self.to_node = reference_volumes * cells.inverse_volumes
        self.to_cell = cells.volumes * inverse_reference_volumes
        self.inverse_content = inverse_reference_volumes
        self._packed = None

    @classmethod
    def from_packed(cls, faces, nodes, geometry, reference_volumes) -> "MovingFrame":
        """The frame whose arrays are rows of ``faces`` (4, N - 1) and ``nodes`` (7, N),
        as :func:`osmofilm.solve.kernels.frame_kernel` fills them (no copies)."""
        from .mesh import Cells

        cells = Cells.__new__(Cells)
        cells.nodes, cells.geometry, cells.size = nodes[NODE_POSITION], geometry, nodes.shape[1]
        cells.spacing, cells.inverse_spacing = faces[3], faces[FACE_INVERSE_SPACING]
        cells.volumes, cells.inverse_volumes = nodes[6], nodes[NODE_INVERSE_VOLUME]
        cells.face_areas, cells.face_weights = faces[FACE_AREA], faces[FACE_WEIGHT]
        frame = cls.__new__(cls)
        frame.cells, frame.velocities = cells, nodes[NODE_VELOCITY]
        frame.reference_volumes = reference_volumes
        frame.to_node, frame.to_cell = nodes[NODE_TO_NODE], nodes[NODE_TO_CELL]
        frame.inverse_content = nodes[NODE_INVERSE_CONTENT]
        # Leading rows of C-contiguous arrays: the kernel sees the types of a fixed grid.
        frame._packed = (faces[:3], nodes[:6])
        return frame

    def node_values(self, content: np.ndarray) -> np.ndarray:
        """Node values (N,) of a conserved field from its unknowns (N,): content V0/V."""
        return content * self.to_node

    def reported_values(self, content: np.ndarray) -> np.ndarray:
        """Node values (N,) as fields and front detection report them: content (V0 / V).

        Equal to :meth:`node_values` (content V0 (1/V), the residual's form) to
        round-off; the quotient keeps reported fields, and the front the band
        controller steers by, bit for bit those of earlier versions.
        """
        return content * (self.reference_volumes / self.cells.volumes)

    def cell_sources(self, source: np.ndarray) -> np.ndarray:
        """A per-area source (N,) as the rate of the unknown (N,): source V/V0."""
        return source * self.to_cell

    def add_mesh_flux(self, flux, values) -> None:
        """Add the ALE flux through the moving faces to ``flux`` (N - 1,) in place, from
        the node values (N,) of a conserved field."""
        w = self.velocities
        flux += mesh_flux(face_mean(w[:-1], w[1:]), values[:-1], values[1:])

    def add_node_following(self, rate, values) -> None:
        """Add the node-following rate of a relaxing field (values (N,)) to ``rate`` (N,)
        in place (interior nodes; w = 0 at both ends)."""
        x = self.cells.nodes
        rate[1:-1] += node_following(self.velocities[1:-1], values[:-2], values[2:], x[:-2], x[2:])

    def packed(self) -> tuple[np.ndarray, np.ndarray]:
        """(faces, nodes) for the compiled residual: the arrays
        :data:`~osmofilm.solve.packing.FACE_ROWS` stacked, shape (3, N - 1), and
        :data:`~osmofilm.solve.packing.NODE_ROWS`, shape (6, N), as for
        :meth:`FixedGeometry.packed`.  Rows of the compiled frame's arrays
        (:meth:`from_packed`), or stacked once per frame."""
        if self._packed is None:
            faces, nodes = _pack(
                self.cells, self.to_node, self.to_cell, self.inverse_content, self.velocities
            )
            self._packed = (np.array(faces), np.array(nodes))
        return self._packed
