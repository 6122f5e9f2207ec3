"""Why films rise above h* and Psi* = h* phi_eq (docs/model.md, "Biomass above Psi*"):
growth alone stops at Psi*, yet the arrested caps hold Psi above it in their centre, fed
by the biomass their rim makes and the flow carries inward; round colonies more so, as
their rim is a larger share of the colony (benchmarks/studies/biomass_overshoot.py)."""

import numpy as np
import pytest

import osmofilm
from osmofilm.model.initial import State

S, G = 1e4, 1.3e-6


def test_growth_alone_stops_at_psi_star_on_a_radial_grid():
    """A flat thick film has no gradients, so nothing is carried: Psi falls to Psi* and
    osmosis brings h to Psi*/phi_eq = h* (to f_w'(h*), 6e-7)."""
    params = osmofilm.Parameters(softness=S, growth_rate=G)
    grid = osmofilm.Grid(np.linspace(0.0, 200.0, 41), geometry="radial")
    start = State(np.full(41, 150.0), np.full(41, 90.0), np.zeros(41), grid=grid)
    ds = osmofilm.simulate(
        params,
        1e8,
        initial=start,
        times=[1e8],
        domain=osmofilm.Domain(200.0, "radial"),
        mesh="fixed",
        stop=osmofilm.StopRules(front_distance=None),
    )
    np.testing.assert_allclose(ds.psi.values[-1], 60.0, atol=1e-6)
    np.testing.assert_allclose(ds.h.values[-1], 120.0, atol=1e-3)


@pytest.fixture(scope="module")
def caps():
    """The arrested caps of s = 1e4, g = 1.3e-6 by Newton, from runs to 1e8."""
    params = osmofilm.Parameters(softness=S, growth_rate=G)
    found = {}
    for geometry in ("planar", "radial"):
        run = osmofilm.simulate(
            params, 1e8, times=[1e6, 1e8], domain=osmofilm.Domain(2000.0, geometry)
        )
        state = osmofilm.arrested_state(params, guess=run)
        grid = osmofilm.Grid(state.x.values, geometry=geometry)
        found[geometry] = (state.isel(time=0), grid)
    return params, found


def _budget(state, grid, psi_star):
    h, psi, j_g, x = state.h.values, state.psi.values, state.growth.values, state.x.values
    above = psi > psi_star
    contour = x[np.flatnonzero(~above)[0]]
    front = float(osmofilm.observables(state.expand_dims("time")).front_position[0])
    return {
        "excess": psi.max() - psi_star,
        "phi_at_top": psi[np.argmax(h)] / h[np.argmax(h)],
        "h_over_psi": h.max() / psi.max(),
        "above_is_the_centre": bool(np.all(above == (x < contour))),
        "contour": contour / front,
        "lost": grid.integrate(np.where(above, j_g, 0.0)),
        "made": grid.integrate(np.where(above, 0.0, j_g)),
        "loss_per_area": -grid.integrate(np.where(above, j_g, 0.0))
        / grid.integrate(above.astype(float)),
        "j_g_where_above": j_g[above],
    }


@pytest.mark.slow
def test_the_excess_is_biomass_carried_from_the_rim_not_a_lower_phi(caps):
    params, found = caps
    psi_star = params.max_height * params.phi_eq
    b = {g: _budget(state, grid, psi_star) for g, (state, grid) in found.items()}
    for geometry, got in b.items():
        # phi stays at phi_eq to 0.6 %: h exceeds h* because Psi exceeds Psi*
        assert abs(got["phi_at_top"] - params.phi_eq) < 3e-3, geometry
        assert got["h_over_psi"] < 1.01 / params.phi_eq, geometry
        # the part above Psi* is the centre, and it decays there ...
        assert got["above_is_the_centre"], geometry
        assert np.all(got["j_g_where_above"] < 0), geometry
        # ... at the rate the rim (Psi < Psi*) makes biomass: the flow brings it in
        assert got["made"] > 0 and got["lost"] == pytest.approx(-got["made"], rel=1e-3)
    # measured (study, 2026-12-25): excess 8.37 planar, 15.3 radial; Psi* contour at
    # 0.57 and 0.69 of the front; loss per area of the centre 4.06e-6 and 6.29e-6 per T
    assert 7.5 < b["planar"]["excess"] < 9.5
    assert 14.0 < b["radial"]["excess"] < 16.5
    assert b["radial"]["contour"] > b["planar"]["contour"] + 0.08
    assert b["radial"]["loss_per_area"] > 1.4 * b["planar"]["loss_per_area"]
    assert b["radial"]["excess"] > 1.6 * b["planar"]["excess"]


@pytest.mark.slow
def test_the_radial_peak_is_converged_in_the_grid_and_the_tolerances():
    """The peak of h_max on the axis (r = 0, far from the refined band) stays where it
    is when the far field is refined fourfold or the tolerances tightened 100-fold."""
    params = osmofilm.Parameters(softness=S, growth_rate=G)
    domain = osmofilm.Domain(2000.0, "radial")
    times = np.linspace(5e7, 1.2e8, 15)
    peaks = []
    for mesh, solver in (
        (osmofilm.MeshSettings("moving"), osmofilm.SolverSettings()),
        (
            osmofilm.MeshSettings("moving", max_spacing=2.0, behind_spacing=4.0),
            osmofilm.SolverSettings(),
        ),
        (osmofilm.MeshSettings("moving"), osmofilm.SolverSettings(rtol=1e-8, atol=1e-8)),
    ):
        ds = osmofilm.simulate(params, 1.2e8, times=times, domain=domain, mesh=mesh, solver=solver)
        peaks.append((float(ds.h.max()), float(ds.psi.max())))
    peaks = np.array(peaks)
    assert 150.0 < peaks[0, 0] < 155.0 and peaks[0, 1] > 1.25 * 60.0
    np.testing.assert_allclose(peaks[1:], peaks[:1].repeat(2, axis=0), rtol=2e-4)
