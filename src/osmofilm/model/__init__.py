"""The model: parameters, scales, grids, operators, every discrete term, energy, initial states.

Modules: :mod:`~osmofilm.model.parameters` (model parameters, scales),
:mod:`~osmofilm.model.grid` (nonuniform grids, planar or radial),
:mod:`~osmofilm.model.terms` (every term of the discrete equations with its derivative),
:mod:`~osmofilm.model.physics` (fields, energies and fluxes computed from the terms),
:mod:`~osmofilm.model.initial` (initial states).  Nothing here imports another stage.
"""
