"""Discretisation and solvers: the DAE, its compiled kernels, the meshes, IDA, steady states.

Modules: :mod:`~osmofilm.solve.layout` (where each unknown and equation sits, bandwidths),
:mod:`~osmofilm.solve.geometry` (the cells at time t, fixed or moving, one interface),
:mod:`~osmofilm.solve.dae` (residual, Jacobian, consistent initial values),
:mod:`~osmofilm.solve.kernels` (the residual compiled with numba),
:mod:`~osmofilm.solve.regrid` (grids that follow the front by regridding, conservative
transfer), :mod:`~osmofilm.solve.mesh` (the moving mesh),
:mod:`~osmofilm.solve.stepper` (IDA on one DAE), :mod:`~osmofilm.solve.pinned` (steady
problems with the front position or speed as an unknown, bordered Newton),
:mod:`~osmofilm.solve.continuation` (pseudo-arclength continuation, folds).  Uses only
:mod:`osmofilm.model`.
"""
