"""The checkpoint format, written and read in one place.

A checkpoint is an ordinary result file (:mod:`osmofilm.results`) that also holds
what a run needs to continue exactly:

- the run configuration (:class:`RunConfig`) as the flattened attribute blocks
  ``solver_*``, ``regrid_*``, ``run_*``, ``t_end_requested`` and the
  ``requested_time`` variable;
- the state on the computational grid: variables ``checkpoint_h``, ``_psi``,
  ``_xi`` (``_exchange``) over the ``checkpoint_node`` dimension with coordinate
  ``checkpoint_x``; attributes ``checkpoint_time``, ``checkpoint_centre``,
  ``checkpoint_grid_*`` and, on a moving mesh, ``checkpoint_motion_*`` and
  ``checkpoint_mesh_cells``;
- the statistics so far, ``stats_*``.

:func:`config_attrs` / :func:`config_from_dataset` and :func:`add_state` /
:func:`read_state` are inverses of each other (the tests round-trip both).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np
import xarray as xr

from .grid import Grid
from . import kernels
from .mesh import BandMotion
from .parameters import Parameters
from .regrid import RegridPolicy
from .results import netcdf_attrs, parameters_of
from .stepper import SolverSettings

__all__ = ["RunConfig", "CheckpointState", "config_attrs", "config_from_dataset", "add_state",
           "read_state", "STATE_FIELDS"]

#: Fields of the state a run continues from (``exchange`` only when tracked).
STATE_FIELDS = ("h", "psi", "xi", "exchange")


@dataclass(frozen=True)
class RunConfig:
    """Everything, besides the state, that a run needs to continue after a checkpoint."""

    params: Parameters
    settings: SolverSettings
    policy: RegridPolicy | None
    track_exchange: bool
    stop_distance: float | None
    stop_when_arrested: bool
    arrest_tolerance: float
    times: np.ndarray  # requested output times, 0 included
    mesh: str = "regrid"

    @property
    def t_end(self) -> float:
        return float(self.times[-1])

    def with_times(self, times) -> "RunConfig":
        return replace(self, times=np.asarray(times, dtype=float))


def config_attrs(config: RunConfig) -> dict:
    """The nested attribute blocks of ``config`` (flattened by results.netcdf_attrs)."""
    s = config.settings
    return {
        "t_end_requested": config.t_end,
        "regrid": config.policy.as_dict() if config.policy is not None else {"enabled": 0},
        "solver": {"library": "SUNDIALS IDA via scikit-sundae", "rtol": s.rtol,
                   "atol": s.atol, "atol_potentials": s.atol_potentials,
                   "jacobian": s.jacobian, "residual": s.residual,
                   "residual_backend": kernels.resolve_backend(s.residual), "max_step": s.max_step,
                   "stall_steps": s.stall_steps, "stall_fraction": s.stall_fraction},
        "run": {"track_exchange": config.track_exchange,
                "stop_distance": -1.0 if config.stop_distance is None else config.stop_distance,
                "stop_when_arrested": config.stop_when_arrested,
                "arrest_tolerance": config.arrest_tolerance, "mesh": config.mesh},
    }


def _resumable_residual(requested: str) -> str:
    """The residual backend a resumed run uses: the original request, except that a
    run asked for numba continues with numpy where numba is missing (the two agree
    to round-off, so a checkpoint never becomes unusable on another machine)."""
    return "auto" if requested == "numba" and not kernels.numba_available() else requested


def config_from_dataset(ds: xr.Dataset) -> RunConfig:
    """The inverse of :func:`config_attrs` (attributes as written by a save)."""
    a = ds.attrs
    settings = SolverSettings(
        rtol=float(a["solver_rtol"]), atol=float(a["solver_atol"]),
        atol_potentials=float(a["solver_atol_potentials"]), jacobian=str(a["solver_jacobian"]),
        residual=_resumable_residual(str(a.get("solver_residual", "auto"))),
        max_step=float(a["solver_max_step"]), stall_steps=int(a["solver_stall_steps"]),
        stall_fraction=float(a["solver_stall_fraction"]))
    policy = None
    if "regrid_band" in a:
        defaults = RegridPolicy().as_dict()
        kinds = {f.name: f.type for f in fields(RegridPolicy)}
        policy = RegridPolicy(**{k: (int(a.get(f"regrid_{k}", defaults[k])) if kinds[k] == "int"
                                     else float(a.get(f"regrid_{k}", defaults[k])))
                                 for k in defaults})
    stop = float(a["run_stop_distance"])
    return RunConfig(parameters_of(ds), settings, policy, bool(a["run_track_exchange"]),
                     None if stop < 0 else stop, bool(a["run_stop_when_arrested"]),
                     float(a["run_arrest_tolerance"]), ds["requested_time"].values.copy(),
                     str(a.get("run_mesh", "regrid")))


@dataclass(frozen=True)
class CheckpointState:
    """The state a run continues from, on its computational grid."""

    time: float
    grid: Grid
    fields: dict
    centre: float
    motion: BandMotion | None = None
    cells: int = 0


def add_state(ds: xr.Dataset, state: CheckpointState) -> xr.Dataset:
    """``ds`` with the checkpoint state added (see the module docstring)."""
    grid = state.grid
    ds = ds.assign_coords(checkpoint_x=("checkpoint_node", grid.nodes,
                                        {"long_name": "computational grid at checkpoint_time",
                                         "units": "L"}))
    for name in STATE_FIELDS:
        if name in state.fields:
            ds[f"checkpoint_{name}"] = ("checkpoint_node", np.array(state.fields[name]),
                                        {"long_name": f"{name} at checkpoint_time",
                                         "units": ds[name].attrs["units"]})
    ds.attrs["checkpoint_time"] = float(state.time)
    ds.attrs["checkpoint_centre"] = float(state.centre)
    ds.attrs.update(netcdf_attrs(dict(grid.settings, geometry=grid.geometry),
                                 prefix="checkpoint_grid_"))
    if state.motion is not None:
        ds.attrs.update(netcdf_attrs(state.motion.as_dict(), prefix="checkpoint_motion_"))
        ds.attrs["checkpoint_mesh_cells"] = int(state.cells)
    return ds


def read_state(ds: xr.Dataset) -> CheckpointState:
    """The inverse of :func:`add_state`."""
    a = ds.attrs
    prefix = "checkpoint_grid_"
    settings = {k[len(prefix):]: v for k, v in a.items() if k.startswith(prefix)}
    geometry = str(settings.pop("geometry", "planar"))
    grid = Grid(ds["checkpoint_x"].values, settings=settings, geometry=geometry)
    state_fields = {n: ds[f"checkpoint_{n}"].values for n in STATE_FIELDS
                    if f"checkpoint_{n}" in ds}
    motion = None
    if "checkpoint_motion_start" in a:
        motion = BandMotion(**{k: float(a[f"checkpoint_motion_{k}"])
                               for k in BandMotion().as_dict()})
    return CheckpointState(float(a["checkpoint_time"]), grid, state_fields,
                           float(a["checkpoint_centre"]), motion,
                           int(a.get("checkpoint_mesh_cells", 0)))


def is_checkpoint(ds: xr.Dataset) -> bool:
    return "checkpoint_h" in ds
