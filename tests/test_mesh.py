"""The moving mesh: its map, its motion, the ALE residual, budgets and agreement with regridding."""

import numpy as np
import pytest
from sksundae.ida import IDA

import osmofilm
from osmofilm import (
    MeshSettings,
    OutputSettings,
    Parameters,
    RunConfig,
    SolverSettings,
    observables,
    simulate,
)
from osmofilm.model.initial import State, drop_radius, parabolic_drop
from osmofilm.solve import kernels
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh
from osmofilm.solve.regrid import RegridPolicy


@pytest.mark.parametrize("behind", [4.0, 16.0])
def test_the_map_is_a_smooth_graded_grid_with_exact_node_velocities(behind):
    mapping = BandMapping(length=2000.0, behind_spacing=behind)
    cells = mapping.cells()
    for centre in (0.0, 40.0, 700.0, 1990.0):
        x = mapping.nodes(centre, cells)
        assert x[0] == 0.0 and x[-1] == 2000.0
        spacing = np.diff(x)
        assert spacing.min() > 0 and spacing.min() <= 0.25 + 1e-12
        assert (spacing[1:] / spacing[:-1]).max() < 1.06  # graded like refined_grid
        assert spacing.max() <= behind + 1e-9
        shift = mapping.node_shift(x, centre)
        numeric = (mapping.nodes(centre + 1e-4, cells) - mapping.nodes(centre - 1e-4, cells)) / 2e-4
        np.testing.assert_allclose(shift, numeric, atol=1e-7)


def test_a_replan_keeps_the_centre_and_its_speed_continuous():
    motion = BandMotion(start=0.0, centre=50.0, speed=0.0, target=1e-3, ramp=100.0)
    before = motion.position(250.0)
    motion.replan(250.0, target=-2e-3, ramp=50.0)
    assert motion.position(250.0) == pytest.approx(before, rel=1e-14)
    # Output times behind the re-plan still see the old plan.
    assert motion.position(100.0) == pytest.approx(
        BandMotion(0.0, 50.0, 0.0, 1e-3, 100.0).position(100.0), rel=1e-14
    )
    c0, v0 = motion.position(260.0)
    c1, _ = motion.position(260.0 + 1e-3)
    assert (c1 - c0) / 1e-3 == pytest.approx(v0, rel=1e-3)


def _moving_dae(params, geometry="planar", speed=0.05, track_exchange=True):
    mesh = MovingMesh(
        BandMapping(length=200.0, fine_spacing=0.5, band=8.0, max_spacing=4.0, behind_spacing=8.0),
        BandMotion(start=0.0, centre=40.0, speed=speed, target=speed),
        geometry=geometry,
    )
    grid = mesh.grid(0.0)
    dae = FilmDAE(params, grid, track_exchange=track_exchange, mesh=mesh)
    return dae, parabolic_drop(grid, params, h0max=10.0)


@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_compiled_moving_residual_equals_the_numpy_one(geometry):
    pytest.importorskip("numba")
    dae, state = _moving_dae(Parameters(softness=1e2, growth_rate=5.3e-6), geometry)
    rng = np.random.default_rng(2)
    y, _ = dae.consistent_initial(
        State(
            state.h,
            state.psi * (1 + 0.2 * rng.random(state.h.size)),
            0.1 * rng.standard_normal(state.h.size),
        )
    )
    yp = rng.standard_normal(dae.size)
    expected, compiled = np.empty(dae.size), np.empty(dae.size)
    dae.residual(7.0, y, yp, expected)
    kernels.compiled_residual(dae)(7.0, y, yp, compiled)
    np.testing.assert_allclose(compiled, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max())


@pytest.mark.parametrize("backend", ["numpy", "numba"])
@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_a_mesh_at_rest_is_the_fixed_grid_of_its_nodes(geometry, backend):
    """The two geometries behind FilmDAE's one interface agree when the nodes do not
    move: same residual (to round-off: V0/V is 1 only to round-off), same fields."""
    if backend == "numba":
        pytest.importorskip("numba")
    params = Parameters(softness=1e2, growth_rate=5.3e-6)
    moving, state = _moving_dae(params, geometry, speed=0.0)
    fixed = FilmDAE(params, moving.grid, track_exchange=True)
    rng = np.random.default_rng(5)
    y, _ = fixed.consistent_initial(
        State(state.h, state.psi * (1 + 0.2 * rng.random(state.h.size)), state.xi)
    )
    yp = rng.standard_normal(fixed.size)
    results = []
    for dae in (fixed, moving):
        res = np.empty(dae.size)
        residual = dae.residual if backend == "numpy" else kernels.compiled_residual(dae)
        residual(50.0, y, yp, res)
        results.append(res)
    np.testing.assert_allclose(results[1], results[0], rtol=1e-12, atol=1e-13)
    for name, value in fixed.fields(50.0, y).items():
        np.testing.assert_allclose(moving.fields(50.0, y)[name], value, rtol=1e-14, err_msg=name)


@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_budgets_hold_to_round_off_on_a_moving_mesh(geometry):
    """The cells move by tens of spacings; int Psi (g = 0) stays put and int h changes
    by exactly the exchanged solvent (the unknowns are cell contents)."""
    params = Parameters(softness=1e2)
    dae, state = _moving_dae(params, geometry, speed=2e-3)
    y, yp = dae.consistent_initial(state)
    solver = IDA(dae.residual, **SolverSettings(residual="numpy").ida_options(dae))
    solver.init_step(0.0, y, yp)
    t = 0.0
    while t < 1e4:
        result = solver.step(1e4, method="onestep")
        assert result.success
        t, y = float(np.ravel(result.t)[-1]), np.ravel(result.y)
    assert dae.mesh.motion.position(t)[0] - 40.0 > 15.0  # the mesh really moved
    fields = dae.fields(t, y)
    grid, _ = dae.mesh.at(t)
    psi0 = state.psi @ dae.reference_volumes
    assert abs(fields["psi"] @ grid.volumes - psi0) <= 1e-13 * psi0
    volume0 = state.h @ dae.reference_volumes
    change = fields["h"] @ grid.volumes - volume0
    assert abs(change) > 1e-6 * volume0
    assert abs(change - fields["exchange"] @ grid.volumes) <= 1e-13 * volume0


@pytest.fixture(scope="module")
def moving_and_regridded():
    params = Parameters(softness=1.0, growth_rate=1e-5)
    times = np.linspace(0, 1.6e6, 9)[1:]
    pol = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0, behind_spacing=8.0)
    g = pol.grid_for(250.0, drop_radius(20.0))
    runs = {
        mesh: simulate(
            params,
            times[-1],
            initial=parabolic_drop(g, params),
            times=times,
            config=RunConfig(output=OutputSettings(track_exchange=True)),
            mesh=MeshSettings(mesh, **pol.as_dict()),
        )
        for mesh in ("moving", "regrid")
    }
    return runs


def test_moving_mesh_agrees_with_regridding(moving_and_regridded):
    moving, regridded = moving_and_regridded["moving"], moving_and_regridded["regrid"]
    assert moving.attrs["status"] == "completed"
    assert osmofilm.RunConfig.from_dataset(moving).mesh.strategy == "moving"
    assert moving.attrs["stats_regrids"] == 0
    r_moving = observables(moving).front_position.values
    r_regrid = observables(regridded).front_position.values
    assert r_moving[-1] > r_moving[1] + 60  # the front really travelled
    np.testing.assert_allclose(r_moving[1:], r_regrid[1:], rtol=1e-3)
    v = moving.volume.values
    np.testing.assert_allclose(v - v[0], moving.exchanged_volume.values, atol=1e-13 * v.max())
    assert moving.attrs["stats_steps"] < regridded.attrs["stats_steps"]


def test_moving_mesh_rejects_the_analytic_jacobian():
    with pytest.raises(ValueError, match="jacobian='band'"):
        simulate(Parameters(), 10.0, mesh="moving", solver=SolverSettings(jacobian="sparse"))
    with pytest.raises(ValueError, match="strategy must be one of"):
        simulate(Parameters(), 10.0, mesh="sliding")
