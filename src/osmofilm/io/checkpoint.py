"""The checkpoint format, written and read in one place.

A checkpoint is an ordinary result file (:mod:`osmofilm.io.results`) that also holds
what a run needs to continue exactly:

- the parameters (``param_*``) and the run configuration
  (:class:`~osmofilm.run.config.RunConfig`, one JSON attribute ``config_<block>`` per
  block, written and read by the configuration itself);
- the state on the computational grid: variables ``checkpoint_h``, ``_psi``,
  ``_xi`` (``_exchange``) over the ``checkpoint_node`` dimension with coordinate
  ``checkpoint_x``; attributes ``checkpoint_time``, ``checkpoint_centre``,
  ``checkpoint_grid_*`` and, on a moving mesh, ``checkpoint_motion_*`` and
  ``checkpoint_mesh_cells``;
- the statistics so far, ``stats_*``.

:func:`add_state` and :func:`read_state` are inverses of each other (the tests
round-trip them).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..io.results import netcdf_attrs, written_by
from ..model.grid import Grid
from ..solve.mesh import BandMotion

__all__ = [
    "CheckpointState",
    "CheckpointLock",
    "add_state",
    "read_state",
    "is_checkpoint",
    "STATE_FIELDS",
]

#: Fields of the state a run of the paper's model continues from (``exchange`` only when
#: tracked); a checkpoint holds every field of its model (``checkpoint_<name>``).
STATE_FIELDS = ("h", "psi", "xi", "exchange")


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
    for name, values in state.fields.items():  # the model's fields (and the exchange)
        ds[f"checkpoint_{name}"] = (
            "checkpoint_node",
            np.array(values),
            {
                "long_name": f"{name} at checkpoint_time",
                **(_units_of(ds[name]) if name in ds else {}),
            },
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
    ValueError
        ``ds`` lacks a part of the state (``checkpoint_x``, ``checkpoint_h``,
        ``checkpoint_psi``, ``checkpoint_xi``, the attributes ``checkpoint_time`` or
        ``checkpoint_centre``, a ``checkpoint_motion_*`` of a stored motion): the
        message names it and the osmofilm version that wrote the file.

    Examples
    --------
    A moving-mesh state, through a file:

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
    missing = [
        n
        for n in ("checkpoint_x", "checkpoint_h", "checkpoint_psi", "checkpoint_xi")
        if n not in ds.variables
    ]
    missing += [n for n in ("checkpoint_time", "checkpoint_centre") if n not in a]
    if "checkpoint_motion_start" in a:
        missing += [
            f"checkpoint_motion_{k}"
            for k in BandMotion().as_dict()
            if f"checkpoint_motion_{k}" not in a
        ]
    if missing:
        raise ValueError(
            f"the checkpoint state is incomplete: no {', '.join(map(repr, missing))} "
            f"({written_by(a)}); the file cannot be continued"
        )
    prefix = "checkpoint_grid_"
    settings = {k[len(prefix) :]: v for k, v in a.items() if k.startswith(prefix)}
    geometry = str(settings.pop("geometry", "planar"))
    grid = Grid(ds["checkpoint_x"].values, settings=settings, geometry=geometry)
    state_fields = {
        str(n)[len("checkpoint_") :]: ds[n].values
        for n in ds.data_vars
        if str(n).startswith("checkpoint_") and ds[n].dims == ("checkpoint_node",)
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
    >>> from osmofilm.io.checkpoint import is_checkpoint
    >>> is_checkpoint(xr.Dataset())
    False
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> is_checkpoint(ds)  # every result carries the state it could continue from
    True
    """
    return "checkpoint_h" in ds


class CheckpointLock:
    """An exclusive lock on a checkpoint file while a run writes or continues it.

    The lock is the hidden file ``.<name>.lock`` beside the checkpoint (a
    :class:`filelock.FileLock`: the operating system frees it when the holder ends,
    however it ends).  Within one process it is re-entrant: :func:`osmofilm.resume
    <osmofilm.run.driver.resume>` holds it while its
    :class:`~osmofilm.run.trackers.Checkpoint` tracker writes the same file.  A second
    process (a second ``osmofilm resume`` of the file, or a run checkpointing into it)
    gets a ValueError at once instead of mixing its states with the first's.

    Parameters
    ----------
    path : path
        The checkpoint file (it need not exist yet).

    Examples
    --------
    >>> from filelock import FileLock
    >>> from osmofilm.io.checkpoint import CheckpointLock
    >>> with CheckpointLock("run.nc"):
    ...     with CheckpointLock("run.nc"):  # the same process: re-entrant
    ...         pass
    >>> with FileLock(".run.nc.lock"):  # as another process would hold it
    ...     try:
    ...         CheckpointLock("run.nc").acquire()
    ...     except ValueError as exc:
    ...         print(str(exc).split(";")[0])
    the checkpoint run.nc is in use by another run (lock .run.nc.lock)
    """

    #: Locks this process holds: resolved path -> [FileLock, count].
    _held: dict = {}

    def __init__(self, path):
        self.path = Path(path)
        self.lock_path = self.path.with_name(f".{self.path.name}.lock")
        self._key = os.path.realpath(self.path)
        self._mine = False

    def acquire(self) -> CheckpointLock:
        """Take the lock (at once or not at all); returns self.

        Raises
        ------
        ValueError
            Another process holds it.
        """
        from filelock import FileLock, Timeout

        if self._mine:
            return self
        held = self._held.get(self._key)
        if held is None:
            lock = FileLock(str(self.lock_path))
            try:
                lock.acquire(timeout=0)
            except Timeout:
                raise ValueError(
                    f"the checkpoint {self.path} is in use by another run (lock "
                    f"{self.lock_path}); wait for it to end, or continue a copy of the file"
                ) from None
            except OSError:  # no lock file can be made (e.g. a read-only folder): go on
                lock = None
            held = self._held[self._key] = [lock, 0]
        held[1] += 1
        self._mine = True
        return self

    def release(self) -> None:
        """Give the lock back (the file lock itself when the last holder in this
        process releases it); does nothing if not held."""
        if not self._mine:
            return
        self._mine = False
        held = self._held.get(self._key)
        if held is None:
            return
        held[1] -= 1
        if held[1] <= 0:
            del self._held[self._key]
            if held[0] is not None:
                held[0].release()

    def __enter__(self) -> CheckpointLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
