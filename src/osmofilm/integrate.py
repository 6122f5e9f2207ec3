"""Integration driver: steps SUNDIALS IDA through the DAE and collects the output.

IDA is advanced one internal step at a time (``step(..., 'onestep', tstop=...)``),
which lets the driver count steps, check positivity after every step, notice a
stalled integration, and keep everything reached so far when the solver fails.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import xarray as xr
from sksundae.ida import IDA

from . import __version__
from .dae import FilmDAE, H, PSI
from .grid import Grid, refined_grid
from .initial import State, drop_radius, parabolic_drop
from .parameters import Parameters
from .results import build_dataset

__all__ = ["simulate", "SimulationError", "SolverSettings", "default_times"]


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
        Absolute tolerance on the algebraic p and mu_Psi.
    jacobian : {'band', 'sparse'}
        'band': SUNDIALS' banded difference-quotient Jacobian and band LU;
        'sparse': the analytic Jacobian with SuperLU_MT.
    max_step : float
        Largest step (0: unbounded).
    stall_steps : int
        Fail as 'stalled' if this many consecutive steps advance t by less than
        ``stall_fraction`` of t in total.
    """

    rtol: float = 1e-6
    atol: float = 1e-8
    atol_potentials: float = 1e-8
    jacobian: str = "band"
    max_step: float = 0.0
    stall_steps: int = 2000
    stall_fraction: float = 1e-8

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "atol_potentials"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be > 0 and finite, got {value!r}")
        if not self.rtol < 0.1:
            raise ValueError(f"rtol must be < 0.1, got {self.rtol!r}")
        if self.jacobian not in ("band", "sparse"):
            raise ValueError(f"jacobian must be 'band' or 'sparse', got {self.jacobian!r}")
        if not (math.isfinite(self.max_step) and self.max_step >= 0):
            raise ValueError(f"max_step must be >= 0 and finite, got {self.max_step!r}")
        if not (isinstance(self.stall_steps, int) and self.stall_steps > 0):
            raise ValueError(f"stall_steps must be a positive int, got {self.stall_steps!r}")

    def ida_options(self, dae: FilmDAE) -> dict:
        n = dae.nvar
        atol = np.full(dae.size, float(self.atol))
        atol[3::n] = self.atol_potentials
        atol[4::n] = self.atol_potentials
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
    """0 followed by ``count`` log-spaced times from min(1, t_end/1e6) to t_end."""
    start = min(1.0, t_end * 1e-6)
    return np.concatenate([[0.0], np.geomspace(start, t_end, count)])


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
    if np.any(h <= 0):
        return "h", int(np.argmax(h <= 0))
    phi = psi / h
    bad = (phi <= 0) | (phi >= 1) | ~np.isfinite(phi)
    if np.any(bad):
        return "phi", int(np.argmax(bad))
    return None


@dataclass
class _Recorder:
    """Collects output samples and solver statistics across the run."""

    dae: FilmDAE
    times: list = field(default_factory=list)
    states: list = field(default_factory=list)
    steps: int = 0
    nfev: int = 0
    njev: int = 0

    def record(self, t: float, y: np.ndarray) -> None:
        self.times.append(float(t))
        self.states.append(np.array(y, dtype=float))


def simulate(params: Parameters | None = None, t_end: float = 1e6, times=None,
             length: float = 2000.0, grid: Grid | None = None, initial: State | None = None,
             rtol: float = 1e-6, atol: float = 1e-8, *, fine_spacing: float = 0.25,
             jacobian: str = "band", settings: SolverSettings | None = None,
             track_exchange: bool = False,
             progress: Callable[[float, float, int], None] | None = None) -> xr.Dataset:
    """Integrate the model from ``initial`` to ``t_end`` and return the result Dataset.

    Parameters
    ----------
    params : Parameters
        Model parameters (default: ``Parameters()``, a passive film on s = 1e4).
    t_end : float
        Final time (units of T), > 0.
    times : array_like, optional
        Output times (strictly increasing, in [0, t_end]); default 0 plus 60
        log-spaced samples up to t_end.
    length : float
        Domain [0, length] (units of L), mirror end at x = 0; ignored if ``grid`` is given.
    grid : Grid, optional
        Default: :func:`refined_grid` with ``fine_spacing`` around the initial contact line.
    initial : State, optional
        Default: :func:`parabolic_drop` with h0max = 20 on ``grid``.
    rtol, atol : float
        IDA tolerances (``atol`` on h, Psi, xi; see :class:`SolverSettings`).
    fine_spacing : float
        Spacing of the default grid at the contact line (units of L).
    jacobian : {'band', 'sparse'}
        See :class:`SolverSettings`; ``settings`` overrides rtol, atol and jacobian.
    track_exchange : bool
        Integrate the cumulative osmotic exchange per node (variables ``exchange``,
        ``exchanged_volume``), for budget checks.
    progress : callable, optional
        Called as ``progress(t, t_end, steps)`` after every output time.

    Returns
    -------
    xarray.Dataset
        See :mod:`osmofilm.results`; ``attrs['status']`` is 'completed'.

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
    t_end = float(out_times[-1])
    settings = settings or SolverSettings(rtol=rtol, atol=atol, atol_potentials=atol,
                                          jacobian=jacobian)
    if grid is None:
        if initial is not None:
            raise ValueError("initial was given without grid: pass the grid its arrays live on")
        grid = refined_grid(length, centres=[drop_radius(20.0)], fine_spacing=fine_spacing)
    elif not isinstance(grid, Grid):
        raise ValueError(f"grid must be an osmofilm Grid, got {type(grid).__name__}")
    if initial is None:
        initial = parabolic_drop(grid, params)
    elif not isinstance(initial, State):
        raise ValueError(f"initial must be an osmofilm State, got {type(initial).__name__}")
    initial.check_grid(grid)

    dae = FilmDAE(params, grid, track_exchange=track_exchange)
    y0, yp0 = dae.consistent_initial(initial)
    recorder = _Recorder(dae)
    recorder.record(0.0, y0)
    wall_start = _time.perf_counter()
    status, message, failure = "completed", "", None
    try:
        _run_segment(dae, settings, y0, yp0, out_times, recorder, progress)
    except SimulationError as exc:
        status, message, failure = exc.status, str(exc), exc
    wall = _time.perf_counter() - wall_start

    attrs = {
        "status": status, "status_message": message,
        "t_end_requested": t_end,
        "grid": dict(grid.settings, nodes=grid.size),
        "solver": {"library": "SUNDIALS IDA via scikit-sundae", "rtol": settings.rtol,
                   "atol": settings.atol, "atol_potentials": settings.atol_potentials,
                   "jacobian": settings.jacobian, "max_step": settings.max_step,
                   "neq": dae.size, "lband": dae.lband, "uband": dae.uband},
        "stats": {"steps": recorder.steps, "residual_evaluations": recorder.nfev,
                  "jacobian_evaluations": recorder.njev, "wall_time_s": wall},
        "osmofilm_version": __version__,
    }
    ds = _to_dataset(recorder, params, attrs)
    if failure is not None:
        failure.dataset = ds
        raise failure
    return ds


def _run_segment(dae: FilmDAE, settings: SolverSettings, y0, yp0, out_times, recorder,
                 progress) -> None:
    """Step IDA from out_times[0] through the remaining output times, recording each."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Custom sparse Jacobian")
        solver = IDA(dae.residual, **settings.ida_options(dae))
    solver.init_step(float(out_times[0]), y0, yp0)
    t_prev, y_prev = float(out_times[0]), y0
    slow_steps, slow_start = 0, t_prev
    nfev0 = njev0 = 0
    t_end = float(out_times[-1])
    try:
        for t_out in out_times[1:]:
            t_out = float(t_out)
            while True:
                result = solver.step(t_out, method="onestep", tstop=t_out)
                nfev0, njev0 = result.nfev, result.njev
                if not result.success:
                    raise SimulationError(
                        f"IDA failed at t = {t_prev:.6g}: {result.message} "
                        f"(status {result.status})", status="solver_failure", time=t_prev)
                recorder.steps += 1
                t = float(np.ravel(result.t)[-1])
                y = np.ravel(result.y) if np.ndim(result.y) == 1 else np.asarray(result.y)[-1]
                bad = _positivity_violation(dae, y)
                if bad is not None:
                    name, node = bad
                    x = float(dae.grid.nodes[node])
                    raise SimulationError(
                        f"{name} left its physical range at t = {t:.6g}, x = {x:.6g} "
                        f"(node {node}): h > 0 and 0 < phi < 1 are required",
                        status="positivity", time=t, position=x)
                # A stalled run crawls: many steps that together advance t negligibly.
                slow_steps += 1
                if t - slow_start > settings.stall_fraction * max(t, 1.0):
                    slow_steps, slow_start = 0, t
                elif slow_steps >= settings.stall_steps:
                    raise SimulationError(
                        f"IDA stalled near t = {t:.6g}: {slow_steps} steps advanced t by "
                        f"{t - slow_start:.3g}", status="stalled", time=t)
                t_prev, y_prev = t, y
                if t >= t_out * (1 - 1e-13):
                    break
            recorder.record(t_out, y_prev)
            if progress is not None:
                progress(t_out, t_end, recorder.steps)
    except SimulationError:
        if t_prev > recorder.times[-1]:
            recorder.record(t_prev, y_prev)  # the last good state, between output times
        raise
    finally:
        recorder.nfev += nfev0
        recorder.njev += njev0


def _to_dataset(recorder: _Recorder, params: Parameters, attrs: dict) -> xr.Dataset:
    dae = recorder.dae
    fields = dae.unpack(np.stack(recorder.states))
    return build_dataset(dae.grid, np.array(recorder.times), fields, params, attrs)
