"""osmofilm: osmotic biofilm spreading on soft, osmotically active substrates.

A method-of-lines implementation of the thin-film gradient-dynamics model of
Pietz, John & Thiele, *The role of substrate mechanics in osmotic biofilm
spreading*, integrated as a DAE with SUNDIALS IDA (scikit-sundae).
"""

from .version import __version__  # noqa: E402

from . import initial, model, physics, steady  # noqa: E402
from .grid import Grid, refined_grid, uniform_grid  # noqa: E402
from .initial import State, parabolic_drop  # noqa: E402
from .integrate import (SimulationError, SimulationInterrupted, SolverSettings,  # noqa: E402
                        default_times, resume, simulate)
from .observables import classify, observables, spreading_speed  # noqa: E402
from .parameters import Parameters, Scales  # noqa: E402
from .regrid import RegridPolicy  # noqa: E402
from .results import load, save, to_si  # noqa: E402
from .steady import arrested_state  # noqa: E402
from .sweep import SweepSettings, sweep  # noqa: E402

__all__ = [
    "Grid", "Parameters", "RegridPolicy", "Scales", "SimulationError", "SolverSettings",
    "SimulationInterrupted", "State", "SweepSettings", "default_times", "classify", "initial", "load", "observables", "parabolic_drop",
    "model", "physics", "steady", "arrested_state", "refined_grid", "resume", "save", "simulate", "spreading_speed", "sweep", "to_si",
    "uniform_grid", "__version__",
]
