"""The model: parameters, scales, grids, operators, every discrete term, energy, initial states.

Modules: :mod:`~osmofilm.model.parameters` (model parameters, scales),
:mod:`~osmofilm.model.grid` (nonuniform grids, planar or radial),
:mod:`~osmofilm.model.spec` (a model as data: fields, energy, mobility, sources),
:mod:`~osmofilm.model.variants` (the models: the paper's and its variants),
:mod:`~osmofilm.model.pointwise` (the terms and their derivatives, generated from a model),
:mod:`~osmofilm.model.physics` (fields, energies and fluxes computed from the terms),
:mod:`~osmofilm.model.initial` (initial states).  Nothing here imports another stage.
"""
