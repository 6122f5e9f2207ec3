"""Every arrested state at one (s, g): the branch of caps followed through its folds.

At fixed softness the arrested caps form a branch in g that is not single-valued:
at s = 1e4 the small stable caps grow with g up to a fold (g = 1.41596e-6, front
509 L), the branch returns to lower g as unstable, wider caps towards the g* at
which a semi-infinite front stops (1.386e-6), turns twice more close to it
(1.38584e-6 at a front of 902 L, 1.38650e-6 at 1279 L; default domain [0, 2000])
and finally runs down in g as the film fills the domain.  :func:`osmofilm.arrested_state
<osmofilm.run.steady.arrested_state>` finds the one cap the default drop reaches;
:func:`arrested_states` finds all of them: it follows the branch through a seed
(the pinned problem, :func:`osmofilm.solve.continuation.pseudo_arclength` in log
g) both ways through every fold, solves at the requested g wherever the branch
crosses it, and judges each state's stability
(:func:`osmofilm.run.steady.pinned_stability`).  Units: lengths in L, growth rates
in 1/T.
"""

from __future__ import annotations

import math
import time

import numpy as np
import xarray as xr

from ..model.parameters import Parameters, parameters_of
from ..model.spec import DEFAULT_MODEL, checked_parameters
from ..run.continuation import _arrested_seed, _weights, start_of
from ..run.front import front_position
from ..run.steady import STABILITY_HORIZON, pinned_stability, steady_dataset
from ..solve.continuation import ParameterFamily, pseudo_arclength
from ..solve.pinned import BorderedNewtonError, PinnedProblem, bordered_newton

__all__ = ["arrested_states"]

#: Two states whose fronts differ by less than this (relative) are one state found
#: twice (from two seeds, or at a seed that lies on g itself).
SAME_FRONT = 1e-3


#: The arclength steps of a branch of caps followed in log g (first, smallest, largest),
#: shared with :func:`osmofilm.run.boundaries.arrested_branch`.
BRANCH_STEPS = {"step": 0.02, "min_step": 1e-4, "max_step": 0.1}


def _front(problem: PinnedProblem, z: np.ndarray) -> float:
    """The inflection front of the solution z of ``problem`` (units of L)."""
    x = problem.dae(problem.centre(z)).grid.nodes
    return float(front_position(x, problem.state(z)[problem.layout.index["h"] :: problem.nvar]))


def _leg(family, z0, lam0, stop, lam_range, end, *, max_steps, tol, log):
    """(lam, z) of every point of the branch from (z0, lam0) towards ``stop``, in order,
    ended where lambda leaves ``lam_range`` or the front passes ``end`` (units of L)."""
    points: list[tuple[float, np.ndarray]] = []

    def record(z, lam):
        points.append((float(lam), np.array(z, float)))
        return {"front": _front(family.problem(lam), z)}

    def leaves(point):
        if not lam_range[0] <= point.lam <= lam_range[1]:
            return f"g = {family.value(point.lam):.6g} left the range"
        if point.extra["front"] > end:
            return f"front {point.extra['front']:.6g} L beyond {end:.6g} L"
        return ""

    branch = pseudo_arclength(
        family,
        z0,
        lam0,
        stop,
        weights=_weights,
        **BRANCH_STEPS,
        max_steps=max_steps,
        tol=tol,
        measure=record,
        end=leaves,
        log=log,
    )
    if log is not None:
        how = f"{branch.status} {branch.message}".strip()
        log(f"leg towards g = {family.value(stop):.6g}: {len(points)} points, {how}")
    return points


def _crossings(points, lam, problem, tol):
    """(z, iterations, folds, index) of each solution at ``lam`` where the leg crosses it.

    ``folds`` counts the turns of lambda along the leg before the crossing, ``index``
    is the point before it, ``iterations`` Newton's (0 at a point of the leg).  Each
    crossing is solved at fixed g by Newton from the linear interpolation between the
    two points that bracket it (from the nearer of the two if that fails): the
    stepper's own marks are landed only once, in the direction it set out, so the
    crossings after a fold would be missed.
    """
    found = []
    folds, previous = 0, 0.0
    for k, (lam_k, z_k) in enumerate(points):
        if k > 0:
            dlam = lam_k - points[k - 1][0]
            if dlam * previous < 0.0:
                folds += 1
            if dlam != 0.0:
                previous = dlam
        if lam_k == lam:
            found.append((z_k, 0, folds, k))
            continue
        if k + 1 == len(points):
            break
        lam_n, z_n = points[k + 1]
        if not (lam_k - lam) * (lam_n - lam) < 0.0:
            continue
        frac = (lam - lam_k) / (lam_n - lam_k)
        for guess in (z_k + frac * (z_n - z_k), z_k if frac < 0.5 else z_n):
            try:
                solved = bordered_newton(problem, guess, tol=tol, max_iter=20)
            except BorderedNewtonError:
                continue
            found.append((solved.z, solved.iterations, folds, k))
            break
    return found


def _check_seed(seed, params: Parameters) -> None:
    if not (isinstance(seed, xr.Dataset) and seed.attrs.get("kind") == "arrested_state"):
        raise ValueError(f"each seed must be a result of arrested_state, got {type(seed).__name__}")
    if seed.attrs.get("steady_method") != "pinned":
        raise ValueError(
            "each seed must be a pinned arrested state (front an unknown, g > 0), got "
            f"steady_method = {seed.attrs.get('steady_method')!r}"
        )
    theirs = parameters_of(seed).replace(growth_rate=params.growth_rate).as_dict()
    differ = [k for k, v in params.as_dict().items() if theirs[k] != v]
    if differ:
        raise ValueError(f"a seed's parameters differ from params in {', '.join(differ)}")


def arrested_states(
    params: Parameters,
    *,
    seeds=(),
    default_seed: bool = True,
    growth_rate_min: float | None = None,
    growth_rate_max: float | None = None,
    end_margin: float = 300.0,
    max_steps: int = 300,
    tol: float = 1e-3,
    domain=None,
    horizon: float = STABILITY_HORIZON,
    log=None,
    model: str | None = None,
) -> list[xr.Dataset]:
    """Every arrested state (steady finite cap) of ``params``, stable and unstable.

    From each seed the branch of arrested states in g through it is followed both
    ways (pseudo-arclength in log g, the pinned problem of
    :func:`osmofilm.arrested_state <osmofilm.run.steady.arrested_state>` on the
    seed's grid) through all its folds, until g leaves [``growth_rate_min``,
    ``growth_rate_max``] or the front comes within ``end_margin`` of the domain
    end (there the film fills the domain and the branch is the domain's, not the
    cap's).  Wherever the branch crosses ``params.growth_rate`` the state is solved
    at it exactly (Newton at fixed g) and judged
    (:func:`osmofilm.run.steady.pinned_stability`).  States found twice (fronts
    within 1e-3 relative) count once.

    The default seed is the arrested state the default drop reaches
    (:func:`osmofilm.arrested_state <osmofilm.run.steady.arrested_state>` at g, or,
    where it spreads, at g / 3, g / 9, ... down to ``growth_rate_min``, as
    :func:`osmofilm.phase_boundary <osmofilm.run.boundaries.phase_boundary>`
    does).  States on a part of the branch not connected to a seed (an isola)
    are not found: give a state on it in ``seeds``.

    Measured on the default domain [0, 2000]: at s = 1e4, g = 1.40e-6 a stable cap
    (front 447.06 L) and an unstable one (629.7 L); g = 1.386e-6 (between the
    second and third fold) four, stable at 429.7 L and unstable at 841.7 L, then
    two 'marginal' ones (960.1 and 1564 L, ``|rate|`` < 6e-11 / T); g = 1.3e-6 the
    stable cap alone (380.8 L; the other crossing lies at 1835 L, within
    ``end_margin``); g = 1.5e-6 (above the fold at 1.41596e-6) none.  At s = 1e5
    (folds at 4.28309e-6, 4.24750e-6, 4.30576e-6), g = 4.27e-6: stable 219.3 L,
    unstable 264.9 L, stable 427.1 L, unstable 1660 L; g = 4.29e-6, above the
    first fold, where the default drop spreads: stable 546.8 L (the seed at
    g / 3), unstable 1534 L.  At s = 5e4 (one fold, 3.46676e-6 at 1037 L), g =
    3.46e-6: stable 621.9 L, unstable 1466 L.  3.5-7.5 s each on one core, half
    of it the default seed's guess run (0.25 s per verdict).

    Parameters
    ----------
    params : Parameters
        Model parameters, g > 0.
    seeds : sequence of xarray.Dataset
        Further starts: pinned results of :func:`osmofilm.arrested_state
        <osmofilm.run.steady.arrested_state>` with the parameters of ``params``
        except g (any g in the range).  A wide one: ``arrested_state(params,
        guess=simulate(params, 1e8, initial=InitialDrop(h0max=300.0)))`` (s = 1e4,
        g = 1.386e-6: 1.5 s, the cap at 844.7 L).  Each seed keeps its own grid
        (cells and pinned level): where the branch is nearly flat in g (s = 1e4
        between its second and third fold) the same state solved on two grids
        differs by more than the 1e-3 that merges them (844.7 L there, 841.7 L
        from the default seed), and both are listed.
    default_seed : bool
        Start from the default seed too (False: from ``seeds`` only).
    growth_rate_min, growth_rate_max : float, optional
        The range of g the branch is followed in (units of 1/T; default g / 3 and 3 g).
    end_margin : float
        States with the front within this of the domain end are not followed or
        returned (units of L).
    max_steps : int
        Cap on the continuation steps of each leg.
    tol : float
        Newton tolerance on the scaled residual.
    domain : Domain, optional
        Domain of the default seed's guess run (default ``Domain()``).
    horizon : float
        Time horizon of the stability verdicts (units of T).
    log : callable, optional
        Called with a line of text per continuation point.
    model : str, optional
        A registered model (default: the seeds', else the paper's); the default seed
        is a run of it, and every seed must be a state of it.

    Returns
    -------
    list of xarray.Dataset
        Sorted by front position, each as :func:`osmofilm.arrested_state
        <osmofilm.run.steady.arrested_state>` returns it (``steady_method =
        'pinned'``, the ``steady_stability*`` verdict, ``steady_leading_growth_rate``
        in 1/T), with ``steady_guess_time`` the guess time of its seed (NaN for a
        seed without one), ``steady_iterations`` Newton's at g (0 where a point of
        the branch lies on g) and where it was found: ``steady_front`` (the front,
        L), ``steady_branch_index`` (its place in the list), ``steady_branch_count``
        (the list's length), ``steady_branch_seed`` (0 the default seed, 1, 2, ...
        ``seeds`` in turn; without the default seed from 0), ``steady_branch_direction``
        ('up' or 'down': the leg of the branch, towards higher or lower g from the
        seed), ``steady_branch_folds`` (the folds passed along the leg before it:
        0 on the seed's own sheet), ``steady_branch_point`` (the leg's point
        before it) and ``steady_branch_growth_rate_range`` (the range followed, 1/T).
        Empty if the branches do not cross g.

    Raises
    ------
    ValueError
        ``params`` not a Parameters, g <= 0, a range not around g, a negative
        ``end_margin``, a seed that is not a pinned arrested state of the same
        parameters (but g), or no seed at all.
    ContinuationError
        No default seed (no arrested state down to ``growth_rate_min``) and no
        ``seeds``.

    Examples
    --------
    >>> from osmofilm.run.branches import arrested_states
    >>> arrested_states(osmofilm.Parameters(softness=1e4, growth_rate=0.0))
    Traceback (most recent call last):
    ...
    ValueError: arrested_states needs g > 0, got growth_rate = 0.0
    """
    if not isinstance(params, Parameters):
        raise ValueError(f"params must be an osmofilm.Parameters, got {type(params).__name__}")
    if isinstance(seeds, xr.Dataset):
        seeds = [seeds]
    seeds = list(seeds)
    recorded = [
        str(seed.attrs.get("model", DEFAULT_MODEL)) for seed in seeds if hasattr(seed, "attrs")
    ]
    if model is None:  # the seeds' model, else the paper's
        model = recorded[0] if recorded else DEFAULT_MODEL
    checked_parameters(params, model)
    for seed in seeds:
        if hasattr(seed, "attrs") and str(seed.attrs.get("model", DEFAULT_MODEL)) != model:
            raise ValueError(
                f"model={model!r}, but a seed is a state of model "
                f"{seed.attrs.get('model', DEFAULT_MODEL)!r}"
            )
    g = float(params.growth_rate)
    if not g > 0.0:
        raise ValueError(f"arrested_states needs g > 0, got growth_rate = {g!r}")
    g_min = g / 3.0 if growth_rate_min is None else float(growth_rate_min)
    g_max = 3.0 * g if growth_rate_max is None else float(growth_rate_max)
    if not 0.0 < g_min <= g <= g_max:
        raise ValueError(
            f"need 0 < growth_rate_min <= g <= growth_rate_max, got {g_min!r}, {g!r}, {g_max!r}"
        )
    if not end_margin >= 0.0:
        raise ValueError(f"end_margin must be >= 0 (units of L), got {end_margin!r}")
    for seed in seeds:
        _check_seed(seed, params)
    if not default_seed and not seeds:
        raise ValueError("no seed: give seeds or leave default_seed=True")
    started = time.perf_counter()
    if default_seed:
        seeds.insert(0, _arrested_seed(params, g, g_min, domain, log, model=model))
    lam, lam_range = math.log10(g), (math.log10(g_min), math.log10(g_max))
    found = []
    for number, seed in enumerate(seeds):
        _, seed_params, factory, z0 = start_of(seed, tol)
        family = ParameterFamily(factory, seed_params, "growth_rate", "log")
        problem = factory(params)
        end = problem.mapping.length - float(end_margin)
        lam0 = family.coordinate(seed_params.growth_rate)
        guess_time = float(seed.attrs.get("steady_guess_time", math.nan))
        for direction, stop in (("up", lam_range[1]), ("down", lam_range[0])):
            points = [(lam0, z0)]
            if lam0 != stop:
                points = _leg(
                    family, z0, lam0, stop, lam_range, end, max_steps=max_steps, tol=tol, log=log
                )
            for z, iterations, folds, index in _crossings(points, lam, problem, tol):
                front = _front(problem, z)
                if front > end:
                    continue
                where = {
                    "seed": number,
                    "direction": direction,
                    "folds": folds,
                    "point": index,
                    "iterations": iterations,
                }
                # The seed's own problem: its pinned level and cells are the state's.
                found.append((front, z, where, problem, guess_time))
    states = []
    for item in sorted(found, key=lambda item: item[0]):
        if states and abs(item[0] - states[-1][0]) <= SAME_FRONT * max(item[0], states[-1][0]):
            continue
        states.append(item)
    out = []
    for index, (front, z, where, problem, guess_time) in enumerate(states):
        verdict = pinned_stability(problem, z, horizon)
        c = problem.centre(z)
        steady = {
            "method": "pinned",
            "centre": c,
            "level": problem.level,
            "residual": problem.scaled_norm(z, problem.residual(z)),
            "guess_time": guess_time,
            **verdict.as_attrs(),
            "front": front,
            "branch_index": index,
            "branch_count": len(states),
            "iterations": where.pop("iterations"),
            **{f"branch_{k}": v for k, v in where.items()},
            "branch_growth_rate_range": [g_min, g_max],
        }
        out.append(steady_dataset(problem.dae(c), problem.state(z), steady))
    if log is not None:
        log(
            f"{len(out)} arrested states at g = {g:g} in {time.perf_counter() - started:.1f} s: "
            + ", ".join(
                f"{d.attrs['steady_front']:.6g} ({d.attrs['steady_stability']})" for d in out
            )
        )
    return out
