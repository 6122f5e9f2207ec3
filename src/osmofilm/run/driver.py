"""Integration driver: runs the DAE through IDA with trackers, and resumes checkpoints.

The pieces it composes, one idea each: :mod:`osmofilm.solve.stepper` (IDA on one DAE,
failure detection), :mod:`osmofilm.run.history` (samples to the result Dataset),
:mod:`osmofilm.io.checkpoint` (the checkpoint format), :mod:`osmofilm.run.trackers`
(progress, checkpoints, stop rules, front following) and :mod:`osmofilm.solve.mesh`
(the moving mesh).  :class:`Run` holds the state of one run: the current DAE and
stepper, the history, the counters; :func:`simulate` and :func:`resume` build one.
"""

from __future__ import annotations

import math
import os
import time as _time
from typing import Callable

import numpy as np
import xarray as xr

from .. import defaults
from ..io.checkpoint import (
    CheckpointState,
    RunConfig,
    add_state,
    config_attrs,
    config_from_dataset,
    is_checkpoint,
    read_state,
)
from ..io.results import load, save
from ..model.grid import Grid, refined_grid
from ..model.initial import State, drop_radius, parabolic_drop
from ..model.parameters import Parameters
from ..run.front import front_position
from ..run.history import History
from ..run.trackers import (
    ArrestTracker,
    BandTracker,
    CheckpointTracker,
    ProgressTracker,
    RegridTracker,
    StopDistanceTracker,
    TqdmProgress,
    Tracker,
)
from ..solve.dae import E, FilmDAE
from ..solve.mesh import BandController, BandMapping, BandMotion, MovingMesh
from ..solve.regrid import RegridPolicy, interpolate_conservative, transfer
from ..solve.stepper import (
    IDAStepper,
    SimulationError,
    SimulationInterrupted,
    SolverSettings,
)
from ..version import __version__

__all__ = [
    "simulate",
    "resume",
    "Run",
    "SimulationError",
    "SimulationInterrupted",
    "SolverSettings",
    "default_times",
]


def default_times(t_end: float, count: int = 60) -> np.ndarray:
    """The default output times of a run to ``t_end``.

    0, then ``count`` log-spaced times from min(1, t_end/1e6) to t_end merged with
    ``count // 2`` evenly spaced ones (late times need even sampling to fit speeds).
    Times closer than 1e-3 (relative) to the previous one are dropped, and the
    last time is exactly ``t_end``.

    Parameters
    ----------
    t_end : float
        Final time (units of T), > 0.
    count : int
        Number of log-spaced times; ``count // 2`` evenly spaced ones are added.

    Returns
    -------
    numpy.ndarray, shape (K,)
        Strictly increasing times (units of T) from 0 to ``t_end``, with
        K <= 1 + count + count // 2 (91 for the default ``count = 60``, fewer
        where the two sets share values).

    Examples
    --------
    >>> import numpy as np
    >>> from osmofilm.run.driver import default_times
    >>> t = default_times(1e3, count=8)
    >>> t.size, float(t[0]), float(t[-1])
    (12, 0.0, 1000.0)
    >>> np.round(t[-4:], 1)  # the evenly spaced late samples
    array([ 250.,  500.,  750., 1000.])
    >>> bool(np.all(np.diff(t) > 0))
    True
    """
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
        raise ValueError(
            f"times must be strictly increasing; times[{i}] = {times[i]!r} >= "
            f"times[{i + 1}] = {times[i + 1]!r}"
        )
    if times[-1] > t_end * (1 + 1e-12):
        raise ValueError(f"times must not exceed t_end = {t_end!r}, got {times[-1]!r}")
    if times[0] > 0:
        times = np.concatenate([[0.0], times])
    return times


class Run:
    """One integration: configuration, current DAE and stepper, history, counters.

    Trackers act on it through :meth:`regrid`, :attr:`mesh`, :meth:`dataset` and
    the read-only attributes ``t``, ``steps``, ``centre``, ``length``.
    :func:`simulate` and :func:`resume` build one; users meet it as the ``run``
    argument of the hooks of a :class:`~osmofilm.run.trackers.Tracker`.

    Parameters
    ----------
    config : osmofilm.io.checkpoint.RunConfig
        Parameters, solver settings, regrid policy, stop rules and the requested
        output times (units of T).
    trackers : list of Tracker
        Run-time hooks, called in this order (see :mod:`osmofilm.run.trackers`).
    checkpoint : path, optional
        File that receives the final (or failed, or interrupted) result.

    Attributes
    ----------
    config : osmofilm.io.checkpoint.RunConfig
        As given.
    params : Parameters
        Model parameters (``config.params``).
    settings : osmofilm.solve.stepper.SolverSettings
        IDA settings (``config.settings``).
    policy : osmofilm.solve.regrid.RegridPolicy or None
        Layout and motion of the fine band (None: fixed grid).
    history : osmofilm.run.history.History
        Output samples recorded so far.
    dae : osmofilm.solve.dae.FilmDAE
        The DAE on the current grid (replaced at every regrid).
    stepper : osmofilm.solve.stepper.IDAStepper
        IDA on ``dae`` (replaced at every regrid).
    mesh : osmofilm.solve.mesh.MovingMesh or None
        The moving mesh (``mesh='moving'`` only).
    t : float
        Time reached by the solver (units of T); between output times it is
        ahead of the last output.
    y : numpy.ndarray, shape (NEQ,)
        State at ``t``: ``dae.nvar`` (5, or 6 with the exchange) unknowns per
        node, interleaved (see :mod:`osmofilm.solve.dae`).
    centre : float
        Centre of the fine band (units of L).
    length : float
        Domain length (units of L).
    steps, nfev, njev : int
        Internal steps and residual / Jacobian evaluations of the steppers
        replaced so far; :meth:`counts` adds those of the current one.

    Examples
    --------
    A tracker that keeps the run it is handed:

    >>> import osmofilm
    >>> from osmofilm.run.driver import Run
    >>> from osmofilm.run.trackers import Tracker
    >>> class Keep(Tracker):
    ...     def output(self, run, t):
    ...         self.run = run
    >>> keep = Keep()
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300, trackers=[keep])
    >>> run = keep.run
    >>> isinstance(run, Run), run.t >= 1e3, run.length
    (True, True, 300.0)
    >>> run.y.shape == (5 * run.dae.grid.size,)
    True
    >>> run.counts()[0] == ds.attrs["stats_steps"]
    True
    """

    def __init__(self, config: RunConfig, trackers: list[Tracker], checkpoint=None):
        self.config, self.trackers, self.checkpoint = config, list(trackers), checkpoint
        self.params, self.settings, self.policy = config.params, config.settings, config.policy
        self.history = History(config.params, config.track_exchange)
        self.mesh: MovingMesh | None = None
        self.controller: BandController | None = None
        self.stepper: IDAStepper | None = None
        self.dae: FilmDAE | None = None
        self.steps = self.nfev = self.njev = 0
        self.wall_before = 0.0  # wall time spent before a resume
        self.wall_start = _time.perf_counter()
        self.grid_attrs: dict = {}
        self.last_state: CheckpointState | None = None
        self.t, self.y, self.centre, self.length = 0.0, None, 0.0, 0.0
        self._since_check = 0

    # -- one IDA integration on one grid ---------------------------------------------
    def attach_mesh(self, length: float, geometry: str, motion: BandMotion, cells: int = 0) -> None:
        """Use a moving mesh laid out like the regrid policy's grids, moving as ``motion``."""
        pol = self.policy
        mapping = BandMapping(
            length=length,
            fine_spacing=pol.fine_spacing,
            band=pol.band,
            max_spacing=pol.max_spacing,
            growth=pol.growth,
            behind_spacing=max(pol.behind_spacing, pol.max_spacing),
        )
        self.mesh = MovingMesh(mapping, motion, cells=cells, geometry=geometry)
        self.controller = BandController(band=pol.band)

    def start(
        self, grid: Grid, state: State, t: float, exchange=None, centre: float | None = None
    ) -> None:
        """Start IDA at time t from ``state`` on ``grid`` (consistent initial values)."""
        self._fold_counts()
        self.dae = FilmDAE(
            self.params, grid, track_exchange=self.config.track_exchange, mesh=self.mesh, start=t
        )
        y0, yp0 = self.dae.consistent_initial(state)
        if exchange is not None:
            y0[E :: self.dae.nvar] = exchange
        self.stepper = IDAStepper(self.dae, self.settings, t, y0, yp0)
        self.t, self.y, self.length = float(t), y0, grid.length
        if centre is None:
            centres = grid.settings.get("centres")
            centre = float(centres[0]) if centres else front_position(grid.nodes, state.h)
        self.centre = float(centre)
        self.history.add_centre(self.centre)

    def regrid(self, front: float) -> None:
        """Move the state onto a grid centred on ``front`` and restart IDA there."""
        old = self.dae.grid
        fields = self.dae.fields(self.t, self.y)
        new = self.policy.grid_for(old.length, front).with_geometry(old.geometry)
        state = transfer(old, new, State(fields["h"], fields["psi"], fields["xi"]))
        exchange = (
            interpolate_conservative(old, new, fields["exchange"], multiplicative=False)
            if self.config.track_exchange
            else None
        )
        self.history.add_regrid(self.t, self.centre, float(front), new.size)
        self.start(new, state, self.t, exchange, centre=float(front))

    def _fold_counts(self) -> None:
        """Add the counts of the current stepper to those of earlier ones (before a
        restart replaces it)."""
        if self.stepper is not None:
            self.steps, self.nfev, self.njev = self.counts()
            self.stepper = None

    def counts(self) -> tuple[int, int, int]:
        """(steps, residual evaluations, Jacobian evaluations) of the whole run."""
        st = self.stepper
        if st is None:
            return self.steps, self.nfev, self.njev
        return self.steps + st.steps, self.nfev + st.nfev, self.njev + st.njev

    # -- output ---------------------------------------------------------------------
    def record(self, t: float, y: np.ndarray | None = None) -> None:
        """Keep the state ``y`` (default: the current one) as the output at time ``t``."""
        y = self.y if y is None else y
        fields = self.dae.fields(t, y)
        fields.pop("x")
        grid, _ = self.dae.geometry(t)
        if self.mesh is not None:
            self.centre = self.mesh.motion.position(t)[0]
        self.history.record(t, grid, fields, self.centre)
        motion = self.mesh.motion.plan_at(t) if self.mesh is not None else None
        self.last_state = CheckpointState(
            float(t),
            grid,
            fields,
            self.centre,
            motion,
            self.mesh.cells if self.mesh is not None else 0,
        )

    def dataset(self, status: str, message: str) -> xr.Dataset:
        """Everything so far as a result Dataset (with the checkpoint state)."""
        steps, nfev, njev = self.counts()
        attrs = {
            "status": status,
            "status_message": message,
            "grid": self.grid_attrs,
            **config_attrs(self.config),
            "osmofilm_version": __version__,
        }
        attrs["solver"].update(neq=self.dae.size, lband=self.dae.lband, uband=self.dae.uband)
        attrs["stats"] = {
            "steps": steps,
            "residual_evaluations": nfev,
            "jacobian_evaluations": njev,
            "regrids": len(self.history.regrids),
            "wall_time_s": self.wall_before + _time.perf_counter() - self.wall_start,
        }
        pol = self.policy or RegridPolicy()
        layout = {
            "fine_spacing": pol.fine_spacing,
            "band": pol.band,
            "max_spacing": pol.max_spacing,
            "growth": pol.growth,
        }
        ds = self.history.to_dataset(attrs, self.config.times, layout)
        ds = add_state(ds, self.last_state)
        if self.controller is not None:
            ds.attrs["run_band_replans"] = int(self.controller.replans)
        return ds

    # -- stepping -------------------------------------------------------------------
    def front(self) -> float:
        """The front position on the current mesh (NaN without a film)."""
        return front_position(*self.dae.height(self.t, self.y))

    def advance(self, t_out: float):
        """Step past ``t_out`` (units of T).

        Returns (y at t_out, None), or (y, (status, message)) when a tracker's
        ``check`` ends the run between steps; y has shape (NEQ,)."""
        check_every = self.policy.check_every if self.policy else 10
        while self.t < t_out:
            self.stepper.step(t_out)
            self.t, self.y = self.stepper.t, self.stepper.y
            if self.t >= t_out:
                break
            # Counted across output times: early outputs are often fewer steps apart.
            self._since_check += 1
            if self._since_check >= check_every:
                self._since_check = 0
                front = self.front()
                for tracker in self.trackers:
                    verdict = tracker.check(self, front)
                    if verdict is not None:
                        return self.y, verdict
        return self.stepper.interpolate(t_out), None

    def execute(self, out_times) -> xr.Dataset:
        """Advance through ``out_times`` and return the result; failures raise
        :class:`~osmofilm.solve.stepper.SimulationError` with the result so far in ``.dataset``."""
        status, message, failure = "completed", "", None
        for tracker in self.trackers:
            tracker.start(self)
        try:
            for t_out in out_times:
                y_out, verdict = self.advance(float(t_out))
                if verdict is not None:
                    status, message = verdict
                    self.record(self.t)
                    break
                self.record(float(t_out), y_out)
                verdict = None
                for tracker in self.trackers:
                    verdict = tracker.output(self, float(t_out)) or verdict
                if verdict is not None:
                    status, message = verdict
                    break
        except SimulationError as exc:
            status, message, failure = exc.status, str(exc), exc
            if self.t > self.history.last_time:
                self.record(self.t)  # the last good state, between output times
        except KeyboardInterrupt:
            status, message = "interrupted", f"interrupted at t = {self.t:.6g}"
            failure = SimulationInterrupted(message, status=status, time=self.t)
            if self.t > self.history.last_time:
                self.record(self.t)
        ds = self.dataset(status, message)
        for tracker in self.trackers:
            tracker.finish(self, status)
        if self.checkpoint is not None:
            save(ds, self.checkpoint)
        if failure is not None:
            failure.dataset = ds
            raise failure
        return ds


def _trackers(config: RunConfig, progress, checkpoint, checkpoint_every) -> list[Tracker]:
    trackers: list[Tracker] = []
    if config.stop_distance is not None:
        trackers.append(StopDistanceTracker(config.stop_distance))
    if config.policy is not None and config.mesh == "regrid":
        trackers.append(RegridTracker(config.policy))
    if progress is not None:
        trackers.append(ProgressTracker(progress))
    if config.stop_when_arrested:
        trackers.append(ArrestTracker(config.arrest_tolerance))
    if checkpoint is not None:
        trackers.append(CheckpointTracker(checkpoint, checkpoint_every, save))
    return trackers


def _progress_callback(progress):
    if progress is True:
        return TqdmProgress()
    if progress is None or progress is False:
        return None
    if not callable(progress):
        raise ValueError(f"progress must be a callable, True or None, got {progress!r}")
    return progress


def _solver_settings(settings, rtol, atol, jacobian, residual) -> SolverSettings:
    """``settings``, or one built from the separate arguments; never both."""
    explicit = {
        k: v
        for k, v in dict(rtol=rtol, atol=atol, jacobian=jacobian, residual=residual).items()
        if v is not None
    }
    if settings is not None:
        if explicit:
            raise ValueError(
                f"give either settings= or {', '.join(sorted(explicit))}=, not "
                f"both (settings would override them)"
            )
        if not isinstance(settings, SolverSettings):
            raise ValueError(
                f"settings must be an osmofilm SolverSettings, got {type(settings).__name__}"
            )
        return settings
    atol = 1e-8 if atol is None else atol
    return SolverSettings(
        rtol=1e-6 if rtol is None else rtol,
        atol=atol,
        atol_potentials=1e4 * atol,
        jacobian=jacobian or "band",
        residual=residual or "auto",
    )


def _regrid_policy(regrid, fine_spacing) -> RegridPolicy | None:
    if isinstance(regrid, RegridPolicy):
        if fine_spacing is not None and fine_spacing != regrid.fine_spacing:
            raise ValueError(
                f"fine_spacing={fine_spacing!r} contradicts the RegridPolicy's "
                f"fine_spacing={regrid.fine_spacing!r}: give one of them"
            )
        return regrid
    if regrid is True:
        return RegridPolicy() if fine_spacing is None else RegridPolicy(fine_spacing=fine_spacing)
    if regrid is False or regrid is None:
        return None
    raise ValueError(f"regrid must be True, False or a RegridPolicy, got {regrid!r}")


def simulate(
    params: Parameters | None = None,
    t_end: float = 1e6,
    times=None,
    length: float = defaults.DOMAIN_LENGTH,
    grid: Grid | None = None,
    initial: State | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    *,
    fine_spacing: float | None = None,
    jacobian: str | None = None,
    residual: str | None = None,
    settings: SolverSettings | None = None,
    regrid: bool | RegridPolicy = True,
    mesh: str = "regrid",
    stop_distance: float | None = defaults.STOP_DISTANCE,
    stop_when_arrested: bool = False,
    arrest_tolerance: float = 1e-3,
    track_exchange: bool = False,
    checkpoint=None,
    checkpoint_every: float = 60.0,
    progress: Callable[[float, float, int], None] | bool | None = None,
    trackers: list[Tracker] | None = None,
) -> xr.Dataset:
    """Integrate the model from ``initial`` to ``t_end`` and return the result Dataset.

    All quantities are dimensionless: heights in h_a, lengths in L, times in T
    (:doc:`/model`, "Fields and scales").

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
        Initial grid (planar or radial); default: the regrid policy's grid around the
        contact line of the h0max = 20 drop.
    initial : State, optional
        Default: :func:`~osmofilm.model.initial.parabolic_drop` with h0max = 20 on ``grid``.
    rtol, atol, jacobian, residual :
        Shorthands for ``settings=SolverSettings(rtol, atol, atol_potentials=1e4 atol,
        jacobian, residual)`` (defaults 1e-6, 1e-8, 'band', 'auto'); giving one of
        them together with ``settings`` is an error.
    settings : SolverSettings, optional
        IDA tolerances and options.
    fine_spacing : float, optional
        Shorthand for ``regrid=RegridPolicy(fine_spacing=...)`` (default 0.25).
    regrid : bool or RegridPolicy
        The fine band around the front and how it follows it (True: ``RegridPolicy()``;
        False: the grid stays as given).  Profiles of all times come back on one
        output grid that is fine around every band position used; integrals
        (volume, biomass, energies) are taken on the computational grids.
    mesh : {'regrid', 'moving'}
        How the band follows the front.  'regrid': a new grid centred on the front
        whenever it has moved ``trigger * band`` (IDA restarts, the state is
        transferred conservatively).  'moving': the nodes move with the front
        (:mod:`osmofilm.solve.mesh`, ALE form of the equations, no restarts; ``grid`` and
        ``initial`` only supply the initial state, which is moved onto the mesh
        conservatively).  Ignored with ``regrid=False``.
    stop_distance : float or None
        Stop (status 'front_reached_end') when the front comes this close to x = length.
    stop_when_arrested : bool
        Stop (status 'arrested') at an output time where the front has been
        stationary to ``arrest_tolerance`` (relative) over the last 2/3 of the
        elapsed time (:func:`osmofilm.run.front.stationary_front`; never before
        t = 1e6).
    arrest_tolerance : float
        Relative tolerance of ``stop_when_arrested``, > 0.
    track_exchange : bool
        Integrate the cumulative osmotic exchange per node (variables ``exchange``,
        ``exchanged_volume``), for budget checks.
    checkpoint : path, optional
        Write the result so far (status 'running') to this netCDF file at the first
        output time, then at most every ``checkpoint_every`` wall-clock seconds, and
        the final (or failed, or interrupted) result at the end.  Writes are atomic.
        Continue with :func:`resume`.
    checkpoint_every : float
        Least wall-clock time between checkpoint writes (seconds), >= 0.
    progress : callable or bool, optional
        Called as ``progress(t, t_end, steps)`` after every output time; ``True``
        shows a tqdm bar with a wall-clock ETA.
    trackers : list of Tracker, optional
        Extra run-time hooks (:mod:`osmofilm.run.trackers`), called after the built-in ones.

    Returns
    -------
    xarray.Dataset
        See :mod:`osmofilm.io.results`; ``attrs['status']`` is 'completed',
        'front_reached_end' or 'arrested' (or a tracker's own status), with
        ``attrs['status_message']`` saying why.  Dims ``(time, x)``: ``time``
        the output times reached (units of T), ``x`` the output grid (units of
        L; the computational grid if it never changed).  Variables:

        - profiles over (time, x): ``h``, ``psi``, ``xi`` (h_a), ``phi`` (1),
          ``pressure``, ``chemical_potential`` (gamma_h h_a / L^2),
          ``osmotic_flux``, ``growth`` (h_a / T) and, with ``track_exchange``,
          ``exchange`` (h_a);
        - integrals over (time,), taken on the computational grids: ``volume``,
          ``biomass`` (h_a L), ``free_energy``, ``grand_potential``
          (gamma_h h_a^2 / L) and ``exchanged_volume``;
        - the run record: ``tracked_front`` (time,) (L), ``regrid_time``,
          ``regrid_old_centre``, ``regrid_new_centre``, ``regrid_nodes`` over
          (regrid,), ``requested_time`` (requested_time,);
        - the checkpoint state for :func:`resume`: ``checkpoint_h``,
          ``checkpoint_psi``, ``checkpoint_xi`` over (checkpoint_node,) with
          coordinate ``checkpoint_x`` (the computational grid at the last time).

        Attributes: ``status``, ``status_message``, every parameter
        (``param_<name>``), ``grid_*``, ``solver_*``, ``regrid_*``, ``run_*``,
        ``stats_*`` (``steps``, ``residual_evaluations``,
        ``jacobian_evaluations``, ``regrids``, ``wall_time_s``),
        ``checkpoint_*`` and ``osmofilm_version``.

    Raises
    ------
    ValueError
        Invalid input (before any computation).
    SimulationError
        The solver failed; ``.dataset`` holds the output reached so far.
    SimulationInterrupted
        Ctrl-C (or SIGTERM turned into KeyboardInterrupt); ``.dataset`` as above.

    See Also
    --------
    resume : continue from a checkpoint file.
    osmofilm.study.analysis.observables : front position, contact angle, ... over time.

    Examples
    --------
    An active film on a soft substrate, on a short domain for a short time:

    >>> import osmofilm
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> ds = osmofilm.simulate(params, t_end=1e3, length=300)
    >>> ds.attrs["status"], ds.h.dims, float(ds.time[-1])
    ('completed', ('time', 'x'), 1000.0)
    >>> float(ds.x[-1]), round(float(ds.h.isel(time=0).max()), 3)
    (300.0, 20.0)
    >>> front = osmofilm.observables(ds).front_position
    >>> 47 < float(front[-1]) < 49
    True

    Output times of one's own choosing:

    >>> ds = osmofilm.simulate(params, t_end=1e3, times=[10.0, 100.0, 1e3], length=300)
    >>> ds.time.values.tolist()
    [0.0, 10.0, 100.0, 1000.0]
    """
    params = Parameters() if params is None else params
    if not isinstance(params, Parameters):
        raise ValueError(f"params must be an osmofilm.Parameters, got {type(params).__name__}")
    out_times = _validated_times(t_end, times)
    settings = _solver_settings(settings, rtol, atol, jacobian, residual)
    policy = _regrid_policy(regrid, fine_spacing)
    if stop_distance is not None and not (math.isfinite(stop_distance) and stop_distance >= 0):
        raise ValueError(f"stop_distance must be >= 0 and finite or None, got {stop_distance!r}")
    if not (math.isfinite(arrest_tolerance) and arrest_tolerance > 0):
        raise ValueError(f"arrest_tolerance must be > 0, got {arrest_tolerance!r}")
    _check_checkpoint(checkpoint, checkpoint_every)
    if mesh not in ("regrid", "moving"):
        raise ValueError(f"mesh must be 'regrid' or 'moving', got {mesh!r}")
    if policy is None:
        mesh = "regrid"  # a fixed grid: nothing moves
    if mesh == "moving" and settings.jacobian != "band":
        raise ValueError(
            "mesh='moving' needs jacobian='band' (the analytic Jacobian is written for fixed grids)"
        )
    if grid is None:
        if initial is not None:
            raise ValueError("initial was given without grid: pass the grid its arrays live on")
        radius = drop_radius(defaults.ACTIVE_H0MAX)
        grid = (
            policy.grid_for(length, radius)
            if policy is not None
            else refined_grid(length, centres=[radius])
        )
    elif not isinstance(grid, Grid):
        raise ValueError(f"grid must be an osmofilm Grid, got {type(grid).__name__}")
    if initial is None:
        initial = parabolic_drop(grid, params, h0max=defaults.ACTIVE_H0MAX)
    elif not isinstance(initial, State):
        raise ValueError(f"initial must be an osmofilm State, got {type(initial).__name__}")
    initial.check_grid(grid)
    _check_resolves_drop(grid, initial)
    if trackers is not None and not all(isinstance(t, Tracker) for t in trackers):
        raise ValueError("trackers must be a list of osmofilm.run.trackers.Tracker")

    config = RunConfig(
        params,
        settings,
        policy,
        bool(track_exchange),
        stop_distance,
        bool(stop_when_arrested),
        float(arrest_tolerance),
        out_times,
        mesh,
    )
    run = Run(
        config,
        _trackers(config, _progress_callback(progress), checkpoint, checkpoint_every)
        + list(trackers or []),
        checkpoint,
    )
    run.grid_attrs = dict(grid.settings, nodes=grid.size, geometry=grid.geometry)
    t0 = float(out_times[0])
    if mesh == "moving":
        centre = front_position(grid.nodes, initial.h)
        run.attach_mesh(
            grid.length,
            grid.geometry,
            BandMotion(start=t0, centre=float(centre) if math.isfinite(centre) else 0.0),
        )
        moved = run.mesh.grid(t0)
        initial, grid = transfer(grid, moved, initial), moved
        run.trackers.insert(0, BandTracker(run.controller))
    run.start(grid, initial, t0)
    run.record(t0)
    return run.execute(out_times[1:])


def _check_resolves_drop(grid: Grid, initial: State) -> None:
    """A grid with fewer than 4 nodes under the film cannot carry it."""
    film = np.count_nonzero(initial.h > 1.5)
    if initial.h.max() > 1.5 and film < 4:
        raise ValueError(
            f"the grid ({grid.describe()}) has {film} node(s) under the initial "
            f"drop: refine it (the contact line needs spacing ~0.25)"
        )


def resume(
    path,
    t_end: float | None = None,
    checkpoint="same",
    checkpoint_every: float = 60.0,
    progress: Callable[[float, float, int], None] | bool | None = None,
) -> xr.Dataset:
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
    checkpoint_every : float
        Least wall-clock time between checkpoint writes (seconds), >= 0.
    progress : callable or bool, optional
        As in :func:`simulate`.

    Returns
    -------
    xarray.Dataset
        The whole run, as an uninterrupted :func:`simulate` would have returned it
        (to the integration tolerance): dims (time, x), the same variables and
        attributes (the ``stats_*`` counts and wall time include the part before
        the checkpoint).

    Raises
    ------
    ValueError
        ``path`` holds no checkpoint state, or ``t_end`` is not later than it.

    Notes
    -----
    The run continues with the configuration stored in the file (parameters,
    solver settings, regrid policy, stop rules); extra ``trackers`` given to
    :func:`simulate` are not stored and do not come back.

    Examples
    --------
    A run interrupted at t = 100 (a tracker stands in for Ctrl-C) and continued:

    >>> import osmofilm
    >>> from osmofilm.run.trackers import Tracker
    >>> class CtrlC(Tracker):
    ...     def output(self, run, t):
    ...         if t >= 100:
    ...             raise KeyboardInterrupt
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> try:
    ...     osmofilm.simulate(params, t_end=1e3, length=300, checkpoint="run.nc",
    ...                       trackers=[CtrlC()])
    ... except osmofilm.SimulationInterrupted as exc:
    ...     print(exc.dataset.attrs["status"], float(exc.dataset.time[-1]) < 1e3)
    interrupted True
    >>> ds = osmofilm.resume("run.nc")
    >>> ds.attrs["status"], float(ds.time[-1]), float(ds.time[0])
    ('completed', 1000.0, 0.0)
    """
    ds = load(path)
    if not is_checkpoint(ds):
        raise ValueError(
            f"{path} holds no checkpoint state: it was not written by simulate(..., checkpoint=...)"
        )
    config = config_from_dataset(ds)
    state = read_state(ds)
    t0 = state.time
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
        config = config.with_times(times)
    remaining = times[times > t0 * (1 + 1e-12)]
    checkpoint = path if checkpoint == "same" else checkpoint
    _check_checkpoint(checkpoint, checkpoint_every)
    run = Run(
        config,
        _trackers(config, _progress_callback(progress), checkpoint, checkpoint_every),
        checkpoint,
    )
    run.history = History.from_dataset(ds, config.params, config.track_exchange)
    run.steps = int(ds.attrs["stats_steps"])
    run.nfev = int(ds.attrs["stats_residual_evaluations"])
    run.njev = int(ds.attrs["stats_jacobian_evaluations"])
    run.wall_before = float(ds.attrs["stats_wall_time_s"])
    run.grid_attrs = {k[5:]: v for k, v in ds.attrs.items() if k.startswith("grid_")}
    run.last_state = state
    grid = state.grid
    if config.mesh == "moving":
        run.attach_mesh(grid.length, grid.geometry, state.motion, cells=state.cells)
        grid = run.mesh.grid(t0)
        run.trackers.insert(0, BandTracker(run.controller))
    initial = State(state.fields["h"], state.fields["psi"], state.fields["xi"])
    run.start(grid, initial, t0, state.fields.get("exchange"), centre=state.centre)
    return run.execute(remaining)


def _check_checkpoint(checkpoint, every) -> None:
    if checkpoint is not None and not isinstance(checkpoint, (str, os.PathLike)):
        raise ValueError(f"checkpoint must be a path or None, got {checkpoint!r}")
    if not (isinstance(every, (int, float)) and math.isfinite(every) and every >= 0):
        raise ValueError(f"checkpoint_every must be >= 0 seconds, got {every!r}")
