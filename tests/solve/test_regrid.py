"""Regridding (osmofilm.solve.regrid): the conservative transfer, its policy, agreement
with a uniformly fine grid, budgets across regrids."""

import numpy as np
import pytest

from osmofilm import (
    MeshSettings,
    OutputSettings,
    Parameters,
    RunConfig,
    StopRules,
    observables,
    parabolic_drop,
    refined_grid,
    simulate,
    uniform_grid,
)
from osmofilm.model.initial import State, drop_radius
from osmofilm.solve.regrid import RegridPolicy, transfer


def test_transfer_conserves_and_stays_physical():
    params = Parameters()
    pol = RegridPolicy(fine_spacing=0.25, band=10.0, max_spacing=4.0, growth=1.05)
    old = pol.grid_for(300.0, 50.0)
    new = pol.grid_for(300.0, 58.0)
    st = parabolic_drop(old, params, h0max=30.0)
    rng = np.random.default_rng(3)
    st = State(
        h=st.h, psi=st.psi * (1 + 0.5 * rng.random(old.size)) * 0.6, xi=np.sin(old.nodes / 7.0)
    )
    moved = transfer(old, new, st)
    assert new.integrate(moved.h) == pytest.approx(old.integrate(st.h), rel=1e-14)
    assert new.integrate(moved.psi) == pytest.approx(old.integrate(st.psi), rel=1e-14)
    assert np.all(moved.h > 0)
    phi = moved.psi / moved.h
    assert np.all((phi > 0) & (phi < 1))
    np.testing.assert_allclose(moved.xi, np.sin(new.nodes / 7.0), atol=0.05)


def test_policy_validation():
    with pytest.raises(ValueError, match="trigger"):
        RegridPolicy(trigger=1.5)
    with pytest.raises(ValueError, match="fine_spacing"):
        RegridPolicy(fine_spacing=-1.0)
    assert RegridPolicy(band=10.0).needs_regrid(56.0, 50.0)
    assert not RegridPolicy(band=10.0).needs_regrid(54.0, 50.0)
    assert not RegridPolicy(band=10.0).needs_regrid(float("nan"), 50.0)


@pytest.fixture(scope="module")
def regridded_and_uniform():
    """A fast-spreading film on a rigid-ish substrate, with a moving band and on a grid
    that is uniformly as fine as the band everywhere."""
    params = Parameters(softness=1.0, growth_rate=1e-5)
    times = np.linspace(0, 1.6e6, 9)[1:]
    pol = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0)
    g = pol.grid_for(250.0, drop_radius(20.0))
    moving = simulate(
        params,
        times[-1],
        initial=parabolic_drop(g, params),
        times=times,
        config=RunConfig(output=OutputSettings(track_exchange=True)),
        mesh=MeshSettings("regrid", **pol.as_dict()),
    )
    u = uniform_grid(250.0, 0.5)
    fixed = simulate(
        params, times[-1], initial=parabolic_drop(u, params), times=times, mesh="fixed"
    )
    return moving, fixed


def test_regridded_run_agrees_with_uniformly_fine_run(regridded_and_uniform):
    moving, fixed = regridded_and_uniform
    assert moving.attrs["stats_regrids"] >= 10
    assert moving.sizes["regrid"] == moving.attrs["stats_regrids"]
    assert np.all(np.diff(moving.regrid_new_centre.values) > 0)
    r_moving = observables(moving).front_position.values
    r_fixed = observables(fixed).front_position.values
    assert r_moving[-1] > r_moving[1] + 60  # the front really travelled
    np.testing.assert_allclose(r_moving[1:], r_fixed[1:], rtol=3e-3)
    np.testing.assert_allclose(moving.volume.values, fixed.volume.values, rtol=3e-3)


def test_budgets_hold_across_regrids(regridded_and_uniform):
    moving, _ = regridded_and_uniform
    v = moving.volume.values
    # The transfer keeps int h and int e to round-off (5e-16 over 23 regrids, measured by
    # benchmarks/studies/round_off.py).
    np.testing.assert_allclose(v - v[0], moving.exchanged_volume.values, atol=1e-13 * v.max())
    # One x coordinate for all times: whole profiles at every time.
    assert not np.any(np.isnan(moving.h.values))
    assert moving.attrs["output_grid_fine_spacing"] == 0.5


def test_front_reaching_the_end_stops_the_run():
    params = Parameters(softness=1.0, growth_rate=1e-5)
    pol = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0)
    g = pol.grid_for(120.0, drop_radius(20.0))
    ds = simulate(
        params,
        1e7,
        initial=parabolic_drop(g, params),
        mesh=MeshSettings("regrid", **pol.as_dict()),
        stop=StopRules(front_distance=30.0),
    )
    assert ds.attrs["status"] == "front_reached_end"
    assert float(ds.time[-1]) < 1e7
    assert observables(ds).front_position.values[-1] >= 90.0 - 1.0


@pytest.mark.parametrize("geometry", ["planar", "radial"])
@pytest.mark.parametrize("multiplicative", [True, False])
def test_conservative_interpolation_keeps_the_integral_in_both_geometries(geometry, multiplicative):
    from osmofilm.solve.regrid import interpolate_conservative

    old = refined_grid(length=300.0, centres=(50.0,)).with_geometry(geometry)
    new = refined_grid(length=300.0, centres=(80.0,)).with_geometry(geometry)
    values = np.sin(old.nodes / 17.0) + 0.5 * np.exp(-old.nodes / 40.0)  # changes sign
    if multiplicative:
        values = values + 2.0
    moved = interpolate_conservative(old, new, values, multiplicative=multiplicative)
    assert new.integrate(moved) == pytest.approx(old.integrate(values), rel=1e-13, abs=1e-10)
    plain = np.interp(new.nodes, old.nodes, values)
    assert abs(new.integrate(plain) - old.integrate(values)) > 1e-6  # the correction matters
