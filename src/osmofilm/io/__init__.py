"""Results on disk: the result Dataset, netCDF files, checkpoints, SI units.

Modules: :mod:`~osmofilm.io.results` (the Dataset, save/load with atomic writes, SI
conversion), :mod:`~osmofilm.io.checkpoint` (the checkpoint state and its format).
"""
