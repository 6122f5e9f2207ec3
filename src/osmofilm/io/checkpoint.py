"""The checkpoint format, written and read in one place.

A checkpoint is an ordinary result file (:mod:`osmofilm.io.results`) that also holds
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

from ..io.results import netcdf_attrs, parameters_of
from ..model.grid import Grid
from ..model.parameters import Parameters
from ..solve import kernels
from ..solve.mesh import BandMotion
from ..solve.regrid import RegridPolicy
from ..solve.stepper import SolverSettings

__all__ = [
    "RunConfig",
    "CheckpointState",
    "config_attrs",
    "config_from_dataset",
    "add_state",
    "read_state",
    "STATE_FIELDS",
]

#: Fields of the state a run continues from (``exchange`` only when tracked).
STATE_FIELDS = ("h", "psi", "xi", "exchange")


@dataclass(frozen=True)
class RunConfig:
    """Everything, besides the state, that a run needs to continue after a checkpoint.

    Built by :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` from its
    arguments and by :func:`config_from_dataset` from a file; the attributes are
    the constructor's arguments, in this order.  A frozen dataclass; as it holds
    an array, compare its fields rather than whole configs.

    Attributes
    ----------
    params : Parameters
        Model parameters.
    settings : osmofilm.solve.stepper.SolverSettings
        IDA settings.
    policy : osmofilm.solve.regrid.RegridPolicy or None
        Layout and motion of the fine band; None for a fixed grid.
    track_exchange : bool
        Whether the exchange e is integrated.
    stop_distance : float or None
        Stop when the front is this close to the domain end (units of L); None:
        never.
    stop_when_arrested : bool
        Stop once the front is stationary.
    arrest_tolerance : float
        Relative tolerance of that test (dimensionless).
    times : ndarray, shape (K,)
        Requested output times (units of T), 0 included; the last is ``t_end``.
    mesh : {'regrid', 'moving'}
        How the band follows the front.  Default 'regrid'.

    Examples
    --------
    >>> import numpy as np
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import RunConfig
    >>> config = RunConfig(osmofilm.Parameters(softness=1e4), osmofilm.SolverSettings(),
    ...                    osmofilm.RegridPolicy(), track_exchange=False, stop_distance=50.0,
    ...                    stop_when_arrested=False, arrest_tolerance=1e-3,
    ...                    times=osmofilm.default_times(1e3, count=8))
    >>> config.t_end, config.mesh
    (1000.0, 'regrid')
    >>> longer = config.with_times(np.append(config.times, 2e3))  # a copy, to t = 2000
    >>> longer.t_end, config.t_end, longer.params is config.params
    (2000.0, 1000.0, True)
    """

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
        """The final requested time ``times[-1]`` (units of T)."""
        return float(self.times[-1])

    def with_times(self, times) -> "RunConfig":
        """A copy with other requested output times (units of T)."""
        return replace(self, times=np.asarray(times, dtype=float))


def config_attrs(config: RunConfig) -> dict:
    """The nested attribute blocks of ``config`` (flattened by results.netcdf_attrs).

    Parameters
    ----------
    config : RunConfig
        The run configuration.

    Returns
    -------
    dict
        ``t_end_requested`` (units of T) and the blocks ``regrid`` (the policy,
        or ``{'enabled': 0}`` without one), ``solver`` (the settings, the
        library and the ``residual_backend`` actually used) and ``run`` (stop
        rules, ``track_exchange``, ``mesh``; ``stop_distance = -1`` for None).
        :func:`osmofilm.io.results.netcdf_attrs` flattens them into
        ``solver_rtol`` & co.  The parameters and the requested times are not
        included: a result file stores them as ``param_*`` attributes and the
        ``requested_time`` variable.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import RunConfig, config_attrs
    >>> from osmofilm.io.results import netcdf_attrs
    >>> config = RunConfig(osmofilm.Parameters(), osmofilm.SolverSettings(rtol=1e-5), None,
    ...                    track_exchange=True, stop_distance=None, stop_when_arrested=False,
    ...                    arrest_tolerance=1e-3, times=osmofilm.default_times(1e3, count=8))
    >>> blocks = config_attrs(config)
    >>> sorted(blocks), blocks["regrid"], blocks["run"]["stop_distance"]
    (['regrid', 'run', 'solver', 't_end_requested'], {'enabled': 0}, -1.0)
    >>> blocks["solver"]["residual_backend"] == osmofilm.solve.kernels.resolve_backend("auto")
    True
    >>> attrs = netcdf_attrs(blocks)
    >>> attrs["solver_rtol"], attrs["run_track_exchange"], attrs["t_end_requested"]
    (1e-05, 1, 1000.0)
    """
    s = config.settings
    return {
        "t_end_requested": config.t_end,
        "regrid": config.policy.as_dict() if config.policy is not None else {"enabled": 0},
        "solver": {
            "library": "SUNDIALS IDA via scikit-sundae",
            "rtol": s.rtol,
            "atol": s.atol,
            "atol_potentials": s.atol_potentials,
            "jacobian": s.jacobian,
            "residual": s.residual,
            "residual_backend": kernels.resolve_backend(s.residual),
            "max_step": s.max_step,
            "stall_steps": s.stall_steps,
            "stall_fraction": s.stall_fraction,
        },
        "run": {
            "track_exchange": config.track_exchange,
            "stop_distance": -1.0 if config.stop_distance is None else config.stop_distance,
            "stop_when_arrested": config.stop_when_arrested,
            "arrest_tolerance": config.arrest_tolerance,
            "mesh": config.mesh,
        },
    }


def _resumable_residual(requested: str) -> str:
    """The residual backend a resumed run uses: the original request, except that a
    run asked for numba continues with numpy where numba is missing (the two agree
    to round-off, so a checkpoint never becomes unusable on another machine)."""
    return "auto" if requested == "numba" and not kernels.numba_available() else requested


def config_from_dataset(ds: xr.Dataset) -> RunConfig:
    """The inverse of :func:`config_attrs` (attributes as written by a save).

    A run asked for with ``residual='numba'`` continues with 'auto' where numba
    is not installed (the residuals agree to round-off).

    Parameters
    ----------
    ds : xarray.Dataset
        A result (or checkpoint) Dataset: the attributes of
        :func:`config_attrs` flattened by :func:`osmofilm.io.results.netcdf_attrs`,
        the ``param_*`` attributes and the ``requested_time`` variable.

    Returns
    -------
    RunConfig
        The configuration of the run (``times`` a copy of ``requested_time``,
        units of T; ``policy`` None if the file has no ``regrid_band``).

    Raises
    ------
    KeyError
        If a ``solver_*`` or ``run_*`` attribute or ``requested_time`` is missing.
    ValueError
        If a ``param_*`` attribute is missing
        (:func:`~osmofilm.model.parameters.parameters_of`).

    Examples
    --------
    A round trip through the attributes of a result file:

    >>> import numpy as np
    >>> import xarray as xr
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import RunConfig, config_attrs, config_from_dataset
    >>> from osmofilm.io.results import netcdf_attrs
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> config = RunConfig(params, osmofilm.SolverSettings(rtol=1e-5),
    ...                    osmofilm.RegridPolicy(fine_spacing=0.5), track_exchange=True,
    ...                    stop_distance=50.0, stop_when_arrested=True, arrest_tolerance=1e-3,
    ...                    times=osmofilm.default_times(1e3, count=8), mesh="moving")
    >>> attrs = netcdf_attrs(config_attrs(config))
    >>> attrs.update({f"param_{k}": v for k, v in params.as_dict().items()})
    >>> ds = xr.Dataset({"requested_time": ("requested_time", config.times)}, attrs=attrs)
    >>> back = config_from_dataset(ds)
    >>> back.params == params, back.settings == config.settings, back.policy == config.policy
    (True, True, True)
    >>> bool(np.array_equal(back.times, config.times)), back.stop_distance, back.mesh
    (True, 50.0, 'moving')
    """
    a = ds.attrs
    settings = SolverSettings(
        rtol=float(a["solver_rtol"]),
        atol=float(a["solver_atol"]),
        atol_potentials=float(a["solver_atol_potentials"]),
        jacobian=str(a["solver_jacobian"]),
        residual=_resumable_residual(str(a.get("solver_residual", "auto"))),
        max_step=float(a["solver_max_step"]),
        stall_steps=int(a["solver_stall_steps"]),
        stall_fraction=float(a["solver_stall_fraction"]),
    )
    policy = None
    if "regrid_band" in a:
        defaults = RegridPolicy().as_dict()
        kinds = {f.name: f.type for f in fields(RegridPolicy)}
        policy = RegridPolicy(
            **{
                k: (
                    int(a.get(f"regrid_{k}", defaults[k]))
                    if kinds[k] == "int"
                    else float(a.get(f"regrid_{k}", defaults[k]))
                )
                for k in defaults
            }
        )
    stop = float(a["run_stop_distance"])
    return RunConfig(
        parameters_of(ds),
        settings,
        policy,
        bool(a["run_track_exchange"]),
        None if stop < 0 else stop,
        bool(a["run_stop_when_arrested"]),
        float(a["run_arrest_tolerance"]),
        ds["requested_time"].values.copy(),
        str(a.get("run_mesh", "regrid")),
    )


@dataclass(frozen=True)
class CheckpointState:
    """The state a run continues from, on its computational grid.

    A frozen dataclass; the attributes are the constructor's arguments, in this
    order.  :func:`add_state` writes it into a result Dataset and
    :func:`read_state` reads it back.

    Attributes
    ----------
    time : float
        Time of the state (units of T).
    grid : Grid
        The computational grid (N nodes) at ``time``.
    fields : dict of str to ndarray
        Node values on ``grid``, each shape (N,): ``h``, ``psi``, ``xi`` and,
        when tracked, ``exchange`` (units of h_a; other keys are ignored by
        :func:`add_state`).
    centre : float
        Centre of the fine band (units of L).
    motion : osmofilm.solve.mesh.BandMotion or None
        The plan of the band centre in force at ``time`` (moving mesh only).
        Default None.
    cells : int
        Cell count of the moving mesh (0 otherwise).  Default 0.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import CheckpointState
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> drop = osmofilm.parabolic_drop(grid, osmofilm.Parameters())
    >>> state = CheckpointState(10.0, grid, {"h": drop.h, "psi": drop.psi, "xi": drop.xi},
    ...                         centre=50.0)
    >>> state.time, state.fields["h"].shape == (grid.size,), state.motion, state.cells
    (10.0, True, None, 0)
    """

    time: float
    grid: Grid
    fields: dict
    centre: float
    motion: BandMotion | None = None
    cells: int = 0


def add_state(ds: xr.Dataset, state: CheckpointState) -> xr.Dataset:
    """``ds`` with the checkpoint state added (see the module docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        A result Dataset; its variables ``x``, ``h``, ``psi``, ... give the units
        (``units`` and ``scale``) of the ``checkpoint_*`` ones.
    state : CheckpointState
        The state to store.

    Returns
    -------
    xarray.Dataset
        A new Dataset: ``ds`` plus the coordinate ``checkpoint_x`` (units of L;
        ``units = "1"`` with a ``scale``, as every variable of a result)
        and the variables ``checkpoint_h``, ``checkpoint_psi``, ``checkpoint_xi``
        (and ``checkpoint_exchange``) over the dimension ``checkpoint_node``
        (N, the nodes of ``state.grid``), and the attributes
        ``checkpoint_time``, ``checkpoint_centre``, ``checkpoint_grid_*`` (and,
        with a motion, ``checkpoint_motion_*``, ``checkpoint_mesh_cells``).

    Examples
    --------
    >>> import numpy as np
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import CheckpointState, add_state, is_checkpoint, read_state
    >>> from osmofilm.io.results import build_dataset
    >>> params = osmofilm.Parameters()
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> drop = osmofilm.parabolic_drop(grid, params)
    >>> fields = {"h": drop.h, "psi": drop.psi, "xi": drop.xi}
    >>> ds = build_dataset(grid, [0.0], {**{k: v[None] for k, v in fields.items()},
    ...                                  "pressure": np.zeros((1, grid.size))}, params)
    >>> stored = add_state(ds, CheckpointState(0.0, grid, fields, centre=50.0))
    >>> is_checkpoint(ds), is_checkpoint(stored), stored.sizes["checkpoint_node"] == grid.size
    (False, True, True)
    >>> back = read_state(stored)
    >>> bool(np.array_equal(back.fields["h"], drop.h)), back.centre, back.grid.geometry
    (True, 50.0, 'planar')
    """

    def _units_of(var):
        # the state is measured as the output field of the same name (x for the nodes)
        return {k: v for k, v in var.attrs.items() if k in ("units", "scale")}

    grid = state.grid
    ds = ds.assign_coords(
        checkpoint_x=(
            "checkpoint_node",
            grid.nodes,
            {"long_name": "computational grid at checkpoint_time", **_units_of(ds["x"])},
        )
    )
    for name in STATE_FIELDS:
        if name in state.fields:
            ds[f"checkpoint_{name}"] = (
                "checkpoint_node",
                np.array(state.fields[name]),
                {"long_name": f"{name} at checkpoint_time", **_units_of(ds[name])},
            )
    ds.attrs["checkpoint_time"] = float(state.time)
    ds.attrs["checkpoint_centre"] = float(state.centre)
    ds.attrs.update(
        netcdf_attrs(dict(grid.settings, geometry=grid.geometry), prefix="checkpoint_grid_")
    )
    if state.motion is not None:
        ds.attrs.update(netcdf_attrs(state.motion.as_dict(), prefix="checkpoint_motion_"))
        ds.attrs["checkpoint_mesh_cells"] = int(state.cells)
    return ds


def read_state(ds: xr.Dataset) -> CheckpointState:
    """The inverse of :func:`add_state`.

    Parameters
    ----------
    ds : xarray.Dataset
        A Dataset written by :func:`add_state` (e.g. a checkpoint file loaded
        with :func:`osmofilm.load <osmofilm.io.results.load>`).

    Returns
    -------
    CheckpointState
        The state: ``grid`` rebuilt from ``checkpoint_x`` and the
        ``checkpoint_grid_*`` attributes (a one-element setting such as
        ``centres`` comes back as a float, as netCDF stores it), ``fields`` the
        ``checkpoint_*`` arrays (shape (N,)), ``motion`` a
        :class:`~osmofilm.solve.mesh.BandMotion` if one was stored.

    Raises
    ------
    KeyError
        If ``ds`` holds no checkpoint state (see :func:`is_checkpoint`).

    Examples
    --------
    A moving-mesh state, through a file:

    >>> import numpy as np
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import CheckpointState, add_state, read_state
    >>> from osmofilm.solve.mesh import BandMotion
    >>> from osmofilm.io.results import build_dataset
    >>> params = osmofilm.Parameters()
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> drop = osmofilm.parabolic_drop(grid, params)
    >>> fields = {"h": drop.h, "psi": drop.psi, "xi": drop.xi}
    >>> ds = build_dataset(grid, [5.0], {**{k: v[None] for k, v in fields.items()},
    ...                                  "pressure": np.zeros((1, grid.size))}, params)
    >>> motion = BandMotion(start=5.0, centre=48.0, speed=1e-3, target=1e-3)
    >>> ds = add_state(ds, CheckpointState(5.0, grid, fields, 48.0, motion, cells=240))
    >>> path = osmofilm.save(ds, "checkpoint.nc")
    >>> state = read_state(osmofilm.load(path))
    >>> state.time, state.motion == motion, state.cells, state.grid.size == grid.size
    (5.0, True, 240, True)
    >>> bool(np.allclose(state.fields["psi"], drop.psi)), state.grid.settings["kind"]
    (True, 'refined')
    """
    a = ds.attrs
    prefix = "checkpoint_grid_"
    settings = {k[len(prefix) :]: v for k, v in a.items() if k.startswith(prefix)}
    geometry = str(settings.pop("geometry", "planar"))
    grid = Grid(ds["checkpoint_x"].values, settings=settings, geometry=geometry)
    state_fields = {
        n: ds[f"checkpoint_{n}"].values for n in STATE_FIELDS if f"checkpoint_{n}" in ds
    }
    motion = None
    if "checkpoint_motion_start" in a:
        motion = BandMotion(
            **{k: float(a[f"checkpoint_motion_{k}"]) for k in BandMotion().as_dict()}
        )
    return CheckpointState(
        float(a["checkpoint_time"]),
        grid,
        state_fields,
        float(a["checkpoint_centre"]),
        motion,
        int(a.get("checkpoint_mesh_cells", 0)),
    )


def is_checkpoint(ds: xr.Dataset) -> bool:
    """Whether ``ds`` holds a checkpoint state (the variable ``checkpoint_h``).

    Parameters
    ----------
    ds : xarray.Dataset
        Any Dataset.

    Returns
    -------
    bool
        True if :func:`read_state` can read it.

    Examples
    --------
    >>> import xarray as xr
    >>> import osmofilm
    >>> from osmofilm.io.checkpoint import is_checkpoint
    >>> is_checkpoint(xr.Dataset())
    False
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300)
    >>> is_checkpoint(ds)  # every result carries the state it could continue from
    True
    """
    return "checkpoint_h" in ds
