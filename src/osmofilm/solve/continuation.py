"""Pseudo-arclength continuation on a bordered sparse system, with step control and folds.

A branch of solutions of R(z, lambda) = 0 (z of size K, one parameter lambda) is
followed in the arclength sigma of the weighted norm
``||(dz, dlambda)||^2 = sum_i w_i dz_i^2 + dlambda^2``: from a point (z_k, lambda_k)
with unit tangent t_k = (tz, tl), the predictor (z_k + ds tz, lambda_k + ds tl)
is corrected by Newton's method on the bordered system

    R(z, lambda) = 0,   <tz, W (z - z_pred)> + tl (lambda - lambda_pred) = 0,

whose (K + 1) x (K + 1) Jacobian [[J, R_lambda], [(W tz)^T, tl]] is solved by
block elimination on the factors of J (J the problem's own sparse Jacobian, a
band with its own border: :func:`osmofilm.solve.linear.factorize`; R_lambda =
dR/dlambda one forward difference, one extra residual per Newton iteration),
refined once.  The next tangent
solves [[J, R_lambda], [(W t_k)^T, tl_k]] t = (0, 1), normalised, so it keeps the
orientation of t_k and passes folds.  A fold (a limit point in lambda) is where
tl changes sign between two points; it is then located by a regula falsi in the
arclength between them (the corrector from the earlier point at trial step
lengths) to ``|tl| < fold_tol``.

The problem is a :class:`ParameterFamily` (or anything with its four methods):
:func:`pseudo_arclength` knows nothing of the physics.  Units: lambda is the
continuation coordinate (e.g. log10 g), whatever the family makes of it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..model.parameters import Parameters, unknown_parameter_message
from .linear import factorize

__all__ = [
    "SCALES",
    "ParameterFamily",
    "BranchPoint",
    "Branch",
    "pseudo_arclength",
    "parameter_derivative",
]

#: Values of ``ParameterFamily(scale=...)``: lambda = log10(value) or value / reference.
SCALES = ("log", "linear")


class ParameterFamily:
    """The problems built by ``factory`` along one parameter of :class:`~osmofilm.Parameters`.

    Turns a problem with fixed parameters (residual(z), jacobian(z),
    scaled_norm(z, res), physical(z), mass(), as
    :class:`osmofilm.solve.pinned.PinnedProblem` and
    :class:`~osmofilm.solve.pinned.CoMovingProblem` have them) into one with the
    continuation coordinate lambda as a second argument.  The problems of the
    last few lambda are cached.

    Parameters
    ----------
    factory : callable
        ``factory(params)`` returns the problem for these parameters.
    params : Parameters
        The parameters at the start; all but ``name`` stay fixed.
    name : str
        The field continued in (e.g. ``'growth_rate'``, ``'softness'``).
    scale : {'log', 'linear'}
        lambda = log10(value) ('log', the value must stay > 0) or value / reference
        ('linear', reference ``|value at the start|``, or 1 if that is 0).

    Attributes
    ----------
    params, name, scale, reference :
        As given (``reference`` the linear scale's unit).

    Raises
    ------
    ValueError
        ``name`` is not a field of Parameters (with the closest field), an unknown
        scale, or 'log' of a value <= 0.

    Examples
    --------
    >>> from osmofilm.solve.continuation import ParameterFamily
    >>> family = ParameterFamily(lambda p: p, osmofilm.Parameters(growth_rate=1e-6), "growth_rate")
    >>> family.coordinate(1e-6), family.value(-5.0)
    (-6.0, 1e-05)
    >>> family.problem(-5.0).growth_rate
    1e-05
    >>> ParameterFamily(lambda p: p, osmofilm.Parameters(), "growthrate")
    Traceback (most recent call last):
    ...
    ValueError: unknown parameter 'growthrate'; did you mean 'growth_rate'? (known: ...)
    """

    def __init__(self, factory: Callable, params: Parameters, name: str, scale: str = "log"):
        if name not in Parameters.names():
            raise ValueError(unknown_parameter_message(name))
        if scale not in SCALES:
            raise ValueError(f"scale must be one of {SCALES}, got {scale!r}")
        start = float(getattr(params, name))
        if scale == "log" and not start > 0.0:
            raise ValueError(f"scale='log' needs {name} > 0, got {start!r} (use scale='linear')")
        self.factory, self.params, self.name, self.scale = factory, params, name, scale
        self.reference = abs(start) if (scale == "linear" and start != 0.0) else 1.0
        self._cache: dict[float, object] = {}

    def coordinate(self, value: float) -> float:
        """lambda of a parameter value."""
        if self.scale == "log":
            return math.log10(value)
        return float(value) / self.reference

    def value(self, lam: float) -> float:
        """The parameter value at lambda."""
        return 10.0 ** float(lam) if self.scale == "log" else float(lam) * self.reference

    def parameters(self, lam: float) -> Parameters:
        """The Parameters at lambda (validated: ValueError out of the allowed range)."""
        return self.params.replace(**{self.name: self.value(lam)})

    def problem(self, lam: float):
        """The problem at lambda (cached)."""
        lam = float(lam)
        if lam not in self._cache:
            if len(self._cache) > 3:
                self._cache.clear()
            self._cache[lam] = self.factory(self.parameters(lam))
        return self._cache[lam]

    def residual(self, z: np.ndarray, lam: float) -> np.ndarray:
        """R(z, lambda), shape (K,)."""
        return self.problem(lam).residual(z)

    def jacobian(self, z: np.ndarray, lam: float) -> sp.spmatrix:
        """dR/dz at lambda, shape (K, K)."""
        return self.problem(lam).jacobian(z)

    def norm(self, z: np.ndarray, lam: float, res: np.ndarray) -> float:
        """The problem's scaled residual norm."""
        return self.problem(lam).scaled_norm(z, res)

    def physical(self, z: np.ndarray, lam: float) -> bool:
        """The problem's physical range."""
        return bool(self.problem(lam).physical(z))


def parameter_derivative(family, z: np.ndarray, lam: float, res: np.ndarray | None = None):
    """dR/dlambda by one forward difference (step 1e-6 (1 + ``|lambda|``)), shape (K,).

    Examples
    --------
    >>> from osmofilm.solve.continuation import parameter_derivative
    >>> class Line:
    ...     def residual(self, z, lam): return z - 3.0 * lam
    >>> np.round(parameter_derivative(Line(), np.zeros(2), 1.0), 6).tolist()
    [-3.0, -3.0]
    """
    if res is None:
        res = family.residual(z, lam)
    delta = 1e-6 * (1.0 + abs(lam))
    return (family.residual(z, lam + delta) - res) / delta


@dataclass(eq=False)
class BranchPoint:
    """One point of a branch: the solution, lambda, the tangent's lambda component
    ``tl`` (d lambda / d sigma), the arclength, the Newton iterations and scaled
    residual, the step length that reached it, whether it is a located fold,
    ``extra`` (what the caller's ``measure`` returned) and whether it was landed on
    one of the ``marks`` of :func:`pseudo_arclength`.

    Examples
    --------
    >>> from osmofilm.solve.continuation import BranchPoint
    >>> BranchPoint(np.zeros(2), 0.5, 1.0, 0.0).fold
    False
    """

    z: np.ndarray
    lam: float
    tl: float
    arclength: float
    iterations: int = 0
    residual: float = math.nan
    step: float = math.nan
    fold: bool = False
    extra: dict = field(default_factory=dict)
    mark: bool = False


@dataclass
class Branch:
    """The points of :func:`pseudo_arclength` in order (folds included where located),
    and how it ended: ``status`` 'reached' (lambda = stop), 'fold' (stopped at the
    first fold), 'ended' (by ``end``), 'max_steps' or 'failed' (``message`` says where and why).

    Examples
    --------
    >>> from osmofilm.solve.continuation import Branch
    >>> Branch([], "reached").folds
    []
    """

    points: list
    status: str
    message: str = ""

    @property
    def folds(self) -> list:
        """The located fold points."""
        return [p for p in self.points if p.fold]


class _Failure(Exception):
    pass


def pseudo_arclength(
    family,
    z0: np.ndarray,
    lam0: float,
    stop: float,
    *,
    weights,
    step: float = 0.02,
    min_step: float = 1e-5,
    max_step: float = 0.2,
    max_steps: int = 100,
    tol: float = 1e-3,
    max_newton: int = 8,
    fast: int = 3,
    grow: float = 1.6,
    stop_at_fold: bool = False,
    fold_tol: float = 1e-3,
    marks=(),
    measure: Callable | None = None,
    end: Callable | None = None,
    log: Callable | None = None,
) -> Branch:
    """Follow the branch through (z0, lam0) towards lambda = ``stop``.

    Parameters
    ----------
    family :
        ``residual(z, lam)``, ``jacobian(z, lam)`` (sparse, K x K),
        ``norm(z, lam, res)`` (the scaled residual norm, converged below ``tol``)
        and ``physical(z, lam)``; e.g. a :class:`ParameterFamily`.
    z0 : numpy.ndarray, shape (K,)
        A solution at ``lam0`` (its norm below ``tol``).
    lam0, stop : float
        Start and target of lambda; the branch sets out towards ``stop``.
    weights : numpy.ndarray, shape (K,), or callable
        w_i of the arclength norm (e.g. 1 / (K scale_i^2), so that the state
        counts as its relative RMS change), or ``weights(z)`` returning them,
        evaluated afresh at every point (for fields whose size changes by orders
        of magnitude along the branch).
    step, min_step, max_step : float
        First, smallest and largest arclength step.
    max_steps : int
        Cap on the continuation steps (fold location not counted).
    tol, max_newton :
        Corrector tolerance (on ``family.norm``) and iterations per step.
    fast, grow :
        A step that converged in <= ``fast`` iterations lets the next grow by
        ``grow`` (up to ``max_step``); > ``max_newton`` - 2 iterations shrink it by
        0.7; a failure (no convergence, an unphysical iterate, parameters out of
        range) halves it and retries, down to ``min_step``.
    stop_at_fold : bool
        End the branch at the first located fold (status 'fold').
    fold_tol : float
        A fold is located when ``|tl|`` < fold_tol (or after 8 trials).
    marks : sequence of float
        Values of lambda to land on exactly on the way (Newton at fixed lambda from
        the interpolated state when a step passes one; ``mark = True``), so that
        the steps can be long and the output still on a chosen grid.
    measure : callable, optional
        ``measure(z, lam)`` returns a dict stored in each point's ``extra``
        (e.g. the stability), evaluated at every point kept.
    log : callable, optional
        Called with a line of text after every point.

    Returns
    -------
    Branch
        The points (the start first; if ``stop`` is reached, the last exactly at
        it), and the status.  A failure (``min_step`` reached) returns the branch
        so far with status 'failed' and a message with lambda and the residual.

    Examples
    --------
    The branch z^2 + lambda = 0 from (1, -1) towards lambda = 1 turns at the fold
    lambda = 0, z = 0, and comes back along z < 0:

    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.continuation import pseudo_arclength
    >>> class Parabola:
    ...     def residual(self, z, lam): return np.array([z[0] ** 2 + lam])
    ...     def jacobian(self, z, lam): return sp.csc_matrix([[2.0 * z[0]]])
    ...     def norm(self, z, lam, res): return float(abs(res[0])) / 1e-10
    ...     def physical(self, z, lam): return True
    >>> branch = pseudo_arclength(Parabola(), np.array([1.0]), -1.0, 1.0, weights=np.ones(1),
    ...                           step=0.1, max_step=0.3, max_steps=30)
    >>> [(abs(p.lam) < 1e-6, abs(float(p.z[0])) < 1e-3) for p in branch.folds]
    [(True, True)]
    >>> branch.status, bool(branch.points[-1].z[0] < -1.0)  # back along z < 0
    ('max_steps', True)
    """
    if callable(weights):
        weigh = weights
    else:
        fixed_weights = np.asarray(weights, float)

        def weigh(z):
            return fixed_weights

    weights = weigh(np.asarray(z0, float))
    direction = 1.0 if stop >= lam0 else -1.0
    z = np.array(z0, float)
    lam = float(lam0)

    def bordered(J, r_lam, tz, tl, rhs):
        """Solve [[J, r_lam], [(W tz)^T, tl]] x = rhs by block elimination on the LU of
        J (the dense border row would make SuperLU fill in: 1 s instead of 10 ms for
        5e3 unknowns), with one step of iterative refinement (J is near-singular at
        a fold)."""
        lu = factorize(J)
        a = lu.solve(r_lam)
        row = weights * tz

        def solve(f):
            b = lu.solve(f[:-1])
            mu = (f[-1] - row @ b) / (tl - row @ a)
            return np.append(b - mu * a, mu)

        x = solve(rhs)
        defect = rhs - np.append(J @ x[:-1] + r_lam * x[-1], row @ x[:-1] + tl * x[-1])
        return x + solve(defect)

    def tangent(z, lam, previous):
        res = family.residual(z, lam)
        r_lam = parameter_derivative(family, z, lam, res)
        J = family.jacobian(z, lam)
        if previous is None:
            dz = factorize(J).solve(-r_lam)
            t = np.append(dz, 1.0)
            t *= direction
        else:
            rhs = np.zeros(z.size + 1)
            rhs[-1] = 1.0
            t = bordered(J, r_lam, previous[:-1], previous[-1], rhs)
        size = math.sqrt(float(np.sum(weights * t[:-1] ** 2) + t[-1] ** 2))
        return t / size

    def correct(z, lam, t, ds):
        """Newton on the bordered system from the predictor; (z, lam, iterations, norm)."""
        zp, lp = z + ds * t[:-1], lam + ds * t[-1]
        x, lx = zp.copy(), lp
        for it in range(1, max_newton + 1):
            try:
                res = family.residual(x, lx)
                r_lam = parameter_derivative(family, x, lx, res)
                J = family.jacobian(x, lx)
            except ValueError as exc:  # parameters out of their range
                raise _Failure(str(exc)) from exc
            arc = float(np.sum(weights * t[:-1] * (x - zp)) + t[-1] * (lx - lp))
            delta = bordered(J, r_lam, t[:-1], t[-1], -np.append(res, arc))
            x, lx = x + delta[:-1], float(lx + delta[-1])
            if not (np.all(np.isfinite(x)) and math.isfinite(lx)):
                raise _Failure("non-finite iterate")
            try:
                if not family.physical(x, lx):
                    raise _Failure(f"unphysical iterate at lambda = {lx:.6g}")
                norm = family.norm(x, lx, family.residual(x, lx))
            except ValueError as exc:
                raise _Failure(str(exc)) from exc
            if norm < tol:
                return x, lx, it, norm
        raise _Failure(f"no convergence in {max_newton} iterations (scaled residual {norm:.3g})")

    def fixed(z, lam, target):
        """Newton at lambda = target from (z, lam) + the tangent's first-order shift."""
        x = z.copy()
        for it in range(1, max_newton + 1):
            res = family.residual(x, target)
            x = x + factorize(family.jacobian(x, target)).solve(-res)
            if not family.physical(x, target):
                raise _Failure(f"unphysical iterate at lambda = {target:.6g}")
            norm = family.norm(x, target, family.residual(x, target))
            if norm < tol:
                return x, it, norm
        raise _Failure(f"no convergence at lambda = {target:.6g} (scaled residual {norm:.3g})")

    def keep(point) -> str:
        """Store the point; the reason to end the branch there ('' to go on)."""
        if measure is not None:
            point.extra = dict(measure(point.z, point.lam))
        points.append(point)
        if log is not None:
            extra = " ".join(f"{k}={v:.6g}" for k, v in point.extra.items())
            kind = "fold " if point.fold else ""
            log(
                f"{kind}point {len(points) - 1}: lambda={point.lam:.6g} tl={point.tl:+.3g} "
                f"ds={point.step:.3g} newton={point.iterations} {extra}"
            )
        return str(end(point) or "") if end is not None else ""

    res0 = family.residual(z, lam)
    norm0 = family.norm(z, lam, res0)
    if not norm0 < tol:
        raise ValueError(
            f"the start is not a solution: scaled residual {norm0:.3g} at lambda = {lam:.6g} "
            f"(tolerance {tol:g})"
        )
    t = tangent(z, lam, None)
    points: list[BranchPoint] = []
    why = keep(BranchPoint(z, lam, float(t[-1]), 0.0, 0, norm0, 0.0))
    if why:
        return Branch(points, "ended", why)
    sigma, ds = 0.0, float(step)
    pending = sorted((float(m) for m in marks), key=lambda m: direction * m)
    pending = [m for m in pending if (m - lam) * direction > 0 and (stop - m) * direction > 0]
    for _ in range(max_steps):
        while True:
            try:
                zn, ln, iterations, norm = correct(z, lam, t, ds)
                tn = tangent(zn, ln, t)
                break
            except (_Failure, RuntimeError) as exc:
                ds *= 0.5
                if ds < min_step:
                    return Branch(
                        points,
                        "failed",
                        f"continuation failed after lambda = {lam:.6g}: {exc}; step "
                        f"{ds:.3g} < min_step = {min_step:g} (last scaled residual "
                        f"{points[-1].residual:.3g})",
                    )
        # Marks passed by this step (before any fold of it: the branch is monotone in lambda
        # between folds, and a step that passes a fold is caught below).
        if np.sign(tn[-1]) == np.sign(t[-1]):
            while pending and (ln - pending[0]) * direction >= 0.0:
                m = pending.pop(0)
                frac = (m - lam) / (ln - lam)
                try:
                    zm, itm, nm = fixed(z + frac * (zn - z), m, m)
                except _Failure:
                    try:  # from the nearer end of the step
                        zm, itm, nm = fixed((z if frac < 0.5 else zn).copy(), m, m)
                    except _Failure:
                        if log is not None:
                            log(f"mark lambda = {m:.6g} not landed on (Newton failed)")
                        continue
                tlm = float(t[-1] + frac * (tn[-1] - t[-1]))
                why = keep(BranchPoint(zm, m, tlm, sigma + frac * ds, itm, nm, ds, mark=True))
                if why:
                    return Branch(points, "ended", why)
        # Passed the target: land on it exactly.
        if (ln - stop) * direction >= 0.0 and not (lam - stop) * direction >= 0.0:
            frac = (stop - lam) / (ln - lam)
            guess = z + frac * (zn - z)
            try:
                zs, iterations, norm = fixed(guess, stop, stop)
            except _Failure:
                zs = None
            if zs is not None:
                ts = tangent(zs, stop, t)
                keep(
                    BranchPoint(
                        zs, float(stop), float(ts[-1]), sigma + frac * ds, iterations, norm, ds
                    )
                )
                return Branch(points, "reached")
        # A fold between (z, lam) and (zn, ln): locate it by regula falsi in the arclength.
        if np.sign(tn[-1]) != np.sign(t[-1]) and t[-1] != 0.0:
            a, fa, b, fb = 0.0, float(t[-1]), ds, float(tn[-1])
            best = None
            for _ in range(8):
                trial = (a * fb - b * fa) / (fb - fa)
                try:
                    zf, lf, itf, nf = correct(z, lam, t, trial)
                    tf = tangent(zf, lf, t)
                except (_Failure, RuntimeError):
                    break
                best = (zf, lf, tf, itf, nf, trial)
                if abs(tf[-1]) < fold_tol:
                    break
                if np.sign(tf[-1]) == np.sign(fa):
                    a, fa, fb = trial, float(tf[-1]), 0.5 * fb
                else:
                    b, fb, fa = trial, float(tf[-1]), 0.5 * fa
            if best is not None:
                zf, lf, tf, itf, nf, trial = best
                why = keep(
                    BranchPoint(zf, lf, float(tf[-1]), sigma + trial, itf, nf, trial, fold=True)
                )
                if stop_at_fold:
                    return Branch(points, "fold")
                if why:
                    return Branch(points, "ended", why)
        sigma += ds
        z, lam, t = zn, ln, tn
        weights = weigh(z)
        why = keep(BranchPoint(z, lam, float(t[-1]), sigma, iterations, norm, ds))
        if why:
            return Branch(points, "ended", why)
        if iterations <= fast:
            ds = min(ds * grow, max_step)
        elif iterations > max_newton - 2:
            ds *= 0.7
    return Branch(points, "max_steps")
