import numpy as np
import pytest

from osmofilm import Parameters, State, parabolic_drop, refined_grid
from osmofilm.dae import H, PSI, XI, P, M, FilmDAE
from osmofilm.physics import disjoining_slope


def _fd_jacobian(dae, y, yp, cj):
    def res(yy, yq):
        out = np.empty(dae.size)
        dae.residual(0.0, yy, yq, out)
        return out

    jac = np.zeros((dae.size, dae.size))
    for j in range(dae.size):
        eps = 1e-7 * max(1.0, abs(y[j]))
        e = np.zeros(dae.size)
        e[j] = eps
        jac[:, j] = (res(y + e, yp + cj * e) - res(y - e, yp - cj * e)) / (2 * eps)
    return jac


@pytest.mark.parametrize("growth_rate, track_exchange", [(0.0, False), (5.3e-6, False),
                                                          (5.3e-6, True)])
def test_analytic_jacobian_matches_finite_differences(growth_rate, track_exchange,
                                                      perturbed_problem):
    dae, y, yp = perturbed_problem(Parameters(softness=1e2, growth_rate=growth_rate), 0,
                                   track_exchange)
    cj = 3.7
    analytic = dae.jacobian_matrix(y, cj).toarray()
    numeric = _fd_jacobian(dae, y, yp, cj)
    scale = np.abs(numeric).max()
    assert np.abs(analytic - numeric).max() <= 1e-6 * scale
    # The declared band holds every nonzero and is no wider than needed (the
    # per-node ordering of unknowns and equations is chosen for that).
    rows, cols = np.nonzero(numeric)
    assert (rows - cols).max() == dae.lband and (cols - rows).max() == dae.uband


def test_consistent_initial_values_solve_the_algebraic_equations():
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(200.0, centres=[50.0], fine_spacing=0.5)
    dae = FilmDAE(params, grid)
    y0, yp0 = dae.consistent_initial(parabolic_drop(grid, params))
    res = np.empty(dae.size)
    dae.residual(0.0, y0, yp0, res)
    assert np.abs(res).max() < 1e-12


def test_flat_film_is_stationary_up_to_the_disjoining_pressure():
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(200.0, centres=[50.0], fine_spacing=0.5)
    hstar = params.max_height
    N = grid.size
    state = State(h=np.full(N, hstar), psi=np.full(N, hstar * params.phi_eq), xi=np.zeros(N))
    dae = FilmDAE(params, grid)
    y0, yp0 = dae.consistent_initial(state)
    rates = dae.rates(y0)
    expected = -params.osmotic_mobility * disjoining_slope(hstar)
    assert expected == pytest.approx(-5.787e-9, rel=1e-3)
    assert np.all(rates["growth"] == 0.0)
    np.testing.assert_allclose(rates["osmotic_flux"], expected, rtol=1e-12)
    np.testing.assert_allclose(yp0[H::5], expected, rtol=1e-12)   # dh/dt = j_o
    assert np.all(yp0[PSI::5] == 0.0)                              # dPsi/dt = 0
    assert np.abs(yp0[XI::5]).max() < 1e-20                        # dxi/dt = 0
    assert np.all(yp0[P::5] == 0.0) and np.all(yp0[M::5] == 0.0)   # algebraic


def test_state_validation():
    with pytest.raises(ValueError, match="h must be > 0"):
        State(h=np.array([1.0, 0.0, 1.0]), psi=np.array([0.5, 0.1, 0.5]), xi=np.zeros(3))
    with pytest.raises(ValueError, match="phi"):
        State(h=np.ones(3), psi=np.array([0.5, 1.0, 0.5]), xi=np.zeros(3))
    with pytest.raises(ValueError, match="one shape"):
        State(h=np.ones(3), psi=np.full(4, 0.5), xi=np.zeros(3))
    with pytest.raises(ValueError, match="h0max"):
        parabolic_drop(refined_grid(100.0, centres=[10.0]), h0max=0.5)


@pytest.mark.parametrize("growth_rate, track_exchange", [(0.0, False), (5.3e-6, True)])
def test_fast_residual_equals_the_reference_assembly(growth_rate, track_exchange,
                                                     perturbed_problem):
    dae, y, yp = perturbed_problem(Parameters(softness=1e2, growth_rate=growth_rate), 5,
                                   track_exchange)
    fast = np.empty(dae.size)
    dae.residual(0.0, y, yp, fast)
    ref = dae.reference_residual(y, yp)
    np.testing.assert_allclose(fast, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
