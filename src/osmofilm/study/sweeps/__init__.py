"""Parameter sweeps, one module per job.

:mod:`~osmofilm.study.sweeps.settings` (the run settings all points share),
:mod:`~osmofilm.study.sweeps.store` (point keys, file names, the lock),
:mod:`~osmofilm.study.sweeps.point` (running one point),
:mod:`~osmofilm.study.sweeps.pool` (local processes with a time limit),
:mod:`~osmofilm.study.sweeps.cluster` (dask), :mod:`~osmofilm.study.sweeps.progress`
(progress and ETA), :mod:`~osmofilm.study.sweeps.combine` (the points as one
Dataset) and :mod:`~osmofilm.study.sweeps.driver` (:func:`sweep` itself).  The
names users need are importable from here.
"""

from .driver import SweepInterrupted, load_sweep, sweep
from .point import run_point
from .settings import SweepSettings
from .store import point_key, point_name, versions

__all__ = [
    "sweep",
    "SweepSettings",
    "SweepInterrupted",
    "load_sweep",
    "point_name",
    "point_key",
    "run_point",
    "versions",
]
