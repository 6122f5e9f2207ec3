"""osmofilm: osmotic biofilm spreading on soft, osmotically active substrates.

A method-of-lines implementation of the thin-film gradient-dynamics model of
Pietz, John & Thiele, *The role of substrate mechanics in osmotic biofilm
spreading*, integrated as a DAE with SUNDIALS IDA (scikit-sundae).

Subpackages by pipeline stage, each using only those before it: ``model``
(parameters, grids, the discrete terms, energies, initial states), ``solve`` (the
DAE, compiled kernels, meshes, the IDA stepper), ``io`` (the result Dataset,
netCDF files, checkpoints), ``run`` (the driver, trackers, history, front
detection, steady states) and ``study`` (observables, sweeps, the paper's figures);
``cli`` is the only module that reads the command line.

The examples in the docstrings assume ``import numpy as np`` and ``import osmofilm``.
"""

from . import io, model, run, solve, study
from .io.results import load, save, to_si
from .model.grid import Grid, refined_grid, uniform_grid
from .model.initial import State, parabolic_drop
from .model.parameters import Parameters, Scales
from .run.boundaries import front_stop, phase_boundary
from .run.branches import arrested_states
from .run.config import (
    Domain,
    InitialDrop,
    MeshSettings,
    OutputSettings,
    RunConfig,
    StopRules,
    default_times,
)
from .run.continuation import (
    ContinuationError,
    continuation,
    fold_curve,
    speed_curve,
)
from .run.driver import SimulationError, SimulationInterrupted, resume, simulate
from .run.fronts import TravellingFront, travelling_front
from .run.steady import arrested_state
from .run.trackers import Checkpoint, ProgressBar, Tracker
from .solve.stepper import SolverSettings
from .study.analysis import Verdict, classify, observables, spreading_speed, verdict
from .study.sweeps import SweepSettings, load_sweep, sweep
from .version import __version__

__all__ = [
    "Checkpoint",
    "ContinuationError",
    "Domain",
    "Grid",
    "InitialDrop",
    "MeshSettings",
    "OutputSettings",
    "Parameters",
    "ProgressBar",
    "RunConfig",
    "Scales",
    "SimulationError",
    "SimulationInterrupted",
    "SolverSettings",
    "State",
    "StopRules",
    "SweepSettings",
    "Tracker",
    "TravellingFront",
    "arrested_state",
    "arrested_states",
    "classify",
    "continuation",
    "default_times",
    "load",
    "load_sweep",
    "observables",
    "parabolic_drop",
    "fold_curve",
    "phase_boundary",
    "front_stop",
    "speed_curve",
    "refined_grid",
    "resume",
    "save",
    "simulate",
    "spreading_speed",
    "sweep",
    "to_si",
    "travelling_front",
    "uniform_grid",
    "verdict",
    "Verdict",
    "__version__",
    # subpackages, by pipeline stage
    "model",
    "solve",
    "io",
    "run",
    "study",
]
