"""The phase boundaries of one softness: where fronts stop, where arrest ends, where the drop goes.

At fixed softness s the model has three growth rates that bound its regimes
(units of 1/T; lengths in L):

- ``g_front`` (:func:`front_stop`): the travelling front of a semi-infinite
  film stops (speed v = 0); below it fronts recede, above it they advance.
- ``g_arrest_max``: the largest g at which a stable arrested cap exists on the
  domain; above it every start spreads.  It is the largest upper fold of the
  stable sheets of the branch of arrested caps in g (:func:`arrested_branch`),
  which is S-shaped at some s and may have several folds.
- ``g_c``: the boundary of the paper's default drop (h0max = 20) as t -> infinity.

Between ``g_front`` and ``g_arrest_max`` (where g_front < g_arrest_max) lies the
*bistable band*: a stable cap and an advancing front coexist; a small drop
arrests as the cap, a film wider than the unstable cap of the same g spreads.
Where ``g_arrest_max < g_front`` (between the cusps of the fold set and on a
window above the upper one, by 5e-5 to 4e-4 relative on the default domain, less
on a longer one) lies the *creeping gap*: no stable cap exists, yet a
semi-infinite front would recede; the film grows slowly until it fills the
domain, and its fate is set by the domain end, not by the model.

``g_c`` is decided by the *chain of stable sheets* the drop's trajectory enters:
the drop grows (its front advances monotonically in time) until it meets the
first stable cap ahead of it.  Starting on the sheet of its own arrested state
at a low g, raising g past that sheet's upper fold sends the drop on to the next
stable sheet of larger caps that exists at that g, if there is one; ``g_c`` is
the upper fold of the last sheet of that chain.  It equals ``g_arrest_max``
wherever the stable sheets overlap in g (every s measured so far), and would lie
below it where a stable sheet is separated from the drop's by a gap in g.
:func:`phase_boundary <osmofilm.run.boundaries.phase_boundary>` returns the
three over softness.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from ..model.parameters import Parameters
from ..run.front import front_position
from ..run.steady import STABILITY_HORIZON, pinned_stability
from ..solve.continuation import ParameterFamily, pseudo_arclength
from ..solve.linear import factorize

__all__ = [
    "ArrestedBranch",
    "arrest_max",
    "drop_limit",
    "FrontStop",
    "Sheet",
    "arrested_branch",
    "front_stop",
    "phase_boundary",
]

#: Corrector tolerances tried in turn (the scaled residual of the pinned problem
#: stalls at ~5e-4 in round-off on very soft substrates, s >= 3e6).
TOLERANCES = (1e-3, 1e-2)


@dataclass(frozen=True)
class Sheet:
    """A monotone piece of the branch of arrested caps between two folds (or a fold
    and an end of the followed branch), with its stability.

    ``growth_rate`` (1/T) and ``front`` (L) are the ranges ``(low, high)`` over the
    sheet (its end points included); ``start`` and ``stop`` its first and last
    point along the branch; ``stability`` 'stable', 'unstable', 'marginal' or 'not
    computed' (a sheet without an interior point), judged at its middle point
    (:func:`osmofilm.run.steady.pinned_stability`), ``rate`` (1/T) the leading growth
    rate there.

    Examples
    --------
    >>> from osmofilm.run.boundaries import Sheet
    >>> Sheet(0, 9, (1e-6, 1.416e-6), (320.6, 507.6), "stable", -1.4e-8).stability
    'stable'
    """

    start: int
    stop: int
    growth_rate: tuple[float, float]
    front: tuple[float, float]
    stability: str
    rate: float


@dataclass
class ArrestedBranch:
    """The branch of arrested caps in g through a seed, with its folds and sheets.

    Arrays over the points of the branch in order: ``growth_rate`` (1/T),
    ``front`` (L), ``h_max`` (h_a), ``fold`` (bool, a located fold).  ``folds``
    are the indices of the located folds, ``sheets`` the :class:`Sheet` between
    them; ``status`` and ``message`` say how the branch ended ('ended': the front
    reached the domain end less the margin, or g left its range; 'failed',
    'max_steps').

    Examples
    --------
    An S-shaped branch (g in units of 1e-6 / T): a stable sheet up to a fold at 3, an
    unstable one back to 2, a stable one up to 4.  The drop that leaves the first
    sheet at g = 3 meets the third (it exists from g = 2 up), so g_c is 4, as is
    g_arrest_max; were the third sheet to start at g = 3.2 only, the drop would
    spread above 3 though stable caps exist up to 4:

    >>> from osmofilm.run.boundaries import ArrestedBranch, Sheet
    >>> def s_shape(low):
    ...     g = np.array([1.0, 2.0, 3.0, 2.5, low, 4.0, 3.5])
    ...     sheets = [Sheet(a, b, (min(g[a:b + 1]), max(g[a:b + 1])), (a, b), v, 0.0)
    ...               for a, b, v in ((0, 2, "stable"), (2, 4, "unstable"),
    ...                               (4, 5, "stable"), (5, 6, "unstable"))]
    ...     fold = np.isin(np.arange(7), [2, 4, 5])
    ...     return ArrestedBranch(g, np.arange(7.0), g, fold, sheets, "ended", "", 1e-3)
    >>> [s_shape(2.0).drop_limit[0], s_shape(2.0).arrest_max[0]]
    [4.0, 4.0]
    >>> [s_shape(3.2).drop_limit[0], s_shape(3.2).arrest_max[0]]
    [3.0, 4.0]
    >>> [s_shape(2.0).fold_type(i) for i in s_shape(2.0).folds]
    ['max', 'min', 'max']
    """

    growth_rate: np.ndarray
    front: np.ndarray
    h_max: np.ndarray
    fold: np.ndarray
    sheets: list[Sheet]
    status: str
    message: str
    tol: float
    folds: list[int] = field(init=False)

    def __post_init__(self):
        self.folds = [int(i) for i in np.flatnonzero(self.fold)]

    def fold_type(self, i: int) -> str:
        """'max' where the branch turns back to lower g at fold point i, 'min' where
        it turns back to higher g."""
        g = self.growth_rate
        neighbours = [g[j] for j in (i - 1, i + 1) if 0 <= j < g.size]
        return "max" if all(g[i] >= v for v in neighbours) else "min"

    @property
    def arrest_max(self) -> tuple[float, int]:
        """(g_arrest_max, its point): the largest g of a stable sheet (NaN, -1 if none)."""
        best, where = math.nan, -1
        for sheet in self.sheets:
            if sheet.stability != "stable":
                continue
            k = sheet.start + int(np.argmax(self.growth_rate[sheet.start : sheet.stop + 1]))
            if not self.growth_rate[k] <= best:
                best, where = float(self.growth_rate[k]), k
        return best, where

    @property
    def drop_limit(self) -> tuple[float, int]:
        """(g_c, its point) by the chain of stable sheets from the first sheet (the
        seed's): see the module docstring.  NaN, -1 if the first sheet is not stable."""
        if not self.sheets or self.sheets[0].stability != "stable":
            return math.nan, -1

        def top(sheet):
            k = sheet.start + int(np.argmax(self.growth_rate[sheet.start : sheet.stop + 1]))
            return float(self.growth_rate[k]), k

        g_top, where = top(self.sheets[0])
        moved = True
        while moved:
            moved = False
            for sheet in self.sheets[1:]:
                low, high = sheet.growth_rate
                if sheet.stability == "stable" and low < g_top < high:
                    g_top, where = top(sheet)
                    moved = True
        return g_top, where


def _follow(seed, tol, growth_rate_max, end_margin, max_steps, log):
    """(Branch, family): the pinned problem of ``seed`` continued up in log g."""
    from ..run.branches import BRANCH_STEPS, _front
    from ..run.continuation import _weights, start_of

    _, params, factory, z0 = start_of(seed, tol)
    family = ParameterFamily(factory, params, "growth_rate", "log")
    lam0 = family.coordinate(params.growth_rate)
    end = family.problem(lam0).mapping.length - end_margin

    def measure(z, lam):
        problem = family.problem(lam)
        return {
            "front": _front(problem, z),
            "h_max": float(problem.state(z)[problem.layout.index["h"] :: problem.nvar].max()),
        }

    def stop_here(point):
        if point.extra["front"] > end:
            return f"front {point.extra['front']:.6g} L beyond {end:.6g} L"
        return ""

    branch = pseudo_arclength(
        family,
        z0,
        lam0,
        math.log10(growth_rate_max),
        weights=_weights,
        **BRANCH_STEPS,
        max_steps=max_steps,
        tol=tol,
        measure=measure,
        end=stop_here,
        log=log,
    )
    return branch, family


def arrested_branch(
    seed: xr.Dataset,
    *,
    growth_rate_max: float = 1e-4,
    end_margin: float = 300.0,
    max_steps: int = 400,
    horizon: float = STABILITY_HORIZON,
    log=None,
) -> ArrestedBranch:
    """Follow the branch of arrested caps through ``seed`` upwards in g through all
    its folds, and judge the stability of each sheet between them.

    The pinned problem on the seed's grid is continued in log g
    (:func:`osmofilm.solve.continuation.pseudo_arclength`, folds located to
    ``|t_lambda| < 1e-3``) until the front comes within ``end_margin`` (L) of the
    domain end (there the film fills the domain: the branch is the domain's, not
    the cap's), g passes ``growth_rate_max`` (1/T) or ``max_steps`` steps.  Each
    sheet's stability is judged at its middle point (one eigenvalue solve, about
    0.25 s).  The corrector runs at tolerance 1e-3, or 1e-2 where that fails
    (:data:`TOLERANCES`).

    Parameters
    ----------
    seed : xarray.Dataset
        A pinned arrested state (:func:`osmofilm.arrested_state
        <osmofilm.run.steady.arrested_state>`, ``method='pinned'``, g > 0).
    growth_rate_max, end_margin, max_steps, horizon, log :
        As above; ``horizon`` (T) of the stability verdicts; ``log`` is called with
        a line of text per point.

    Returns
    -------
    ArrestedBranch

    Raises
    ------
    ValueError
        A seed that is not a pinned arrested state.

    Examples
    --------
    >>> from osmofilm.run.boundaries import arrested_branch
    >>> arrested_branch("a drop")
    Traceback (most recent call last):
    ...
    ValueError: continuation starts from a result of arrested_state or travelling_front, got str
    """
    for tol in TOLERANCES:
        branch, family = _follow(seed, tol, growth_rate_max, end_margin, max_steps, log)
        if branch.status != "failed":
            break
    points = branch.points
    g = np.array([family.value(p.lam) for p in points])
    fold = np.array([p.fold for p in points], dtype=bool)
    bounds = [0, *np.flatnonzero(fold).tolist(), len(points) - 1]
    bounds = sorted(set(bounds))
    sheets = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        inner = [k for k in range(a + 1, b)]
        if inner:
            k = inner[len(inner) // 2]
            verdict = pinned_stability(family.problem(points[k].lam), points[k].z, horizon)
            stability, rate = verdict.verdict, verdict.rate
        else:
            stability, rate = "not computed", math.nan
        fronts = [points[k].extra["front"] for k in range(a, b + 1)]
        sheets.append(
            Sheet(
                a,
                b,
                (float(g[a : b + 1].min()), float(g[a : b + 1].max())),
                (float(min(fronts)), float(max(fronts))),
                stability,
                float(rate),
            )
        )
    return ArrestedBranch(
        growth_rate=g,
        front=np.array([p.extra["front"] for p in points]),
        h_max=np.array([p.extra["h_max"] for p in points]),
        fold=fold,
        sheets=sheets,
        status=branch.status,
        message=branch.message,
        tol=tol,
    )


@dataclass(frozen=True)
class FrontStop:
    """The growth rate ``growth_rate`` (1/T) at which the travelling front stops, the
    front's ``speed`` (L/T) there (the residual of the root), the ``iterations`` of the
    regula falsi in the bracket and the Newton ``solves`` that found the bracket.

    Examples
    --------
    >>> from osmofilm.run.boundaries import FrontStop
    >>> FrontStop(1.38662e-6, -2.5e-20, 2, 4).growth_rate
    1.38662e-06
    """

    growth_rate: float
    speed: float
    iterations: int
    solves: int


def front_stop(
    params: Parameters,
    growth_rate_above: float,
    *,
    rtol: float = 1e-9,
    log=None,
    model: str | None = None,
) -> FrontStop:
    """g_front: the growth rate at which the travelling front at ``params.softness``
    stops (speed 0), units of 1/T.

    The advancing front of :func:`osmofilm.travelling_front
    <osmofilm.run.fronts.travelling_front>` at ``growth_rate_above`` (which must
    spread) is followed down in log g by secant steps on its speed (each state by
    Newton at fixed g from the secant predictor) until the speed turns negative;
    the root is then refined by regula falsi in the bracket, to ``rtol`` in g.  The
    front is planar (the semi-infinite film); a round colony's front approaches it as
    its radius grows.  About 3-10 s (the front's grid reaches eight substrate decay
    lengths ahead, so it grows with s).

    Raises
    ------
    ValueError
        The front at ``growth_rate_above`` does not advance, or its speed does not
        change sign down to ``growth_rate_above / 3``.

    Examples
    --------
    ``front_stop(osmofilm.Parameters(softness=1e4), 1.5e-6)`` gives g_front =
    1.38662e-6 in about 3 s (``tests/run/test_phase_boundary.py``).

    >>> from osmofilm.run.boundaries import front_stop
    >>> front_stop(osmofilm.Parameters(softness=1e4), 0.0)
    Traceback (most recent call last):
    ...
    ValueError: growth_rate_above must be > 0 (units of 1/T), got 0.0
    """
    if not (isinstance(params, Parameters) and float(growth_rate_above) > 0.0):
        if not isinstance(params, Parameters):
            raise ValueError(f"params must be an osmofilm.Parameters, got {type(params).__name__}")
        raise ValueError(f"growth_rate_above must be > 0 (units of 1/T), got {growth_rate_above!r}")
    from ..run.continuation import start_of
    from ..run.fronts import travelling_front

    start = travelling_front(params.replace(growth_rate=float(growth_rate_above)), model=model)
    _, p0, factory, z0 = start_of(start, 1e-2)
    family = ParameterFamily(factory, p0, "growth_rate", "log")

    def speed(z, lam):
        return float(family.problem(lam).speed(z))

    # Secant steps in log g on v, each state solved by Newton at fixed g from the
    # secant predictor (a step that fails is halved), until v changes sign; then
    # regula falsi (Illinois) inside the bracket: v(g) is nearly linear there.
    la, za = family.coordinate(p0.growth_rate), z0
    va = speed(za, la)
    if not va > 0.0:
        raise ValueError(
            f"the front at g = {growth_rate_above:.6g} does not advance (v = {va:.3g})"
        )
    dlam, zb = -math.log10(1.05), None
    solves = 0
    lam_floor = la - math.log10(3.0)
    previous = None  # (lam, z) before a
    while True:
        lam = max(la + dlam, lam_floor)
        guess = (
            za if previous is None else za + (za - previous[1]) * (lam - la) / (la - previous[0])
        )
        try:
            z = _newton(family, guess.copy(), lam)
        except (ValueError, RuntimeError):
            dlam *= 0.5
            if abs(dlam) < 1e-6:
                raise ValueError(
                    f"the front at s = {params.softness:g} could not be followed below g = "
                    f"{family.value(la):.6g}"
                ) from None
            continue
        solves += 1
        v = speed(z, lam)
        if log is not None:
            log(f"front at g = {family.value(lam):.8g}: v = {v:.4g} L/T")
        if v <= 0.0:
            lb, zb, vb = lam, z, v
            break
        if lam <= lam_floor:
            raise ValueError(
                f"the front at s = {params.softness:g} does not stop between g = "
                f"{growth_rate_above:.6g} and {growth_rate_above / 3:.6g}"
            )
        # The secant's zero, at most 4x the last step further on.
        step = lam - la
        zero = lam - v * (lam - la) / (v - va) if v < va else lam + 4.0 * step
        previous, (la, za, va) = (la, za), (lam, z, v)
        dlam = max(min(zero - lam, -1e-6), 4.0 * step) * 1.02
    iterations, lam, side = 0, la, 0
    while iterations < 20:
        iterations += 1
        previous_lam = lam
        lam = la - va * (lb - la) / (vb - va)
        z = _newton(family, (za if abs(lam - la) < abs(lam - lb) else zb).copy(), lam)
        v = speed(z, lam)
        if v > 0.0:
            la, za, va = lam, z, v
            if side == 1:
                vb *= 0.5
            side = 1
        else:
            lb, zb, vb = lam, z, v
            if side == -1:
                va *= 0.5
            side = -1
        if abs(lam - previous_lam) * math.log(10.0) < rtol or v == 0.0:
            break
    return FrontStop(float(family.value(lam)), v, iterations, solves)


def _newton(family, z: np.ndarray, lam: float, tol: float = 1e-2, max_iter: int = 12):
    """Newton at fixed lambda from z (the scaled residual below ``tol``)."""
    for _ in range(max_iter):
        res = family.residual(z, lam)
        if family.norm(z, lam, res) < tol:
            break
        z = z + factorize(family.jacobian(z, lam)).solve(-res)
    else:
        raise ValueError(f"Newton at fixed g = {family.value(lam):.6g} did not converge")
    # One more step: the secant needs the speed to well below the tolerance's.
    return z + factorize(family.jacobian(z, lam)).solve(-family.residual(z, lam))


def _top(branch: ArrestedBranch, sheet: Sheet) -> tuple[float, int]:
    k = sheet.start + int(np.argmax(branch.growth_rate[sheet.start : sheet.stop + 1]))
    return float(branch.growth_rate[k]), k


def arrest_max(branches) -> tuple[float, int, int]:
    """(g_arrest_max, branch, point) over the stable sheets of several branches (NaN,
    0, -1 if none is stable).

    Examples
    --------
    >>> from osmofilm.run.boundaries import arrest_max
    >>> arrest_max([])
    (nan, 0, -1)
    """
    best = (math.nan, 0, -1)
    for n, branch in enumerate(branches):
        g, k = branch.arrest_max
        if k >= 0 and not g <= best[0]:
            best = (g, n, k)
    return best


def drop_limit(branches) -> tuple[float, int, int]:
    """(g_c, branch, point): the chain of stable sheets (the module docstring) from the
    first sheet of the first branch (the drop's seed), moving on to a stable sheet of
    any of the branches that exists at the current sheet's upper fold.  NaN, 0, -1 if
    the first sheet is not stable.

    Examples
    --------
    >>> from osmofilm.run.boundaries import drop_limit
    >>> drop_limit([])
    (nan, 0, -1)
    """
    if not branches or not branches[0].sheets or branches[0].sheets[0].stability != "stable":
        return math.nan, 0, -1
    g_top, k = _top(branches[0], branches[0].sheets[0])
    where = (0, k)
    seen = {(0, 0)}
    moved = True
    while moved:
        moved = False
        for n, branch in enumerate(branches):
            for m, sheet in enumerate(branch.sheets):
                low, high = sheet.growth_rate
                if (n, m) in seen or sheet.stability != "stable" or not low < g_top < high:
                    continue
                seen.add((n, m))
                g_top, k = _top(branch, sheet)
                where, moved = (n, k), True
    return g_top, where[0], where[1]


#: The film seed is on the drop's branch when its front is this close (relative) to a
#: crossing of the branch with the seed's g.
SAME_STATE = 2e-3


def _film_branch(params: Parameters, drop: ArrestedBranch, options: dict) -> dict:
    """The arrested state a wide film (h0max = 300) reaches at the drop seed's g, and its
    branch if it is not on the drop's: {'front', 'on_branch' (1, 0, or -1 when no state
    was found), 'branch', 'status'}."""
    from ..run.config import InitialDrop
    from ..run.driver import simulate
    from ..run.steady import arrested_state

    g0 = float(drop.growth_rate[0])
    p0 = params.replace(growth_rate=g0)
    try:
        run = simulate(
            p0,
            options["film_time"],
            initial=InitialDrop(h0max=options["film_height"]),
            domain=options["domain"],
            times=[options["film_time"] / 100, options["film_time"]],
            model=options["model"],
        )
        film = arrested_state(p0, guess=run, method="pinned", model=options["model"])
    except Exception as exc:  # noqa: BLE001 -- recorded: a film seed is a check, not a need
        return {"front": math.nan, "on_branch": -1, "branch": None, "status": str(exc)[:200]}
    front = float(front_position(film.x.values, film.h.values[0]))
    g, f = drop.growth_rate, drop.front
    crossings = [
        f[k] + (g0 - g[k]) * (f[k + 1] - f[k]) / (g[k + 1] - g[k])
        for k in range(g.size - 1)
        if (g[k] - g0) * (g[k + 1] - g0) <= 0.0 and g[k + 1] != g[k]
    ] + [f[0]]
    if any(abs(front - c) <= SAME_STATE * c for c in crossings):
        return {"front": front, "on_branch": 1, "branch": None}
    branch = arrested_branch(
        film,
        growth_rate_max=options["growth_rate_max"],
        end_margin=options["end_margin"],
        max_steps=options["max_steps"],
        horizon=options["horizon"],
    )
    return {"front": front, "on_branch": 0, "branch": branch}


def _row_at(softness: float, params: Parameters, seed, options: dict) -> dict:
    """The boundaries at one softness (a dict of plain values: it crosses processes)."""
    from ..run.continuation import ContinuationError, _arrested_seed

    started = time.perf_counter()
    params = params.replace(softness=float(softness))
    row: dict = {"softness": float(softness), "status": "ok"}
    try:
        if seed is None:
            seed = _arrested_seed(
                params,
                options["growth_rate_start"],
                options["growth_rate_min"],
                options["domain"],
                t_guess=options["seed_time"],
                model=options["model"],
            )
        branch = arrested_branch(
            seed,
            growth_rate_max=options["growth_rate_max"],
            end_margin=options["end_margin"],
            max_steps=options["max_steps"],
            horizon=options["horizon"],
        )
    except (ContinuationError, ValueError, RuntimeError) as exc:
        row.update(status=f"no branch: {exc}", elapsed=time.perf_counter() - started)
        return row
    row["growth_rate_start"] = float(branch.growth_rate[0])
    row["steps"] = int(branch.growth_rate.size)
    row["branch_status"] = f"{branch.status} {branch.message}".strip()
    branches = [branch]
    if options["film_seed"]:
        film = _film_branch(params, branch, options)
        row["film_seed_front"], row["film_seed_on_branch"] = film["front"], film["on_branch"]
        if film.get("status"):
            row["film_seed_status"] = film["status"]
        if film.get("branch") is not None:
            branches.append(film["branch"])
    row["folds"] = [
        (
            float(b.growth_rate[i]),
            float(b.front[i]),
            float(b.h_max[i]),
            b.fold_type(i),
            n,
        )
        for n, b in enumerate(branches)
        for i in b.folds
    ]
    row["sheets"] = [
        (*sheet.growth_rate, *sheet.front, sheet.stability, sheet.rate, n)
        for n, b in enumerate(branches)
        for sheet in b.sheets
    ]
    for name, (g, n, k) in (
        ("critical", drop_limit(branches)),
        ("arrest_max", arrest_max(branches)),
    ):
        row[f"growth_rate_{name}"] = g
        row[f"front_{name}"] = float(branches[n].front[k]) if k >= 0 else math.nan
        row[f"h_max_{name}"] = float(branches[n].h_max[k]) if k >= 0 else math.nan
    if not branch.folds:
        row["status"] = f"no fold: {row['branch_status']}"
    elif not math.isfinite(row["growth_rate_critical"]):
        # A coarse seed grid: the verdict cannot resolve the sign of its sheet's rate.
        row["status"] = f"the seed's sheet is {branch.sheets[0].stability}, not stable"
    elif branch.status not in ("ended", "reached"):
        row["status"] = f"branch incomplete: {row['branch_status']}"
    if row.get("film_seed_status"):
        row["status"] += f"; film seed failed: {row['film_seed_status']}"
    if options["front"]:
        above = 1.1 * float(np.nanmax(branch.growth_rate))
        try:
            stop = front_stop(params, above, model=options["model"])
            row["growth_rate_front_stops"] = stop.growth_rate
        except (ValueError, RuntimeError) as exc:
            row["status"] += f"; no front stop: {exc}"
    row["elapsed"] = time.perf_counter() - started
    return row


def _row_job(job):
    return _row_at(*job)


def phase_boundary(
    softness,
    params: Parameters | None = None,
    *,
    seed: xr.Dataset | None = None,
    domain=None,
    growth_rate_start: float = 2.5e-7,
    growth_rate_min: float = 1e-8,
    growth_rate_max: float = 1e-4,
    seed_time: float = 3e7,
    end_margin: float = 300.0,
    max_steps: int = 400,
    front: bool = True,
    film_seed: bool = True,
    workers: int = 1,
    horizon: float = STABILITY_HORIZON,
    log=None,
    model: str | None = None,
) -> xr.Dataset:
    """The phase boundaries over softness: g_c of the default drop, g_arrest_max, g_front.

    Definitions (see also the module docstring of :mod:`osmofilm.run.boundaries`
    and the docs' model page), per softness s, in 1/T:

    - ``growth_rate_front_stops``, g_front: the travelling front of a
      semi-infinite film stops (:func:`front_stop`); below it fronts recede.
    - ``growth_rate_arrest_max``, g_arrest_max: above it no stable arrested cap
      exists on the domain (the largest upper fold of a stable sheet of the
      branch of caps, :func:`arrested_branch`), so every start spreads.
    - ``growth_rate_critical``, g_c: the boundary of the paper's default drop
      (h0max = 20) as t -> infinity, by the chain of stable sheets its
      trajectory enters (the drop's front advances until it meets the first
      stable cap ahead of it); it equals g_arrest_max where the stable sheets
      overlap in g, as at every softness measured.
    - ``band``: 'bistable' where g_front < g_arrest_max (between the two a stable
      cap and an advancing front coexist: a small drop arrests, a film wider than
      the unstable cap of the same g spreads), 'creeping gap' where g_arrest_max <
      g_front (no stable cap, yet a semi-infinite front recedes: the film creeps
      until it fills the domain; its fate is the domain's).

    The finite-time class of a time-stepped diagram (Fig. 4 to t = 1e8) is a
    different thing: near the boundaries runs are still slow at t_end.

    At each softness (independently, so ``workers`` processes share the list) the
    seed is the arrested state the default drop reaches at ``growth_rate_start``
    (:func:`osmofilm.arrested_state <osmofilm.run.steady.arrested_state>` from a
    guess run to ``seed_time`` on ``domain``; where it spreads, at g / 3, g / 9, ...
    down to ``growth_rate_min``), its branch followed up in g through every fold to the
    domain end less ``end_margin``; the folds are listed along ``fold`` and the
    sheets between them, with their stability, along ``sheet``.  With ``film_seed``
    a wide film is a second seed; branches connected to neither start (an isola) are
    not seen (:func:`osmofilm.arrested_states
    <osmofilm.run.branches.arrested_states>` takes further seeds).  The fronts are
    planar (a round colony's front approaches it as it grows).

    Parameters
    ----------
    softness : sequence of float
        The softnesses s (> 0), any order.
    params : Parameters, optional
        The other parameters (default ``Parameters()``).
    seed : xarray.Dataset, optional
        A pinned arrested state to use as the seed at its own softness (which must
        be listed), instead of the default there.
    domain : Domain, optional
        Domain of the default seeds' guess runs (default ``Domain()``, planar on
        [0, 2000]); ``Domain(2000.0, 'radial')`` gives the boundary of round
        colonies.
    growth_rate_start, growth_rate_min, growth_rate_max : float
        The seeds' g (default below the rigid substrate's g_c = 5.1e-7, the lowest
        of all s), the lowest g tried for them, and the highest g the branch is
        followed to (1/T).
    seed_time : float
        Length of the seeds' guess runs (T): the pinned Newton needs the drop near
        its arrest, not arrested.
    end_margin : float
        The branch ends where the cap's front comes this close to the domain end (L).
    max_steps : int
        Cap on the continuation steps per softness.
    front : bool
        Compute g_front (False: NaN; saves 2.5-5 s per softness).
    film_seed : bool
        Also seed from a wide film (h0max = 300, run to 1e8 at the drop seed's g, then
        Newton): where it arrests on a state off the drop's branch, that branch is
        followed too and its folds and sheets join the others (``fold_branch``,
        ``sheet_branch`` = 1); where it lands on the drop's branch (every softness
        measured), ``film_seed_on_branch`` = 1.  About 3 s per softness.
    workers : int
        Processes working on the softnesses at once (1: in this process).
    horizon : float
        Time horizon of the stability verdicts (T).
    log : callable, optional
        Called with a line of text per softness done.
    model : str, optional
        The model (default: the seed's, else the paper's); ``params`` must be of its
        parameter class.  The result records it (``attrs['model']``).

    Returns
    -------
    xarray.Dataset
        Over ``softness`` (ascending): ``growth_rate_critical``,
        ``growth_rate_arrest_max``, ``growth_rate_front_stops`` (1/T; NaN where
        not found), ``front_critical`` and ``front_arrest_max`` (the cap at the
        fold, L), ``h_max_critical`` (h_a), ``band``, ``growth_rate_start``
        (the seed's g), ``steps`` (branch points), ``status`` ('ok' or what is
        missing) and ``elapsed`` (s); over (``softness``, ``fold``), NaN-padded:
        ``growth_rate_fold``, ``front_fold``, ``h_max_fold``, ``fold_type``
        ('max', 'min', ''), ``fold_branch`` (0 the drop's, 1 the film's, -1 padding);
        over (``softness``, ``sheet``): ``sheet_growth_rate_low``,
        ``sheet_growth_rate_high``, ``sheet_front_low``, ``sheet_front_high``,
        ``sheet_stability``, ``sheet_leading_growth_rate``, ``sheet_branch``; over
        ``softness``: ``film_seed_front`` (L) and ``film_seed_on_branch`` (1 on the
        drop's branch, 0 off it, -1 no state found or not computed).  Attributes: ``kind``,
        ``method = 'branch'``, ``geometry``, ``domain_length``, ``end_margin``,
        ``workers``, ``elapsed``, the fixed parameters (``param_*``),
        ``osmofilm_version``.

    Raises
    ------
    ValueError
        No softness, a softness <= 0, ``workers`` < 1, or a seed that is not a
        pinned arrested state at a listed softness.

    Examples
    --------
    >>> from osmofilm.run.boundaries import phase_boundary
    >>> phase_boundary([])
    Traceback (most recent call last):
    ...
    ValueError: softness must be a non-empty sequence of values > 0, got []
    """
    from ..io.results import netcdf_attrs
    from ..run.continuation import start_of
    from ..version import __version__

    values = np.unique(np.asarray(softness, dtype=float).ravel())
    if values.size == 0 or not np.all(values > 0):
        raise ValueError(
            f"softness must be a non-empty sequence of values > 0, got {list(softness)!r}"
        )
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an int >= 1, got {workers!r}")
    from ..run.steady import _model_of

    params = params or Parameters()
    model = _model_of(params, model, seed)
    seeds: dict = {}
    if seed is not None:
        start_of(seed)  # validates
        s_seed = float(seed.attrs["param_softness"])
        if not np.any(values == s_seed):
            raise ValueError(f"the seed's softness {s_seed:g} is not among the softnesses")
        seeds[s_seed] = seed
    options = dict(
        growth_rate_start=float(growth_rate_start),
        growth_rate_min=float(growth_rate_min),
        growth_rate_max=float(growth_rate_max),
        end_margin=float(end_margin),
        max_steps=int(max_steps),
        horizon=float(horizon),
        front=bool(front),
        domain=domain,
        seed_time=float(seed_time),
        film_seed=bool(film_seed),
        film_time=1e8,
        film_height=300.0,
        model=model,
    )
    started = time.perf_counter()
    jobs = [(float(s), params, seeds.get(float(s)), options) for s in values]
    rows = []

    def done(row):
        rows.append(row)
        if log is not None:
            log(
                f"s = {row['softness']:g}: g_c = {row.get('growth_rate_critical', math.nan):.6g}, "
                f"g_arrest_max = {row.get('growth_rate_arrest_max', math.nan):.6g}, g_front = "
                f"{row.get('growth_rate_front_stops', math.nan):.6g} ({row['status']}, "
                f"{row['elapsed']:.1f} s)"
            )

    if workers == 1 or len(jobs) == 1:
        for job in jobs:
            done(_row_at(*job))
    else:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor, as_completed

        method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
        with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=mp.get_context(method)) as ex:
            futures = [ex.submit(_row_job, job) for job in jobs]
            try:
                for future in as_completed(futures):
                    done(future.result())
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
    rows.sort(key=lambda r: r["softness"])
    ds = _boundary_dataset(values, rows)
    geometry = (
        getattr(domain, "geometry", "planar")
        if seed is None
        else str(seed.attrs.get("grid_geometry", "planar"))
    )
    fixed = {k: v for k, v in params.as_dict().items() if k not in ("softness", "growth_rate")}
    attrs = {
        "kind": "phase_boundary",
        "model": model,
        "method": "branch",
        "geometry": str(geometry),
        "domain_length": float(getattr(domain, "length", 2000.0)),
        "end_margin": float(end_margin),
        "workers": int(workers),
        "elapsed": round(time.perf_counter() - started, 3),
        "param": fixed,
        "osmofilm_version": __version__,
    }
    ds.attrs.update(netcdf_attrs(attrs))
    return ds


def _boundary_dataset(values: np.ndarray, rows: list[dict]) -> xr.Dataset:
    n_fold = max([len(r.get("folds", [])) for r in rows] + [1])
    n_sheet = max([len(r.get("sheets", [])) for r in rows] + [1])

    def column(name, fill=math.nan):
        return [r.get(name, fill) for r in rows]

    def padded(name, k, size, fill=math.nan):
        out = []
        for r in rows:
            items = [item[k] for item in r.get(name, [])]
            out.append(items + [fill] * (size - len(items)))
        return out

    g_c, g_a, g_f = (
        np.asarray(column(f"growth_rate_{n}"), float)
        for n in ("critical", "arrest_max", "front_stops")
    )
    band = np.where(
        np.isfinite(g_a) & np.isfinite(g_f),
        np.where(g_f < g_a, "bistable", "creeping gap"),
        "",
    )
    sf, ss = ("softness", "fold"), ("softness", "sheet")
    ds = xr.Dataset(
        {
            "growth_rate_critical": (
                "softness",
                g_c,
                {"long_name": "g_c: boundary of the default drop (t -> infinity)", "units": "1/T"},
            ),
            "growth_rate_arrest_max": (
                "softness",
                g_a,
                {"long_name": "g_arrest_max: largest g of a stable arrested cap", "units": "1/T"},
            ),
            "growth_rate_front_stops": (
                "softness",
                g_f,
                {"long_name": "g_front: the travelling front stops", "units": "1/T"},
            ),
            "front_critical": ("softness", column("front_critical"), {"units": "L"}),
            "h_max_critical": ("softness", column("h_max_critical"), {"units": "h_a"}),
            "front_arrest_max": ("softness", column("front_arrest_max"), {"units": "L"}),
            "band": ("softness", band.astype(str)),
            "growth_rate_start": ("softness", column("growth_rate_start"), {"units": "1/T"}),
            "steps": ("softness", np.asarray(column("steps", 0), int), {"units": "1"}),
            "status": ("softness", np.asarray(column("status", ""), str)),
            "elapsed_softness": ("softness", column("elapsed"), {"units": "s"}),
            "growth_rate_fold": (sf, padded("folds", 0, n_fold), {"units": "1/T"}),
            "front_fold": (sf, padded("folds", 1, n_fold), {"units": "L"}),
            "h_max_fold": (sf, padded("folds", 2, n_fold), {"units": "h_a"}),
            "fold_type": (sf, np.asarray(padded("folds", 3, n_fold, ""), str)),
            "fold_branch": (sf, np.asarray(padded("folds", 4, n_fold, -1), int), {"units": "1"}),
            "sheet_growth_rate_low": (ss, padded("sheets", 0, n_sheet), {"units": "1/T"}),
            "sheet_growth_rate_high": (ss, padded("sheets", 1, n_sheet), {"units": "1/T"}),
            "sheet_front_low": (ss, padded("sheets", 2, n_sheet), {"units": "L"}),
            "sheet_front_high": (ss, padded("sheets", 3, n_sheet), {"units": "L"}),
            "sheet_stability": (ss, np.asarray(padded("sheets", 4, n_sheet, ""), str)),
            "sheet_leading_growth_rate": (ss, padded("sheets", 5, n_sheet), {"units": "1/T"}),
            "sheet_branch": (ss, np.asarray(padded("sheets", 6, n_sheet, -1), int), {"units": "1"}),
            "film_seed_front": ("softness", column("film_seed_front"), {"units": "L"}),
            "film_seed_on_branch": (
                "softness",
                np.asarray(column("film_seed_on_branch", -1), int),
                {"units": "1"},
            ),
        },
        coords={
            "softness": ("softness", values, {"units": "1"}),
            "fold": ("fold", np.arange(n_fold)),
            "sheet": ("sheet", np.arange(n_sheet)),
        },
    )
    return ds
