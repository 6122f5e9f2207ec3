"""Steady states computed directly: arrested films by Newton on the DAE residual.

An arrested biofilm is a steady state of the semi-discrete model, F(y, y' = 0) = 0
with the same residual and analytic (block-tridiagonal) Jacobian the time
stepper uses (:mod:`osmofilm.solve.dae`, assembled from :mod:`osmofilm.model.pointwise`).  Time
stepping reaches it only after a creep of 1e8-1e9 time units.  The steady
problem has a slow, strongly nonlinear mode (the translation of the contact line
across the cells, rate ~1e-8 / T): on a grid fixed during Newton, Newton converges
only from a state whose front is already within a fraction of a cell of its final
place (s = 1e4, g = 1.3e-6: from the time-stepped state at t = 1e9 in 19
iterations, from the one at t = 1e8, front 22 L short, not at all), even with the
backward-Euler steps of growing length :func:`newton` starts with (a
pseudo-transient continuation).

:func:`arrested_state` therefore makes the front position an unknown
(:func:`pinned_state`, :class:`osmofilm.solve.pinned.PinnedProblem`): the nodes
are those of the moving mesh's band mapping x_i = X_i(c), the band centre c is
solved for with the film height pinned there, and a translation of the front is
a change of c.  From the run to t = 1e8 it converges in 4 iterations.

Passive films (g = 0) conserve int Psi: the steady problem then has a
one-parameter family of solutions (the total biomass), and one biomass equation
is replaced by int Psi = int Psi(guess) (on the guess's grid, :func:`newton`).
Units: heights in h_a, lengths in L.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import fields as dataclass_fields

import numpy as np
import scipy.sparse as sp
import xarray as xr
from scipy.interpolate import CubicSpline

from ..defaults import COARSEST_FRONT_SPACING, FRONT_SPACING_SLACK
from ..io.checkpoint import read_state
from ..io.results import build_dataset
from ..model.grid import Grid
from ..model.initial import State
from ..model.parameters import Parameters
from ..model.pointwise import first_unphysical
from ..model.spec import DEFAULT_MODEL, checked_parameters
from ..run.config import Domain, MeshSettings
from ..run.driver import simulate
from ..run.front import front_position, front_spacing
from ..solve.dae import FilmDAE
from ..solve.linear import factorize
from ..solve.mesh import BandMapping
from ..solve.pinned import (
    BorderedNewtonError,
    BorderedResult,
    PinnedProblem,
    bordered_newton,
    eigenvalue_error,
    growth_rates,
    row_scales,
)
from ..solve.regrid import transfer

__all__ = [
    "arrested_state",
    "steady_dataset",
    "pinned_state",
    "pin_level",
    "smooth_transfer",
    "band_mapping_of",
    "METHODS",
    "SteadyStateError",
    "NewtonResult",
    "newton",
    "stability",
    "STABILITY_HORIZON",
    "StabilityVerdict",
    "judge_stability",
    "pinned_stability",
    "fixed_stability",
    "mass_matrix",
]


class SteadyStateError(RuntimeError):
    """Newton did not converge; ``state`` is the last iterate, ``residual`` its norm.

    Parameters
    ----------
    message : str
        What failed, with the residual norm reached.
    state : numpy.ndarray, shape (NEQ,), optional
        The last (physical) iterate, laid out as the DAE's ``y``.
    residual : float
        Its scaled residual norm (see :func:`newton`).

    Attributes
    ----------
    state : numpy.ndarray, shape (NEQ,) or None
        As given.
    residual : float
        As given (NaN if unknown).

    Examples
    --------
    Three Newton iterations are not enough from a fresh drop:

    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params, h0max=10.0))
    >>> from osmofilm.run.steady import SteadyStateError, newton
    >>> try:
    ...     newton(dae, y0, conserve_biomass=True, max_iter=3)
    ... except SteadyStateError as exc:
    ...     print(exc.residual > 1e-3, exc.state.shape == y0.shape)
    ...     print(str(exc)[:50])
    True True
    steady solver did not converge in 3 Newton iterati
    """

    def __init__(self, message: str, state=None, residual: float = math.nan):
        super().__init__(message)
        self.state, self.residual = state, residual


@dataclass(frozen=True)
class NewtonResult:
    """y, its scaled residual norm, the iterations taken and the norm after each.

    Returned by :func:`newton`.

    Attributes
    ----------
    y : numpy.ndarray, shape (NEQ,)
        The steady state, laid out as the DAE's ``y`` (see :mod:`osmofilm.solve.dae`;
        read it with ``dae.fields(0.0, y)``).
    residual : float
        Its scaled residual norm (1: the rates would change the state by its own
        size over 1e9 T).
    iterations : int
        Newton iterations taken in all (of every backward-Euler step).
    history : tuple of float
        The scaled residual norm of the initial iterate and after every accepted
        backward-Euler step.

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params, h0max=10.0))
    >>> from osmofilm.run.steady import newton
    >>> result = newton(dae, y0, conserve_biomass=True)
    >>> result.y.shape == y0.shape, result.residual < 1e-3
    (True, True)
    >>> result.history[0] > 1.0 > 1e-3 > result.history[-1] == result.residual
    True
    """

    y: np.ndarray
    residual: float
    iterations: int
    history: tuple


def _scaled_residual(dae: FilmDAE, y: np.ndarray, res: np.ndarray) -> float:
    """max_i |F_i| / scale_i (see :func:`osmofilm.solve.pinned.row_scales`)."""
    return float(np.max(np.abs(res) / row_scales(dae, y)))


def newton(
    dae: FilmDAE,
    y0: np.ndarray,
    tol: float = 1e-3,
    max_iter: int = 200,
    conserve_biomass: bool = False,
    pseudo_step: float = 1e6,
) -> NewtonResult:
    """Solve F(y, 0) = 0: implicit Euler steps of growing length, then Newton.

    A near-arrested front has a slow mode (its translation, with a rate of order
    1e-8 / T): plain Newton from a state that still creeps takes a step of tens of
    L along it, and a linear step that long leaves the physical range.  So each
    outer iteration is a backward-Euler step of length dtau of the model's own
    dynamics, M (y - y_k)/dtau + F(y, 0) = 0, solved by Newton with the analytic
    Jacobian J + M/dtau (M = dF/dy', see :func:`mass_matrix`); dtau starts at
    ``pseudo_step`` (units of T), grows 4x after every converged step and is cut
    4x after a failed one.  Once dtau is far beyond the slowest time scale this
    is Newton's method on F(y, 0) = 0 itself.

    ``tol`` bounds the scaled residual max_i ``|F_i|`` / scale_i (1 means the rates
    change the state by its own size over 1e9 T: the scale of a differential row
    is (``|y_i|`` + 1) 1e-9, that of an algebraic row the largest ``|p|`` plus the
    largest ``|mu_Psi|``).  With ``conserve_biomass`` the
    last biomass equation is replaced by sum(V Psi) = sum(V Psi0).  ``max_iter``
    caps the total number of Newton iterations.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The discretised model on a fixed grid, without the exchange variable.
    y0 : numpy.ndarray, shape (NEQ,)
        Initial iterate (e.g. from ``dae.consistent_initial(state)``); h, Psi, xi
        in units of h_a.
    tol : float
        Tolerance on the scaled residual.
    max_iter : int
        Cap on the Newton iterations of all steps together.
    conserve_biomass : bool
        Fix int Psi dx at its value in ``y0`` (needed for g = 0, whose steady
        states form a family parametrised by the biomass).
    pseudo_step : float
        First backward-Euler step length dtau (units of T).

    Returns
    -------
    NewtonResult
        The steady state ``y`` (NEQ,), its scaled residual, the iterations and the
        residual history.

    Raises
    ------
    SteadyStateError
        No convergence within ``max_iter`` iterations, or the backward-Euler
        steps fail down to dtau < 1e-3.
    ValueError
        ``dae`` tracks the exchange.

    Examples
    --------
    The equilibrium of a passive drop on a nearly rigid substrate, straight from
    the initial parabola (biomass conserved; no time stepping):

    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params, h0max=10.0))
    >>> from osmofilm.run.steady import newton
    >>> result = newton(dae, y0, conserve_biomass=True)
    >>> result.residual < 1e-3, result.iterations < 200
    (True, True)
    >>> fields = dae.fields(0.0, result.y)
    >>> float(np.ptp(fields["pressure"])) < 1e-6  # equilibrium: uniform pressure
    True
    >>> biomass = grid.integrate(fields["psi"]), grid.integrate(dae.fields(0.0, y0)["psi"])
    >>> bool(abs(biomass[0] - biomass[1]) < 1e-9)
    True
    >>> 8.5 < float(fields["h"].max()) < 9.5  # the drop lost solvent to the substrate
    True
    """
    if dae.track_exchange:
        raise ValueError("steady states are computed without the exchange variable")
    n, N = dae.nvar, dae.grid.size
    PSI = dae.layout.index["psi"]
    zero = np.zeros(dae.size)
    row = (N - 1) * n + dae.layout.row["psi"]
    volumes = dae.grid.volumes
    target = float(y0[PSI::n] @ volumes)
    mass = mass_matrix(dae, y0)
    if conserve_biomass:
        mass = sp.diags(np.where(np.arange(dae.size) == row, 0.0, 1.0)) @ mass
    columns = np.arange(PSI, dae.size, n)
    # Newton converges when each update is below the error weights IDA would use with
    # rtol = 1e-8: 1e-10 absolute on h, Psi, xi and 1e-6 on the potentials.
    floor = np.full(dae.size, 1e-10)
    floor[dae.algebraic_indices] = 1e-6

    def residual(y):
        res = np.empty(dae.size)
        dae.residual(0.0, y, zero, res)
        if conserve_biomass:
            res[row] = (y[PSI::n] @ volumes - target) * 1e-6
        return res

    def physical(y):
        return dae.first_unphysical(y) is None

    y = y0.copy()
    norm = _scaled_residual(dae, y, residual(y))
    history = [norm]
    dtau, iterations = float(pseudo_step), 0
    while iterations < max_iter:
        if norm < tol:
            return NewtonResult(y, norm, iterations, tuple(history))
        # One backward-Euler step of length dtau, solved by Newton.
        x, converged = y.copy(), False
        for _ in range(10):
            iterations += 1
            g = residual(x) + mass @ (x - y) / dtau
            jac = dae.jacobian_matrix(x, 1.0 / dtau)
            if conserve_biomass:
                jac = jac.tolil()
                jac[row, :] = 0.0
                jac[row, columns] = volumes * 1e-6
            step = factorize(jac).solve(-g)
            x = x + step
            if not (np.all(np.isfinite(x)) and physical(x)):
                break
            if np.max(np.abs(step) / (1e-8 * np.abs(x) + floor)) < 1.0:
                converged = True
                break
        if converged:
            y = x
            norm = _scaled_residual(dae, y, residual(y))
            history.append(norm)
            dtau *= 4.0
        else:
            dtau *= 0.25
            if dtau < 1e-3:
                raise SteadyStateError(
                    f"steady solver stalled: backward-Euler steps fail "
                    f"down to dtau = {dtau:.3g}; scaled residual "
                    f"{norm:.3g}",
                    y,
                    norm,
                )
    if norm < tol:
        return NewtonResult(y, norm, iterations, tuple(history))
    raise SteadyStateError(
        f"steady solver did not converge in {max_iter} Newton iterations: "
        f"scaled residual {norm:.3g} (tolerance {tol:g})",
        y,
        norm,
    )


def _guess(params: Parameters, t_guess: float, mesh: str, domain: Domain | None, model=None):
    return simulate(
        params, t_guess, times=[t_guess / 100, t_guess], mesh=mesh, domain=domain, model=model
    )


def _model_of(params, model, result=None) -> str:
    """The model of a steady solve: ``model``, else the model of the result it starts from
    (``result.attrs['model']``; files before 0.3: the paper's), checked against the
    class of ``params``."""
    recorded = None if result is None else str(result.attrs.get("model", DEFAULT_MODEL))
    if model is None:
        model = recorded or DEFAULT_MODEL
    elif recorded is not None and recorded != model:
        raise ValueError(f"model={model!r}, but the guess is a run of model {recorded!r}")
    checked_parameters(params, model)
    return model


#: Values of ``arrested_state(method=...)``.
METHODS = ("auto", "pinned", "fixed")


def band_mapping_of(grid: Grid, settings: MeshSettings | None = None) -> BandMapping:
    """The band mapping a pinned steady solve places its nodes with.

    The moving mesh's own map if ``grid`` is one of its meshes (``settings['kind']
    == 'moving'``), otherwise that of ``settings`` (default ``MeshSettings('moving')``)
    on the grid's length.

    Examples
    --------
    >>> from osmofilm.run.steady import band_mapping_of
    >>> mapping = band_mapping_of(osmofilm.refined_grid(500.0))
    >>> mapping.length, mapping.far_field, mapping.fine_spacing
    (500.0, 'stretch', 0.125)
    """
    recorded = dict(grid.settings)
    if settings is None and recorded.get("kind") == "moving":
        names = [f.name for f in dataclass_fields(BandMapping)]
        values = {k: v for k, v in recorded.items() if k in names}
        return BandMapping(
            **{k: (str(v) if k == "far_field" else float(v)) for k, v in values.items()}
        )
    settings = settings or MeshSettings("moving")
    layout = settings.layout()
    return BandMapping(
        length=grid.length,
        fine_spacing=layout.fine_spacing,
        band=layout.band,
        max_spacing=layout.max_spacing,
        growth=layout.growth,
        behind_spacing=max(layout.behind_spacing, layout.max_spacing),
        far_field=settings.far_field,
    )


def pin_level(x: np.ndarray, h: np.ndarray) -> tuple[float, float]:
    """(level, crossing): the height pinned at the band centre, and where h falls through it.

    The level is h at the front (the inflection, :func:`osmofilm.run.front.front_position`),
    kept within 2 % and 50 % of the way from the adsorption layer to h_max, so
    that it sits on the steep edge of the film (on a rounded arrested cap the
    half height lies tens of L behind the contact line); the crossing is the
    outermost one, linearly interpolated (units of h_a and L).

    Raises
    ------
    ValueError
        No film (h_max < 1.5).

    Examples
    --------
    >>> from osmofilm.run.steady import pin_level
    >>> x = np.linspace(0.0, 300.0, 1201)
    >>> h = 1.0 + 9.5 * (1.0 - np.tanh((x - 120.0) / 3.0))
    >>> level, crossing = pin_level(x, h)
    >>> round(level, 3), round(crossing, 3)
    (10.5, 120.0)
    """
    x, h = np.asarray(x, float), np.asarray(h, float)
    front = front_position(x, h)
    if not math.isfinite(front):
        raise ValueError("no film to pin (h_max < 1.5)")
    top = float(h.max())
    level = float(np.interp(front, x, h))
    level = min(max(level, 1.0 + 0.02 * (top - 1.0)), 1.0 + 0.5 * (top - 1.0))
    i = int(np.flatnonzero(h >= level)[-1])
    if i == h.size - 1:
        raise ValueError("the film reaches the end of the domain: no front to pin")
    crossing = x[i] + (level - h[i]) * (x[i + 1] - x[i]) / (h[i + 1] - h[i])
    return level, float(crossing)


def smooth_transfer(old: Grid, new: Grid, state: State) -> State:
    """(h, Psi, xi) moved from ``old`` to ``new`` by cubic splines (or unchanged if the
    nodes agree).

    A steady solve starts from the pressure p = f_w'(h) - (h + xi)_xx of the moved
    state: linear interpolation onto finer nodes leaves kinks whose curvature
    makes the scaled residual ~4e8 and Newton diverge, a cubic spline (C2) keeps
    it near that of the guess on its own grid.  Where the spline leaves the
    physical range (overshoot at the foot of the front) the conservative linear
    :func:`osmofilm.solve.regrid.transfer` is used instead.

    Examples
    --------
    >>> from osmofilm.run.steady import smooth_transfer
    >>> coarse, fine = osmofilm.refined_grid(200.0), osmofilm.refined_grid(200.0, fine_spacing=0.1)
    >>> moved = smooth_transfer(coarse, fine, osmofilm.parabolic_drop(coarse))
    >>> moved.h.shape == fine.nodes.shape, bool(moved.h.min() > 0)
    (True, True)
    """
    if old.size == new.size and np.allclose(old.nodes, new.nodes, rtol=0.0, atol=1e-12):
        return state
    h, psi, xi = (CubicSpline(old.nodes, u)(new.nodes) for u in (state.h, state.psi, state.xi))
    if first_unphysical({"h": h, "psi": psi}) is not None:
        return transfer(old, new, state)
    return State(h, psi, xi)


def pinned_state(
    params: Parameters,
    grid: Grid,
    state: State,
    mapping: BandMapping,
    tol: float = 1e-3,
    max_iter: int = 200,
    pseudo_step: float = math.inf,
    model: str = DEFAULT_MODEL,
) -> tuple[PinnedProblem, BorderedResult]:
    """Newton on the pinned problem (:class:`osmofilm.solve.pinned.PinnedProblem`) from
    ``state`` on ``grid``: the band is centred on the crossing of :func:`pin_level`,
    the state moved onto the mapped nodes conservatively
    (:func:`smooth_transfer`), then solved with the centre c free.

    Returns
    -------
    (problem, result)
        The problem (its ``dae(c)`` is the fixed-grid DAE at the solution) and the
        :class:`~osmofilm.solve.pinned.BorderedResult` (``z = (y, c)``).

    Raises
    ------
    SteadyStateError
        Newton failed (with the last iterate's state and residual norm).

    Examples
    --------
    A film that swells towards its arrest (s = 1e6, g = 1.3e-6), from a state at
    t = 1e6 on a short domain:

    >>> from osmofilm.run.steady import band_mapping_of, pinned_state
    >>> from osmofilm.model.initial import State
    >>> params = osmofilm.Parameters(softness=1e6, growth_rate=1.3e-6)
    >>> run = osmofilm.simulate(params, 1e6, times=[1e6], mesh="moving",
    ...                         domain=osmofilm.Domain(600.0))
    >>> from osmofilm.io.checkpoint import read_state
    >>> last = read_state(run)
    >>> state = State(last.fields["h"], last.fields["psi"], last.fields["xi"])
    >>> problem, result = pinned_state(params, last.grid, state, band_mapping_of(last.grid))
    >>> result.residual < 1e-3, problem.centre(result.z) > 50.0
    (True, True)
    """
    level, crossing = pin_level(grid.nodes, state.h)
    if grid.settings.get("kind") == "moving" and mapping == band_mapping_of(grid):
        cells = grid.size - 1  # the guess's own map and cells: no change of resolution
    else:
        cells = mapping.cells(crossing) if mapping.stretch else mapping.cells()
    problem = PinnedProblem(params, mapping, cells, level, geometry=grid.geometry, model=model)
    start = problem.grid(crossing)
    y0, _ = problem.dae(crossing).consistent_initial(smooth_transfer(grid, start, state))
    try:
        result = bordered_newton(
            problem, problem.pack(y0, crossing), tol=tol, max_iter=max_iter, pseudo_step=pseudo_step
        )
    except BorderedNewtonError as exc:
        raise SteadyStateError(
            f"pinned steady solver failed: {exc}",
            None if exc.z is None else problem.state(exc.z),
            exc.residual,
        ) from exc
    return problem, result


def arrested_state(
    params: Parameters,
    guess: xr.Dataset | None = None,
    *,
    t_guess: float = 1e8,
    tol: float = 1e-3,
    max_iter: int = 200,
    mesh: str = "moving",
    domain: Domain | None = None,
    method: str = "auto",
    mapping: BandMapping | None = None,
    model: str | None = None,
) -> xr.Dataset:
    """The arrested (steady) film of ``params``: the front position is an unknown.

    ``method='pinned'``: the steady equations F(y, 0) = 0 are solved on the nodes
    x_i = X_i(c) of the moving mesh's band mapping with the band centre c as an
    extra unknown and the pinning equation h(c) = level (h at the guess's front,
    :func:`pin_level`), by Newton's method on the bordered sparse system
    (:mod:`osmofilm.solve.pinned`).  Newton moves the refined band with the
    contact line, so a guess whose front is still tens of L short of its arrest
    converges (s = 1e4, g = 1.3e-6 from the default run to t = 1e8: 4 iterations).
    ``method='fixed'``: Newton with a pseudo-transient continuation on the guess's
    own grid (:func:`newton`; osmofilm 0.2's solver, which needs a front within a
    fraction of a cell of its final place).  ``'auto'`` (the default): 'pinned'
    for g > 0, and 'fixed' if the pinned solve fails; 'fixed' for g = 0 (a
    passive drop's steady states are a family in the biomass, held at the
    guess's).

    Parameters
    ----------
    params : Parameters
        Model parameters.
    guess : Dataset, optional
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` (its
        last computational state is the initial iterate); default: a run to
        ``t_guess``.
    t_guess : float
        Length of the default guess run (units of T).
    tol, max_iter :
        Newton tolerance on the scaled residual (see :func:`newton`) and iteration cap.
    mesh : {'moving', 'regrid'}
        Mesh of the default guess run.
    domain : Domain, optional
        Domain (length and geometry) of the default guess run (default
        ``Domain()``, planar on [0, 2000]); ``Domain(1500.0, 'radial')`` for a round
        colony.  Not allowed with ``guess`` (whose grid decides).
    method : {'auto', 'pinned', 'fixed'}
        As above.
    mapping : osmofilm.solve.mesh.BandMapping, optional
        'pinned': the node map (default :func:`band_mapping_of` the guess's grid:
        its own map on a moving mesh, else ``MeshSettings('moving')``'s).
    model : str, optional
        The model (default: the guess's, ``attrs['model']``, else the paper's);
        ``params`` must be of its parameter class.  The result records it.

    Returns
    -------
    xarray.Dataset
        One time (``time = inf``) shaped like a simulation result, so that
        :func:`osmofilm.observables <osmofilm.study.analysis.observables>` works on it: dims
        (time: 1, x: N) with ``x`` the nodes of the solve (units of L: the guess's
        grid for 'fixed', X(c) for 'pinned'); profiles ``h``, ``psi``, ``xi`` (h_a),
        ``phi``, ``pressure``, ``chemical_potential``, ``osmotic_flux``, ``growth``
        over (time, x) and ``volume``, ``biomass``, ``free_energy``,
        ``grand_potential`` over (time,), in the units of :func:`osmofilm.simulate
        <osmofilm.run.driver.simulate>` (no ``tracked_front``, ``regrid_*`` or
        ``checkpoint_*``: it cannot be resumed).  Attributes ``status = 'steady'``,
        ``kind = 'arrested_state'``, ``param_*``, ``grid_*``, ``steady_method``,
        ``steady_residual`` (scaled residual norm), ``steady_iterations``,
        ``steady_guess_time`` (units of T), ``steady_centre`` and
        ``steady_level`` ('pinned': the band centre, units of L, and the height
        pinned there, h_a), and the stability (:class:`StabilityVerdict`,
        'pinned': :func:`pinned_stability`, 'fixed': :func:`fixed_stability`):
        ``steady_leading_growth_rate`` (units of 1/T), ``steady_stability``
        ('stable', 'unstable' or 'marginal': ``|rate|`` not above the scale),
        ``steady_stability_scale`` = max(1 / horizon, discretisation, round-off)
        (1/T) with its terms ``steady_stability_horizon`` (T, default
        :data:`STABILITY_HORIZON`), ``steady_stability_discretisation`` and
        ``steady_stability_round_off`` (1/T), ``steady_growth_rate_fixed_grid``
        (1/T) and ``steady_stable`` (1 for 'stable', 0 otherwise).

    Raises
    ------
    SteadyStateError
        Newton failed; the message gives the residual norm reached.
    ValueError
        ``params`` is not a Parameters, ``guess`` has no checkpoint state, both
        ``guess`` and ``domain`` are given, an unknown ``method``, 'pinned'
        for g = 0 or a guess without a film, or a guess whose grid is coarser
        at the front than :data:`~osmofilm.defaults.COARSEST_FRONT_SPACING`
        (0.5 L: the front of the run sticks to the cells, so the guess is pinned,
        not arrested).

    Examples
    --------
    A passive drop (g = 0) on a nearly rigid substrate, run briefly on a small
    grid and then solved for its equilibrium:

    >>> from osmofilm.run.steady import arrested_state
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> run = osmofilm.simulate(params, t_end=1e4,
    ...                         initial=osmofilm.parabolic_drop(grid, params, h0max=10.0),
    ...                         times=[1e4], mesh="fixed")
    >>> steady = arrested_state(params, guess=run)
    >>> steady.attrs["status"], steady.sizes["time"], steady.sizes["x"] == grid.size
    ('steady', 1, True)
    >>> steady.attrs["steady_residual"] < 1e-3, steady.attrs["steady_stable"]
    (True, 1)
    >>> steady.attrs["steady_stability"], steady.attrs["steady_stability_scale"]
    ('stable', 1e-10)
    >>> steady.attrs["steady_method"]
    'fixed'
    >>> float(abs(steady.osmotic_flux).max()) < 1e-10  # no exchange with the substrate
    True
    >>> r_run = float(osmofilm.observables(run).front_position[-1])
    >>> r_steady = float(osmofilm.observables(steady).front_position[0])
    >>> r_steady < r_run  # the front still recedes at t = 1e4
    True

    The same drop as a cap of revolution (a round drop; the grid's geometry decides).
    From this early state the pseudo-transient continuation follows a slow mode of
    the round drop for about 230 Newton iterations (the planar drop needs 37), more
    than the default cap:

    >>> disc = grid.with_geometry("radial")
    >>> run = osmofilm.simulate(params, t_end=1e4,
    ...                         initial=osmofilm.parabolic_drop(disc, params, h0max=10.0),
    ...                         times=[1e4], mesh="fixed")
    >>> round_drop = arrested_state(params, guess=run, max_iter=400)
    >>> round_drop.attrs["grid_geometry"], round_drop.attrs["steady_stable"]
    ('radial', 1)
    """
    model = _model_of(params, model, guess if isinstance(guess, xr.Dataset) else None)
    if domain is not None and not isinstance(domain, Domain):
        raise ValueError(f"domain must be an osmofilm.Domain, got {type(domain).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if method == "pinned" and params.growth_rate == 0.0:
        raise ValueError("method='pinned' needs g > 0 (passive drops: method='fixed')")
    if mapping is not None and not isinstance(mapping, BandMapping):
        raise ValueError(f"mapping must be a BandMapping, got {type(mapping).__name__}")
    if guess is not None and not (isinstance(guess, xr.Dataset) and "checkpoint_h" in guess):
        raise ValueError("guess must be a result of osmofilm.simulate (with its checkpoint state)")
    if guess is None:
        guess = _guess(params, float(t_guess), mesh, domain, model)
    elif domain is not None:
        raise ValueError("give either guess or domain: the guess's grid decides the domain")
    if not isinstance(guess, xr.Dataset) or "checkpoint_h" not in guess:
        raise ValueError("guess must be a result of osmofilm.simulate (with its checkpoint state)")
    state = read_state(guess)
    fields0 = State(state.fields["h"], state.fields["psi"], state.fields["xi"])
    coarse = _coarse_front(state.grid, fields0.h)
    if coarse is not None:
        raise ValueError(coarse)
    extra = {}
    result, pinned_failure = None, None
    if method == "pinned" or (method == "auto" and params.growth_rate > 0.0):
        try:
            problem, solved = pinned_state(
                params,
                state.grid,
                fields0,
                mapping or band_mapping_of(state.grid),
                tol=tol,
                max_iter=max_iter,
                model=model,
            )
        except (SteadyStateError, ValueError) as exc:
            if method == "pinned":
                raise
            pinned_failure = exc
        else:
            centre = problem.centre(solved.z)
            dae = problem.dae(centre)
            grid = dae.grid
            result = NewtonResult(
                problem.state(solved.z), solved.residual, solved.iterations, solved.history
            )
            extra = {"method": "pinned", "centre": centre, "level": problem.level}
    if result is None:
        grid = Grid(
            state.grid.nodes,
            settings=dict(state.grid.settings, kind="steady"),
            geometry=state.grid.geometry,
        )
        dae = FilmDAE(params, grid, model=model)
        y0, _ = dae.consistent_initial(fields0)
        try:
            result = newton(
                dae, y0, tol=tol, max_iter=max_iter, conserve_biomass=params.growth_rate == 0.0
            )
        except SteadyStateError as exc:
            if pinned_failure is None:
                raise
            # Both failed: say so (a spreading film has no arrested state nearby).
            raise SteadyStateError(
                f"no arrested state found: {pinned_failure}; then the fixed grid: {exc}",
                exc.state,
                exc.residual,
            ) from exc
        extra = {"method": "fixed"}
    if extra["method"] == "pinned":
        verdict = pinned_stability(problem, solved.z)
    else:
        verdict = fixed_stability(dae, result.y)
    steady = {
        **extra,
        "residual": result.residual,
        "iterations": result.iterations,
        "guess_time": float(state.time),
        **verdict.as_attrs(),
    }
    return steady_dataset(dae, result.y, steady)


def steady_dataset(dae: FilmDAE, y: np.ndarray, steady: dict) -> xr.Dataset:
    """The Dataset of :func:`arrested_state` for the steady state ``y`` of ``dae``.

    One time (``time = inf``) on ``dae.grid``, the profiles and integrals of
    ``dae.fields(0.0, y)``, ``status = 'steady'``, ``kind = 'arrested_state'``,
    the ``grid_*`` and ``param_*`` attributes, and ``steady`` as the ``steady_*``
    attributes (whatever the solver records: method, residual, the verdict's
    :meth:`StabilityVerdict.as_attrs`, ...).  Shared by :func:`arrested_state` and
    :func:`osmofilm.run.branches.arrested_states`, so that their results agree
    variable for variable.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The discretised model on the nodes of the solve (units of L).
    y : numpy.ndarray, shape (NEQ,)
        The steady state, laid out as the DAE's ``y``.
    steady : dict
        The ``steady_*`` attributes without the prefix.

    Returns
    -------
    xarray.Dataset
        Dims (time: 1, x: N), as :func:`arrested_state` describes.

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.run.steady import steady_dataset
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(osmofilm.Parameters(), grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, h0max=10.0))
    >>> ds = steady_dataset(dae, y, {"method": "fixed", "residual": 1.0})
    >>> ds.attrs["kind"], ds.attrs["steady_method"], ds.sizes["time"]
    ('arrested_state', 'fixed', 1)
    """
    grid = dae.grid
    fields = {k: v[None, :] for k, v in dae.fields(0.0, y).items() if k != "x"}
    attrs = {
        "status": "steady",
        "kind": "arrested_state",
        "model": dae.model,
        "steady": dict(steady),
        "grid": dict(grid.settings, nodes=grid.size, geometry=grid.geometry),
    }
    return build_dataset(grid, np.array([np.inf]), fields, dae.params, attrs)


def _coarse_front(grid: Grid, h: np.ndarray) -> str | None:
    """Why a steady solve on ``grid`` cannot be trusted (one line), or None.

    On cells coarser than :data:`~osmofilm.defaults.COARSEST_FRONT_SPACING` at the
    front the contact line sticks to the nodes: the guess's front is where the
    coarse run pinned it, and Newton on that grid accepts it as arrested (from a
    drop on 4 L cells at s = 1e4, g = 1.3e-6: 'stable' at x = 40.5 after 0
    iterations, where the arrested front is at 380.8).
    """
    front, spacing = front_spacing(grid.nodes, h)
    # The pinned solve lays out its own, fine nodes, but from a pinned guess it finds
    # no arrested state (200 iterations) or, falling back to the guess's grid, the
    # pinned one: refused for every method.
    if not spacing > COARSEST_FRONT_SPACING * FRONT_SPACING_SLACK:  # False without a film
        return None
    return (
        f"the guess's grid has spacing {spacing:.3g} L at its front (x = {front:.6g}), "
        f"coarser than the {COARSEST_FRONT_SPACING:g} L a steady solve needs there (the "
        f"front sticks to coarser cells, so the guess is pinned, not arrested): compute "
        f"the guess on a finer grid, e.g. with simulate(..., mesh='regrid'), which "
        f"refines it around the front"
    )


def mass_matrix(dae: FilmDAE, y: np.ndarray) -> sp.csc_matrix:
    """M = dF/dy': 1 where a differential equation meets its unknown (the rows and
    columns are interleaved in different orders, so M is not diagonal).

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The discretised model.
    y : numpy.ndarray, shape (NEQ,)
        A state (M does not depend on it on a fixed grid).

    Returns
    -------
    scipy.sparse.csc_matrix, shape (NEQ, NEQ)
        Ones at (equation, unknown) of h, Psi and xi (and the exchange) at every
        node, zero rows for the algebraic p and mu_Psi.

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params, h0max=10.0))
    >>> from osmofilm.run.steady import mass_matrix
    >>> M = mass_matrix(dae, y0)
    >>> M.shape == (5 * grid.size, 5 * grid.size), int(M.count_nonzero()) == 3 * grid.size
    (True, True)
    >>> float(M.sum()) == 3 * grid.size
    True
    """
    return sp.csc_matrix(dae.jacobian_matrix(y, 1.0) - dae.jacobian_matrix(y, 0.0))


def stability(dae: FilmDAE, y: np.ndarray, count: int = 6, shift: float = 1e-6) -> float:
    """Leading growth rate (units of 1/T) of perturbations of the steady state y: the
    largest real part of the eigenvalues sigma of M v' = -J v, i.e. of
    J v = -sigma M v with M = dF/dy' (zero on the algebraic rows).

    Shift-invert: (J + shift M)^-1 M v = v / (shift - sigma), whose largest
    eigenvalues are the ``count`` sigma nearest ``shift``: the slow, decisive modes
    (for an arrested front the translation of the contact line).  The shift keeps
    the factorised matrix regular when J is singular (g = 0: the conserved biomass
    gives sigma = 0, which is skipped).  < 0 means linearly stable.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The discretised model.
    y : numpy.ndarray, shape (NEQ,)
        The steady state (e.g. ``newton(dae, y0).y``).
    count : int
        Eigenvalues computed (those nearest ``shift``).
    shift : float
        Shift of the shift-invert (units of 1/T).

    Returns
    -------
    float
        The largest real part of the computed sigma (units of 1/T).

    Examples
    --------
    The equilibrium drop of :func:`newton` is stable; its slowest mode decays
    at a rate of order 1e-8 / T:

    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params, h0max=10.0))
    >>> from osmofilm.run.steady import newton, stability
    >>> y = newton(dae, y0, conserve_biomass=True).y
    >>> sigma = stability(dae, y)
    >>> -1e-6 < sigma < 0
    True
    """
    return float(_leading(dae, y, count, shift).real)


def _leading(dae: FilmDAE, y: np.ndarray, count: int = 6, shift: float = 1e-6) -> complex:
    """The eigenvalue of largest real part of :func:`stability` (complex)."""
    sigma = growth_rates(dae.jacobian_matrix(y, 0.0), mass_matrix(dae, y), count, shift)
    if dae.params.growth_rate == 0.0:
        sigma = sigma[np.abs(sigma) > 1e-6 * shift]
    return complex(sigma[np.argmax(sigma.real)])


#: The time horizon of a stability verdict (units of T): the longest runs the package's
#: checks make (integrations to 1e9-1e10; a passive drop loses its biomass on 1e10).  A
#: mode growing or decaying at ``|sigma|`` < 1 / horizon changes by less than a factor
#: e within it, so no run to that time tells its sign.
STABILITY_HORIZON = 1e10


@dataclass(frozen=True)
class StabilityVerdict:
    """The leading growth rate of a steady state and what it is judged against.

    ``verdict`` is 'stable' if ``rate < -scale``, 'unstable' if ``rate > scale``
    and 'marginal' in between (the sign is not resolved), with

        scale = max(1 / horizon, discretisation, round_off)

    (units of 1/T): the rate the time horizon resolves, the disagreement of two
    consistent discretisations of the same linearisation, and what round-off
    leaves of the eigenvalue (:func:`osmofilm.solve.pinned.eigenvalue_error`).
    See :func:`pinned_stability` and :func:`fixed_stability`.

    Attributes
    ----------
    rate : float
        The leading growth rate (largest real part, units of 1/T).
    scale : float
        As above (units of 1/T).
    verdict : {'stable', 'unstable', 'marginal'}
        As above.
    horizon : float
        The time horizon (units of T).
    discretisation : float
        ``|rate - fixed_grid_rate|`` (NaN where only one discretisation exists).
    round_off : float
        The round-off bound of ``rate`` (units of 1/T).
    fixed_grid_rate : float
        The leading rate of the fixed-grid pencil on the same nodes (units of 1/T).

    Examples
    --------
    >>> from osmofilm.run.steady import judge_stability
    >>> judge_stability(-1.5e-8).verdict, judge_stability(4e-11).verdict
    ('stable', 'marginal')
    >>> judge_stability(4e-10).stable, judge_stability(-5e-10, discretisation=7e-10).verdict
    (0, 'marginal')
    """

    rate: float
    scale: float
    verdict: str
    horizon: float = STABILITY_HORIZON
    discretisation: float = math.nan
    round_off: float = 0.0
    fixed_grid_rate: float = math.nan

    @property
    def stable(self) -> int:
        """1 for a 'stable' verdict, 0 for 'unstable' or 'marginal'."""
        return int(self.verdict == "stable")

    def as_attrs(self) -> dict:
        """The ``steady_*`` attributes of :func:`arrested_state` (without the prefix)."""
        return {
            "leading_growth_rate": self.rate,
            "stable": self.stable,
            "stability": self.verdict,
            "stability_scale": self.scale,
            "stability_horizon": self.horizon,
            "stability_discretisation": self.discretisation,
            "stability_round_off": self.round_off,
            "growth_rate_fixed_grid": self.fixed_grid_rate,
        }


def judge_stability(
    rate: float,
    horizon: float = STABILITY_HORIZON,
    discretisation: float = math.nan,
    round_off: float = 0.0,
    fixed_grid_rate: float = math.nan,
) -> StabilityVerdict:
    """The verdict on a leading growth rate (see :class:`StabilityVerdict`).

    Parameters
    ----------
    rate : float
        The leading growth rate (units of 1/T).
    horizon : float
        Time horizon (units of T, > 0; default :data:`STABILITY_HORIZON`).
    discretisation, round_off : float
        The other two terms of the scale (units of 1/T; NaN: not known, not counted).
    fixed_grid_rate : float
        Recorded as given.

    Returns
    -------
    StabilityVerdict

    Examples
    --------
    >>> from osmofilm.run.steady import judge_stability
    >>> v = judge_stability(-3e-10, horizon=1e9)
    >>> v.verdict, v.scale
    ('marginal', 1e-09)
    """
    if not horizon > 0:
        raise ValueError(f"horizon must be > 0 (units of T), got {horizon!r}")
    terms = [1.0 / float(horizon)] + [
        float(t) for t in (discretisation, round_off) if math.isfinite(float(t))
    ]
    scale = max(terms)
    rate = float(rate)
    if not math.isfinite(rate):
        raise ValueError(f"the growth rate must be finite, got {rate!r}")
    verdict = "stable" if rate < -scale else "unstable" if rate > scale else "marginal"
    return StabilityVerdict(
        rate,
        scale,
        verdict,
        float(horizon),
        float(discretisation),
        float(round_off),
        float(fixed_grid_rate),
    )


def pinned_stability(
    problem: PinnedProblem,
    z: np.ndarray,
    horizon: float = STABILITY_HORIZON,
    count: int = 6,
    shift: float = 1e-6,
) -> StabilityVerdict:
    """Stability of a pinned arrested state, judged against what is resolved.

    The rate is the leading eigenvalue of the pinned problem's own linearisation,
    the nodes following the front (:meth:`PinnedProblem.stability_mass
    <osmofilm.solve.pinned.PinnedProblem.stability_mass>`): it is 0 exactly at
    the folds the continuation finds.  The second discretisation is the
    fixed-grid pencil on the same nodes (:func:`stability`); the two are
    consistent linearisations of one steady state (they differ in how a
    perturbation moves the contact line across the cells), so their difference
    is the discretisation term of the scale (:class:`StabilityVerdict`): a rate
    smaller than it has a sign the discretisation decides.  The round-off term
    is :func:`osmofilm.solve.pinned.eigenvalue_error` of the rate.

    Measured on the arrested branch in g at s = 1e4 (``benchmarks`` default grid,
    fine spacing 0.125): the two pencils differ by 6.6e-11 to 8.2e-11 / T along
    the branch (6.3e-11 at fine spacing 0.0625, 2.3e-8 at 0.25, where the fixed
    grid pins the contact line), round-off 2e-14 / T, so the horizon's 1e-10 / T
    sets the scale; rates -1.5e-8 (g = 1.3e-6), -6.0e-10 (g = 1.41526e-6, just
    before the fold), +4e-11 at the located fold (marginal), +7.0e-10 beyond it.
    The bordered pencil of the Newton solve (c massless) is not used: its rates
    near a fold are spurious (+1.8e-6 / T just before it).  About 0.25 s at 4600
    unknowns.

    Parameters
    ----------
    problem : osmofilm.solve.pinned.PinnedProblem
        The problem.
    z : numpy.ndarray, shape (problem.size,)
        Its solution.
    horizon : float
        Time horizon (units of T).
    count, shift :
        As for :func:`osmofilm.solve.pinned.growth_rates`.

    Returns
    -------
    StabilityVerdict

    Examples
    --------
    See :func:`arrested_state` (its ``steady_stability*`` attributes):

    >>> from osmofilm.run.steady import pinned_stability
    >>> pinned_stability.__name__
    'pinned_stability'
    """
    jac, mass = problem.jacobian(z), problem.stability_mass(z)
    sigma = growth_rates(jac, mass, count, shift)
    lead = complex(sigma[0])
    round_off = eigenvalue_error(jac, mass, lead)
    dae = problem.dae(problem.centre(z))
    fixed = _leading(dae, problem.state(z), count, shift).real
    return judge_stability(lead.real, horizon, abs(lead.real - fixed), round_off, fixed)


def fixed_stability(
    dae: FilmDAE,
    y: np.ndarray,
    horizon: float = STABILITY_HORIZON,
    count: int = 6,
    shift: float = 1e-6,
) -> StabilityVerdict:
    """Stability of a steady state on a fixed grid (:func:`stability`), judged.

    The scale is max(1 / horizon, round-off) (:class:`StabilityVerdict`): a fixed
    grid has no second discretisation on the same nodes to compare with, so the
    discretisation term is NaN (not counted).  A fixed grid coarse at the contact
    line makes the cap look more stable than it is (s = 1e4, g = 1.3e-6 at fine
    spacing 0.25: -3.8e-8 / T against -1.55e-8 / T with the nodes following the
    front), which is why arrested states are solved pinned where they can be.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The discretised model.
    y : numpy.ndarray, shape (NEQ,)
        The steady state.
    horizon, count, shift :
        As for :func:`pinned_stability`.

    Returns
    -------
    StabilityVerdict

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(params, grid)
    >>> y0, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params, h0max=10.0))
    >>> from osmofilm.run.steady import fixed_stability, newton
    >>> verdict = fixed_stability(dae, newton(dae, y0, conserve_biomass=True).y)
    >>> verdict.verdict, verdict.scale
    ('stable', 1e-10)
    """
    lead = _leading(dae, y, count, shift)
    jac, mass = dae.jacobian_matrix(y, 0.0), mass_matrix(dae, y)
    round_off = eigenvalue_error(jac, mass, lead)
    return judge_stability(lead.real, horizon, math.nan, round_off, lead.real)
