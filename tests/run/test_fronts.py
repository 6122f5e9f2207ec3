"""Travelling fronts in the co-moving frame (osmofilm.travelling_front): the speed of
time stepping, independent of the truncation, the budgets of a travelling wave, and
clear errors."""

import numpy as np
import pytest

import osmofilm
from osmofilm import MeshSettings, Parameters, observables, simulate, spreading_speed

#: The mesh of the time-stepped references: spacing 0.125 in the band.
FINE = MeshSettings("moving", fine_spacing=0.125, max_spacing=8, behind_spacing=32, growth=1.1)


@pytest.fixture(scope="module")
def rigid_spreading():
    """s = 1e-2, g = 6e-6 (a rigid substrate, fast spreading), time stepped to 2e7, and
    its travelling front."""
    params = Parameters(softness=1e-2, growth_rate=6e-6)
    run = simulate(params, 2e7, times=np.linspace(1e6, 2e7, 20), mesh=FINE)
    return params, run, osmofilm.travelling_front(params, guess=run)


def test_speed_equals_that_of_time_stepping(rigid_spreading):
    params, run, front = rigid_spreading
    stepped = spreading_speed(observables(run))
    assert stepped.steady
    assert front.speed == pytest.approx(stepped.speed, rel=2e-3)
    assert front.iterations <= 10 and front.residual < 1e-3
    attrs = front.dataset.attrs
    assert attrs["kind"] == "travelling_front" and attrs["front_speed"] == front.speed


def test_speed_is_independent_of_the_truncation(rigid_spreading):
    params, run, front = rigid_spreading
    behind, ahead = front.dataset.attrs["front_behind"], front.dataset.attrs["front_ahead"]
    longer = osmofilm.travelling_front(params, guess=run, behind=1.5 * behind, ahead=2 * ahead)
    assert longer.speed == pytest.approx(front.speed, rel=1e-3)
    assert longer.dataset.sizes["x"] > front.dataset.sizes["x"]


def test_the_travelling_wave_balances_its_budgets(rigid_spreading):
    """In the frame of the front what grows or is drawn in is carried out behind:
    v (Psi_behind - Psi_ahead) = int j_g and v (h_behind - h_ahead) = int j_o; behind
    the front the film is the saturated flat film (Psi = h* phi_eq, j_o = j_g = 0)."""
    params, _, front = rigid_spreading
    ds = front.dataset.isel(time=0)
    grid = front.problem.grid
    v = front.speed
    assert v * float(ds.psi[0] - ds.psi[-1]) == pytest.approx(
        float(grid.integrate(ds.growth.values)), rel=1e-6
    )
    assert v * float(ds.h[0] - ds.h[-1]) == pytest.approx(
        float(grid.integrate(ds.osmotic_flux.values)), rel=1e-6
    )
    assert float(ds.psi[0]) == pytest.approx(params.max_height * params.phi_eq, rel=1e-3)


def test_the_front_is_stable_with_the_translation_mode_removed(rigid_spreading):
    """The bordered eigenproblem drops sigma = 0 (translation) that the unbordered one
    has; the slowest mode left is the decay of biomass in the adsorption layer ahead,
    g phi_eq (1 - phi_eq) (h_u - 1) (1 - 1 / h*) (h = 1 ahead)."""
    from osmofilm.run.fronts import front_stability
    from osmofilm.solve.pinned import growth_rates

    params, _, front = rigid_spreading
    problem, z = front.problem, front.z
    rate = front_stability(problem, z)
    g, phi = params.growth_rate, params.phi_eq
    hu, top = params.onset_height, params.max_height
    assert rate == pytest.approx(-g * phi * (1 - phi) * (hu - 1) * (1 - 1 / top), rel=1e-3)
    n = problem.dae.size
    jac = problem.dae.jacobian_matrix(problem.state(z), 0.0) + front.speed * problem.operator
    unbordered = growth_rates(jac, problem.mass()[:n, :n], count=4)
    assert abs(unbordered[0]) < 1e-3 * abs(rate)  # translation: sigma = 0


def test_observables_work_on_the_front(rigid_spreading):
    _, _, front = rigid_spreading
    obs = observables(front.dataset).isel(time=0)
    assert float(obs.front_position) == pytest.approx(front.front)
    assert abs(front.front - front.dataset.attrs["front_pin"]) < front.dataset.attrs["grid_band"]
    assert 100.0 < float(obs.h_max) < 140.0 and np.isfinite(float(obs.contact_angle))


def test_bad_input_is_rejected_clearly(rigid_spreading):
    params, run, _ = rigid_spreading
    with pytest.raises(ValueError, match="growth_rate > 0"):
        osmofilm.travelling_front(Parameters(growth_rate=0.0), guess=run)
    with pytest.raises(ValueError, match="guess must be a result"):
        osmofilm.travelling_front(params, guess=observables(run))
    with pytest.raises(ValueError, match="Parameters"):
        osmofilm.travelling_front({"growth_rate": 6e-6}, guess=run)
    with pytest.raises(ValueError, match="behind must be a length"):
        osmofilm.travelling_front(params, guess=run, behind=-5.0)
    with pytest.raises(ValueError, match="non-zero speed"):
        osmofilm.travelling_front(params, guess=run, speed=0.0)
    with pytest.raises(ValueError, match="does not spread"):
        osmofilm.travelling_front(params, guess=run.isel(time=[0]))


def test_an_arresting_cell_has_a_receding_front():
    """s = 1e4, g = 1.3e-6 (drops arrest when time stepped): the edge of a semi-infinite
    saturated film recedes, at the same speed from any initial speed."""
    params = Parameters(softness=1e4, growth_rate=1.3e-6)
    run = simulate(params, 1e7, times=[1e6, 1e7], mesh="moving")
    speeds = [osmofilm.travelling_front(params, guess=run, speed=v).speed for v in (1e-6, 1e-5)]
    assert speeds[0] < 0
    assert speeds[0] == pytest.approx(-5.4e-7, rel=0.02)
    assert speeds[1] == pytest.approx(speeds[0], rel=1e-6)


def test_a_spreading_film_has_no_arrested_state(rigid_spreading):
    """arrested_state from a spreading run fails, and says that both solvers did."""
    params, run, _ = rigid_spreading
    with pytest.raises(osmofilm.run.steady.SteadyStateError, match="no arrested state found"):
        osmofilm.arrested_state(params, guess=run, max_iter=40)


def test_a_speed_curve_continues_one_front_through_the_softnesses():
    # v(s) at g = 8e-6 on s = 1, 1e2 (one front continued in log s) against the front
    # solved afresh at s = 1e2, and the rise of v between them (Fig. 4h)
    curve = osmofilm.speed_curve(8e-6, [1.0, 1e2])
    assert curve.attrs["status"] == "reached" and curve.softness.values.tolist() == [1.0, 1e2]
    direct = osmofilm.travelling_front(Parameters(softness=1e2, growth_rate=8e-6))
    assert float(curve.speed[-1]) == pytest.approx(direct.speed, rel=2e-3)
    assert float(curve.speed[-1]) > 1.05 * float(curve.speed[0])
