"""osmofilm: osmotic biofilm spreading on soft, osmotically active substrates.

A method-of-lines implementation of the thin-film gradient-dynamics model of
Pietz, John & Thiele, *The role of substrate mechanics in osmotic biofilm
spreading*, integrated as a DAE with SUNDIALS IDA (scikit-sundae).

Modules, bottom to top: ``parameters``, ``defaults``, ``grid``, ``model`` (the
discrete model, written once), ``physics``, ``dae``, ``kernels``, ``mesh``,
``stepper``, ``results``, ``history``, ``checkpoint``, ``trackers``,
``integrate``, ``steady``, ``analysis``, ``sweeps``, ``scenarios``, ``plot``,
``cli``.  No function here shares its name with a module.
"""

from . import analysis, initial, model, physics, steady, sweeps, trackers
from .analysis import classify, observables, spreading_speed
from .grid import Grid, refined_grid, uniform_grid
from .initial import State, parabolic_drop
from .integrate import (SimulationError, SimulationInterrupted, SolverSettings, default_times,
                        resume, simulate)
from .parameters import Parameters, Scales
from .regrid import RegridPolicy
from .results import load, save, to_si
from .steady import arrested_state
from .sweeps import SweepSettings, load_sweep, sweep
from .version import __version__

__all__ = [
    "Grid", "Parameters", "RegridPolicy", "Scales", "SimulationError", "SimulationInterrupted",
    "SolverSettings", "State", "SweepSettings", "arrested_state", "classify", "default_times",
    "load", "load_sweep", "observables", "parabolic_drop", "refined_grid", "resume", "save",
    "simulate", "spreading_speed", "sweep", "to_si", "uniform_grid", "__version__",
    # modules
    "analysis", "initial", "model", "physics", "steady", "sweeps", "trackers",
]
