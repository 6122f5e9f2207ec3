"""Long checks of the paper-level results (minutes each): ``pytest -m slow``."""

import pytest

import osmofilm
from osmofilm.study.analysis import spreading_speed

pytestmark = pytest.mark.slow


def _arrest(fine_spacing, rtol=1e-6, atol=1e-8):
    # To 1e9: at 4.4e8 the front still creeps by 1 % over the last half of the run.
    ds = osmofilm.simulate(
        osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6),
        1e9,
        times=osmofilm.run.driver.default_times(1e9, 80),
        mesh=osmofilm.MeshSettings(fine_spacing=fine_spacing),
        solver=osmofilm.SolverSettings(rtol=rtol, atol=atol, atol_potentials=1e4 * atol),
    )
    return osmofilm.observables(ds)


def _spread(fine_spacing, rtol=1e-6, atol=1e-8):
    ds = osmofilm.simulate(
        osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
        4e7,
        mesh=osmofilm.MeshSettings(fine_spacing=fine_spacing),
        solver=osmofilm.SolverSettings(rtol=rtol, atol=atol, atol_potentials=1e4 * atol),
    )
    return osmofilm.observables(ds)


def test_arrested_front_is_converged_in_space_and_time():
    base = _arrest(0.25)
    # The front creeps towards its arrested position with an e-fold time of ~6e7 T, so
    # at 1e9 it has not been still (to 1e-3) over [t/3, t], as `classify` demands;
    # over [t/2, t] it has, and it is the steady solver's arrested front.
    late = base.front_position.sel(time=[5e8, 1e9], method="nearest").values
    assert abs(late[1] - late[0]) < 1e-3 * late[1]
    steady = osmofilm.arrested_state(osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6))
    assert float(osmofilm.observables(steady).front_position[-1]) == pytest.approx(
        late[1], rel=2e-3
    )
    for other in (_arrest(0.125), _arrest(0.25, rtol=1e-7, atol=1e-9)):
        for t in (4.4e8, 1e9):
            r = float(base.front_position.sel(time=t, method="nearest"))
            assert float(other.front_position.sel(time=t, method="nearest")) == pytest.approx(
                r, rel=5e-3
            )


def test_spreading_speed_is_converged_in_space_and_time():
    base = spreading_speed(_spread(0.25))
    assert base.steady and base.speed > 0
    for other in (_spread(0.125), _spread(0.25, rtol=1e-7, atol=1e-9)):
        assert spreading_speed(other).speed == pytest.approx(base.speed, rel=5e-3)


@pytest.mark.parametrize("softness", [1e-2, 1e0, 1e2, 1e4, 1e5, 1e6, 1e7])
def test_passive_drops_reach_their_equilibrium_ridge(softness):
    params = osmofilm.Parameters(softness=softness, growth_rate=0.0)
    grid = osmofilm.solve.regrid.RegridPolicy().grid_for(
        2000.0, osmofilm.model.initial.drop_radius(100.0)
    )
    ds = osmofilm.simulate(
        params,
        3e7,
        initial=osmofilm.parabolic_drop(grid, params, h0max=100.0),
        times=[1e6, 1e7, 3e7],
    )
    assert ds.attrs["status"] == "completed"
    obs = osmofilm.observables(ds)
    # Soft substrates keep adjusting until ~1e7 (the ridge grows ~10 % after 3e6).
    ridge = obs.ridge_height.sel(time=[1e7, 3e7]).values
    assert abs(ridge[1] - ridge[0]) <= 0.01 * abs(ridge[1]) + 1e-6
