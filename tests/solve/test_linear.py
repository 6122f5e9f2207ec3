"""The direct solver of the steady problems: band LU with a border against SuperLU."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import osmofilm
from osmofilm.solve.linear import BandBorderLU, factorize


def _bordered(n, border, lband, uband, seed=0):
    rng = np.random.default_rng(seed)
    diagonals = [rng.standard_normal(n - abs(k)) for k in range(-lband, uband + 1)]
    core = sp.diags(diagonals, range(-lband, uband + 1), shape=(n, n)).tolil()
    core.setdiag(core.diagonal() + 2.0 * (lband + uband + 1))  # well conditioned
    matrix = sp.lil_matrix((n + border, n + border))
    matrix[:n, :n] = core
    matrix[:n, n:] = rng.standard_normal((n, border))  # dense columns
    for k in range(border):  # sparse rows, as the pinning equations
        matrix[n + k, rng.integers(0, n, 3)] = 1.0
        matrix[n + k, n + k] = 1.0
    return matrix.tocsc()


@pytest.mark.parametrize("border", [0, 1, 2])
def test_band_with_a_border_solves_like_superlu(border):
    matrix = _bordered(300, border, lband=5, uband=8)
    lu = factorize(matrix)
    assert isinstance(lu, BandBorderLU) and lu.border == border
    assert (lu.lband, lu.uband) == (5, 8)
    rhs = np.random.default_rng(1).standard_normal(matrix.shape[0])
    np.testing.assert_allclose(lu.solve(rhs), spla.splu(matrix).solve(rhs), rtol=1e-10)


def test_a_matrix_without_a_narrow_band_goes_to_superlu():
    rng = np.random.default_rng(2)
    matrix = sp.random(60, 60, density=0.2, random_state=3) + 10.0 * sp.eye(60)
    lu = factorize(sp.csc_matrix(matrix))
    assert not isinstance(lu, BandBorderLU)
    rhs = rng.standard_normal(60)
    np.testing.assert_allclose(matrix @ lu.solve(rhs), rhs, atol=1e-10)


def test_a_singular_core_is_refused_by_the_band_solver():
    matrix = _bordered(50, 1, 1, 1).tolil()
    matrix[10, :] = 0.0  # a zero row in the core
    with pytest.raises(np.linalg.LinAlgError):
        BandBorderLU(matrix.tocsc(), 1, 1, 1)


def test_the_pinned_problems_jacobian_is_factorised_as_a_band_with_one_border():
    # The Jacobian of a front-pinned steady problem: the banded DAE Jacobian on the
    # band mapping plus the column of the front position and the pinning row.
    from osmofilm.solve.pinned import CoMovingProblem

    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    front = osmofilm.travelling_front(params)
    assert isinstance(front.problem, CoMovingProblem)
    matrix = front.problem.jacobian(front.z)
    lu = factorize(matrix)
    assert isinstance(lu, BandBorderLU) and lu.border == 1
    rhs = np.random.default_rng(4).standard_normal(matrix.shape[0])
    x = lu.solve(rhs)
    assert np.abs(matrix @ x - rhs).max() < 1e-8 * np.abs(rhs).max()
