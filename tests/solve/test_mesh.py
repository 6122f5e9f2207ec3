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
    mapping = BandMapping(
        length=2000.0, fine_spacing=0.25, max_spacing=4.0, growth=1.05, behind_spacing=behind
    )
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
    pol = RegridPolicy(
        fine_spacing=0.5, band=10.0, max_spacing=4.0, growth=1.05, behind_spacing=8.0
    )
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


# -- stretching far fields, the compiled frame, the hold ------------------------------


@pytest.mark.parametrize("centre", [35.0, 48.8, 100.0, 300.0, 883.0, 1900.0])
def test_stretching_far_fields_keep_their_cells_and_move_the_band_rigidly(centre):
    mapping = BandMapping(
        length=2000.0,
        fine_spacing=0.25,
        max_spacing=4.0,
        growth=1.05,
        behind_spacing=16.0,
        far_field="stretch",
    )
    cells = mapping.cells(48.8)
    kept = mapping.behind_cells()
    x = mapping.nodes(centre, cells)
    assert x[0] == 0.0 and x[-1] == 2000.0 and np.all(np.diff(x) > 0)
    assert x[kept] == pytest.approx(centre, abs=1e-9)  # the centre keeps its node
    spacing = np.diff(x)
    behind, ahead = mapping.far_spacings(centre, cells)
    if min(behind, ahead) >= 0.25:  # the band and the graded zones are the pattern's
        band = (x[:-1] >= centre - 30.0 + 1e-9) & (x[1:] <= centre + 30.0 - 1e-9)
        np.testing.assert_allclose(spacing[band], 0.25, rtol=1e-9)
        assert (spacing[1:] / spacing[:-1]).max() < 1.06
    shift = mapping.node_shift(x, centre)
    numeric = (mapping.nodes(centre + 1e-4, cells) - mapping.nodes(centre - 1e-4, cells)) / 2e-4
    np.testing.assert_allclose(shift, numeric, atol=1e-7)
    inside = np.abs(x - centre) <= 30.0
    if min(behind, ahead) >= 0.25:
        np.testing.assert_allclose(shift[inside], 1.0, rtol=0, atol=1e-12)


def test_far_spacing_solves_the_count_and_refuses_what_cannot_fit():
    from osmofilm.solve.mesh import far_spacing, side_count

    for length, count in [(1000.0, 400.0), (1000.0, 250.0), (500.0, 3000.0), (20.0, 200.0)]:
        top = far_spacing(length, count, 0.25, 30.0, 0.05, 4.0)
        assert side_count(length, 0.25, 30.0, 0.05, top) == pytest.approx(count, rel=1e-13)
    with pytest.raises(ValueError, match="more length than its cells"):
        far_spacing(1000.0, 200.0, 0.25, 30.0, 0.05, 4.0)  # a graded side needs 230


@pytest.mark.parametrize("far_field", ["fixed", "stretch"])
@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_the_compiled_frame_equals_the_numpy_one(far_field, geometry):
    """One compiled call per new time gives the nodes, velocities and cells of the
    numpy mapping (BandMapping.nodes / node_shift, Cells) to round-off."""
    pytest.importorskip("numba")
    from osmofilm.solve.geometry import MovingGeometry

    def geometry_of(compiled):
        mesh = MovingMesh(
            BandMapping(behind_spacing=16.0, far_field=far_field),
            BandMotion(centre=48.8, speed=0.0, target=2e-5, ramp=1e5),
            geometry=geometry,
            compiled=compiled,
        )
        return MovingGeometry(mesh, mesh.grid(0.0), 0.0)

    numpy_path, compiled = geometry_of(False), geometry_of(True)
    for t in (0.0, 5e4, 3e7):
        a, b = numpy_path.at(t), compiled.at(t)
        assert b.velocities.max() > 0 or t == 0.0
        for name in ("nodes", "spacing", "inverse_spacing", "volumes", "inverse_volumes",
                     "face_areas", "face_weights"):  # fmt: skip
            np.testing.assert_allclose(
                getattr(b.cells, name), getattr(a.cells, name), rtol=1e-12, err_msg=name
            )
        scale = np.abs(a.velocities).max() + 1e-300
        np.testing.assert_allclose(b.velocities, a.velocities, rtol=0, atol=1e-12 * scale)
        for ours, theirs in zip(b.packed(), a.packed()):
            assert ours.shape == theirs.shape and ours.flags.c_contiguous
            np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12 * scale)


@pytest.mark.parametrize("far_field", ["fixed", "stretch"])
def test_a_stretching_far_field_conserves_the_budgets(far_field):
    """int Psi (g = 0) and int h - int e to round-off while the far fields stretch."""
    params = Parameters(softness=1e2)
    mesh = MovingMesh(
        BandMapping(
            length=200.0,
            fine_spacing=0.5,
            band=8.0,
            max_spacing=4.0,
            behind_spacing=8.0,
            far_field=far_field,
        ),
        BandMotion(start=0.0, centre=40.0, speed=2e-3, target=2e-3),
        compiled=False,
    )
    grid = mesh.grid(0.0)
    dae = FilmDAE(params, grid, track_exchange=True, mesh=mesh)
    state = parabolic_drop(grid, params, h0max=10.0)
    y, yp = dae.consistent_initial(state)
    solver = IDA(dae.residual, **SolverSettings(residual="numpy").ida_options(dae))
    solver.init_step(0.0, y, yp)
    t = 0.0
    while t < 1e4:
        result = solver.step(1e4, method="onestep")
        assert result.success
        t, y = float(np.ravel(result.t)[-1]), np.ravel(result.y)
    start, now = (
        mesh.mapping.far_spacings(40.0, mesh.cells),
        mesh.mapping.far_spacings(mesh.motion.position(t)[0], mesh.cells),
    )
    if far_field == "stretch":
        assert abs(now[1] - start[1]) > 1e-3 * start[1]  # the far field ahead did change
    fields = dae.fields(t, y)
    cells, _ = mesh.at(t)
    psi0 = state.psi @ dae.reference_volumes
    assert abs(fields["psi"] @ cells.volumes - psi0) <= 1e-13 * psi0
    volume0 = state.h @ dae.reference_volumes
    change = fields["h"] @ cells.volumes - volume0
    assert abs(change) > 1e-6 * volume0
    assert abs(change - fields["exchange"] @ cells.volumes) <= 1e-13 * volume0


def test_the_centre_holds_while_the_drop_contracts_and_swells_back():
    from osmofilm.solve.mesh import BandController

    controller = BandController(band=30.0, t0=10.0, hold=0.05)
    motion = BandMotion(centre=50.0)
    # Contracts by 12 and swells back: no re-plan, the mesh stays at rest.
    for t in range(10, 3000, 10):
        controller.update(motion, float(t), 50.0 - 12.0 * np.sin(np.pi * t / 3000.0))
    assert controller.replans == 0 and motion.position(3000.0) == (50.0, 0.0)
    # Then leads it outwards: the centre follows.
    for t in range(3000, 6000, 10):
        controller.update(motion, float(t), 50.0 + 0.01 * (t - 3000))
    assert controller.replans > 0 and motion.position(6000.0)[1] > 0
    # Without a hold the same contraction is followed.
    eager = BandController(band=30.0, t0=10.0, hold=0.0)
    motion = BandMotion(centre=50.0)
    for t in range(10, 3000, 10):
        eager.update(motion, float(t), 50.0 - 12.0 * np.sin(np.pi * t / 3000.0))
    assert eager.replans > 0


def test_mesh_settings_validate_the_moving_knobs():
    assert MeshSettings("moving").far_field == "stretch"
    with pytest.raises(ValueError, match="far_field must be one of"):
        MeshSettings("moving", far_field="elastic")
    with pytest.raises(ValueError, match="hold must be in"):
        MeshSettings("moving", hold=0.5)


def test_a_checkpoint_of_the_fixed_far_field_continues_on_it():
    """A moving-mesh checkpoint written on the 0.2 map ('fixed') resumes on that map
    even though the settings' default is now 'stretch'."""
    from types import SimpleNamespace

    from osmofilm.run.config import Domain
    from osmofilm.run.meshes import MovingMesh as MovingStrategy

    old = MovingStrategy(MeshSettings("moving", far_field="fixed"))
    grid = old.default_grid(Domain(2000.0), h0max=20.0)
    placed, _ = old.place(grid, parabolic_drop(grid), t0=0.0)
    plan, cells = old.motion_at(0.0)
    checkpoint = SimpleNamespace(grid=placed, motion=plan, cells=cells, time=0.0)
    new = MovingStrategy(MeshSettings("moving"))
    restored = new.restore(checkpoint)
    assert new.geometry.mapping.far_field == "fixed"
    np.testing.assert_array_equal(restored.nodes, placed.nodes)


# slow suite: keeps the default suite under 3 minutes from a clean clone with a cold
# cache of generated code (tests/MOVED.md)
@pytest.mark.slow
def test_a_stopped_front_brings_the_band_to_rest_and_keeps_it_there():
    from osmofilm.solve.mesh import BandController

    controller = BandController(band=30.0, t0=10.0, hold=0.0)
    motion = BandMotion(centre=100.0, speed=1e-3, target=1e-3)
    # The front moves with the band, then stops near 120 and creeps on slowly.
    for t in range(10, 100_000, 10):
        controller.update(motion, float(t), min(100.0 + 1e-3 * t, 120.0 + 1e-6 * t))
    centre, speed = motion.position(1e5)
    assert speed == 0.0 and motion.target == 0.0
    assert abs(centre - 120.1) < 2 * controller.tolerance * controller.band
    replans = controller.replans
    for t in range(100_000, 400_000, 100):  # a creep of 0.3 more: no re-plan
        controller.update(motion, float(t), 120.0 + 1e-6 * t)
    assert controller.replans == replans


# -- the band that keeps pace (plan='power') -----------------------------------------
def test_a_decaying_plan_is_c1_at_every_join_and_its_centre_integrates_its_speed():
    motion = BandMotion(centre=50.0, speed=0.0, target=0.0)
    joins = []
    # Re-plans in the middle of ramps and after them, with and without decay.
    for t, target, ramp, decay in [
        (1e3, 4e-2, 200.0, 0.5),
        (1.1e3, 3e-2, 300.0, 1.0),
        (2e3, 2e-2, 100.0, 1.7),
        (5e3, 1e-2, 400.0, 0.0),
        (6e3, 5e-3, 500.0, 0.3),
    ]:
        motion.replan(t, target, ramp, decay=decay, scale=t + 1e3)
        joins += [t, t + ramp]  # the plan's start and the end of its ramp
    for t in joins:
        (c_minus, v_minus), (c_plus, v_plus) = motion.position(t - 1e-7), motion.position(t + 1e-7)
        c, v = motion.position(t)
        # No jump in c or c' (only the change of a C1 curve over 2e-7).
        assert (
            abs(c_plus - c_minus - 2e-7 * v) < 1e-11
            and abs(v_plus - v_minus) < 1e-6 * abs(v) + 1e-15
        )
    # The position is the integral of the speed (central differences, away from joins).
    for t in np.linspace(900.0, 2e4, 397):
        numeric = (motion.position(t + 1e-3)[0] - motion.position(t - 1e-3)[0]) / 2e-3
        assert abs(numeric - motion.position(t)[1]) < 1e-8
    # After its ramp a plan's speed decays as the power of the time it was given.
    _, v1 = motion.position(7e3)
    _, v2 = motion.position(1.4e4)
    assert abs(v2 / v1 - ((1.4e4 - 6e3 + 7e3) / (7e3 - 6e3 + 7e3)) ** -0.3) < 1e-12


@pytest.mark.parametrize("exponent, amplitude", [(0.5, 0.1), (0.8, 4e-4)])
def test_the_band_keeps_pace_with_a_decelerating_front(exponent, amplitude):
    from osmofilm.solve.mesh import BandController

    controller = BandController(band=30.0, t0=1e3, hold=0.0, plan="power")
    motion = BandMotion(centre=50.0)

    def front(t):  # speed decaying like (t + 1e3)^(exponent - 1), to x ~ 1050 at 1e8
        return 50.0 + amplitude * ((t + 1e3) ** exponent - 1e3**exponent)

    times = np.geomspace(1e3, 1e8, 4000)  # checks ~0.3 % of t apart, as in a run
    offsets = []
    for t in times:
        controller.update(motion, float(t), front(t))
        offsets.append(front(t) - motion.position(t)[0])
    # Within its offset limit all along, and on pace at the end.
    assert np.abs(offsets).max() < controller.offset_limit * controller.band
    _, speed = motion.position(1e8)
    true_speed = amplitude * exponent * (1e8 + 1e3) ** (exponent - 1)
    assert abs(speed / true_speed - 1) < 0.02
    assert abs(motion.decay - (1 - exponent)) < 0.01  # the fitted decay of the speed
    # Keeping pace needs few re-plans over five decades.
    assert controller.replans < 20


def test_a_checkpoint_of_a_decaying_plan_restores_the_same_nodes():
    from types import SimpleNamespace

    from osmofilm.run.config import Domain
    from osmofilm.run.meshes import MovingMesh as MovingStrategy

    strategy = MovingStrategy(MeshSettings("moving"))
    grid = strategy.default_grid(Domain(2000.0), h0max=20.0)
    placed, _ = strategy.place(grid, parabolic_drop(grid), t0=0.0)
    strategy.geometry.motion.replan(1e3, 1e-3, 50.0, decay=0.6, scale=2e3)
    t = 1.2e4
    plan, cells = strategy.motion_at(t)
    assert plan.position(t) == pytest.approx(strategy.geometry.motion.position(t), rel=1e-14)
    checkpoint = SimpleNamespace(grid=strategy.geometry.grid(t), motion=plan, cells=cells, time=t)
    restored = MovingStrategy(MeshSettings("moving")).restore(checkpoint)
    np.testing.assert_allclose(restored.nodes, checkpoint.grid.nodes, rtol=0, atol=1e-9)


def test_mesh_settings_validate_the_plan():
    assert MeshSettings("moving").plan == "power"
    with pytest.raises(ValueError, match="plan must be one of"):
        MeshSettings("moving", plan="cubic")
