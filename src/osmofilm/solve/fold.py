"""Folds continued in a second parameter: the minimally augmented system.

A fold (limit point) of the branch R(z, a) = 0 in the first parameter a is where the
Jacobian J = dR/dz is singular.  With vectors b, c that are not orthogonal to its
left and right null vectors, the bordered system

    [[J, b], [c^T, 0]] (v, g) = (0, 1)

is regular near the fold and g(z, a) = 0 exactly there (Govaerts, *Numerical
Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, ch. 4).  The fold
curve in a second parameter b2 is then the branch of

    G(z, a; b2) = (R(z, a), g(z, a)) = 0

in the unknowns (z, a), which :func:`osmofilm.solve.continuation.pseudo_arclength`
follows like any other branch.  The derivatives of g need no second derivatives
of R written out: with w from the transposed system [[J^T, c], [b^T, 0]] (w, g) =
(0, 1), dg/dz_k = -w^T (dJ/dz_k) v, which by the symmetry of second derivatives is
the k-th entry of -(d/de J(z + e v))^T w, a central difference of two Jacobians
(and dg/da = -w^T (dJ/da) v another).  b and c are refreshed with w and v at every
point of the curve, so the bordered system stays well conditioned as the null
vectors turn.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from .linear import factorize

__all__ = ["FoldFamily", "null_vectors"]


def _bordered(matrix, column: np.ndarray, row: np.ndarray):
    """The factors of [[matrix, column], [row^T, 0]]."""
    return factorize(
        sp.bmat(
            [[matrix, sp.csc_matrix(column[:, None])], [sp.csr_matrix(row[None, :]), None]],
            format="csc",
        )
    )


def null_vectors(jacobian, iterations: int = 3, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Approximate right and left null vectors (v, w) of a nearly singular sparse
    matrix by inverse iteration, each of unit 2-norm.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.fold import null_vectors
    >>> J = sp.csc_matrix(np.diag([1e-9, 1.0, 2.0]))
    >>> v, w = null_vectors(J)
    >>> np.round(np.abs(v), 6).tolist(), np.round(np.abs(w), 6).tolist()
    ([1.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    """
    rng = np.random.default_rng(seed)
    out = []
    for matrix in (jacobian, jacobian.T):
        matrix = sp.csc_matrix(matrix)
        try:
            lu = factorize(matrix)
        except (RuntimeError, np.linalg.LinAlgError):  # exactly singular: shift it off
            size = float(np.abs(matrix.data).max()) if matrix.nnz else 1.0
            lu = factorize(matrix + 1e-10 * max(size, 1.0) * sp.eye(matrix.shape[0]))
        x = rng.standard_normal(matrix.shape[0])
        for _ in range(iterations):
            x = lu.solve(x / np.linalg.norm(x))
        out.append(x / np.linalg.norm(x))
    return out[0], out[1]


class FoldFamily:
    """The fold of a one-parameter family as a family in a second parameter.

    Unknowns Z = (z, a): the base problem's unknowns and the first parameter's
    continuation coordinate a; the second coordinate lam is the continuation
    parameter of :func:`osmofilm.solve.continuation.pseudo_arclength`.

    Parameters
    ----------
    problem : callable
        ``problem(a, lam)`` returns the base problem (``residual(z)``,
        ``jacobian(z)``, ``scaled_norm(z, res)``, ``physical(z)``, as
        :class:`~osmofilm.solve.pinned.PinnedProblem`); cache it if it is costly.
    z, a, lam : numpy.ndarray, float, float
        A point at (or next to) a fold, used to start the null vectors.
    a_tol : float
        Tolerance on a of the fold condition: the scaled norm of g is
        ``|g / (dg/da)| / a_tol`` (g vanishes linearly in a at the fold, so this
        estimates the distance in a), combined with the base problem's norm by max.

    Examples
    --------
    The fold of z^2 + a = 0 at a = 0, followed in lam where the family is
    z^2 + a - lam = 0: the fold sits at a = lam, z = 0.

    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.fold import FoldFamily
    >>> class Parabola:
    ...     def __init__(self, a, lam): self.a, self.lam = a, lam
    ...     def residual(self, z): return np.array([z[0] ** 2 + self.a - self.lam])
    ...     def jacobian(self, z): return sp.csc_matrix([[2.0 * z[0]]])
    ...     def scaled_norm(self, z, res): return float(abs(res[0])) / 1e-10
    ...     def physical(self, z): return True
    >>> family = FoldFamily(Parabola, np.array([1e-3]), 0.0, 0.0)
    >>> Z = np.array([0.0, 0.5])
    >>> bool(np.allclose(family.residual(Z, 0.5), 0.0, atol=1e-12))  # on the fold curve
    True
    """

    def __init__(self, problem: Callable, z: np.ndarray, a: float, lam: float, a_tol=1e-7):
        self.problem, self.a_tol = problem, float(a_tol)
        jac = problem(a, lam).jacobian(z)
        self.right, self.left = null_vectors(jac)
        self._last: tuple | None = None

    def _g(self, problem, z):
        jac = problem.jacobian(z)
        solution = _bordered(jac, self.left, self.right).solve(np.append(np.zeros(z.size), 1.0))
        return jac, solution[:-1], float(solution[-1])

    def residual(self, Z: np.ndarray, lam: float) -> np.ndarray:
        """(R(z, a), g(z, a)) at lam, shape (K + 1,)."""
        z, a = Z[:-1], float(Z[-1])
        problem = self.problem(a, lam)
        _, _, g = self._g(problem, z)
        return np.append(problem.residual(z), g)

    def jacobian(self, Z: np.ndarray, lam: float) -> sp.csc_matrix:
        """d(R, g)/d(z, a) at lam, shape (K + 1, K + 1): J with the column dR/da (one
        forward difference) and the row (dg/dz, dg/da) (central differences of J)."""
        z, a = Z[:-1], float(Z[-1])
        problem = self.problem(a, lam)
        jac, v, g = self._g(problem, z)
        transposed = _bordered(sp.csc_matrix(jac.T), self.right, self.left)
        w = transposed.solve(np.append(np.zeros(z.size), 1.0))[:-1]
        delta_a = 1e-6 * (1.0 + abs(a))
        r_a = (self.problem(a + delta_a, lam).residual(z) - problem.residual(z)) / delta_a
        eps = 1e-7 * (1.0 + float(np.linalg.norm(z))) / max(float(np.linalg.norm(v)), 1e-300)
        dj_v = (problem.jacobian(z + eps * v) - problem.jacobian(z - eps * v)) / (2.0 * eps)
        g_z = -(dj_v.T @ w)
        plus, minus = self.problem(a + delta_a, lam), self.problem(a - delta_a, lam)
        dj_a = (plus.jacobian(z) - minus.jacobian(z)) / (2.0 * delta_a)
        g_a = -float(w @ (dj_a @ v))
        self._last = (v, w, g_a)
        return sp.bmat(
            [
                [jac, sp.csc_matrix(r_a[:, None])],
                [sp.csr_matrix(g_z[None, :]), sp.csc_matrix([[g_a]])],
            ],
            format="csc",
        )

    def norm(self, Z: np.ndarray, lam: float, res: np.ndarray) -> float:
        """max(base norm of R, ``|g / (dg/da)| / a_tol``)."""
        z, a = Z[:-1], float(Z[-1])
        base = self.problem(a, lam).scaled_norm(z, res[:-1])
        g_a = self._last[2] if self._last is not None else math.nan
        if not (math.isfinite(g_a) and g_a != 0.0):
            self.jacobian(Z, lam)
            g_a = self._last[2]
        return max(float(base), abs(float(res[-1]) / g_a) / self.a_tol)

    def physical(self, Z: np.ndarray, lam: float) -> bool:
        """The base problem's physical range."""
        return bool(self.problem(float(Z[-1]), lam).physical(Z[:-1]))

    def refresh(self) -> None:
        """Take the null vectors of the last Jacobian as the new borders (call at each
        point of the curve: the bordered system stays well conditioned)."""
        if self._last is not None:
            v, w, _ = self._last
            self.right = v / np.linalg.norm(v)
            self.left = w / np.linalg.norm(w)
