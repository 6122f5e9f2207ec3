"""One IDA integration of one DAE: solver settings, stepping, failure detection.

The driver (:mod:`osmofilm.run.driver`) advances IDA one internal step at a time
(``step(t, 'onestep')``), so that it can count steps, check positivity after every
step, let trackers act between steps, notice a stalled integration, and keep
everything reached so far when the solver fails.  Output times are interpolated
by IDA, never imposed as stop times (stop times force step cuts and Jacobian
updates that made runs ~10x slower).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
import xarray as xr
from sksundae.ida import IDA

from ..model.parameters import require_positive
from ..solve.dae import FilmDAE
from ..solve.kernels import compiled_residual, resolve_backend

__all__ = [
    "SimulationError",
    "SimulationInterrupted",
    "SolverSettings",
    "IDAStepper",
    "positivity_violation",
]


class SimulationError(RuntimeError):
    """The integration failed; ``dataset`` holds everything reached before the failure.

    Raised by :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` and
    :func:`osmofilm.resume <osmofilm.run.driver.resume>` (the exception is re-exported as
    ``osmofilm.SimulationError``).

    Parameters
    ----------
    message : str
        What happened, where and when.
    dataset : xarray.Dataset, optional
        The result so far (set by the driver before it raises).
    status : str
        Short machine-readable reason.
    time, position : float, optional
        Where the failure was detected (units of T and L).

    Attributes
    ----------
    dataset : xarray.Dataset or None
        Output up to the last good time (``status`` attribute says why it ended): a result
        like that of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>`, dims
        (time, x), whose last time is the last good state (possibly between output times).
    status : str
        Short machine-readable reason ('solver_failure', 'positivity', 'stalled', ...).
    time, position : float or None
        Where the failure was detected (units of T and L), if known.

    Examples
    --------
    Settings that call every step a stall (one step advancing t by less than
    t itself) make the run fail at once:

    >>> hopeless = osmofilm.SolverSettings(stall_steps=1, stall_fraction=1.0)
    >>> try:
    ...     osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6), t_end=1e3,
    ...                       domain=osmofilm.Domain(300), solver=hopeless)
    ... except osmofilm.SimulationError as exc:
    ...     print(exc.status, exc.dataset.attrs["status"], float(exc.dataset.time[-1]))
    ...     print(str(exc)[:16])
    stalled stalled 0.0
    IDA stalled near
    """

    def __init__(
        self,
        message: str,
        dataset: xr.Dataset | None = None,
        status: str = "failed",
        time: float | None = None,
        position: float | None = None,
    ):
        super().__init__(message)
        self.dataset = dataset
        self.status = status
        self.time = time
        self.position = position


class SimulationInterrupted(SimulationError, KeyboardInterrupt):
    """The run was interrupted (Ctrl-C, or SIGTERM turned into KeyboardInterrupt).

    ``dataset`` holds everything reached (status 'interrupted'); when the run had a
    checkpoint file, that file was written with it and
    :func:`osmofilm.run.driver.resume` continues.
    It is a KeyboardInterrupt too, so code that stops on Ctrl-C keeps doing so.

    Parameters
    ----------
    message : str
        E.g. ``"interrupted at t = 100.4"``.
    dataset, status, time, position :
        As in :class:`SimulationError`; the driver sets ``status = 'interrupted'``
        and ``time`` (units of T).

    Attributes
    ----------
    dataset : xarray.Dataset or None
        The result up to the interruption (dims (time, x), status 'interrupted').
    status : str
        'interrupted'.
    time, position : float or None
        Time (units of T) of the interruption; position is None.

    Examples
    --------
    >>> exc = osmofilm.SimulationInterrupted("interrupted at t = 100", status="interrupted",
    ...                                      time=100.0)
    >>> isinstance(exc, KeyboardInterrupt), isinstance(exc, osmofilm.SimulationError)
    (True, True)
    >>> exc.status, exc.time, exc.dataset is None
    ('interrupted', 100.0, True)

    :func:`osmofilm.run.driver.resume` shows a run that raises it and its continuation.
    """


@dataclass(frozen=True)
class SolverSettings:
    """Tolerances and options handed to IDA.

    Attributes
    ----------
    rtol : float
        Relative tolerance.
    atol : float
        Absolute tolerance on h, Psi and the exchange (units of h_a), and the scale of
        that on xi.  1e-6: h >= 1 and Psi >= 0.46 in the precursor of the
        reference run, so the relative tolerance rules nearly everywhere; the 1e-8 of
        0.2 took 3 394 steps for the headline run and 3 824 for the arrest run (s =
        1e4, g = 1.3e-6, to 1e9), 1e-6 takes 2 606 and 2 958 and moves their fronts
        by 2e-6 and 3e-5 (relative) from those of rtol = 1e-7, atol = 1e-9, against
        6e-4 for the spatial error (``benchmarks/studies/tolerance_scan.py``,
        BENCHMARKS.md).
    atol_substrate : float or None
        Absolute tolerance on the substrate displacement xi (units of h_a), > 0.
        None (the default): ``atol * min(1, softness)``.  The substrate's far field
        rests near xi = 0, where this tolerance alone decides how finely xi is
        resolved: it set the step size (``benchmarks/studies/atol_by_field.py``).
        The factor min(1, s) follows the ridge height, about 0.25 s h_a on stiff
        substrates (s < 1), so the tolerance stays near 5e-6 of it there.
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
        'numba' is the compiled loop of :mod:`osmofilm.solve.kernels` (needs the
        ``fast`` extra; active runs about 1.5x faster), 'auto' takes it when numba
        is installed and numpy otherwise.
    max_step : float
        Largest step (units of T; 0: unbounded).
    stall_steps : int
        Fail as 'stalled' if this many consecutive steps advance t by less than
        ``stall_fraction`` of t in total.
    stall_fraction : float
        Relative advance below which consecutive steps count as stalled
        (relative to max(t, 1), t in units of T).

    Raises
    ------
    ValueError
        A tolerance is not positive, ``rtol >= 0.1``, an unknown ``jacobian`` or
        ``residual`` (or 'numba' without numba installed), a negative
        ``max_step``, a non-positive ``stall_steps`` or a non-positive ``stall_fraction``.

    Examples
    --------
    >>> settings = osmofilm.SolverSettings(rtol=1e-5, atol=1e-7, atol_potentials=1e-3)
    >>> settings.jacobian, settings.max_step
    ('band', 0.0)
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300), solver=settings)
    >>> osmofilm.RunConfig.from_dataset(ds).solver == settings  # the file's config_solver
    True

    The command line's ``--atol`` sets ``atol_potentials = 100 * atol`` (the defaults'
    ratio).
    """

    rtol: float = 1e-6
    atol: float = 1e-6
    atol_potentials: float = 1e-4
    atol_substrate: float | None = None
    jacobian: str = "band"
    residual: str = "auto"
    max_step: float = 0.0
    stall_steps: int = 2000
    stall_fraction: float = 1e-8

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "atol_potentials"):
            require_positive(name, getattr(self, name))
        if self.atol_substrate is not None:
            require_positive("atol_substrate", self.atol_substrate)
        if not self.rtol < 0.1:
            raise ValueError(f"rtol must be < 0.1, got {self.rtol!r}")
        if self.jacobian not in ("band", "sparse"):
            raise ValueError(f"jacobian must be 'band' or 'sparse', got {self.jacobian!r}")
        resolve_backend(self.residual)  # ValueError for unknown values or missing numba
        if not (math.isfinite(self.max_step) and self.max_step >= 0):
            raise ValueError(f"max_step must be >= 0 and finite, got {self.max_step!r}")
        if not (isinstance(self.stall_steps, int) and self.stall_steps > 0):
            raise ValueError(f"stall_steps must be a positive int, got {self.stall_steps!r}")
        if not (
            isinstance(self.stall_fraction, (int, float))
            and not isinstance(self.stall_fraction, bool)
            and math.isfinite(self.stall_fraction)
            and self.stall_fraction > 0
        ):
            raise ValueError(
                f"stall_fraction must be a finite number > 0, got {self.stall_fraction!r}"
            )

    def substrate_atol(self, softness: float) -> float:
        """The absolute tolerance on xi of a run at this softness (units of h_a).

        >>> settings = osmofilm.SolverSettings()
        >>> settings.substrate_atol(1e4), settings.substrate_atol(1e-2)
        (1e-06, 1e-08)
        """
        if self.atol_substrate is not None:
            return float(self.atol_substrate)
        return self.atol * min(1.0, float(softness))

    def ida_options(self, dae: FilmDAE) -> dict:
        """Keyword arguments of :class:`sksundae.ida.IDA` for ``dae``: tolerances (the
        absolute one per unknown, shape (NEQ,)), the algebraic indices and the
        linear solver (band with ``dae.lband``, ``dae.uband``, or sparse with the
        analytic Jacobian)."""
        atol = np.full(dae.size, float(self.atol))
        for name in dae.layout.relaxing:
            atol[dae.layout.index[name] :: dae.nvar] = self.substrate_atol(dae.params.softness)
        atol[dae.algebraic_indices] = self.atol_potentials
        options = dict(
            rtol=self.rtol,
            atol=atol,
            algebraic_idx=dae.algebraic_indices,
            # No IDA constraints: scikit-sundae 1.2.0 leaves the unconstrained entries
            # of its constraints vector uninitialised (N_VNew_Serial), which either
            # fails IDASetConstraints or silently constrains random unknowns.  The
            # residual clips instead and every step is checked (positivity_violation).
            max_num_steps=100000,
            max_step=self.max_step,
        )
        if self.jacobian == "band":
            options.update(linsolver="band", lband=dae.lband, uband=dae.uband)
        else:
            options.update(linsolver="sparse", sparsity=dae.sparsity(), jacfn=dae.jacobian_sparse)
        return options


def positivity_violation(dae: FilmDAE, y: np.ndarray):
    """(field, node) of the first unphysical value in ``y``, or None.

    Checks h > 0 and then 0 < phi = Psi/h < 1 at every node (NaN fails both;
    :func:`osmofilm.model.pointwise.first_unphysical`); called after every internal step.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        Gives the layout of ``y`` (``dae.nvar`` unknowns per node).
    y : ndarray, shape (NEQ,)
        A state vector of ``dae``.  On a moving mesh its h and Psi are cell
        contents per start volume; the signs of h and Psi/h are those of the
        node values.

    Returns
    -------
    tuple of (str, int) or None
        ``('h', i)`` for the first node i with h <= 0 (or NaN), else ``('phi',
        i)`` for the first node with phi outside (0, 1), else None.

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.solve.stepper import positivity_violation
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> dae = FilmDAE(params, grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> positivity_violation(dae, y) is None
    True
    >>> H, PSI = dae.layout.index["h"], dae.layout.index["psi"]
    >>> bad = y.copy()
    >>> bad[7 * dae.nvar + PSI] = 2.0 * bad[7 * dae.nvar + H]  # phi = 2 at node 7
    >>> positivity_violation(dae, bad)
    ('phi', 7)
    >>> bad[3 * dae.nvar + H] = float("nan")  # h is checked first
    >>> positivity_violation(dae, bad)
    ('h', 3)
    """
    return dae.first_unphysical(y)


class IDAStepper:
    """IDA on one DAE from one consistent state, one internal step at a time.

    The constructor builds the ``sksundae.ida.IDA`` solver with the residual
    of ``settings.residual`` (:func:`osmofilm.solve.kernels.resolve_backend`) and the
    options of :meth:`SolverSettings.ida_options`, and initialises it at
    ``(t, y0, yp0)``.  :meth:`step` raises :class:`SimulationError` on solver
    failure, unphysical values (:func:`positivity_violation`) or a stall.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The DAE to integrate.
    settings : SolverSettings
        Tolerances, linear solver, residual backend and stall rule.
    t : float
        Initial time (units of T).
    y0, yp0 : ndarray, shape (NEQ,)
        Consistent initial state and its time derivative (per T), e.g. from
        :meth:`osmofilm.solve.dae.FilmDAE.consistent_initial`.

    Attributes
    ----------
    t, y : float, ndarray (NEQ,)
        Time (units of T) and state after the last internal step.
    steps, nfev, njev : int
        Internal steps taken and residual / Jacobian evaluations reported by IDA.
    dae, settings :
        As given.
    solver : sksundae.ida.IDA
        The solver.

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.solve.stepper import IDAStepper
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, yp0 = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> stepper = IDAStepper(dae, osmofilm.SolverSettings(), 0.0, y0, yp0)
    >>> while stepper.t < 1.0:
    ...     stepper.step(1.0)  # may step past t_out
    >>> stepper.t >= 1.0, stepper.steps > 0, stepper.nfev >= stepper.steps
    (True, True, True)
    >>> y = stepper.interpolate(1.0)  # the state at t = 1, shape (NEQ,)
    >>> y.shape == (dae.size,), round(float(dae.fields(1.0, y)["h"].max()), 2)
    (True, 20.0)
    """

    def __init__(
        self, dae: FilmDAE, settings: SolverSettings, t: float, y0: np.ndarray, yp0: np.ndarray
    ):
        self.dae, self.settings = dae, settings
        if resolve_backend(settings.residual) == "numba":
            residual = compiled_residual(dae)
        else:
            residual = dae.residual
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Custom sparse Jacobian")
            self.solver = IDA(residual, **settings.ida_options(dae))
        self.solver.init_step(t, y0, yp0)
        self.t, self.y = float(t), y0
        self.steps = self.nfev = self.njev = 0
        self._slow_steps, self._slow_start = 0, float(t)

    def step(self, t_out: float) -> None:
        """One internal step towards (and possibly past) ``t_out``."""
        result = self.solver.step(t_out, method="onestep")
        self.nfev, self.njev = result.nfev, result.njev
        if not result.success:
            raise SimulationError(
                f"IDA failed at t = {self.t:.6g}: {result.message} (status {result.status})",
                status="solver_failure",
                time=self.t,
            )
        t = float(np.ravel(result.t)[-1])
        if t == self.t:
            # After an interpolated output IDA's one-step mode first returns the step
            # it had already taken (SUNDIALS: tretlast != tn): not a new step.
            return
        self.steps += 1
        y = np.ravel(result.y)
        self._check_physical(t, y)
        # A stalled run crawls: many steps that together advance t negligibly.
        settings = self.settings
        self._slow_steps += 1
        if t - self._slow_start > settings.stall_fraction * max(t, 1.0):
            self._slow_steps, self._slow_start = 0, t
        elif self._slow_steps >= settings.stall_steps:
            raise SimulationError(
                f"IDA stalled near t = {t:.6g}: {self._slow_steps} steps advanced t by "
                f"{t - self._slow_start:.3g}",
                status="stalled",
                time=t,
            )
        self.t, self.y = t, y

    def interpolate(self, t_out: float) -> np.ndarray:
        """The state at ``t_out`` (within the last step), without a new step."""
        if t_out == self.t:
            return self.y
        result = self.solver.step(t_out, method="normal")
        if not result.success:
            raise SimulationError(
                f"IDA could not interpolate to t = {t_out:.6g}: {result.message}",
                status="solver_failure",
                time=self.t,
            )
        return np.ravel(result.y)

    def _check_physical(self, t: float, y: np.ndarray) -> None:
        bad = positivity_violation(self.dae, y)
        if bad is not None:
            name, node = bad
            x = float(self.dae.nodes(t)[node])
            raise SimulationError(
                f"{name} left its physical range at t = {t:.6g}, x = {x:.6g} "
                f"(node {node}): h > 0 and 0 < phi < 1 are required",
                status="positivity",
                time=t,
                position=x,
            )
