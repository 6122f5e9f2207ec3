"""Steady states by Newton: they solve the steady equations and equal the long-time limit."""

import numpy as np
import pytest

from osmofilm import Parameters, observables, parabolic_drop, refined_grid, simulate
from osmofilm.model.initial import drop_radius
from osmofilm.run import steady


@pytest.fixture(scope="module")
def passive_rigid():
    params = Parameters(softness=1e-2, growth_rate=0.0)
    grid = refined_grid(
        200.0, centres=[drop_radius(15.0)], fine_spacing=0.25, band=10, max_spacing=2.0
    )
    run = simulate(
        params,
        1e7,
        initial=parabolic_drop(grid, params, h0max=15.0),
        times=[1e5, 1e7],
        mesh="fixed",
    )
    return params, run, steady.arrested_state(params, guess=run)


def test_passive_steady_drop_is_the_true_equilibrium(passive_rigid):
    """g = 0: the steady drop keeps int Psi; biomass has spread through the adsorption
    layer (phi uniform), which time stepping reaches only on a ~1e10 time scale
    (at t = 1e7 the layer still has phi = phi_eq), so the steady front lies a little
    inside the quasi-equilibrium one."""
    params, run, state = passive_rigid
    assert state.attrs["status"] == "steady"
    assert state.attrs["steady_residual"] < 1e-3
    # int Psi is held at the guess's value (g = 0: a one-parameter family).
    assert float(state.biomass[0]) == pytest.approx(float(run.biomass[-1]), rel=1e-12)
    phi = state.phi.values[0]
    assert np.ptp(phi) < 1e-4 * phi.mean()  # one biomass fraction everywhere
    assert abs(float(run.phi[-1, -1]) - params.phi_eq) < 1e-3  # not yet at t = 1e7
    final, steady_obs = observables(run).isel(time=-1), observables(state).isel(time=0)
    assert 0.95 < float(steady_obs.front_position) / float(final.front_position) < 1.0
    # The rigid-substrate cap meets the adsorption layer at the equilibrium angle.
    assert float(steady_obs.contact_angle) == pytest.approx(np.sqrt(3 / 5), rel=0.03)
    assert state.attrs["steady_stable"] == 1


def test_steady_state_solves_the_steady_equations(passive_rigid):
    from osmofilm.model.grid import Grid
    from osmofilm.solve.dae import FilmDAE

    params, _, state = passive_rigid
    dae = FilmDAE(params, Grid(state.x.values))
    n = dae.nvar
    fields = {k: state[k].values[0] for k in ("h", "psi", "xi", "pressure", "chemical_potential")}
    y = dae.pack(
        fields["h"], fields["psi"], fields["xi"], fields["pressure"], fields["chemical_potential"]
    )
    res = np.empty(dae.size)
    dae.residual(0.0, y, np.zeros(dae.size), res)
    rates = np.abs(res).reshape(-1, n)
    assert rates.max() < 1e-9  # h_a / T: nothing changes over 1e9 T


def test_bad_guess_is_rejected():
    with pytest.raises(ValueError, match="guess"):
        steady.arrested_state(Parameters(), guess=observables)
    with pytest.raises(ValueError, match="Parameters"):
        steady.arrested_state("s = 1e4")


@pytest.mark.slow
def test_arrested_active_film_equals_the_long_time_limit():
    """s = 1e4, g = 1.3e-6: Newton from the time-stepped state at 1e9 (moving mesh)."""
    params = Parameters(softness=1e4, growth_rate=1.3e-6)
    run = simulate(params, 1e9, times=[1e6, 1e9], mesh="moving")
    state = steady.arrested_state(params, guess=run)
    r_run = float(observables(run).front_position[-1])
    r_steady = float(observables(state).front_position[0])
    assert r_steady == pytest.approx(r_run, rel=5e-4)
    assert state.attrs["steady_stable"] == 1
