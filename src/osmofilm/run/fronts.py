"""Travelling fronts computed directly: the steady problem in the co-moving frame.

A film that spreads at a constant speed v and shape is a steady state in the
coordinate zeta = x - c(t), c' = v.  :func:`travelling_front` solves it with v an
unknown fixed by a pinning (phase) condition, h(zeta_0) = level, on a domain
truncated ``behind`` the front (inside the film, where the biomass has
saturated and the film is a flat plateau) and ``ahead`` of it (the adsorption
layer): :class:`osmofilm.solve.pinned.CoMovingProblem`.  At both ends the
gradients vanish and the film is carried through the end faces at the frame's
speed (out behind, the precursor in ahead), which makes the truncated problem
translation-free; the truncation lengths are checked to leave v unchanged
(tests/run/test_fronts.py).  Units: lengths in L, heights in h_a, speeds in L / T.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.interpolate import CubicSpline

from ..io.checkpoint import read_state
from ..io.results import build_dataset
from ..model.grid import Grid, refined_grid
from ..model.initial import State
from ..model.parameters import Parameters
from ..model.pointwise import first_unphysical
from ..run.driver import simulate
from ..run.front import front_position
from ..run.steady import SteadyStateError, _model_of, judge_stability, pin_level
from ..solve.pinned import (
    BorderedNewtonError,
    CoMovingProblem,
    bordered_newton,
    eigenvalue_error,
    growth_rates,
)

__all__ = [
    "TravellingFront",
    "travelling_front",
    "front_stability",
    "front_guess",
    "capillary_length",
]


@dataclass(frozen=True)
class TravellingFront:
    """A front travelling at constant speed and shape (:func:`travelling_front`).

    Attributes
    ----------
    speed : float
        The front speed v (units of L / T): > 0 spreading, < 0 receding (the edge
        of a semi-infinite film that retreats).
    front : float
        The front position (the inflection, :func:`osmofilm.run.front.front_position`)
        in the co-moving coordinate of ``dataset`` (units of L).
    dataset : xarray.Dataset
        The profile in the co-moving frame, one time (``time = inf``), dims (time: 1,
        x: N), shaped like a result of :func:`osmofilm.simulate
        <osmofilm.run.driver.simulate>` so that :func:`osmofilm.observables
        <osmofilm.study.analysis.observables>` works on it; ``x`` runs from the
        truncated end behind the front (0) to the one ahead (units of L).  Attributes
        ``kind = 'travelling_front'``, ``front_speed`` (L / T), ``front_residual``,
        ``front_iterations``, ``front_behind``, ``front_ahead`` (L), ``front_level``
        (h_a), ``front_pin`` (the pinned node's x, L).
    residual : float
        Scaled residual norm (:func:`osmofilm.solve.pinned.row_scales`).
    iterations : int
        Newton iterations.
    problem : osmofilm.solve.pinned.CoMovingProblem
        The discrete problem (its ``dae`` on the co-moving grid).
    z : numpy.ndarray
        The solution (y, v / speed_scale).
    leading_growth_rate : float
        With ``travelling_front(..., stability=True)``: the largest real part of the
        growth rates of perturbations in the co-moving frame, the translation mode
        removed (:func:`front_stability`; units of 1/T), else NaN.
    stable : int or None
        1 if the verdict is 'stable' (``leading_growth_rate`` below minus the scale
        of :class:`osmofilm.run.steady.StabilityVerdict`), 0 if 'unstable' or
        'marginal', None if not computed; the verdict and its scale are the
        dataset's ``front_stability`` and ``front_stability_scale`` (1/T).

    Examples
    --------
    See :func:`travelling_front`, which returns one:

    >>> from osmofilm.run.fronts import TravellingFront
    >>> [name in TravellingFront.__dataclass_fields__ for name in ("speed", "dataset", "stable")]
    [True, True, True]
    """

    speed: float
    front: float
    dataset: xr.Dataset
    residual: float
    iterations: int
    problem: CoMovingProblem
    z: np.ndarray
    leading_growth_rate: float = math.nan
    stable: int | None = None


def _guess_run(params: Parameters, t_guess: float, model=None) -> xr.Dataset:
    times = np.linspace(0.5 * t_guess, t_guess, 11)
    return simulate(params, t_guess, times=times, mesh="moving", model=model)


def _speed_of(guess: xr.Dataset) -> float:
    """The late spreading speed of a run (units of L / T), NaN if it has none."""
    x, h = guess.x.values, guess.h.values
    t = guess.time.values.astype(float)
    r = np.array([front_position(x, row) for row in h])
    ok = np.isfinite(r) & np.isfinite(t)
    t, r = t[ok], r[ok]
    if t.size < 2:
        return math.nan
    late = t >= t[-1] / 2
    if np.count_nonzero(late) >= 2:
        return float(np.polyfit(t[late], r[late], 1)[0])
    return float((r[-1] - r[-2]) / (t[-1] - t[-2]))


def capillary_length(params: Parameters, speed: float) -> float:
    """(Q / v)^(1/3) (units of L): the length over which capillary flow in the
    saturated film behind a front moving at ``speed`` (L / T) relaxes its shape;
    Q = h*^3 / eta(phi_eq) with h* = ``params.max_height``.

    Examples
    --------
    >>> from osmofilm.run.fronts import capillary_length
    >>> round(capillary_length(osmofilm.Parameters(), 1.94e-5))
    261
    """
    phi = params.phi_eq
    eta = 1.0 - phi + params.viscosity_ratio * phi
    return float((params.max_height**3 / eta / speed) ** (1.0 / 3.0))


def front_guess(
    grid: Grid, state: State, behind: float, ahead: float, **layout
) -> tuple[Grid, int, float, State]:
    """The co-moving grid and the guess's last state cut around its front.

    The grid is :func:`osmofilm.model.grid.refined_grid` of length ``behind +
    ahead`` with its band on x = ``behind``; the pinned node is the one nearest
    it, placed on the crossing of :func:`osmofilm.run.steady.pin_level` of
    ``state``.  The fields are moved by cubic splines; beyond the guess's ends
    its end values are used (behind x = 0 the film interior, not the mirror image).

    Returns
    -------
    (grid, pin, level, state)
        Co-moving grid, index of the pinned node, pinned height (h_a) and the
        state on the grid.

    Examples
    --------
    >>> from osmofilm.run.fronts import front_guess
    >>> lab = osmofilm.refined_grid(600.0, centres=[300.0])
    >>> x = lab.nodes
    >>> h = 1.0 + 59.5 * (1.0 - np.tanh((x - 300.0) / 5.0))
    >>> drop = osmofilm.State(h, 0.5 * h, 0.0 * h)
    >>> grid, pin, level, moved = front_guess(lab, drop, behind=200.0, ahead=100.0)
    >>> float(grid.nodes[-1]), abs(float(grid.nodes[pin]) - 200.0) < 0.25
    (300.0, True)
    >>> bool(abs(moved.h[pin] - level) < 0.5), round(float(moved.h[0]), 3)  # film behind
    (True, 120.0)
    """
    level, crossing = pin_level(grid.nodes, state.h)
    comoving = refined_grid(behind + ahead, centres=[behind], **layout)
    pin = int(np.argmin(np.abs(comoving.nodes - behind)))
    lab = comoving.nodes - comoving.nodes[pin] + crossing
    # Beyond the guess's ends its end values: behind x = 0 the film interior (not
    # the mirror image, whose far side is a second front), ahead the precursor.
    lab = np.clip(lab, grid.nodes[0], grid.nodes[-1])
    fields = [CubicSpline(grid.nodes, u)(lab) for u in (state.h, state.psi, state.xi)]
    moved = State(*fields)
    if first_unphysical({"h": moved.h, "psi": moved.psi}) is not None:
        moved = State(*(np.interp(lab, grid.nodes, u) for u in (state.h, state.psi, state.xi)))
    return comoving, pin, level, moved


def travelling_front(
    params: Parameters,
    guess: xr.Dataset | None = None,
    *,
    t_guess: float = 3e7,
    speed: float | None = None,
    behind: float | None = None,
    ahead: float | None = None,
    fine_spacing: float = 0.0625,
    band: float = 30.0,
    max_spacing: float = 2.0,
    growth: float = 1.025,
    tol: float = 1e-3,
    max_iter: int = 60,
    stability: bool = False,
    model: str | None = None,
) -> TravellingFront:
    """The front of ``params`` that travels at a constant speed, by Newton in its frame.

    The steady equations in the co-moving coordinate zeta = x - c(t)
    (:class:`osmofilm.solve.pinned.CoMovingProblem`: the residual of the
    time-stepped model with all nodes moving at the front speed v, the end faces
    included) are solved for the profile and v together, with h = level pinned
    at the band centre (the guess's height at its front, :func:`osmofilm.run.steady.pin_level`).
    The domain is truncated ``behind`` the front (inside the film) and ``ahead``
    of it (the adsorption layer); both ends have zero gradients and carry the
    film through at speed v.

    Parameters
    ----------
    params : Parameters
        Model parameters, growth_rate > 0 (a passive film does not spread at a
        constant speed).
    guess : Dataset, optional
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` that
        spreads (its last computational state, cut around the front, is the
        initial iterate; its late front speed the initial speed); default: a
        moving-mesh run to ``t_guess``.
    t_guess : float
        Length of the default guess run (units of T).
    speed : float, optional
        Initial speed (units of L / T, non-zero); default the guess's late front
        speed (which must be > 0).
    behind, ahead : float, optional
        Truncation lengths behind and ahead of the front (units of L).  Default
        ``behind``: max(1000, 10 l_c) with the capillary length of the film
        interior l_c = (Q / v)^(1/3), Q = h*^3 / eta the mobility of the
        saturated film (h* = ``max_height``, eta at phi_eq): the rear of the
        front relaxes to the flat saturated film in damped oscillations over a
        few l_c (s = 1e4, g = 5.3e-6: l_c = 261; truncating at 600 lowers v by
        0.035 %, at 1000 and more v changes by < 1e-6; s = 1e-2, g = 6e-6: at 1000
        the rear is 0.2 % below h* but v is within 3e-7 of its value at 2500).
        Default ``ahead``: max(300, 8 sqrt((1 + sigma) s)), eight decay lengths of
        the substrate deformation.
    fine_spacing, band, max_spacing, growth :
        Layout of the co-moving grid (:func:`osmofilm.model.grid.refined_grid`;
        units of L).  The defaults (0.0625 in a band of 30 either side of the
        front, graded by 1.025 to 2) give v within 0.02 % of its limit under
        refinement at s = 1e4, g = 5.3e-6 (second order: 1.944795, 1.940026,
        1.938848, 1.938552 e-5 at 0.25/8/1.1 and three halvings).
    tol, max_iter :
        Newton tolerance on the scaled residual and iteration cap.
    model : str, optional
        The model (default: the guess's, ``attrs['model']``, else the paper's);
        ``params`` must be of its parameter class.  The result records it.
    stability : bool
        Also compute the leading growth rate of perturbations
        (:func:`front_stability`: an eigenvalue solve on the front's grid, 1-3 s
        more on its 2 300-2 900 nodes on 2 idle cores, against 0.1-0.2 s for
        the front itself; several times that on a loaded machine).

    Returns
    -------
    TravellingFront
        ``.speed`` (L / T), ``.front`` (L), ``.dataset`` (profile in the co-moving frame).

    Raises
    ------
    ValueError
        ``params`` not a Parameters, g = 0, a guess that is not a result of
        simulate, in radial geometry, or without a film; a guess that does not
        spread without ``speed``; a zero speed; truncation lengths below ``band``.
    SteadyStateError
        Newton did not converge (the message gives the residual reached).

    Notes
    -----
    Newton may also find a receding front (v < 0): at s = 1e4, g = 1.3e-6 (a
    film that arrests when time stepped from a drop) the edge of a semi-infinite
    saturated film recedes at v = -5.4e-7 L/T, from initial speeds 1e-6 to 1e-5.

    Examples
    --------
    A rigid substrate (s = 1e-2) at g = 6e-6, from a moving-mesh run to 3e7 (the
    default guess, about 2 s): the front spreads at 4.289e-5 L/T (time stepping:
    4.290e-5), the saturated film (h* = 120) behind it:

    >>> from osmofilm.run.fronts import travelling_front
    >>> params = osmofilm.Parameters(softness=1e-2, growth_rate=6e-6)
    >>> run = osmofilm.simulate(params, 3e7, times=np.linspace(1.5e7, 3e7, 11), mesh="moving")
    >>> front = travelling_front(params, guess=run, stability=True)
    >>> round(front.speed / 1e-5, 3), front.iterations < 10
    (4.289, True)
    >>> obs = osmofilm.observables(front.dataset)
    >>> bool(abs(float(obs.front_position[0]) - front.front) < 1e-9)
    True
    >>> round(float(front.dataset.h[0, 0]), 2)
    120.0

    It is stable (the translation mode removed); the slowest perturbations decay at
    g phi_eq (1 - phi_eq) (h_u - 1) (1 - 1/h*) = 1.4875e-6 / T, in the adsorption
    layer ahead:

    >>> front.stable, round(front.leading_growth_rate / 1e-6, 4)
    (1, -1.4875)
    >>> front.dataset.attrs["front_stability"], front.dataset.attrs["front_stability_scale"]
    ('stable', 1e-10)

    A passive film has no travelling front:

    >>> travelling_front(osmofilm.Parameters(growth_rate=0.0))
    Traceback (most recent call last):
    ...
    ValueError: a travelling front needs growth_rate > 0 (a passive film does not spread)
    """
    model = _model_of(params, model, guess if isinstance(guess, xr.Dataset) else None)
    if not params.growth_rate > 0.0:
        raise ValueError(
            "a travelling front needs growth_rate > 0 (a passive film does not spread)"
        )
    if ahead is None:
        ahead = max(300.0, 8.0 * math.sqrt((1.0 + params.tension_ratio) * params.softness))
    if guess is not None and not (isinstance(guess, xr.Dataset) and "checkpoint_h" in guess):
        raise ValueError("guess must be a result of osmofilm.simulate (with its checkpoint state)")
    if guess is None:
        guess = _guess_run(params, float(t_guess), model)
    state = read_state(guess)
    if state.grid.geometry != "planar":
        raise ValueError(
            "travelling fronts are planar (a round colony's front is not a translation)"
        )
    v0 = _speed_of(guess) if speed is None else float(speed)
    if speed is None and not (math.isfinite(v0) and v0 > 0):
        raise ValueError(f"the guess does not spread (late front speed {v0:.3g} L/T): give speed=")
    if not (math.isfinite(v0) and v0 != 0.0):
        raise ValueError(f"speed must be a non-zero speed (units of L/T), got {speed!r}")
    if behind is None:
        behind = max(1000.0, 10.0 * capillary_length(params, abs(v0)))
    for name, value in (("behind", behind), ("ahead", ahead)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > band):
            raise ValueError(f"{name} must be a length (units of L) > band = {band}, got {value!r}")
    fields0 = State(state.fields["h"], state.fields["psi"], state.fields["xi"])
    grid, pin, level, moved = front_guess(
        state.grid,
        fields0,
        float(behind),
        float(ahead),
        fine_spacing=fine_spacing,
        band=band,
        max_spacing=max_spacing,
        growth=growth,
    )
    problem = CoMovingProblem(
        params,
        grid,
        pin,
        level,
        speed_scale=10.0 ** math.floor(math.log10(abs(v0))),
        model=model,
    )
    y0, _ = problem.dae.consistent_initial(moved)
    try:
        result = bordered_newton(problem, problem.pack(y0, v0), tol=tol, max_iter=max_iter)
    except BorderedNewtonError as exc:
        raise SteadyStateError(f"travelling front not found: {exc}", None, exc.residual) from exc
    z = result.z
    v = problem.speed(z)
    values = problem.dae.fields(0.0, problem.state(z))
    front = front_position(values["x"], values["h"])
    attrs = {
        "status": "steady",
        "kind": "travelling_front",
        "model": model,
        "front": {
            "speed": v,
            "residual": result.residual,
            "iterations": result.iterations,
            "behind": float(behind),
            "ahead": float(ahead),
            "level": level,
            "pin": float(grid.nodes[pin]),
            "guess_time": float(state.time),
        },
        "grid": dict(grid.settings, nodes=grid.size, geometry=grid.geometry),
    }
    rate, stable = math.nan, None
    if stability:
        jac, mass = problem.jacobian(z), problem.mass()
        lead = complex(growth_rates(jac, mass)[0])
        verdict = judge_stability(lead.real, round_off=eigenvalue_error(jac, mass, lead))
        rate, stable = verdict.rate, verdict.stable
        attrs["front"].update(
            leading_growth_rate=rate,
            stable=stable,
            stability=verdict.verdict,
            stability_scale=verdict.scale,
        )
    profiles = {k: u[None, :] for k, u in values.items() if k != "x"}
    dataset = build_dataset(grid, np.array([np.inf]), profiles, params, attrs)
    return TravellingFront(
        v, float(front), dataset, result.residual, result.iterations, problem, z, rate, stable
    )


def front_stability(
    problem: CoMovingProblem, z: np.ndarray, count: int = 6, shift: float = 1e-6
) -> float:
    """Leading growth rate (units of 1/T) of perturbations of a travelling front.

    The generalised eigenproblem A v = -sigma B v of the bordered system
    (:func:`osmofilm.solve.pinned.growth_rates`): A the bordered Jacobian of the
    co-moving problem (J + v B_x, the speed column and the pinning row), B its mass
    matrix, zero in the speed column and the pinning row, so the translation mode
    (sigma = 0 on an unbounded domain) is removed.  < 0: linearly stable.  On a
    truncated domain the slowest modes are those of the far fields (measured: the
    leading rate is the local decay of biomass in the adsorption layer ahead,
    -g phi_eq (1 - phi_eq) (h_u - 1) (1 - 1 / h*) (h = 1 there), at (s, g) =
    (1e-2, 6e-6), (1e2, 1.3e-6), (1e3, 2.5e-6)).

    Parameters
    ----------
    problem : osmofilm.solve.pinned.CoMovingProblem
        The problem, e.g. ``front.problem`` of :func:`travelling_front`.
    z : numpy.ndarray
        Its solution (``front.z``).
    count, shift :
        As for :func:`osmofilm.solve.pinned.growth_rates`.

    Returns
    -------
    float
        The largest real part of the computed sigma (units of 1/T).

    Examples
    --------
    See :func:`travelling_front` with ``stability=True``:

    >>> from osmofilm.run.fronts import front_stability
    >>> front_stability.__name__
    'front_stability'
    """
    sigma = growth_rates(problem.jacobian(z), problem.mass(), count=count, shift=shift)
    return float(np.max(sigma.real))
