"""Integration driver: runs the DAE through IDA with trackers, and resumes checkpoints.

The pieces it composes, one idea each: :mod:`osmofilm.run.config` (the
configuration of a run), :mod:`osmofilm.run.meshes` (how the mesh follows the
front), :mod:`osmofilm.solve.stepper` (IDA on one DAE, failure detection),
:mod:`osmofilm.run.history` (samples to the result Dataset),
:mod:`osmofilm.io.checkpoint` (the checkpoint format) and
:mod:`osmofilm.run.trackers` (progress, checkpoints, stop rules).  :class:`Run`
holds the state of one run: the current DAE and stepper, the history, the
counters; :func:`simulate` and :func:`resume` build one.
"""

from __future__ import annotations

import math
import time as _time
from pathlib import Path

import numpy as np
import xarray as xr

from .. import defaults
from ..io.checkpoint import (
    CheckpointLock,
    CheckpointState,
    add_state,
    is_checkpoint,
    read_state,
)
from ..io.results import load, written_by
from ..model.grid import Grid
from ..model.initial import State, parabolic_drop
from ..model.parameters import Parameters, parameters_of
from ..model.spec import DEFAULT_MODEL, checked_parameters, model_parameters
from ..run.config import (
    Domain,
    InitialDrop,
    MeshSettings,
    RunConfig,
    StopRules,
    check_file_parameters,
    check_node_count,
    default_times,
)
from ..run.front import front_position
from ..run.history import History
from ..run.meshes import MeshStrategy, mesh_strategy
from ..run.trackers import ArrestTracker, Checkpoint, StopDistanceTracker, Tracker
from ..solve import kernels
from ..solve.dae import FilmDAE
from ..solve.mesh import BandPlacementError
from ..solve.stepper import IDAStepper, SimulationError, SimulationInterrupted, SolverSettings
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


class Run:
    """One integration: parameters and configuration, mesh strategy, current DAE and
    stepper, history, counters.

    Trackers act on it through :meth:`dataset`, :meth:`counts` and the read-only
    attributes ``t``, ``steps``, ``centre``, ``length``; mesh strategies through
    :meth:`start`.  :func:`simulate` and :func:`resume` build one; users meet it as
    the ``run`` argument of the hooks of a :class:`~osmofilm.run.trackers.Tracker`.

    Parameters
    ----------
    params : Parameters
        Model parameters.
    config : osmofilm.run.config.RunConfig
        The configuration, with its output times (units of T).
    trackers : list of Tracker
        Run-time hooks, called in this order (see :mod:`osmofilm.run.trackers`).
    model : str
        A registered model (default the paper's).

    Attributes
    ----------
    params, config : as given
    mesh : osmofilm.run.meshes.MeshStrategy
        How the mesh follows the front.
    history : osmofilm.run.history.History
        Output samples recorded so far.
    dae : osmofilm.solve.dae.FilmDAE
        The DAE on the current mesh (replaced at every restart).
    stepper : osmofilm.solve.stepper.IDAStepper
        IDA on ``dae`` (replaced at every restart).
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
    result : xarray.Dataset or None
        The final result, set before the trackers' ``finish`` hooks run.

    Examples
    --------
    A tracker that keeps the run it is handed:

    >>> from osmofilm.run.driver import Run
    >>> from osmofilm.run.trackers import Tracker
    >>> class Keep(Tracker):
    ...     def output(self, run, t):
    ...         self.run = run
    >>> keep = Keep()
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300), trackers=[keep])
    >>> run = keep.run
    >>> isinstance(run, Run), run.t >= 1e3, run.length, run.mesh.name  # 'auto': active
    (True, True, 300.0, 'moving')
    >>> run.y.shape == (5 * run.dae.grid.size,)
    True
    >>> run.counts()[0] == ds.attrs["stats_steps"]
    True
    """

    def __init__(
        self,
        params: Parameters,
        config: RunConfig,
        trackers: list[Tracker],
        model: str = DEFAULT_MODEL,
    ):
        self.params, self.config, self.model = params, config, model
        self.mesh: MeshStrategy = mesh_strategy(config.mesh)
        self.trackers = _stop_trackers(config.stop) + list(trackers)
        self.history = History(params, config.output.track_exchange, model)
        self.stepper: IDAStepper | None = None
        self.dae: FilmDAE | None = None
        self.steps = self.nfev = self.njev = 0
        self.wall_before = 0.0  # wall time spent before a resume
        self.wall_start = _time.perf_counter()
        self.grid_attrs: dict = {}
        self.last_state: CheckpointState | None = None
        self.result: xr.Dataset | None = None
        self.t, self.y, self.centre, self.length = 0.0, None, 0.0, 0.0
        self._since_check = 0

    # -- one IDA integration on one mesh ---------------------------------------------
    def start(
        self,
        grid: Grid,
        state: State,
        t: float,
        exchange=None,
        centre: float | None = None,
    ) -> None:
        """Start IDA at time t from ``state`` on ``grid`` (consistent initial values);
        ``exchange`` (N,) continues a tracked exchange, ``centre`` (units of L) is
        the band centre (default: the grid's, else the front)."""
        self._fold_counts()
        moving = self.mesh.geometry
        if moving is not None and moving.compiled is None:
            # The frame of the moving mesh follows the residual asked for: numpy all through
            # with residual='numpy' (a run then needs no numba at all).
            moving.compiled = kernels.resolve_backend(self.config.solver.residual) == "numba"
        self.dae = FilmDAE(
            self.params,
            grid,
            track_exchange=self.config.output.track_exchange,
            mesh=self.mesh.geometry,
            start=t,
            model=self.model,
        )
        y0, yp0 = self.dae.consistent_initial(state)
        if exchange is not None:
            y0[self.dae.layout.index["exchange"] :: self.dae.nvar] = exchange
        self.stepper = IDAStepper(self.dae, self.config.solver, t, y0, yp0)
        self.t, self.y, self.length = float(t), y0, grid.length
        if centre is None:
            centres = grid.settings.get("centres")
            centre = float(centres[0]) if centres else front_position(grid.nodes, state.h)
        self.centre = float(centre)
        self.history.add_centre(self.centre)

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
        self.centre = self.mesh.centre(t, self.centre)
        self.history.record(t, grid, fields, self.centre)
        motion, cells = self.mesh.motion_at(t)
        self.last_state = CheckpointState(float(t), grid, fields, self.centre, motion, cells)

    def dataset(self, status: str, message: str) -> xr.Dataset:
        """Everything so far as a result Dataset (with the checkpoint state)."""
        steps, nfev, njev = self.counts()
        solver = self.config.solver
        attrs = {
            "status": status,
            "status_message": message,
            "model": self.model,
            "grid": self.grid_attrs,
            **self.config.to_attrs(),
            "solver": {
                "library": "SUNDIALS IDA via scikit-sundae",
                "residual_backend": kernels.resolve_backend(solver.residual),
                "neq": self.dae.size,
                "lband": self.dae.lband,
                "uband": self.dae.uband,
            },
            "osmofilm_version": __version__,
        }
        attrs["stats"] = {
            "steps": steps,
            "residual_evaluations": nfev,
            "jacobian_evaluations": njev,
            "regrids": len(self.history.regrids),
            "wall_time_s": self.wall_before + _time.perf_counter() - self.wall_start,
        }
        layout = self.mesh.layout
        band_layout = {
            "fine_spacing": layout.fine_spacing,
            "band": layout.band,
            "max_spacing": layout.max_spacing,
            "growth": layout.growth,
        }
        ds = self.history.to_dataset(attrs, self.config.times, band_layout)
        ds = add_state(ds, self.last_state)
        ds.attrs.update(self.mesh.attrs())
        return ds

    # -- stepping -------------------------------------------------------------------
    def front(self) -> float:
        """The front position on the current mesh (NaN without a film)."""
        return front_position(*self.dae.height(self.t, self.y))

    def advance(self, t_out: float):
        """Step past ``t_out`` (units of T).

        Returns (y at t_out, None), or (y, (status, message)) when a tracker's
        ``check`` ends the run between steps; y has shape (NEQ,).  Every
        ``check_every`` steps the mesh strategy acts first (it may restart IDA on a
        new grid), then the trackers judge."""
        check_every = self.config.mesh.check_every
        while self.t < t_out:
            try:
                self.stepper.step(t_out)
            except BandPlacementError as exc:
                raise self.mesh.failure(self, exc) from exc
            self.t, self.y = self.stepper.t, self.stepper.y
            if self.t >= t_out:
                break
            # Counted across output times: early outputs are often fewer steps apart.
            self._since_check += 1
            if self._since_check >= check_every:
                self._since_check = 0
                front = self.front()
                verdict = self._judge(front)
                if verdict is not None:
                    return self.y, verdict
        return self.stepper.interpolate(t_out), None

    def _judge(self, front: float):
        for tracker in self.trackers:
            if tracker.acts_before_mesh:
                verdict = tracker.check(self, front)
                if verdict is not None:
                    return verdict
        self.mesh.check(self, front)
        for tracker in self.trackers:
            if not tracker.acts_before_mesh:
                verdict = tracker.check(self, front)
                if verdict is not None:
                    return verdict
        return None

    def execute(self, out_times) -> xr.Dataset:
        """Advance through ``out_times`` and return the result; failures raise
        :class:`~osmofilm.solve.stepper.SimulationError` with the result so far in
        ``.dataset`` (the trackers' ``finish`` hooks, a checkpoint's final write
        among them, run in every case)."""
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
        self.result = ds = self.dataset(status, message)
        for tracker in self.trackers:
            tracker.finish(self, status)
        if failure is not None:
            failure.dataset = ds
            raise failure
        return ds


def _stop_trackers(stop: StopRules) -> list[Tracker]:
    trackers: list[Tracker] = []
    if stop.front_distance is not None:
        trackers.append(StopDistanceTracker(stop.front_distance))
    if stop.when_arrested:
        trackers.append(ArrestTracker(stop.arrest_tolerance))
    return trackers


def _block(name: str, value, kind, coerce=None):
    """A configuration block given to :func:`simulate`: an instance of ``kind``, or
    a value ``coerce`` turns into one (None: the configuration's own)."""
    if value is None or isinstance(value, kind):
        return value
    if coerce is not None:
        return coerce(value)
    raise ValueError(f"{name} must be an osmofilm {kind.__name__}, got {type(value).__name__}")


def _mesh_block(value) -> MeshSettings:
    if isinstance(value, str):
        return MeshSettings(strategy=value)
    raise ValueError(
        f"mesh must be an osmofilm MeshSettings or a strategy name, got {type(value).__name__}"
    )


def simulate(
    params: Parameters | None = None,
    t_end: float = defaults.MAIN_JOB_T_END,
    initial: State | InitialDrop | None = None,
    times=None,
    config: RunConfig | None = None,
    *,
    domain: Domain | None = None,
    mesh: MeshSettings | str | None = None,
    solver: SolverSettings | None = None,
    stop: StopRules | None = None,
    trackers: list[Tracker] | None = None,
    model: str | None = None,
) -> xr.Dataset:
    """Integrate the model from ``initial`` to ``t_end`` and return the result Dataset.

    All quantities are dimensionless: heights in h_a, lengths in L, times in T
    (:doc:`/model`, "Fields and scales").  Called with no arguments it runs the
    main job, the same run as ``osmofilm run`` (the README's and the quickstart's):
    an active film, s = 1e4 and g = 5.3e-6 (the paper's Fig. 3b,
    ``osmofilm.defaults.MAIN_JOB``), from the drop of apex 20 to t = 4e7 (``MAIN_JOB_T_END``).
    ``Parameters()`` is not that film: it holds the paper's reference values
    (Table S1), where the growth rate is 0, a passive film; pass it for one.  The
    run's configuration is one
    :class:`~osmofilm.run.config.RunConfig`; ``domain``, ``mesh``, ``solver`` and
    ``stop`` replace its blocks of the same name.

    Parameters
    ----------
    params : Parameters, optional
        Model parameters (default: the main job's, ``Parameters(softness=1e4,
        growth_rate=5.3e-6)``; note that ``Parameters()`` alone is passive, g = 0).
    t_end : float
        Final time (units of T), > 0 (default 4e7, the main job's).
    initial : State, InitialDrop, optional
        The initial state on its grid (``State(..., grid=grid)``, e.g. from
        :func:`~osmofilm.model.initial.parabolic_drop`), or the default drop of
        apex ``InitialDrop.h0max`` on the mesh strategy's default grid (default
        ``config.initial``: h0max = 20).
    times : array_like, optional
        Output times (strictly increasing, in [0, t_end]); default
        :func:`~osmofilm.run.config.default_times` (``config.output.count``).
    config : RunConfig, optional
        The configuration (default ``RunConfig()``: mesh 'auto', i.e. the moving
        mesh for active films and regridding for passive ones, fine spacing 0.125
        on [0, 2000], rtol 1e-6, stop 50 before the domain end).
    domain : Domain, optional
        The domain [0, length] and its geometry (with a given ``initial`` State:
        must agree with its grid, which is the default).
    mesh : MeshSettings or {'auto', 'moving', 'regrid', 'fixed'}, optional
        How the mesh follows the front (a name means ``MeshSettings(name)``);
        'auto' is resolved for ``params`` (:meth:`MeshSettings.resolved
        <osmofilm.run.config.MeshSettings.resolved>`) and the file records the result.
        'regrid' first moves an ``initial`` State whose grid is coarser at its
        front than the fine spacing and than
        :data:`~osmofilm.defaults.COARSEST_FRONT_SPACING` (0.5) onto its refined
        grid around the front (a regrid at the start time in ``regrid_*``).
    solver : SolverSettings, optional
        IDA tolerances and options.
    stop : StopRules, optional
        When the run ends early.
    trackers : list of Tracker, optional
        Run-time hooks (:mod:`osmofilm.run.trackers`), called after the stop
        rules: e.g. :class:`~osmofilm.run.trackers.ProgressBar` or
        :class:`~osmofilm.run.trackers.Checkpoint` (continue with :func:`resume`).
    model : str, optional
        The model (:func:`osmofilm.model.spec.available_models`; default ``"paper"``,
        the paper's); ``params`` must be of its parameter class.  The result records
        it (``attrs['model']``) and :func:`resume` continues with it.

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
          ``osmotic_flux``, ``growth`` (h_a / T) and, with
          ``OutputSettings.track_exchange``, ``exchange`` (h_a);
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
        (``param_<name>``), the configuration as one JSON attribute per block
        (``config_domain``, ``config_mesh``, ``config_solver``, ``config_stop``,
        ``config_output``, ``config_initial``; :meth:`RunConfig.from_attrs
        <osmofilm.run.config.RunConfig.from_attrs>` reads them back),
        ``grid_*``, ``solver_*`` (library, backend, bandwidths), ``stats_*``
        (``steps``, ``residual_evaluations``, ``jacobian_evaluations``,
        ``regrids``, ``wall_time_s``), ``checkpoint_*`` and ``osmofilm_version``.

    Raises
    ------
    ValueError
        Invalid input (before any computation), among it a layout that would put
        more than :data:`osmofilm.defaults.MAX_NODES` nodes on the domain
        (:func:`~osmofilm.run.config.check_node_count`).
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

    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> ds = osmofilm.simulate(params, t_end=1e3, domain=osmofilm.Domain(300))
    >>> ds.attrs["status"], ds.h.dims, float(ds.time[-1])
    ('completed', ('time', 'x'), 1000.0)
    >>> float(ds.x[-1]), round(float(ds.h.isel(time=0).max()), 3)
    (300.0, 20.0)
    >>> front = osmofilm.observables(ds).front_position
    >>> 47 < float(front[-1]) < 49
    True

    Output times of one's own choosing, on the moving mesh:

    >>> ds = osmofilm.simulate(params, t_end=1e3, times=[10.0, 100.0, 1e3],
    ...                        domain=osmofilm.Domain(300), mesh="moving")
    >>> ds.time.values.tolist()
    [0.0, 10.0, 100.0, 1000.0]
    >>> osmofilm.RunConfig.from_attrs(ds.attrs).mesh.strategy
    'moving'
    """
    model = DEFAULT_MODEL if model is None else model
    params = model_parameters(model)(**defaults.MAIN_JOB) if params is None else params
    checked_parameters(params, model)
    config = RunConfig() if config is None else config
    if not isinstance(config, RunConfig):
        raise ValueError(f"config must be an osmofilm RunConfig, got {type(config).__name__}")
    blocks = {
        "domain": _block("domain", domain, Domain),
        "mesh": _block("mesh", mesh, MeshSettings, _mesh_block),
        "solver": _block("solver", solver, SolverSettings),
        "stop": _block("stop", stop, StopRules),
    }
    config = config.replace(**{k: v for k, v in blocks.items() if v is not None})
    config = config.replace(mesh=config.mesh.resolved(params, config.solver.jacobian))
    if trackers is not None and not all(isinstance(t, Tracker) for t in trackers):
        raise ValueError("trackers must be a list of osmofilm.run.trackers.Tracker")
    if config.mesh.strategy == "moving" and config.solver.jacobian != "band":
        raise ValueError(
            "mesh 'moving' needs SolverSettings(jacobian='band') (the analytic "
            "Jacobian is written for fixed grids)"
        )
    if isinstance(initial, InitialDrop):
        config, initial = config.replace(initial=initial), None
    if initial is None or config.mesh.strategy != "fixed":
        # Before any grid is laid out: a spacing of 1e-9 must not end in a MemoryError.
        check_node_count(config.domain.length, config.mesh.layout())
    if initial is None:
        if config.initial is None:
            raise ValueError("config.initial is None: give the initial State (with its grid)")
        grid = mesh_strategy(config.mesh).default_grid(config.domain, config.initial.h0max)
        initial = parabolic_drop(grid, params, h0max=config.initial.h0max, model=model)
    elif isinstance(initial, State):
        if initial.grid is None:
            raise ValueError(
                "initial State has no grid: build it as State(h, psi, xi, grid=grid) "
                "(parabolic_drop(grid, ...) does)"
            )
        grid = initial.grid
        given = Domain(grid.length, grid.geometry)
        if domain is not None and domain != given:
            raise ValueError(
                f"domain={domain!r} contradicts the initial state's grid "
                f"({grid.describe()}): give one of them"
            )
        config = config.replace(domain=given, initial=None)
    else:
        raise ValueError(
            f"initial must be an osmofilm State or InitialDrop, got {type(initial).__name__}"
        )
    _check_resolves_drop(grid, initial)
    config = config.until(t_end, times)

    run = Run(params, config, list(trackers or []), model)
    run.grid_attrs = dict(grid.settings, nodes=grid.size, geometry=grid.geometry)
    t0 = float(config.times[0])
    grid, initial = run.mesh.place(grid, initial, t0, run.history)
    run.start(grid, initial, t0)
    run.record(t0)
    return run.execute(config.times[1:])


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
    trackers: list[Tracker] | None = None,
) -> xr.Dataset:
    """Continue a run from its checkpoint file (see :class:`~osmofilm.run.trackers.Checkpoint`).

    Parameters
    ----------
    path : path
        A checkpoint or final result written by a run with a
        :class:`~osmofilm.run.trackers.Checkpoint` tracker.
    t_end : float, optional
        Run to this time instead of the originally requested one (must be later
        than the checkpoint); extra output times are added as by
        :func:`~osmofilm.run.config.default_times`.
    checkpoint : path, 'same' or None
        Where to keep checkpointing (default: ``path`` itself, every 60 s of
        wall-clock time; a :class:`~osmofilm.run.trackers.Checkpoint` in
        ``trackers`` replaces it).
    trackers : list of Tracker, optional
        Run-time hooks, as in :func:`simulate` (they are not stored in files).

    Returns
    -------
    xarray.Dataset
        The whole run, as an uninterrupted :func:`simulate` would have returned it
        (to the integration tolerance, see Notes): dims (time, x), the same
        variables and attributes (the ``stats_*`` counts and wall time include the
        part before the checkpoint), and samples at the requested output times only
        (the state an interrupted or failed run recorded between output times is
        where it continues from, not an output of the whole run).

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    ValueError
        ``path`` holds no checkpoint state or lacks a part of it (the message names
        it), ``t_end`` is not later than it, or another process is running from or
        into the same checkpoint (:class:`~osmofilm.io.checkpoint.CheckpointLock`).

    Warns
    -----
    osmofilm.io.results.FileVersionWarning
        The file holds settings or parameters this version does not know (a newer
        version wrote it); they are ignored.

    Notes
    -----
    The run continues with the parameters and the configuration stored in the
    file (:meth:`RunConfig.from_attrs <osmofilm.run.config.RunConfig.from_attrs>`).
    The checkpoint is locked while it runs: a second ``resume`` of it fails at once.

    IDA restarts at the checkpoint with a fresh step history (first order, a
    new initial step), so the resumed run takes other steps than an uninterrupted
    one and the two differ by the integration error, not by round-off.  At the
    default tolerances (rtol = atol = 1e-6) the main job's film on [0, 300],
    interrupted at t = 100 and at 1e3 and resumed to 1e4, is within 1.7e-4 of the
    uninterrupted run in the front position (relative), 2.5e-4 in h (relative to
    its maximum) and 2.3e-6 in the volume; ``tests/run/test_checkpoint.py``
    measures these and holds them to 3e-4, 5e-4 and 5e-6.  Tighter tolerances
    bring them closer.

    Examples
    --------
    A run interrupted at t = 100 (a tracker stands in for Ctrl-C) and continued:

    >>> from osmofilm.run.trackers import Checkpoint, Tracker
    >>> class CtrlC(Tracker):
    ...     def output(self, run, t):
    ...         if t >= 100:
    ...             raise KeyboardInterrupt
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> try:
    ...     osmofilm.simulate(params, t_end=1e3, domain=osmofilm.Domain(300),
    ...                       trackers=[Checkpoint("run.nc"), CtrlC()])
    ... except osmofilm.SimulationInterrupted as exc:
    ...     print(exc.dataset.attrs["status"], float(exc.dataset.time[-1]) < 1e3)
    interrupted True
    >>> ds = osmofilm.resume("run.nc")
    >>> ds.attrs["status"], float(ds.time[-1]), float(ds.time[0])
    ('completed', 1000.0, 0.0)
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such file: {path}")
    # Locked before it is read: a second resume of the same file fails here.
    with CheckpointLock(path):
        return _resume(path, t_end, checkpoint, trackers)


def _resume(path: Path, t_end, checkpoint, trackers) -> xr.Dataset:
    ds = load(path)
    if not is_checkpoint(ds):
        raise ValueError(
            f"{path} holds no checkpoint state: it was not written by a run with "
            f"a Checkpoint tracker"
        )
    trackers = list(trackers or [])
    if not all(isinstance(t, Tracker) for t in trackers):
        raise ValueError("trackers must be a list of osmofilm.run.trackers.Tracker")
    try:
        run, state, remaining = _continued_run(ds, path, t_end, checkpoint, trackers)
    except KeyError as exc:  # a part of the file a run needs, missing
        raise ValueError(
            f"{path} cannot be continued: it has no {exc.args[0]!r} ({written_by(ds.attrs)})"
        ) from None
    grid = run.mesh.restore(state)
    initial = State.from_fields(state.fields, model=run.model)
    run.start(grid, initial, state.time, state.fields.get("exchange"), centre=state.centre)
    return run.execute(remaining)


def _continued_run(ds: xr.Dataset, path: Path, t_end, checkpoint, trackers):
    """The Run of :func:`resume` from a loaded checkpoint ``ds``: (run, state, the
    output times left)."""
    check_file_parameters(ds.attrs, path)
    params, config = parameters_of(ds), RunConfig.from_dataset(ds, source=path)
    state = read_state(ds)
    t0 = state.time
    if "requested_time" in ds:
        # A run interrupted or failed between output times recorded that state too: it
        # is where the run continues, not an output the whole run was asked for.
        requested = np.isin(ds["time"].values, ds["requested_time"].values)
        if not requested.all():
            ds = ds.isel(time=np.flatnonzero(requested))
    times = config.times
    if t_end is not None:
        t_end = float(t_end)
        if not (math.isfinite(t_end) and t_end > t0):
            raise ValueError(f"t_end must be later than the checkpoint time {t0:g}, got {t_end!r}")
        if t_end > times[-1]:
            extra = default_times(t_end, config.output.count)
            times = np.union1d(times, extra[extra > times[-1]])
        else:
            times = np.union1d(times[times < t_end], [t_end])
        config = config.until(float(times[-1]), times)
    remaining = times[times > t0 * (1 + 1e-12)]
    if checkpoint is not None and not any(isinstance(t, Checkpoint) for t in trackers):
        trackers.append(Checkpoint(path if checkpoint == "same" else checkpoint))
    model = str(ds.attrs.get("model", DEFAULT_MODEL))  # files before 0.3: the paper's
    model_parameters(model)  # ValueError if this installation does not know it
    run = Run(params, config, trackers, model)
    run.history = History.from_dataset(ds, params, config.output.track_exchange, model)
    a = ds.attrs
    run.steps = int(a.get("stats_steps", 0))
    run.nfev = int(a.get("stats_residual_evaluations", 0))
    run.njev = int(a.get("stats_jacobian_evaluations", 0))
    run.wall_before = float(a.get("stats_wall_time_s", 0.0))
    run.grid_attrs = {k[5:]: v for k, v in a.items() if k.startswith("grid_")}
    run.last_state = state
    return run, state, remaining
