"""The geometry of a mesh at one time, packed as two arrays for the compiled kernels.

:meth:`osmofilm.solve.geometry.FixedGeometry.packed` and
:meth:`~osmofilm.solve.geometry.MovingFrame.packed` hand the compiled residual
(:mod:`osmofilm.solve.kernels`) its cells as (faces, nodes), two stacked arrays
whose rows are named here; the compiled frame of the moving mesh fills them.  A
module of its own, so that the kernels and the geometry read one definition
without importing each other.  Units: lengths in L, volumes in L (L^2 radial),
velocities in L / T.

Examples
--------
>>> from osmofilm.solve import packing
>>> faces, nodes = osmofilm.solve.geometry.FixedGeometry(osmofilm.uniform_grid(4.0, 1.0)).packed()
>>> faces.shape == (len(packing.FACE_ROWS), 4), nodes.shape == (len(packing.NODE_ROWS), 5)
(True, True)
>>> nodes[packing.NODE_POSITION].tolist()
[0.0, 1.0, 2.0, 3.0, 4.0]
"""

__all__ = ["FACE_ROWS", "NODE_ROWS"]

#: The face arrays of :meth:`FixedGeometry.packed`, in order, each shape (N - 1,):
#: 1/spacing (1/L), face area / spacing, face area (1 planar, 2 pi r radial, L).
FACE_ROWS = ("inverse_spacing", "face_weights", "face_areas")
FACE_INVERSE_SPACING, FACE_WEIGHT, FACE_AREA = range(3)
#: The node arrays of :meth:`FixedGeometry.packed`, in order, each shape (N,): 1/V of
#: the current cells, V0/V, V/V0, the inverse volumes the face fluxes are divided by,
#: node velocity w (L/T), node position x (L).
NODE_ROWS = ("inverse_volumes", "to_node", "to_cell", "inverse_content", "velocities", "nodes")
(
    NODE_INVERSE_VOLUME,
    NODE_TO_NODE,
    NODE_TO_CELL,
    NODE_INVERSE_CONTENT,
    NODE_VELOCITY,
    NODE_POSITION,
) = range(6)
