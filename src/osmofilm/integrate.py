"""Integration driver: steps SUNDIALS IDA through the DAE and collects the output.

IDA is advanced one internal step at a time (``step(t, 'onestep')``), which lets
the driver count steps, check positivity after every step, follow the front
with the grid, notice a stalled integration, and keep everything reached so far
when the solver fails.  Output times are interpolated by IDA, never imposed as
stop times (see :meth:`_Run.advance`).
"""

from __future__ import annotations

import math
import os
import time as _time
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np
import xarray as xr
from sksundae.ida import IDA

from . import __version__
from . import physics
from .dae import E, FilmDAE, H, PSI
from .front import front_position, stationary_front
from .grid import Grid, refined_grid
from .initial import State, drop_radius, parabolic_drop
from . import kernels
from .kernels import compiled_residual, resolve_backend
from .mesh import BandController, BandMapping, BandMotion, MovingMesh
from .parameters import Parameters, require_positive
from .regrid import RegridPolicy, interpolate_conservative, transfer
from .results import build_dataset, netcdf_attrs

__all__ = ["simulate", "resume", "SimulationError", "SimulationInterrupted", "SolverSettings",
           "default_times"]


class SimulationError(RuntimeError):
    """The integration failed; ``dataset`` holds everything reached before the failure.

    Attributes
    ----------
    dataset : xarray.Dataset or None
        Output up to the last good time (``status`` attribute says why it ended).
    status : str
        Short machine-readable reason ('solver_failure', 'positivity', 'stalled', ...).
    time, position : float or None
        Where the failure was detected (units of T and L), if known.
    """

    def __init__(self, message: str, dataset: xr.Dataset | None = None, status: str = "failed",
                 time: float | None = None, position: float | None = None):
        super().__init__(message)
        self.dataset = dataset
        self.status = status
        self.time = time
        self.position = position


class SimulationInterrupted(SimulationError, KeyboardInterrupt):
    """The run was interrupted (Ctrl-C, or SIGTERM turned into KeyboardInterrupt).

    ``dataset`` holds everything reached (status 'interrupted'); when the run had a
    checkpoint file, that file was written with it and :func:`resume` continues.
    It is a KeyboardInterrupt too, so code that stops on Ctrl-C keeps doing so.
    """


@dataclass(frozen=True)
class SolverSettings:
    """Tolerances and options handed to IDA.

    Attributes
    ----------
    rtol : float
        Relative tolerance.
    atol : float
        Absolute tolerance on h, Psi, xi and the exchange (units of h_a).
    atol_potentials : float
        Absolute tolerance on the algebraic p and mu_Psi.  They are functions of
        (h, Psi, xi), so their error is already controlled; IDA (through
        scikit-sundae) cannot exclude them from the error test, and a tight value
        only shrinks the steps: 1e-4 instead of 1e-8 cut the steps of the s = 1e4
        arrest run by 1.7x and moved its front by 3e-6 (relative).
    jacobian : {'band', 'sparse'}
        'band': SUNDIALS' banded difference-quotient Jacobian and band LU;
        'sparse': the analytic Jacobian with SuperLU_MT.
    residual : {'auto', 'numpy', 'numba'}
        Implementation of the residual (same equations, equal to round-off):
        'numba' is the compiled loop of :mod:`osmofilm.kernels` (needs the
        ``fast`` extra; active runs about 1.5x faster), 'auto' takes it when numba
        is installed and numpy otherwise.
    max_step : float
        Largest step (0: unbounded).
    stall_steps : int
        Fail as 'stalled' if this many consecutive steps advance t by less than
        ``stall_fraction`` of t in total.
    """

    rtol: float = 1e-6
    atol: float = 1e-8
    atol_potentials: float = 1e-4
    jacobian: str = "band"
    residual: str = "auto"
    max_step: float = 0.0
    stall_steps: int = 2000
    stall_fraction: float = 1e-8

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "atol_potentials"):
            require_positive(name, getattr(self, name))
        if not self.rtol < 0.1:
            raise ValueError(f"rtol must be < 0.1, got {self.rtol!r}")
        if self.jacobian not in ("band", "sparse"):
            raise ValueError(f"jacobian must be 'band' or 'sparse', got {self.jacobian!r}")
        resolve_backend(self.residual)  # ValueError for unknown values or missing numba
        if not (math.isfinite(self.max_step) and self.max_step >= 0):
            raise ValueError(f"max_step must be >= 0 and finite, got {self.max_step!r}")
        if not (isinstance(self.stall_steps, int) and self.stall_steps > 0):
            raise ValueError(f"stall_steps must be a positive int, got {self.stall_steps!r}")

    def ida_options(self, dae: FilmDAE) -> dict:
        atol = np.full(dae.size, float(self.atol))
        atol[dae.algebraic_indices] = self.atol_potentials
        options = dict(
            rtol=self.rtol, atol=atol, algebraic_idx=dae.algebraic_indices,
            # No IDA constraints: scikit-sundae 1.2.0 leaves the unconstrained entries
            # of its constraints vector uninitialised (N_VNew_Serial), which either
            # fails IDASetConstraints or silently constrains random unknowns.  The
            # residual clips instead and every step is checked (_positivity_violation).
            max_num_steps=100000, max_step=self.max_step,
        )
        if self.jacobian == "band":
            options.update(linsolver="band", lband=dae.lband, uband=dae.uband)
        else:
            options.update(linsolver="sparse", sparsity=dae.sparsity(), jacfn=dae.jacobian_sparse)
        return options


def default_times(t_end: float, count: int = 60) -> np.ndarray:
    """0, then ``count`` log-spaced times from min(1, t_end/1e6) to t_end merged with
    ``count // 2`` evenly spaced ones (late times need even sampling to fit speeds)."""
    start = min(1.0, t_end * 1e-6)
    log = np.geomspace(start, t_end, count)
    even = np.linspace(0.0, t_end, count // 2 + 1)[1:]
    merged = np.unique(np.concatenate([log, even]))
    # Drop near-duplicates that would force needlessly tiny steps.
    keep = np.concatenate([[True], np.diff(merged) > 1e-3 * merged[1:]])
    merged = merged[keep]
    merged[-1] = t_end
    return np.concatenate([[0.0], merged])


def _validated_times(t_end, times) -> np.ndarray:
    try:
        t_end = float(t_end)
    except (TypeError, ValueError):
        raise ValueError(f"t_end must be a number > 0, got {t_end!r}") from None
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end must be > 0 and finite, got {t_end!r}")
    if times is None:
        return default_times(t_end)
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size == 0:
        raise ValueError(f"times must be a non-empty 1-D sequence, got shape {times.shape}")
    if not np.all(np.isfinite(times)):
        raise ValueError("times must be finite")
    if np.any(times < 0):
        raise ValueError(f"times must be >= 0, got min {times.min()!r}")
    if np.any(np.diff(times) <= 0):
        i = int(np.argmax(np.diff(times) <= 0))
        raise ValueError(f"times must be strictly increasing; times[{i}] = {times[i]!r} >= "
                         f"times[{i + 1}] = {times[i + 1]!r}")
    if times[-1] > t_end * (1 + 1e-12):
        raise ValueError(f"times must not exceed t_end = {t_end!r}, got {times[-1]!r}")
    if times[0] > 0:
        times = np.concatenate([[0.0], times])
    return times


def _positivity_violation(dae: FilmDAE, y: np.ndarray):
    """(field, node) of the first unphysical value in ``y``, or None."""
    n = dae.nvar
    h, psi = y[H::n], y[PSI::n]
    # Reductions first (this runs after every step); NaN fails every comparison.
    if not h.min() > 0:
        return "h", int(np.argmax(~(h > 0)))
    phi = psi / h
    if not (phi.min() > 0 and phi.max() < 1):
        return "phi", int(np.argmax(~((phi > 0) & (phi < 1))))
    return None


class _Run:
    """State of one integration: the current grid, DAE and IDA object, and the output."""

    def __init__(self, params: Parameters, settings: SolverSettings, policy: RegridPolicy | None,
                 track_exchange: bool, progress, mesh: str = "regrid"):
        self.params, self.settings, self.policy = params, settings, policy
        self.mesh_mode = mesh
        self.mesh: MovingMesh | None = None
        self.controller: BandController | None = None
        self.track_exchange, self.progress = track_exchange, progress
        self.samples: list[tuple[float, Grid, dict]] = []
        self.fronts: list[float] = []
        self.scalars: dict[str, list] = {k: [] for k in (
            "free_energy", "grand_potential", "volume", "biomass", "exchanged_volume")}
        self.regrids: list[tuple[float, float, float, int]] = []
        self.centres: list[float] = []
        self.wall_before = 0.0  # wall time spent before a resume
        self.steps = self.nfev = self.njev = 0
        self._slow_steps, self._slow_start = 0, 0.0
        self._solver_nfev = self._solver_njev = 0  # counts of the current IDA object
        self.t = 0.0

    # -- one IDA integration on one grid ------------------------------------------
    def start(self, grid: Grid, state: State, t: float, exchange=None,
              centre: float | None = None) -> None:
        self.finish_stats()
        self.dae = FilmDAE(self.params, grid, track_exchange=self.track_exchange,
                           mesh=self.mesh, start=t)
        y0, yp0 = self.dae.consistent_initial(state)
        if exchange is not None:
            y0[E::self.dae.nvar] = exchange
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Custom sparse Jacobian")
            self.solver = IDA(self._residual_function(), **self.settings.ida_options(self.dae))
        self.solver.init_step(t, y0, yp0)
        self.t, self.y = t, y0
        self.centre = _grid_centre(grid, state) if centre is None else centre
        if not self.centres or self.centres[-1] != self.centre:
            self.centres.append(self.centre)

    def attach_mesh(self, length: float, geometry: str, motion: BandMotion,
                    cells: int = 0) -> None:
        """Use a moving mesh laid out like the regrid policy's grids, moving as ``motion``."""
        pol = self.policy
        mapping = BandMapping(length=length, fine_spacing=pol.fine_spacing, band=pol.band,
                              max_spacing=pol.max_spacing, growth=pol.growth,
                              behind_spacing=max(pol.behind_spacing, pol.max_spacing))
        self.mesh = MovingMesh(mapping, motion, cells=cells, geometry=geometry)
        self.controller = BandController(band=pol.band)

    def _residual_function(self):
        if resolve_backend(self.settings.residual) == "numba":
            return compiled_residual(self.dae)
        return self.dae.residual

    def restore(self, ds: xr.Dataset) -> Grid:
        """Take over the output and statistics of a checkpoint written by this module;
        returns the computational grid of the checkpoint state."""
        grid = Grid(ds["x"].values, settings={"kind": "output"})
        names = [n for n in ("h", "psi", "xi", "pressure", "chemical_potential", "exchange")
                 if n in ds]
        for k, t in enumerate(ds["time"].values):
            self.samples.append((float(t), grid, {n: ds[n].values[k] for n in names}))
        self.fronts = list(ds["tracked_front"].values)
        for name in self.scalars:
            if name in ds:
                self.scalars[name] = list(ds[name].values)
        self.regrids = [tuple(row) for row in np.stack(
            [ds[f"regrid_{k}"].values for k in ("time", "old_centre", "new_centre", "nodes")],
            axis=1)]
        self.centres = list(np.atleast_1d(ds.attrs["run_centres"]))
        self.steps = int(ds.attrs["stats_steps"])
        self.nfev = int(ds.attrs["stats_residual_evaluations"])
        self.njev = int(ds.attrs["stats_jacobian_evaluations"])
        self.wall_before = float(ds.attrs["stats_wall_time_s"])
        fields = {n: ds[f"checkpoint_{n}"].values for n in ("h", "psi", "xi", "exchange")
                  if f"checkpoint_{n}" in ds}
        native = Grid(ds["checkpoint_x"].values,
                      settings={k[16:]: v for k, v in ds.attrs.items()
                                if k.startswith("checkpoint_grid_")})
        self.last_native = (float(ds.attrs["checkpoint_time"]), native, fields,
                            float(ds.attrs["checkpoint_centre"]))
        return native
    def _fields(self, y=None, t=None) -> dict:
        fields = self.dae.fields(self.t if t is None else t, self.y if y is None else y)
        fields.pop("x")
        return fields

    def record(self, t: float, y: np.ndarray | None = None) -> None:
        """Keep the state ``y`` (default: the current one) as the output at time ``t``."""
        grid, _ = self.dae.geometry(t)
        fields = self._fields(y, t)
        h, psi, xi = fields["h"], fields["psi"], fields["xi"]
        if self.mesh is not None:
            self.centre = self.mesh.motion.position(t)[0]
            self.centres.append(self.centre)
        self.samples.append((float(t), grid, fields))
        self.last_native = (float(t), grid, fields, self.centre)
        self.fronts.append(front_position(grid.nodes, h))
        sc = self.scalars
        sc["free_energy"].append(physics.free_energy(grid, h, psi, xi, self.params))
        sc["grand_potential"].append(physics.grand_potential(grid, h, psi, xi, self.params))
        sc["volume"].append(grid.integrate(h))
        sc["biomass"].append(grid.integrate(psi))
        if self.track_exchange:
            sc["exchanged_volume"].append(grid.integrate(fields["exchange"]))

    def regrid(self, front: float) -> None:
        old = self.dae.grid
        fields = self._fields()
        new = self.policy.grid_for(old.length, front)
        state = transfer(old, new, State(fields["h"], fields["psi"], fields["xi"]))
        exchange = (interpolate_conservative(old, new, fields["exchange"], multiplicative=False)
                    if self.track_exchange else None)
        self.regrids.append((self.t, self.centre, float(front), new.size))
        self.start(new, state, self.t, exchange, centre=float(front))

    # -- stepping ------------------------------------------------------------------
    def advance(self, t_out: float, stop_front: float | None) -> str | None:
        """Step past ``t_out`` and set ``self.y_out`` to the solution there.

        Returns a terminal status ('front_reached_end') or None.  IDA steps
        freely and the output is interpolated (IDA 'normal' mode within the last
        step): setting a stop time on every step instead forces step cuts and
        Jacobian updates that made runs ~10x slower.
        """
        settings = self.settings
        since_check = 0
        while self.t < t_out:
            result = self.solver.step(t_out, method="onestep")
            self._solver_nfev, self._solver_njev = result.nfev, result.njev
            if not result.success:
                raise SimulationError(
                    f"IDA failed at t = {self.t:.6g}: {result.message} (status {result.status})",
                    status="solver_failure", time=self.t)
            self.steps += 1
            t = float(np.ravel(result.t)[-1])
            y = np.ravel(result.y)
            self._check_physical(t, y)
            # A stalled run crawls: many steps that together advance t negligibly.
            self._slow_steps += 1
            if t - self._slow_start > settings.stall_fraction * max(t, 1.0):
                self._slow_steps, self._slow_start = 0, t
            elif self._slow_steps >= settings.stall_steps:
                raise SimulationError(
                    f"IDA stalled near t = {t:.6g}: {self._slow_steps} steps advanced t by "
                    f"{t - self._slow_start:.3g}", status="stalled", time=t)
            self.t, self.y = t, y
            if t >= t_out:
                break
            since_check += 1
            if since_check >= (self.policy.check_every if self.policy else 10):
                since_check = 0
                if self.mesh is not None:
                    fields = self.dae.fields(t, y)
                    front = front_position(fields["x"], fields["h"])
                    self.controller.update(self.mesh.motion, t, front)
                else:
                    front = front_position(self.dae.grid.nodes, y[H::self.dae.nvar])
                if stop_front is not None and np.isfinite(front) and front >= stop_front:
                    self.y_out = y
                    return "front_reached_end"
                if (self.mesh is None and self.policy is not None
                        and self.policy.needs_regrid(front, self.centre)):
                    self.regrid(front)
        if self.t == t_out:
            self.y_out = self.y
        else:
            result = self.solver.step(t_out, method="normal")  # interpolates, no new step
            if not result.success:
                raise SimulationError(f"IDA could not interpolate to t = {t_out:.6g}: "
                                      f"{result.message}", status="solver_failure", time=self.t)
            self.y_out = np.ravel(result.y)
        return None

    def _check_physical(self, t: float, y: np.ndarray) -> None:
        bad = _positivity_violation(self.dae, y)
        if bad is not None:
            name, node = bad
            x = float((self.mesh.at(t)[0] if self.mesh is not None else self.dae.grid).nodes[node])
            raise SimulationError(
                f"{name} left its physical range at t = {t:.6g}, x = {x:.6g} "
                f"(node {node}): h > 0 and 0 < phi < 1 are required",
                status="positivity", time=t, position=x)

    def finish_stats(self) -> None:
        """Fold the counts of the current IDA object into the totals."""
        self.nfev += self._solver_nfev
        self.njev += self._solver_njev
        self._solver_nfev = self._solver_njev = 0


def _grid_centre(grid: Grid, state: State) -> float:
    centres = grid.settings.get("centres")
    if centres:
        return float(centres[0])
    return front_position(grid.nodes, state.h)


@dataclass(frozen=True)
class _RunConfig:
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

    def attrs(self) -> dict:
        s = self.settings
        return {
            "t_end_requested": self.t_end,
            "regrid": self.policy.as_dict() if self.policy is not None else {"enabled": 0},
            "solver": {"library": "SUNDIALS IDA via scikit-sundae", "rtol": s.rtol,
                       "atol": s.atol, "atol_potentials": s.atol_potentials,
                       "jacobian": s.jacobian, "residual": s.residual,
                       "residual_backend": resolve_backend(s.residual), "max_step": s.max_step,
                       "stall_steps": s.stall_steps, "stall_fraction": s.stall_fraction},
            "run": {"track_exchange": self.track_exchange,
                    "stop_distance": -1.0 if self.stop_distance is None else self.stop_distance,
                    "stop_when_arrested": self.stop_when_arrested,
                    "arrest_tolerance": self.arrest_tolerance, "mesh": self.mesh},
        }

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "_RunConfig":
        from .results import parameters_of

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
            policy = RegridPolicy(**{k: (int(a[f"regrid_{k}"]) if k == "check_every"
                                         else float(a.get(f"regrid_{k}", defaults[k])))
                                     for k in defaults})
        stop = float(a["run_stop_distance"])
        return cls(parameters_of(ds), settings, policy, bool(a["run_track_exchange"]),
                   None if stop < 0 else stop, bool(a["run_stop_when_arrested"]),
                   float(a["run_arrest_tolerance"]), ds["requested_time"].values.copy(),
                   str(a.get("run_mesh", "regrid")))


def _resumable_residual(requested: str) -> str:
    """The residual backend a resumed run uses: the original request, except that a
    run asked for numba continues with numpy where numba is missing (the two agree
    to round-off, so a checkpoint never becomes unusable on another machine)."""
    return "auto" if requested == "numba" and not kernels.numba_available() else requested


def simulate(params: Parameters | None = None, t_end: float = 1e6, times=None,
             length: float = 2000.0, grid: Grid | None = None, initial: State | None = None,
             rtol: float = 1e-6, atol: float = 1e-8, *, fine_spacing: float = 0.25,
             jacobian: str = "band", residual: str = "auto",
             settings: SolverSettings | None = None,
             regrid: bool | RegridPolicy = True, stop_distance: float | None = 50.0,
             stop_when_arrested: bool = False, arrest_tolerance: float = 1e-3,
             track_exchange: bool = False, checkpoint=None, checkpoint_every: float = 60.0,
             progress: Callable[[float, float, int], None] | None = None,
             mesh: str = "regrid") -> xr.Dataset:
    """Integrate the model from ``initial`` to ``t_end`` and return the result Dataset.

    Parameters
    ----------
    params : Parameters
        Model parameters (default: ``Parameters()``, a passive film on s = 1e4).
    t_end : float
        Final time (units of T), > 0.
    times : array_like, optional
        Output times (strictly increasing, in [0, t_end]); default
        :func:`default_times` (log-spaced and evenly spaced samples).
    length : float
        Domain [0, length] (units of L), mirror end at x = 0; ignored if ``grid`` is given.
    grid : Grid, optional
        Initial grid; default refined with ``fine_spacing`` around the initial contact line.
    initial : State, optional
        Default: :func:`parabolic_drop` with h0max = 20 on ``grid``.
    rtol, atol : float
        IDA tolerances: ``atol`` on h, Psi, xi and ``1e4 * atol`` on the algebraic
        potentials (see :class:`SolverSettings`).
    fine_spacing : float
        Spacing at the contact line (units of L) of the default grid and regrid policy.
    jacobian : {'band', 'sparse'}
    residual : {'auto', 'numpy', 'numba'}
        See :class:`SolverSettings`; ``settings`` overrides rtol, atol, jacobian and
        residual.
    regrid : bool or RegridPolicy
        Follow the front with the fine band (True: ``RegridPolicy(fine_spacing)``).
        With regridding, profiles are mapped onto one output grid that is fine
        around every band position used (see :meth:`RegridPolicy.output_grid`);
        integrals (volume, biomass, energies) are taken on the computational grid.
    stop_distance : float or None
        Stop (status 'front_reached_end') when the front comes this close to x = length.
    stop_when_arrested : bool
        Stop (status 'arrested') at an output time where the front has been
        stationary to ``arrest_tolerance`` (relative) over the last 2/3 of the
        elapsed time (:func:`osmofilm.front.stationary_front`).
    track_exchange : bool
        Integrate the cumulative osmotic exchange per node (variables ``exchange``,
        ``exchanged_volume``), for budget checks.
    checkpoint : path, optional
        Write the result so far (status 'running') to this netCDF file at output
        times, at most every ``checkpoint_every`` wall-clock seconds, and the final
        result at the end.  Writes are atomic.  Continue with :func:`resume`.
    progress : callable or bool, optional
        Called as ``progress(t, t_end, steps)`` after every output time; ``True``
        shows a tqdm bar over simulated time with a wall-clock ETA (late times of
        these runs cost about the same per unit time, so linear time is the better
        proxy for the cost than log time).
    mesh : {'regrid', 'moving'}
        How the fine band follows the front.  'regrid': a new grid centred on the
        front whenever it has moved ``trigger * band`` (IDA restarts, the state is
        transferred conservatively).  'moving': the nodes move with the front
        (:mod:`osmofilm.mesh`, ALE form of the equations; the band layout is that of
        the regrid policy, ``grid`` and ``initial`` only supply the initial state,
        which is moved onto the mesh conservatively).  Ignored with ``regrid=False``.

    Returns
    -------
    xarray.Dataset
        See :mod:`osmofilm.results`; ``attrs['status']`` is 'completed',
        'front_reached_end' or 'arrested'.

    Raises
    ------
    ValueError
        Invalid input (before any computation).
    SimulationError
        The solver failed; ``.dataset`` holds the output reached so far.
    """
    params = Parameters() if params is None else params
    if not isinstance(params, Parameters):
        raise ValueError(f"params must be an osmofilm.Parameters, got {type(params).__name__}")
    out_times = _validated_times(t_end, times)
    settings = settings or SolverSettings(rtol=rtol, atol=atol, atol_potentials=1e4 * atol,
                                          jacobian=jacobian, residual=residual)
    if isinstance(regrid, RegridPolicy):
        policy = regrid
    elif regrid is True:
        policy = RegridPolicy(fine_spacing=fine_spacing)
    elif regrid in (False, None):
        policy = None
    else:
        raise ValueError(f"regrid must be True, False or a RegridPolicy, got {regrid!r}")
    if stop_distance is not None and not (math.isfinite(stop_distance) and stop_distance >= 0):
        raise ValueError(f"stop_distance must be >= 0 and finite or None, got {stop_distance!r}")
    if not (math.isfinite(arrest_tolerance) and arrest_tolerance > 0):
        raise ValueError(f"arrest_tolerance must be > 0, got {arrest_tolerance!r}")
    _check_checkpoint(checkpoint, checkpoint_every)
    if grid is None:
        if initial is not None:
            raise ValueError("initial was given without grid: pass the grid its arrays live on")
        radius = drop_radius(20.0)
        grid = (policy.grid_for(length, radius) if policy is not None
                else refined_grid(length, centres=[radius], fine_spacing=fine_spacing))
    elif not isinstance(grid, Grid):
        raise ValueError(f"grid must be an osmofilm Grid, got {type(grid).__name__}")
    if initial is None:
        initial = parabolic_drop(grid, params)
    elif not isinstance(initial, State):
        raise ValueError(f"initial must be an osmofilm State, got {type(initial).__name__}")
    initial.check_grid(grid)
    if mesh not in ("regrid", "moving"):
        raise ValueError(f"mesh must be 'regrid' or 'moving', got {mesh!r}")
    if policy is None:
        mesh = "regrid"  # a fixed grid: nothing moves
    if mesh == "moving" and settings.jacobian != "band":
        raise ValueError("mesh='moving' needs jacobian='band' (the analytic Jacobian is "
                         "written for fixed grids)")

    progress = _progress_callback(progress)
    config = _RunConfig(params, settings, policy, bool(track_exchange), stop_distance,
                        bool(stop_when_arrested), float(arrest_tolerance), out_times, mesh)
    run = _Run(params, settings, policy, config.track_exchange, progress, mesh=mesh)
    if mesh == "moving":
        centre = front_position(grid.nodes, initial.h)
        if not math.isfinite(centre):
            centre = 0.0
        run.attach_mesh(grid.length, grid.geometry, BandMotion(start=float(out_times[0]),
                                                               centre=float(centre)))
        moved = run.mesh.grid(float(out_times[0]))
        initial, grid = transfer(grid, moved, initial), moved
    run.start(grid, initial, float(out_times[0]))
    run.record(out_times[0])
    return _execute(run, config, out_times[1:], grid, checkpoint, checkpoint_every)


def resume(path, t_end: float | None = None, checkpoint="same", checkpoint_every: float = 60.0,
           progress: Callable[[float, float, int], None] | None = None) -> xr.Dataset:
    """Continue a run from its checkpoint file (see ``simulate(checkpoint=...)``).

    Parameters
    ----------
    path : path
        A checkpoint or final result written by :func:`simulate` with ``checkpoint``.
    t_end : float, optional
        Run to this time instead of the originally requested one (must be later
        than the checkpoint); extra output times are added as by :func:`default_times`.
    checkpoint : path, 'same' or None
        Where to keep checkpointing (default: ``path`` itself).

    Returns
    -------
    xarray.Dataset
        The whole run, as an uninterrupted :func:`simulate` would have returned it
        (to the integration tolerance).
    """
    from .results import load

    ds = load(path)
    if "checkpoint_h" not in ds:
        raise ValueError(f"{path} holds no checkpoint state: it was not written by "
                         f"simulate(..., checkpoint=...)")
    config = _RunConfig.from_dataset(ds)
    t0 = float(ds.attrs["checkpoint_time"])
    times = config.times
    if t_end is not None:
        t_end = float(t_end)
        if not (math.isfinite(t_end) and t_end > t0):
            raise ValueError(f"t_end must be later than the checkpoint time {t0:g}, got {t_end!r}")
        if t_end > times[-1]:
            extra = default_times(t_end)
            times = np.union1d(times, extra[extra > times[-1]])
        else:
            times = np.union1d(times[times < t_end], [t_end])
        config = _RunConfig(**{**config.__dict__, "times": times})
    remaining = times[times > t0 * (1 + 1e-12)]
    checkpoint = path if checkpoint == "same" else checkpoint
    _check_checkpoint(checkpoint, checkpoint_every)
    state = State(ds["checkpoint_h"].values, ds["checkpoint_psi"].values,
                  ds["checkpoint_xi"].values)
    run = _Run(config.params, config.settings, config.policy, config.track_exchange,
               _progress_callback(progress), mesh=config.mesh)
    grid = run.restore(ds)
    if config.mesh == "moving":
        motion = BandMotion(**{k: float(ds.attrs[f"checkpoint_motion_{k}"])
                               for k in BandMotion().as_dict()})
        run.attach_mesh(grid.length, grid.geometry, motion,
                        cells=int(ds.attrs["checkpoint_mesh_cells"]))
        grid = run.mesh.grid(t0)
    exchange = ds["checkpoint_exchange"].values if config.track_exchange else None
    run.start(grid, state, t0, exchange, centre=float(ds.attrs["checkpoint_centre"]))
    return _execute(run, config, remaining, grid, checkpoint, checkpoint_every,
                    initial_grid_attrs={k[5:]: v for k, v in ds.attrs.items()
                                        if k.startswith("grid_")})


class _TqdmProgress:
    """progress=True: a tqdm bar over simulated time."""

    def __init__(self):
        self.bar = None

    def __call__(self, t: float, t_end: float, steps: int) -> None:
        from tqdm.auto import tqdm

        if self.bar is None:
            self.bar = tqdm(total=t_end, unit="T", unit_scale=True, desc="osmofilm",
                            bar_format="{l_bar}{bar}| t = {n:.3g}/{total:.3g} [{elapsed}<{remaining}]{postfix}")
        self.bar.n = min(t, t_end)
        self.bar.set_postfix_str(f"{steps} steps", refresh=False)
        self.bar.refresh()
        if t >= t_end:
            self.bar.close()


def _progress_callback(progress):
    if progress is True:
        return _TqdmProgress()
    if progress in (None, False):
        return None
    if not callable(progress):
        raise ValueError(f"progress must be a callable, True or None, got {progress!r}")
    return progress


def _check_checkpoint(checkpoint, every) -> None:
    if checkpoint is not None and not isinstance(checkpoint, (str, os.PathLike)):
        raise ValueError(f"checkpoint must be a path or None, got {checkpoint!r}")
    if not (isinstance(every, (int, float)) and math.isfinite(every) and every >= 0):
        raise ValueError(f"checkpoint_every must be >= 0 seconds, got {every!r}")


def _execute(run: _Run, config: _RunConfig, out_times, grid: Grid, checkpoint,
             checkpoint_every: float, initial_grid_attrs: dict | None = None) -> xr.Dataset:
    """Advance ``run`` through ``out_times``, checkpointing, and build the result."""
    from .results import save

    stop_front = (None if config.stop_distance is None
                  else grid.nodes[-1] - config.stop_distance)
    wall_start = _time.perf_counter()
    last_checkpoint = -math.inf  # the first checkpoint comes at the first output time
    grid_attrs = initial_grid_attrs or dict(grid.settings, nodes=grid.size)

    def dataset(status: str, message: str) -> xr.Dataset:
        run.finish_stats()
        attrs = {"status": status, "status_message": message, "grid": grid_attrs,
                 **config.attrs(), "osmofilm_version": __version__}
        attrs["solver"].update(neq=run.dae.size, lband=run.dae.lband, uband=run.dae.uband)
        attrs["stats"] = {"steps": run.steps, "residual_evaluations": run.nfev,
                          "jacobian_evaluations": run.njev, "regrids": len(run.regrids),
                          "wall_time_s": run.wall_before + _time.perf_counter() - wall_start}
        return _to_dataset(run, config, attrs)

    status, message, failure = "completed", "", None
    try:
        for t_out in out_times:
            terminal = run.advance(float(t_out), stop_front)
            if terminal is not None:
                status = terminal
                message = f"front within {config.stop_distance} of the domain end"
                run.record(run.t)
                break
            run.record(t_out, run.y_out)
            if run.progress is not None:
                run.progress(float(t_out), config.t_end, run.steps)
            if config.stop_when_arrested and stationary_front(
                    [s[0] for s in run.samples], run.fronts, tolerance=config.arrest_tolerance):
                status = "arrested"
                message = f"front stationary to {config.arrest_tolerance:g} over [t/3, t]"
                break
            now = _time.perf_counter()
            if checkpoint is not None and now - last_checkpoint >= checkpoint_every:
                save(dataset("running", f"checkpoint at t = {float(t_out):.6g}"), checkpoint)
                last_checkpoint = _time.perf_counter()
    except SimulationError as exc:
        status, message, failure = exc.status, str(exc), exc
        if run.t > run.samples[-1][0]:
            run.record(run.t)  # the last good state, between output times
    except KeyboardInterrupt:
        status = "interrupted"
        message = f"interrupted at t = {run.t:.6g}"
        failure = SimulationInterrupted(message, status=status, time=run.t)
        if run.t > run.samples[-1][0]:
            run.record(run.t)
    ds = dataset(status, message)
    if checkpoint is not None:
        save(ds, checkpoint)
    if failure is not None:
        failure.dataset = ds
        raise failure
    return ds


def _to_dataset(run: _Run, config: _RunConfig, attrs: dict) -> xr.Dataset:
    grids = [s[1] for s in run.samples]
    same = all(g is grids[0] or np.array_equal(g.nodes, grids[0].nodes) for g in grids)
    if same:
        out_grid = grids[0]
    else:
        out_grid = run.policy.output_grid(grids[0].length, run.centres)
    names = list(run.samples[0][2])
    fields = {}
    for name in names:
        rows = []
        for _, grid, values in run.samples:
            v = values[name]
            rows.append(v if same else np.interp(out_grid.nodes, grid.nodes, v))
        fields[name] = np.stack(rows)
    scalars = {k: np.array(v) for k, v in run.scalars.items() if v}
    attrs = dict(attrs, run={**attrs.get("run", {}), "centres": np.array(run.centres)})
    ds = build_dataset(out_grid, np.array([s[0] for s in run.samples]), fields, config.params,
                       attrs, scalars=scalars)
    if not same:
        ds.attrs["output_grid_note"] = (
            "profiles linearly interpolated onto one grid fine around every band position "
            "used; integrals computed on the computational grids")
        ds.attrs.update(netcdf_attrs(out_grid.settings, prefix="output_grid_"))
    ds["tracked_front"] = ("time", np.array(run.fronts, dtype=float),
                           {"long_name": "front position found on the computational grid "
                                         "during the run", "units": "L"})
    ev = np.array(run.regrids, dtype=float).reshape(-1, 4)
    ds["regrid_time"] = ("regrid", ev[:, 0], {"long_name": "time of regrid", "units": "T"})
    ds["regrid_old_centre"] = ("regrid", ev[:, 1], {"long_name": "band centre before", "units": "L"})
    ds["regrid_new_centre"] = ("regrid", ev[:, 2], {"long_name": "band centre after", "units": "L"})
    ds["regrid_nodes"] = ("regrid", ev[:, 3].astype(np.int64),
                          {"long_name": "nodes of the new grid", "units": "1"})
    ds["requested_time"] = ("requested_time", np.asarray(config.times, dtype=float),
                            {"long_name": "output times requested", "units": "T"})
    # The exact state the run can continue from (resume), on its computational grid.
    t_state, grid, current, centre = run.last_native
    ds = ds.assign_coords(checkpoint_x=("checkpoint_node", grid.nodes,
                                        {"long_name": "computational grid at checkpoint_time",
                                         "units": "L"}))
    for name in ("h", "psi", "xi") + (("exchange",) if run.track_exchange else ()):
        ds[f"checkpoint_{name}"] = ("checkpoint_node", np.array(current[name]),
                                    {"long_name": f"{name} at checkpoint_time",
                                     "units": ds[name].attrs["units"]})
    ds.attrs["checkpoint_time"] = t_state
    ds.attrs["checkpoint_centre"] = float(centre)
    if run.mesh is not None:
        ds.attrs.update(netcdf_attrs(run.mesh.motion.plan_at(t_state).as_dict(),
                                     prefix="checkpoint_motion_"))
        ds.attrs["checkpoint_mesh_cells"] = int(run.mesh.cells)
        ds.attrs["run_band_replans"] = int(run.controller.replans)
    ds.attrs.update(netcdf_attrs(grid.settings, prefix="checkpoint_grid_"))
    return ds
