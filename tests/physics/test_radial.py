"""Round colonies (radial geometry): observables in radial terms, budgets over the disc,
regularity at the axis, grid convergence, and the steady solver."""

import matplotlib
import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm import (
    MeshSettings,
    OutputSettings,
    Parameters,
    RunConfig,
    observables,
    parabolic_drop,
    refined_grid,
    simulate,
)
from osmofilm.io.results import to_si
from osmofilm.model.initial import drop_radius
from osmofilm.model.parameters import Scales
from osmofilm.study import analysis

THETA_EQ = np.sqrt(3 / 5)


def _radial_grid(length, centre, fine=0.25, max_spacing=2.0, growth=1.05, band=15.0):
    return refined_grid(
        length,
        centres=[centre],
        fine_spacing=fine,
        band=band,
        max_spacing=max_spacing,
        growth=growth,
    ).with_geometry("radial")


@pytest.fixture(scope="module")
def rigid_cap():
    """A passive cap of revolution (h0max = 30) relaxing on a nearly rigid substrate."""
    params = Parameters(softness=1e-2, growth_rate=0.0)
    grid = _radial_grid(300.0, drop_radius(30.0))
    return simulate(
        params,
        1e7,
        initial=parabolic_drop(grid, params, h0max=30.0),
        times=np.geomspace(1e2, 1e7, 11),
        mesh="fixed",
        config=RunConfig(output=OutputSettings(track_exchange=True)),
    )


@pytest.fixture(scope="module")
def moving_passive():
    """A passive round drop on a soft substrate on the moving mesh (its front recedes
    and the cells follow)."""
    params = Parameters(softness=1e2, growth_rate=0.0)
    return simulate(
        params,
        1e6,
        times=np.geomspace(1e2, 1e6, 9),
        domain=osmofilm.Domain(400.0, "radial"),
        mesh=MeshSettings("moving", fine_spacing=0.5),
        config=RunConfig(output=OutputSettings(track_exchange=True)),
    )


# -- 1. observables in radial terms --------------------------------------------------------
def test_the_initial_cap_of_revolution_has_the_equilibrium_angle_and_its_volume():
    grid = _radial_grid(300.0, drop_radius(20.0))
    drop = parabolic_drop(grid, h0max=20.0)
    assert analysis.contact_angle(grid.nodes, drop.h) == pytest.approx(THETA_EQ, rel=1e-4)
    # Volume of the paraboloid above the layer: pi R^2 (h0max - 1) / 2 (smoothing aside).
    radius = drop_radius(20.0)
    cap = float(grid.integrate(drop.h - 1.0))
    assert cap == pytest.approx(np.pi * radius**2 * 19.0 / 2.0, rel=2e-3)


def test_the_apex_estimate_uses_the_axisymmetric_curvature():
    """p_c = -(1/r)(r h')' = 4 a for h = h0 - a r^2: the planar formula sqrt(2 p_c (h0 - 1))
    would overestimate theta by sqrt(2)."""
    h0, a = 20.0, 0.75 / 80.0  # theta^2 / (4 h0) with theta^2 = 0.75
    theta = 2.0 * np.sqrt(a * (h0 - 1.0))
    assert analysis.apex_contact_angle(h0, 4.0 * a, "radial") == pytest.approx(theta, rel=1e-12)
    assert analysis.apex_contact_angle(h0, 2.0 * a, "planar") == pytest.approx(theta, rel=1e-12)
    with pytest.raises(ValueError, match="geometry"):
        analysis.apex_contact_angle(h0, a, "spherical")


def test_a_rigid_substrates_equilibrium_cap_of_revolution_meets_at_sqrt_3_5(rigid_cap):
    obs = observables(rigid_cap)
    assert rigid_cap.attrs["grid_geometry"] == "radial"
    assert "colony radius" in obs.front_position.attrs["long_name"]
    assert float(obs.contact_angle[-1]) == pytest.approx(THETA_EQ, rel=0.03)
    # below theta_eq by 1.6 % at R = 76 (a line-tension effect, see REPRODUCTION.md)
    assert float(obs.apex_contact_angle[-1]) == pytest.approx(THETA_EQ, rel=0.03)
    r = obs.front_position.sel(time=[1e6, 1e7], method="nearest").values
    assert abs(r[1] - r[0]) / r[1] < 0.01  # settled


def test_integrals_over_the_disc_and_their_si_units(rigid_cap):
    ds = rigid_cap
    assert ds.volume.attrs["scale"].startswith("h_a L^2")
    assert ds.free_energy.attrs["scale"].startswith("gamma_h h_a^2 ")
    assert "dA" in ds.grand_potential.attrs["long_name"]
    si, sc = to_si(ds), Scales()
    assert si.volume.attrs["units"] == "m3" and si.biomass.attrs["units"] == "m3"
    assert si.free_energy.attrs["units"] == "J" and si.grand_potential.attrs["units"] == "J"
    assert si.x.attrs["units"] == "m"
    assert float(si.biomass[-1]) == pytest.approx(
        float(ds.biomass[-1]) * sc.height * sc.length**2, rel=1e-12
    )
    assert float(si.free_energy[-1]) == pytest.approx(
        float(ds.free_energy[-1]) * sc.surface_tension * sc.height**2, rel=1e-12
    )
    # observables keep the disc integrals with their labels
    obs = observables(ds)
    assert obs.volume.attrs["long_name"] == ds.volume.attrs["long_name"]


def test_run_figures_of_a_round_colony_are_labelled_in_r(rigid_cap):
    matplotlib.use("Agg")
    from osmofilm.study.figures.run import axis_units, draw_run, draw_series

    fig = draw_run(rigid_cap)
    try:
        assert fig.axes[0].get_xlabel() == "r / L"
        assert fig.axes[3].get_ylabel() == "colony radius r / L"
        assert fig.axes[5].get_ylabel() == "volume / (h_a L²)"
        assert fig.axes[5].get_legend().get_texts()[0].get_text() == "V = ∫h dA"
    finally:
        matplotlib.pyplot.close(fig)
    fig = draw_series(observables(rigid_cap), si=True)
    try:
        assert fig.axes[0].get_ylabel() == "colony radius r / µm"
        assert fig.axes[2].get_ylabel() == "volume / µm³"
    finally:
        matplotlib.pyplot.close(fig)
    with pytest.raises(ValueError, match="geometry"):
        axis_units(False, "spherical")


# -- 2. checks ------------------------------------------------------------------------------
def test_biomass_over_the_disc_is_conserved_and_the_solvent_budget_closes(rigid_cap):
    b, v = rigid_cap.biomass.values, rigid_cap.volume.values
    assert np.abs(b / b[0] - 1).max() <= 1e-13
    change = v - v[0]
    assert np.abs(change).max() > 1e-4 * v[0]
    np.testing.assert_allclose(change, rigid_cap.exchanged_volume.values, atol=1e-13 * v[0])


def test_budgets_on_the_moving_radial_mesh(moving_passive):
    ds = moving_passive
    assert ds.attrs["grid_geometry"] == "radial" and ds.attrs["status"] == "completed"
    b, v = ds.biomass.values, ds.volume.values
    assert np.abs(b / b[0] - 1).max() <= 1e-12
    np.testing.assert_allclose(v - v[0], ds.exchanged_volume.values, atol=1e-12 * v[0])
    assert np.abs(v - v[0]).max() > 1e-4 * v[0]


def test_grand_potential_over_the_disc_never_increases(rigid_cap):
    omega = rigid_cap.grand_potential.values
    assert np.all(np.diff(omega) <= 1e-9 * np.abs(omega).max())
    assert omega[-1] < omega[0]


def test_regular_at_the_axis(rigid_cap, moving_passive):
    """dh/dr -> 0 at r = 0: the slope across the first face is that of a smooth even
    profile h(0) + c r^2 (c from nodes 1 and 2), of order c r1, not a kink."""
    for ds in (rigid_cap, moving_passive):
        r = ds.x.values
        assert r[0] == 0.0
        for k in range(1, ds.sizes["time"]):
            h = ds.h.values[k]
            c = (h[2] - h[1]) / (r[2] ** 2 - r[1] ** 2)
            slope_first_face = (h[1] - h[0]) / r[1]
            steepest = np.max(np.abs(np.diff(h) / np.diff(r)))
            assert abs(slope_first_face) <= 2.0 * abs(c) * r[1] + 1e-12
            assert abs(slope_first_face) < 0.05 * steepest


def test_no_flux_through_the_axis():
    """The face at r = 0 has zero area: the divergence of any face flux integrates to
    zero over the disc, and a uniform film's Laplacian is zero at the axis cell."""
    from osmofilm.model.grid import divergence, laplacian

    grid = _radial_grid(100.0, 30.0, fine=0.5)
    rng = np.random.default_rng(3)
    flux = rng.standard_normal(grid.size - 1) * grid.face_areas
    div = divergence(flux, 1.0 / grid.volumes)
    assert abs(grid.volumes @ div) <= 1e-12 * np.abs(flux).sum()
    # the axis cell loses exactly what crosses its only (outer) face
    assert div[0] * grid.volumes[0] == pytest.approx(flux[0], rel=1e-14)
    weights = grid.face_areas / np.diff(grid.nodes)
    lap = laplacian(np.full(grid.size, 3.0), weights, 1.0 / grid.volumes)
    assert np.all(lap == 0.0)
    # r^2 has Laplacian 4 at the axis too (exact for the finite volume of the axis cell)
    assert laplacian(grid.nodes**2, weights, 1.0 / grid.volumes)[0] == pytest.approx(4.0)


def _converging_cap(level):
    """A passive h0max = 12 cap of revolution, s = 10, to t = 2e4 on the whole mapping of
    level ``level`` (all spacings and growth - 1 halved per level)."""
    f = 0.5**level
    params = Parameters(softness=10.0, growth_rate=0.0)
    grid = _radial_grid(
        150.0,
        drop_radius(12.0),
        fine=2.0 * f,
        max_spacing=16.0 * f,
        growth=1.0 + 0.4 * f,
        band=10.0,
    )
    ds = simulate(
        params, 2e4, initial=parabolic_drop(grid, params, h0max=12.0), times=[2e4], mesh="fixed"
    )
    obs = observables(ds).isel(time=-1)
    return np.array([float(obs.front_position), float(obs.h_max), float(obs.volume)])


def test_second_order_grid_convergence_in_radial_geometry():
    """Fine spacing 0.5 -> 0.25 -> 0.125 with max spacing and growth - 1 (measured orders
    1.90, 2.05, 1.91 for radius, h_max and volume; the nodal ridge maximum is not smooth
    in the spacing and is left out; fine spacing 1 is outside the asymptotic range)."""
    values = [_converging_cap(level) for level in (2, 3, 4)]
    orders = np.log2(np.abs(values[0] - values[1]) / np.abs(values[1] - values[2]))
    assert np.all(orders > 1.7), orders


# -- 4. the direct solver on a round colony ---------------------------------------------
def test_arrested_state_of_a_round_drop_is_the_long_time_limit(rigid_cap):
    params = Parameters(softness=1e-2, growth_rate=0.0)
    state = osmofilm.arrested_state(params, guess=rigid_cap)
    assert state.attrs["grid_geometry"] == "radial"
    assert state.attrs["status"] == "steady" and state.attrs["steady_stable"] == 1
    assert float(state.biomass[0]) == pytest.approx(float(rigid_cap.biomass[-1]), rel=1e-12)
    r_run = float(observables(rigid_cap).front_position[-1])
    r_steady = float(observables(state).front_position[0])
    assert 0.95 < r_steady / r_run < 1.0  # biomass spreads through the layer (as planar)
    assert float(observables(state).contact_angle[0]) == pytest.approx(THETA_EQ, rel=0.03)


def test_arrested_state_takes_a_domain_for_its_guess_but_not_with_a_guess(rigid_cap):
    with pytest.raises(ValueError, match="either guess or domain"):
        osmofilm.arrested_state(
            Parameters(softness=1e-2, growth_rate=0.0),
            guess=rigid_cap,
            domain=osmofilm.Domain(300.0, "radial"),
        )
    with pytest.raises(ValueError, match="Domain"):
        osmofilm.arrested_state(Parameters(), domain="radial")


def test_the_arrested_branch_of_a_round_colony_folds_above_the_planar_one():
    # The fold g_c of the arrested branch in g (the arrest boundary) at s = 1e4 on
    # [0, 2000]: the round colony's lies above the planar film's 1.41596e-6 (found by
    # the direct solvers in radial geometry), at a larger cap.
    params = Parameters(softness=1e4, growth_rate=1.3e-6)
    state = osmofilm.arrested_state(params, domain=osmofilm.Domain(2000.0, "radial"))
    assert state.attrs["grid_geometry"] == "radial" and state.attrs["steady_method"] == "pinned"
    branch = osmofilm.continuation(state, "growth_rate", 3e-6, stop_at_fold=True, stability_every=0)
    assert branch.attrs["status"] == "fold" and branch.attrs["end_grid_geometry"] == "radial"
    g_c = float(branch.attrs["folds"])
    assert 1.03 * 1.41596e-6 < g_c < 1.06 * 1.41596e-6
    assert float(branch.front[-1]) > 1.3 * 509.5  # the planar cap at its fold: 509.5 L


@pytest.mark.slow
def test_the_boundary_of_round_colonies_on_very_soft_substrates():
    # s = 3.16e6: the pinned problem's scaled residual stalls at ~5e-4 there, and the
    # boundary's continuations retry with a corrector tolerance of 1e-2 (about 25 s)
    s = [3.16227766e6]
    radial = osmofilm.phase_boundary(s, domain=osmofilm.Domain(2000.0, "radial"), front=False)
    planar = osmofilm.phase_boundary(s, front=False)
    assert radial.status.values.tolist() == ["ok"] == planar.status.values.tolist()
    assert radial.attrs["geometry"] == "radial" and planar.attrs["geometry"] == "planar"
    ratio = float(radial.growth_rate_critical[0] / planar.growth_rate_critical[0])
    assert 1.03 < ratio < 1.12  # 1.08 on rigid and on other very soft substrates


# -- bad input ----------------------------------------------------------------------------
def test_an_unknown_geometry_is_rejected_clearly():
    import xarray as xr

    with pytest.raises(ValueError, match="geometry must be one of 'planar', 'radial'"):
        osmofilm.Domain(300.0, "spherical")
    with pytest.raises(ValueError, match="grid_geometry"):
        analysis.geometry_of(xr.Dataset(attrs={"grid_geometry": "cylindrical"}))
    with pytest.raises(ValueError, match="must start at r = 0"):
        osmofilm.Grid(np.array([1.0, 2.0, 4.0]), geometry="radial")
    with pytest.raises(ValueError, match="geometry must be 'planar' or 'radial'"):
        refined_grid(300.0).with_geometry("polar")


def test_a_planar_initial_state_in_a_radial_domain_is_rejected():
    planar = parabolic_drop(refined_grid(300.0))
    with pytest.raises(ValueError, match="contradicts the initial state's grid"):
        simulate(Parameters(), 10.0, initial=planar, domain=osmofilm.Domain(300.0, "radial"))


# -- Jacobian and variational structure in radial geometry ---------------------------------
def _transport_derivatives():
    """The generated derivatives that the radial face weights (2 pi r / dr) and annulus
    volumes multiply: the mobilities', the Laplacians' combinations' and the rows' with
    respect to the Laplacians, by (stage function, index, key)."""
    from osmofilm.model.pointwise import numpy_module

    terms = numpy_module("paper")
    node = [
        ("node_derivatives", k, key)
        for k, key in enumerate(terms.NODE_DERIVATIVES)
        if not key[0].startswith("value:")  # the ALE flux: moving meshes only
    ]
    row = [
        ("row_derivatives", k, key)
        for k, key in enumerate(terms.ROW_DERIVATIVES)
        if key[1].startswith("div_")
    ]
    return node + row


@pytest.mark.parametrize(
    "function, index, key", _transport_derivatives(), ids=lambda v: str(v).replace(" ", "")
)
def test_the_radial_jacobian_check_sees_every_transport_derivative(
    function, index, key, perturbed_problem, monkeypatch
):
    """As tests/solve/test_dae.py in planar geometry: dropping any one generated derivative
    that the radial geometry weights makes the finite-difference check fail."""
    from helpers import fd_jacobian as _fd_jacobian
    from helpers import jacobian_error
    from helpers import strong_problem as _strong_problem

    dae, y, yp = _strong_problem(perturbed_problem, "radial")
    numeric = _fd_jacobian(dae, y, yp, 3.7)
    assert jacobian_error(dae.jacobian_matrix(y, 3.7).toarray(), numeric) < 1e-6
    original = getattr(dae.terms, function)

    def without_one_term(*args):
        return tuple(0.0 * v if k == index else v for k, v in enumerate(original(*args)))

    monkeypatch.setattr(dae.terms, function, without_one_term)
    assert jacobian_error(dae.jacobian_matrix(y, 3.7).toarray(), numeric) > 1e-4


def test_radial_consistent_initial_values_solve_the_algebraic_equations():
    from osmofilm.solve.dae import FilmDAE

    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = _radial_grid(200.0, 50.0, fine=0.5, max_spacing=4.0)
    dae = FilmDAE(params, grid)
    y0, yp0 = dae.consistent_initial(parabolic_drop(grid, params))
    res = np.empty(dae.size)
    dae.residual(0.0, y0, yp0, res)
    assert np.abs(res).max() < 1e-12


# -- 3./5. sweeps and the radial phase diagram ---------------------------------------------
def test_sweeps_say_their_geometry(tmp_path):
    matplotlib.use("Agg")
    from osmofilm.study.figures.sweep import draw_sweep
    from osmofilm.study.sweeps.store import point_name
    from osmofilm.study.sweeps.synthetic import synthetic_sweep

    def settings(geometry):
        return osmofilm.SweepSettings(
            t_end=1e6, config=RunConfig(domain=osmofilm.Domain(1500.0, geometry))
        )

    radial, planar = settings("radial"), settings("planar")
    assert point_name(Parameters(), radial) != point_name(Parameters(), planar)
    sw = synthetic_sweep(
        Parameters(), store=tmp_path, settings=radial, softness=[1.0, 10.0], growth_rate=[2e-6]
    )
    assert analysis.geometry_of(sw) == "radial"
    back = osmofilm.load(osmofilm.save(sw, tmp_path / "sweep.nc"))
    assert analysis.geometry_of(back) == "radial"
    fig = draw_sweep(back)
    try:
        assert "round colonies" in fig.axes[0].get_title()
    finally:
        matplotlib.pyplot.close(fig)


def test_fig4_radial_compares_equal_settings_and_draws_from_its_file(tmp_path):
    matplotlib.use("Agg")
    from osmofilm.study.scenarios import SCENARIOS
    from osmofilm.study.sweeps.synthetic import synthetic_sweep

    calls = []

    def recording(params, **kwargs):
        calls.append(kwargs["settings"])
        return synthetic_sweep(params, **kwargs)

    def boundary(softness, domain):  # a stand-in for phase_boundary, per geometry
        g_c = 1.2e-6 if domain.geometry == "radial" else 1e-6
        return xr.Dataset(
            {
                "growth_rate_critical": ("softness", np.full(len(softness), g_c)),
                "front_critical": ("softness", np.full(len(softness), 400.0)),
                "status": ("softness", ["fold"] * len(softness)),
            },
            coords={"softness": softness},
        )

    scenario = SCENARIOS["fig4-radial"]
    ds = scenario.build(True, tmp_path / "store", 1, False, run_sweep=recording, boundary=boundary)
    assert ds.growth_rate_critical.sel(geometry="radial").values.tolist() == [1.2e-6] * 9
    radial, planar = calls
    assert radial.config.domain.geometry == "radial" and planar.config.domain.geometry == "planar"
    assert radial.config.replace(domain=planar.config.domain) == planar.config
    assert radial.t_end == planar.t_end
    # the synthetic sweep ignores geometry: equal regimes, speed ratio 1 where spreading
    spreading = ds.regime.sel(geometry="radial").values.astype(str) == "spreading"
    np.testing.assert_allclose(ds.speed_ratio.values[spreading], 1.0)
    assert np.isnan(ds.speed_ratio.values[~spreading]).all()
    back = osmofilm.load(
        osmofilm.save(
            ds.assign_attrs(scenario="fig4-radial", osmofilm_version=osmofilm.__version__),
            tmp_path / "fig4-radial.nc",
        )
    )
    assert analysis.geometry_of(back) == "radial"
    fig = scenario.draw(back)
    try:
        titled = [ax for ax in fig.axes if ax.get_title()]
        assert len(titled) == 4 and all(ax.has_data() for ax in titled[:3])
    finally:
        matplotlib.pyplot.close(fig)


@pytest.mark.slow
def test_arrested_round_colony_equals_the_long_time_limit():
    """s = 1e4, g = 1e-6 as a round colony: Newton from the moving-mesh state at 1e9
    (benchmarks/studies/results/radial_arrested.jsonl: 8.4e-5 apart, R / x = 1.25)."""
    params = Parameters(softness=1e4, growth_rate=1e-6)
    run = simulate(
        params, 1e9, times=[1e6, 1e9], domain=osmofilm.Domain(2000.0, "radial"), mesh="moving"
    )
    state = osmofilm.arrested_state(params, guess=run)
    r_run = float(observables(run).front_position[-1])
    r_steady = float(observables(state).front_position[0])
    assert r_steady == pytest.approx(r_run, rel=5e-4)
    assert state.attrs["steady_stable"] == 1 and state.attrs["grid_geometry"] == "radial"
    assert r_steady > 1.2 * 320.0  # the planar film arrests at 320.7


def test_a_round_colony_resumes_round_from_its_checkpoint(tmp_path):
    from osmofilm.run.driver import resume

    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    path = tmp_path / "colony.nc"
    first = osmofilm.simulate(
        params,
        2e3,
        times=[1e3, 2e3],
        domain=osmofilm.Domain(300.0, "radial"),
        trackers=[osmofilm.Checkpoint(path, every=0)],
    )
    resumed = resume(path, t_end=4e3)
    assert resumed.attrs["status"] == "completed" and float(resumed.time[-1]) == 4e3
    assert resumed.attrs["grid_geometry"] == "radial" == first.attrs["grid_geometry"]
    assert osmofilm.RunConfig.from_dataset(resumed).domain == osmofilm.Domain(300.0, "radial")
