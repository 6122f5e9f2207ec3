"""Direct solves with the Jacobians of the steady solvers: a banded core with a border.

The Jacobians of the front-pinned and co-moving problems (:mod:`osmofilm.solve.pinned`)
are block tridiagonal in the unknowns of the nodes (interleaved, so banded with the
bandwidths of :class:`osmofilm.solve.layout.Layout`) plus one or two border rows and
columns: the pinning equation and the dense column of the front position or speed.
A general sparse LU (SuperLU) reorders the whole matrix and fills in around the dense
column; LAPACK's band LU of the core and block elimination of the border is 6x faster
to factorise (4 against 26 ms for 11 466 unknowns, ``benchmarks/studies/steady_lu.py``)
and as accurate, with one step of iterative refinement for a core that is nearly
singular (the translation mode of a front).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

__all__ = ["BandBorderLU", "factorize"]

#: The widest band (kl + ku) factorised as a band; wider cores go to SuperLU.
MAX_BAND = 40
#: The most border rows and columns looked for.
MAX_BORDER = 3


class BandBorderLU:
    """LU factors of J = [[A, B], [C, D]], A banded (``lband``, ``uband``), with
    ``border`` rows and columns in B, C, D (dense).

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        J.
    border : int
        Number k of trailing rows and columns outside the band (0 <= k < n).
    lband, uband : int
        Bandwidths of the leading (n - k) block A.

    Raises
    ------
    numpy.linalg.LinAlgError
        A or the Schur complement D - C A^-1 B is singular.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.linear import factorize
    >>> J = sp.diags([1.0, 4.0, 1.0], [-1, 0, 1], shape=(60, 60)).tolil()
    >>> J[:, 59] = 1.0  # a dense last column
    >>> J[59, :] = 0.5
    >>> lu = factorize(J.tocsc())
    >>> type(lu).__name__, lu.border, (lu.lband, lu.uband)
    ('BandBorderLU', 1, (1, 1))
    >>> b = np.arange(60.0)
    >>> bool(np.allclose(J @ lu.solve(b), b))
    True
    """

    def __init__(self, matrix, border: int, lband: int, uband: int):
        matrix = sp.csr_matrix(matrix)
        n = matrix.shape[0]
        self.matrix, self.border, self.lband, self.uband = matrix, int(border), lband, uband
        self.core = core = n - self.border
        a = matrix[:core, :core].tocoo()
        band = np.zeros((2 * lband + uband + 1, core))
        band[lband + uband + a.row - a.col, a.col] = a.data
        self._lu, self._pivots, info = lapack.dgbtrf(band, lband, uband)
        if info != 0:
            raise np.linalg.LinAlgError(f"band LU: the core is singular (info {info})")
        if self.border:
            self._b = matrix[:core, core:].toarray()
            self._c = matrix[core:, :core].toarray()
            d = matrix[core:, core:].toarray()
            self._a_inv_b = self._core_solve(self._b)
            self._schur = d - self._c @ self._a_inv_b
            if not np.all(np.isfinite(self._schur)) or np.linalg.cond(self._schur) > 1e15:
                raise np.linalg.LinAlgError("band LU: the bordered matrix is singular")

    def _core_solve(self, rhs: np.ndarray) -> np.ndarray:
        x, info = lapack.dgbtrs(self._lu, self.lband, self.uband, rhs, self._pivots)
        if info != 0:
            raise np.linalg.LinAlgError(f"band LU: dgbtrs info {info}")
        return x

    def _eliminate(self, rhs: np.ndarray) -> np.ndarray:
        core = self.core
        y = self._core_solve(rhs[:core])
        if not self.border:
            return y
        mu = np.linalg.solve(self._schur, rhs[core:] - self._c @ y)
        return np.concatenate([y - self._a_inv_b @ mu, mu])

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """J^-1 rhs, shape (n,), with one step of iterative refinement."""
        rhs = np.asarray(rhs, float)
        x = self._eliminate(rhs)
        return x + self._eliminate(rhs - self.matrix @ x)


def _bandwidths(rows: np.ndarray, cols: np.ndarray, size: int) -> tuple[int, int]:
    inside = (rows < size) & (cols < size)
    if not np.any(inside):
        return 0, 0
    offset = rows[inside] - cols[inside]
    return max(int(offset.max()), 0), max(int(-offset.min()), 0)


def factorize(matrix, max_band: int = MAX_BAND, max_border: int = MAX_BORDER):
    """A factorisation of the sparse square ``matrix`` with a ``solve(rhs)`` method.

    The fewest trailing rows and columns (at most ``max_border``) whose removal
    leaves a band of kl + ku <= ``max_band`` are taken as the border of a
    :class:`BandBorderLU`; a matrix with no such band, or whose band LU fails, gets
    SuperLU's (:func:`scipy.sparse.linalg.splu`).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.linear import factorize
    >>> banded = sp.diags([1.0, 3.0, 1.0], [-1, 0, 1], shape=(50, 50), format="csc")
    >>> type(factorize(banded)).__name__, factorize(banded).border
    ('BandBorderLU', 0)
    >>> dense = sp.csc_matrix(np.eye(50) + np.ones((50, 50)))  # no band
    >>> type(factorize(dense)).__name__
    'SuperLU'
    """
    matrix = sp.csc_matrix(matrix)
    n = matrix.shape[0]
    coo = matrix.tocoo()
    for border in range(0, min(max_border, n - 1) + 1):
        lband, uband = _bandwidths(coo.row, coo.col, n - border)
        if lband + uband <= max_band:
            try:
                return BandBorderLU(matrix, border, lband, uband)
            except np.linalg.LinAlgError:
                break
    return spla.splu(matrix)
