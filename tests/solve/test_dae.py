"""The DAE: its analytic Jacobian, its tie to the free energy, and its layout."""

import numpy as np
import pytest

from helpers import EQ_P, EQ_XI, PSI, XI, H, M, P, jacobian_error
from helpers import fd_jacobian as _fd_jacobian
from helpers import residual as _residual
from helpers import strong_problem as _strong_problem
from osmofilm import Parameters, State, parabolic_drop, refined_grid
from osmofilm.model import physics
from osmofilm.model.physics import disjoining_slope
from osmofilm.model.pointwise import numpy_module
from osmofilm.solve.dae import FilmDAE


@pytest.mark.parametrize("geometry", ["planar", "radial"])
@pytest.mark.parametrize("track_exchange", [False, True])
def test_analytic_jacobian_matches_finite_differences_row_by_row(
    geometry, track_exchange, perturbed_problem
):
    dae, y, yp = _strong_problem(perturbed_problem, geometry, track_exchange)
    cj = 3.7
    numeric = _fd_jacobian(dae, y, yp, cj)
    assert jacobian_error(dae.jacobian_matrix(y, cj).toarray(), numeric) < 1e-6
    # The declared band holds every nonzero and is no wider than needed (the
    # per-node ordering of unknowns and equations is chosen for that).
    rows, cols = np.nonzero(numeric)
    assert (rows - cols).max() == dae.lband and (cols - rows).max() == dae.uband


@pytest.mark.parametrize("geometry", ["planar", "radial"])
@pytest.mark.parametrize("track_exchange", [False, True])
def test_generated_jacobian_matches_finite_differences_on_a_moving_mesh(
    geometry, track_exchange, perturbed_problem
):
    """The ALE terms (the flux through moving faces, the node following of xi, the
    contents V u / V0 as unknowns) have their derivatives too, at a time where the
    cells have moved."""
    dae, y, yp = _strong_problem(perturbed_problem, geometry, track_exchange, moving=True)
    t, cj = 40.0, 3.7
    assert not np.allclose(dae.nodes(t), dae.nodes(0.0))
    numeric = _fd_jacobian(dae, y, yp, cj, t)
    assert jacobian_error(dae.jacobian_matrix(y, cj, t).toarray(), numeric) < 1e-6
    rows, cols = np.nonzero(numeric)
    assert (rows - cols).max() <= dae.lband and (cols - rows).max() <= dae.uband


# Every generated derivative of the paper's model, by (stage, index in its tuple).
_TERMS = numpy_module("paper")
DERIVATIVES = [("node_derivatives", k, key) for k, key in enumerate(_TERMS.NODE_DERIVATIVES)] + [
    ("row_derivatives", k, key) for k, key in enumerate(_TERMS.ROW_DERIVATIVES)
]


@pytest.mark.parametrize(
    "function, index, key", DERIVATIVES, ids=[f"{d[2][0]}-{d[2][1]}" for d in DERIVATIVES]
)
def test_the_jacobian_check_sees_every_generated_derivative(
    function, index, key, perturbed_problem, monkeypatch
):
    """Dropping any one generated derivative makes the check above fail (the node
    values of the conserved fields enter only through the moving mesh's ALE flux)."""
    moving = key[0].startswith("value:")
    dae, y, yp = _strong_problem(perturbed_problem, "planar", moving=moving)
    t, cj = (40.0 if moving else 0.0), 3.7
    numeric = _fd_jacobian(dae, y, yp, cj, t)
    original = getattr(dae.terms, function)

    def without_one_term(*args):
        return tuple(0.0 * v if k == index else v for k, v in enumerate(original(*args)))

    monkeypatch.setattr(dae.terms, function, without_one_term)
    assert jacobian_error(dae.jacobian_matrix(y, cj, t).toarray(), numeric) > 1e-4


@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_residual_potentials_are_the_variational_derivatives_of_the_free_energy(geometry):
    """dF/dh_i / V_i = mu_h = p + ln(1-phi)/Wm, dF/dPsi_i / V_i = mu_Psi = m and
    dF/dxi_i / V_i = mu_xi, with p, m from the residual's algebraic equations and
    mu_xi from its substrate equation: the equations are the gradient dynamics of
    physics.free_energy."""
    params = Parameters(softness=50.0, tension_ratio=0.3)
    grid = refined_grid(
        80.0, centres=[25.0], fine_spacing=0.5, band=3.0, max_spacing=2.0
    ).with_geometry(geometry)
    rng = np.random.default_rng(4)
    drop = parabolic_drop(grid, params, h0max=8.0)
    state = State(
        drop.h, drop.psi * (1 + 0.3 * rng.random(grid.size)), 0.2 * rng.standard_normal(grid.size)
    )
    dae = FilmDAE(params, grid)
    y, _ = dae.consistent_initial(state)
    n = dae.nvar
    res = _residual(dae, y, np.zeros(dae.size))
    assert np.abs(res[EQ_P::n]).max() < 1e-10  # p solves its equation
    phi = state.psi / state.h
    mu_h = y[P::n] + np.log1p(-phi) / params.wetting_parameter
    mu_psi = y[M::n]
    mu_xi = res[EQ_XI::n] / params.substrate_mobility  # residual = -rate = k mu_xi

    def energy(h, psi, xi):
        return physics.free_energy(grid, h, psi, xi, params)

    for field, expected in (("h", mu_h), ("psi", mu_psi), ("xi", mu_xi)):
        derivative = np.empty(grid.size)
        for i in range(grid.size):
            # F is a sum over the domain (~1e4 in the radial case): a step this large
            # keeps its round-off below the O(eps^2) truncation error.
            eps = 1e-4
            up = {k: getattr(state, k).copy() for k in ("h", "psi", "xi")}
            down = {k: v.copy() for k, v in up.items()}
            up[field][i] += eps
            down[field][i] -= eps
            derivative[i] = (energy(**up) - energy(**down)) / (2 * eps)
        np.testing.assert_allclose(
            derivative / grid.volumes,
            expected,
            rtol=1e-6,
            atol=1e-7 * np.abs(expected).max(),
            err_msg=field,
        )


def test_consistent_initial_values_solve_the_algebraic_equations():
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(200.0, centres=[50.0], fine_spacing=0.5)
    dae = FilmDAE(params, grid)
    y0, yp0 = dae.consistent_initial(parabolic_drop(grid, params))
    res = _residual(dae, y0, yp0)
    assert np.abs(res).max() < 1e-12


@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_flat_film_is_stationary_up_to_the_disjoining_pressure(geometry):
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(200.0, centres=[50.0], fine_spacing=0.5).with_geometry(geometry)
    hstar = params.max_height
    N = grid.size
    state = State(h=np.full(N, hstar), psi=np.full(N, hstar * params.phi_eq), xi=np.zeros(N))
    dae = FilmDAE(params, grid)
    y0, yp0 = dae.consistent_initial(state)
    expected = -params.osmotic_mobility * disjoining_slope(hstar)
    assert expected == pytest.approx(-5.787e-9, rel=1e-3)
    # At Psi = h* phi_eq growth has saturated, and the flat film's pressure is f_w'(h*).
    assert physics.growth_flux(state.h, state.psi, params).tolist() == [0.0] * N
    np.testing.assert_allclose(y0[P::5], disjoining_slope(hstar), rtol=1e-12)
    # dh/dt = j_o: a difference of terms of size Qo ln 2 / Wm, to their round-off
    np.testing.assert_allclose(yp0[H::5], expected, rtol=0, atol=1e-16 * params.osmotic_mobility)
    assert np.all(yp0[PSI::5] == 0.0)  # dPsi/dt = 0
    assert np.abs(yp0[XI::5]).max() < 1e-20  # dxi/dt = 0
    assert np.all(yp0[P::5] == 0.0) and np.all(yp0[M::5] == 0.0)  # algebraic


def test_state_validation():
    with pytest.raises(ValueError, match="h must be > 0"):
        State(h=np.array([1.0, 0.0, 1.0]), psi=np.array([0.5, 0.1, 0.5]), xi=np.zeros(3))
    with pytest.raises(ValueError, match="phi"):
        State(h=np.ones(3), psi=np.array([0.5, 1.0, 0.5]), xi=np.zeros(3))
    with pytest.raises(ValueError, match="one shape"):
        State(h=np.ones(3), psi=np.full(4, 0.5), xi=np.zeros(3))
    with pytest.raises(ValueError, match="h0max"):
        parabolic_drop(refined_grid(100.0, centres=[10.0]), h0max=0.5)
