"""Steady problems with the front as an unknown (osmofilm.solve.pinned): the bordered
Jacobians against finite differences, the co-moving terms, and the pinned arrested state
against the long-time limit of time stepping."""

import numpy as np
import pytest

import osmofilm
from helpers import EQ_H, EQ_PSI, EQ_XI, PSI, XI, H, M, P
from osmofilm import Parameters, observables, parabolic_drop, refined_grid, simulate
from osmofilm.run import steady
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.mesh import BandMapping
from osmofilm.solve.pinned import (
    BorderedNewtonError,
    CoMovingProblem,
    PinnedProblem,
    bordered_newton,
    comoving_operator,
)


def _perturbed(dae, seed):
    """A drop on dae's grid with every field perturbed (away from special structure)."""
    rng = np.random.default_rng(seed)
    y, _ = dae.consistent_initial(parabolic_drop(dae.grid, dae.params, h0max=20.0))
    n, N = dae.nvar, dae.grid.size
    y[XI::n] += 0.1 * rng.standard_normal(N)
    y[PSI::n] *= 1 + 0.2 * rng.random(N)
    y[P::n] += 0.01 * rng.standard_normal(N)
    y[M::n] += 0.1 * rng.standard_normal(N)
    return y, rng


def _check_jacobian(problem, z, rng, eps=1e-6):
    """J dz against a central difference of the residual along random directions,
    row by row relative to the row's size."""
    jac = problem.jacobian(z)
    for _ in range(3):
        dz = rng.standard_normal(z.size) * (np.abs(z) + 1e-3)
        numeric = (problem.residual(z + eps * dz) - problem.residual(z - eps * dz)) / (2 * eps)
        analytic = jac @ dz
        size = np.abs(numeric) + np.abs(analytic)
        rel = np.abs(numeric - analytic) / np.maximum(size, 1e-6 * size.max())
        assert rel.max() < 1e-4, (int(np.argmax(rel)), rel.max())


def test_comoving_operator_is_the_translation_minus_v_d_dx():
    """B y = -u_x (central differences inside, the end faces carrying -v u out)."""
    grid = refined_grid(60.0, centres=[30.0], fine_spacing=0.1, band=5.0, max_spacing=0.5)
    dae = FilmDAE(Parameters(), grid)
    x, n = grid.nodes, dae.nvar
    y = np.zeros(dae.size)
    y[H::n], y[PSI::n], y[XI::n] = 2 + np.sin(x / 5), 1 + np.cos(x / 7), np.sin(x / 3)
    out = comoving_operator(dae) @ y
    inner = slice(1, -1)
    assert np.allclose(out[EQ_H::n][inner], -np.cos(x / 5)[inner] / 5, atol=2e-3)
    assert np.allclose(out[EQ_PSI::n][inner], np.sin(x / 7)[inner] / 7, atol=2e-3)
    assert np.allclose(out[EQ_XI::n][inner], -np.cos(x / 3)[inner] / 3, atol=2e-3)
    # What crosses the end faces: int (B y) dV = u(0) - u(L) (per unit v).
    assert grid.integrate(out[EQ_H::n]) == pytest.approx(y[H] - y[H::n][-1], rel=1e-12)
    with pytest.raises(ValueError, match="planar"):
        comoving_operator(FilmDAE(Parameters(), grid.with_geometry("radial")))


def test_bordered_jacobian_of_the_pinned_problem_matches_finite_differences():
    params = Parameters(softness=1e2, growth_rate=5.3e-6)
    mapping = BandMapping(length=200.0, fine_spacing=0.5, band=10.0, far_field="stretch")
    problem = PinnedProblem(params, mapping, mapping.cells(40.0), level=8.0)
    y, rng = _perturbed(problem.dae(40.3), seed=1)
    _check_jacobian(problem, problem.pack(y, 40.3), rng)


def test_bordered_jacobian_of_the_comoving_problem_matches_finite_differences():
    params = Parameters(softness=1e2, growth_rate=5.3e-6)
    grid = refined_grid(150.0, centres=[50.0], fine_spacing=0.5, band=5.0, max_spacing=4.0)
    problem = CoMovingProblem(params, grid, pin=40, level=8.0)
    y, rng = _perturbed(problem.dae, seed=2)
    _check_jacobian(problem, problem.pack(y, 2e-5), rng)


def test_bordered_newton_reports_where_it_stopped():
    params = Parameters(softness=1e2, growth_rate=5.3e-6)
    grid = refined_grid(150.0, centres=[50.0], fine_spacing=0.5, band=5.0, max_spacing=4.0)
    problem = CoMovingProblem(params, grid, pin=40, level=8.0)
    y, _ = problem.dae.consistent_initial(parabolic_drop(grid, params, h0max=20.0))
    with pytest.raises(BorderedNewtonError, match="did not converge in 2") as info:
        bordered_newton(problem, problem.pack(y, 2e-5), max_iter=2)
    assert info.value.residual > 1e-3 and info.value.z.shape == (problem.size,)


@pytest.fixture(scope="module")
def arrest_runs():
    """s = 1e4, g = 1.3e-6: the default short guess run (t = 1e8, front ~22 L short of
    its arrest) and a run to 1e9 (moving mesh)."""
    params = Parameters(softness=1e4, growth_rate=1.3e-6)
    short = simulate(params, 1e8, times=[1e6, 1e8], mesh="moving")
    long = simulate(params, 1e9, times=[1e6, 1e9], mesh="moving")
    return params, short, long


def test_pinned_arrested_state_from_the_short_run_is_the_long_time_limit(arrest_runs):
    """The case 0.2's fixed-grid Newton failed (scaled residual 215 after 200 iterations);
    the converged arrest front under refinement of the mapping is 380.733
    (benchmarks/studies/results/arrested_state.jsonl)."""
    params, short, long = arrest_runs
    state = steady.arrested_state(params, guess=short)
    assert state.attrs["steady_method"] == "pinned"
    assert state.attrs["steady_iterations"] <= 10 and state.attrs["steady_stable"] == 1
    r_short = float(observables(short).front_position[-1])
    r_long = float(observables(long).front_position[-1])
    r_steady = float(observables(state).front_position[0])
    assert r_steady - r_short > 15.0  # the guess was far from its arrest
    assert r_steady == pytest.approx(r_long, rel=5e-4)
    assert r_steady == pytest.approx(380.733, rel=5e-4)
    # The band sits on the contact line, and the level is pinned there.
    assert abs(state.attrs["steady_centre"] - r_steady) < 0.1 * state.attrs["grid_band"]
    x, h = state.x.values, state.h.values[0]
    assert np.interp(state.attrs["steady_centre"], x, h) == pytest.approx(
        state.attrs["steady_level"], abs=1e-6
    )
    # From the long run the same state (same map, another level): within 0.01 %.
    again = steady.arrested_state(params, guess=long)
    assert float(observables(again).front_position[0]) == pytest.approx(r_steady, rel=1e-4)


def test_fixed_method_is_the_old_solver_and_bad_methods_are_rejected(arrest_runs):
    params, short, _ = arrest_runs
    with pytest.raises(steady.SteadyStateError, match="scaled residual"):
        steady.arrested_state(params, guess=short, method="fixed", max_iter=30)
    with pytest.raises(ValueError, match="method must be one of"):
        steady.arrested_state(params, guess=short, method="newton")
    with pytest.raises(ValueError, match="g > 0"):
        steady.arrested_state(Parameters(growth_rate=0.0), guess=short, method="pinned")
    with pytest.raises(ValueError, match="BandMapping"):
        steady.arrested_state(params, guess=short, mapping={"fine_spacing": 0.1})
    with pytest.raises(ValueError, match="guess must be a result"):
        steady.arrested_state(params, guess=short.drop_vars("checkpoint_h"))


@pytest.mark.parametrize(
    "softness, growth_rate, front",
    [(1e6, 1.3e-6, 118.63), (1e5, 2.5e-6, 144.02)],
    ids=["s1e6", "s1e5"],
)
def test_pinned_arrested_state_keeps_the_cells_that_worked(softness, growth_rate, front):
    """From the default guess (t = 1e8) to the fronts recorded for these cells when the
    pinned solver came in (118.63 and 144.02 L) within 0.05 %."""
    params = Parameters(softness=softness, growth_rate=growth_rate)
    state = osmofilm.arrested_state(params)
    assert state.attrs["steady_method"] == "pinned" and state.attrs["steady_stable"] == 1
    assert float(observables(state).front_position[0]) == pytest.approx(front, rel=5e-4)
