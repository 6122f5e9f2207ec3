"""The variant ``surfactant`` (osmofilm.model.variants.surfactant): a fourth field, an
insoluble surfactant the biomass produces, which lowers the surface tension (the
field-dependent square-gradient coefficient 1 - b Gamma) and drives Marangoni flow.

Checked here: the generated Jacobian against finite differences (the new operators
div(a grad s) and |grad s|^2 included, fixed and moving grids, planar and radial), the
compiled kernel against the numpy residual, the potentials against the variations of the
discrete free energy, the reduction to the paper's model (residual, time-stepped front),
the surfactant budget, the decay of the free energy, the angle a lower tension gives, and
files and resumed runs that keep the fourth field."""

import numpy as np
import pytest

import osmofilm
from helpers import STRONG as PAPER_STRONG
from helpers import fd_jacobian, jacobian_error, residual
from osmofilm.io.results import derive
from osmofilm.model import physics
from osmofilm.model.initial import State
from osmofilm.model.variants.surfactant import SurfactantParameters
from osmofilm.solve import kernels
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh

#: Strong couplings, so that every term shows in the Jacobian: the paper's strong set
#: (helpers.STRONG) and the surfactant's own.
STRONG = SurfactantParameters(
    **PAPER_STRONG.as_dict(),
    production_rate=0.2,
    marangoni=2.0,
    tension_drop=0.4,
    surface_diffusivity=0.5,
)


def _grid(geometry):
    grid = osmofilm.refined_grid(60.0, centres=[20.0], fine_spacing=0.5, band=3.0, max_spacing=2.0)
    return grid.with_geometry(geometry)


def _patchy_state(grid, params, seed=3):
    """A drop with noisy biomass and substrate and a surfactant patch (Gamma in 0.05..0.9:
    away from its regularisation, where central differences of its log are accurate)."""
    rng = np.random.default_rng(seed)
    drop = osmofilm.parabolic_drop(grid, params, h0max=6.0)
    x = grid.nodes
    gamma = 0.05 + 0.4 * (1 + np.tanh((12.0 - x) / 3.0)) + 0.05 * rng.random(grid.size)
    return State(
        drop.h * (1 + 0.05 * rng.random(grid.size)),
        drop.psi * (1 + 0.2 * rng.random(grid.size)),
        0.2 * rng.standard_normal(grid.size),
        extra={"surfactant": gamma},
    )


def _problem(geometry, moving=False, params=STRONG):
    mesh = None
    if moving:
        mesh = MovingMesh(
            BandMapping(length=60.0, fine_spacing=0.5, band=3.0, max_spacing=2.0),
            BandMotion(centre=20.0, speed=0.05, target=0.05),
            geometry=geometry,
        )
        grid = mesh.grid(0.0)
    else:
        grid = _grid(geometry)
    dae = FilmDAE(params, grid, mesh=mesh, model="surfactant")
    y, _ = dae.consistent_initial(_patchy_state(grid, params))
    rng = np.random.default_rng(11)
    y = y * (1 + 1e-3 * rng.standard_normal(y.size))
    yp = 1e-2 * rng.standard_normal(y.size)
    return dae, y, yp


@pytest.mark.parametrize("moving", [False, True], ids=["fixed", "moving"])
@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_generated_jacobian_matches_finite_differences(geometry, moving):
    dae, y, yp = _problem(geometry, moving)
    t, cj = (40.0 if moving else 0.0), 3.7
    numeric = fd_jacobian(dae, y, yp, cj, t)
    assert jacobian_error(dae.jacobian_matrix(y, cj, t).toarray(), numeric) < 1e-6
    rows, cols = np.nonzero(numeric)
    assert (rows - cols).max() <= dae.lband and (cols - rows).max() <= dae.uband


def test_the_jacobian_check_sees_the_field_dependent_tension(monkeypatch):
    """Dropping the derivative of the tension 1 - b Gamma (the node term a:0) or of the
    operator |grad s|^2 breaks the check above."""
    dae, y, yp = _problem("planar")
    numeric = fd_jacobian(dae, y, yp, 3.7)
    for function, keys in (
        ("node_derivatives", dae.terms.NODE_DERIVATIVES),
        ("row_derivatives", dae.terms.ROW_DERIVATIVES),
    ):
        for index, key in enumerate(keys):
            if key[0] != "a:0" and key[1] != "sq_0":
                continue
            original = getattr(dae.terms, function)

            def without(*args, _index=index, _original=original):
                return tuple(0.0 * v if k == _index else v for k, v in enumerate(_original(*args)))

            monkeypatch.setattr(dae.terms, function, without)
            error = jacobian_error(dae.jacobian_matrix(y, 3.7).toarray(), numeric)
            monkeypatch.setattr(dae.terms, function, original)
            assert error > 1e-4, key


@pytest.mark.parametrize("moving", [False, True], ids=["fixed", "moving"])
@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_the_generated_kernel_is_the_numpy_residual(geometry, moving):
    dae, y, yp = _problem(geometry, moving)
    t = 40.0 if moving else 0.0
    expected = residual(dae, y, yp, t)
    kernel = kernels.python_kernel("surfactant")
    faces, nodes = dae.mesh_geometry.at(t).packed()
    out = np.empty(dae.size)
    kernel(y, yp, out, dae.constants, kernels.flags_of(dae), faces, nodes, kernels.work_of(dae))
    np.testing.assert_allclose(out, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max())


@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_potentials_are_the_variations_of_the_discrete_free_energy(geometry):
    """dF/dGamma_i / V_i = mu_Gamma = M ln(Gamma + eps) - b |grad(h + xi)|^2 / 2 and
    dF/dh_i / V_i = p + ln(1 - phi) / Wm (p with the tension 1 - b Gamma in its
    curvature term): the new operators are the exact variations of
    physics.model_free_energy."""
    params = SurfactantParameters(softness=50.0, tension_ratio=0.3, marangoni=2.0, tension_drop=0.4)
    grid = _grid(geometry)
    state = _patchy_state(grid, params)
    dae = FilmDAE(params, grid, model="surfactant")
    y, _ = dae.consistent_initial(state)
    index, n = dae.layout.index, dae.nvar
    phi = state.psi / state.h
    expected = {
        "surfactant": y[index["surfactant_potential"] :: n],
        "h": y[index["pressure"] :: n] + np.log1p(-phi) / params.wetting_parameter,
    }
    fields = dict(state.fields)

    def energy(changed):
        return physics.model_free_energy(grid, {**fields, **changed}, params, "surfactant")

    for name, mu in expected.items():
        derivative = np.empty(grid.size)
        for i in range(grid.size):
            eps = 1e-5
            up, down = fields[name].copy(), fields[name].copy()
            up[i] += eps
            down[i] -= eps
            derivative[i] = (energy({name: up}) - energy({name: down})) / (2 * eps)
        np.testing.assert_allclose(
            derivative / grid.volumes, mu, rtol=1e-6, atol=1e-7 * np.abs(mu).max(), err_msg=name
        )


@pytest.mark.parametrize("geometry", ["planar", "radial"])
def test_without_surfactant_the_residual_is_the_paper_s(geometry):
    """Gamma = 0 and no production: every equation the paper's model has is the paper's
    to 1e-12 of its scale, and the surfactant's own equations leave Gamma at rest."""
    grid = _grid(geometry)
    plain = osmofilm.Parameters(softness=30.0, growth_rate=0.05, osmotic_mobility=2.0)
    params = SurfactantParameters(**plain.as_dict(), production_rate=0.0)
    rng = np.random.default_rng(5)
    drop = osmofilm.parabolic_drop(grid, plain, h0max=6.0)
    state = State(drop.h, drop.psi * (1 + 0.2 * rng.random(grid.size)), 0.1 * drop.h)
    paper = FilmDAE(plain, grid)
    mine = FilmDAE(params, grid, model="surfactant")
    y_paper, _ = paper.consistent_initial(state)
    y_mine, _ = mine.consistent_initial(state)
    yp = rng.standard_normal(paper.size)
    unknowns = paper.unpack(y_paper)
    zero = np.zeros(grid.size)
    yp_mine = mine.pack(**paper.unpack(yp), surfactant=zero, surfactant_potential=zero)
    r_paper = residual(paper, y_paper, yp)
    r_mine = residual(mine, y_mine, yp_mine)
    for name in paper.layout.names:
        a = r_paper[paper.layout.row[name] :: paper.nvar]
        b = r_mine[mine.layout.row[name] :: mine.nvar]
        scale = max(np.abs(a).max(), np.abs(unknowns[name]).max(), 1e-300)
        assert np.abs(a - b).max() <= 1e-12 * scale, name
    # The surfactant's row: d(Gamma)/dt (given 0) with no flux at Gamma = 0.
    assert np.abs(r_mine[mine.layout.row["surfactant"] :: mine.nvar]).max() == 0.0


def test_a_run_without_surfactant_is_the_paper_s_run():
    """Time stepped to t = 3e4 on a rigid substrate: the same front and volume within the
    time integration's tolerance; Gamma stays at round-off."""
    base = dict(softness=1e-2, growth_rate=5.3e-6)
    paper = osmofilm.simulate(osmofilm.Parameters(**base), 3e4)
    mine = osmofilm.simulate(
        SurfactantParameters(**base, production_rate=0.0), 3e4, model="surfactant"
    )
    assert mine.attrs["model"] == "surfactant" and "surfactant" in mine
    front_paper = osmofilm.observables(paper).front_position.values
    front_mine = osmofilm.observables(mine).front_position.values
    assert np.abs(front_mine - front_paper).max() < 1e-3 * front_paper.max()
    assert float(mine.volume[-1]) == pytest.approx(float(paper.volume[-1]), rel=1e-5)
    assert np.abs(mine.surfactant.values).max() < 1e-12


@pytest.fixture(scope="module")
def producing():
    """A colony producing surfactant on a rigid substrate, to t = 1e5."""
    params = SurfactantParameters(softness=1e-2, growth_rate=5.3e-6, production_rate=1e-5)
    times = np.linspace(0.0, 1e5, 101)[1:]
    return osmofilm.simulate(params, 1e5, model="surfactant", times=times)


@pytest.mark.slow
def test_the_surfactant_changes_only_by_its_production(producing):
    ds = derive(producing)
    grid = osmofilm.Grid(ds.x.values)
    produced = grid.integrate(ds.production.values)
    t = ds.time.values
    expected = np.concatenate([[0.0], np.cumsum(0.5 * (produced[1:] + produced[:-1]) * np.diff(t))])
    amount = ds.surfactant_amount.values - float(ds.surfactant_amount[0])
    assert amount[-1] > 10.0  # it is produced ...
    # ... and the amount follows the integrated production (trapezoid over 1e3 T steps).
    np.testing.assert_allclose(amount, expected, rtol=2e-3, atol=1e-6 * amount[-1])
    assert float(ds.surfactant.values.max()) < 1.05  # saturating near Gamma_sat = 1


@pytest.mark.slow
def test_the_marangoni_flow_carries_surfactant_and_film_outward(producing):
    """Surfactant produced under the colony spreads beyond it along the layer ahead, and
    the colony's front runs ahead of the paper's (Marangoni flow from the colony, where
    there is more surfactant, to the front)."""
    paper = osmofilm.simulate(osmofilm.Parameters(softness=1e-2, growth_rate=5.3e-6), 1e5)
    front = float(osmofilm.observables(producing).front_position[-1])
    front_paper = float(osmofilm.observables(paper).front_position[-1])
    assert front > 1.1 * front_paper
    last = producing.isel(time=-1)
    ahead = last.x.values > front + 5.0
    assert float(last.surfactant.values[ahead].max()) > 0.01


def test_without_production_and_growth_the_free_energy_decays():
    """A surfactant patch on a passive drop: Marangoni flow and surface diffusion spread
    it, and the grand potential (the Lyapunov functional with the osmotic exchange)
    never increases."""
    params = SurfactantParameters(softness=1e2, growth_rate=0.0, production_rate=0.0)
    grid = osmofilm.refined_grid(300.0)
    drop = osmofilm.parabolic_drop(grid, params)
    patch = 0.8 / (1 + np.exp((grid.nodes - 25.0) / 3.0))
    initial = State(drop.h, drop.psi, drop.xi, grid=grid, extra={"surfactant": patch})
    times = np.geomspace(1.0, 1e5, 40)
    ds = osmofilm.simulate(params, 1e5, initial=initial, model="surfactant", times=times)
    omega = ds.grand_potential.values
    assert np.all(np.diff(omega) <= 1e-9 * np.abs(omega).max())
    assert omega[-1] < omega[0] - 1.0
    amount = ds.surfactant_amount.values
    np.testing.assert_allclose(amount, amount[0], rtol=1e-9)
    last = ds.surfactant.values[-1]
    assert last.max() < 0.5 * patch.max()  # the patch has spread


@pytest.mark.slow
def test_files_and_resumed_runs_keep_the_fourth_field(tmp_path):
    params = SurfactantParameters(softness=1e4, growth_rate=5.3e-6)
    path = tmp_path / "surfactant.nc"
    first = osmofilm.simulate(params, 1e4, model="surfactant", times=[5e3, 1e4])
    osmofilm.save(first, path)
    import xarray as xr

    with xr.open_dataset(path) as plain:  # plain xarray sees the field with its units
        assert plain.surfactant.attrs["long_name"].startswith("surfactant amount")
        assert plain.attrs["model"] == "surfactant"
        assert plain.attrs["param_production_rate"] == 1e-5
        assert "checkpoint_surfactant" in plain
    resumed = osmofilm.resume(path, t_end=2e4)
    uninterrupted = osmofilm.simulate(params, 2e4, model="surfactant", times=[5e3, 1e4, 2e4])
    assert float(resumed.surfactant_amount[-1]) == pytest.approx(
        float(uninterrupted.surfactant_amount[-1]), rel=1e-3
    )


def test_variant_parameters_are_validated_like_the_paper_s():
    with pytest.raises(ValueError, match="tension_drop must be in the interval"):
        SurfactantParameters(tension_drop=1.0)
    with pytest.raises(ValueError, match="production_rate must be >= 0"):
        SurfactantParameters(production_rate=-1.0)
    with pytest.raises(ValueError, match="unknown parameter 'marangony'"):
        SurfactantParameters().replace(marangony=1.0)
    with pytest.raises(ValueError, match="params must be"):
        osmofilm.simulate(osmofilm.Parameters(), 10.0, model="surfactant")


@pytest.mark.slow
def test_without_surfactant_the_arrested_state_is_the_paper_s():
    """s = 1e4, g = 1.3e-6: Newton from one state (a run of the variant without
    production to t = 1e8, read as a run of either model) finds the same arrested film
    in both models, to 1e-9 (Gamma stays at 1e-9 of Gamma_sat)."""
    base = dict(softness=1e4, growth_rate=1.3e-6)
    params = SurfactantParameters(**base, production_rate=0.0)
    guess = osmofilm.simulate(params, 1e8, model="surfactant")
    as_paper = guess.drop_vars(
        [v for v in guess.variables if "surfactant" in str(v) or str(v) == "production"]
    )
    own = set(SurfactantParameters.names()) - set(osmofilm.Parameters.names())
    as_paper.attrs = {
        k: v for k, v in guess.attrs.items() if not (k.startswith("param_") and k[6:] in own)
    }
    as_paper.attrs["model"] = "paper"
    paper = osmofilm.arrested_state(osmofilm.Parameters(**base), as_paper)
    mine = osmofilm.arrested_state(params, guess, model="surfactant")
    assert mine.attrs["model"] == "surfactant"
    assert np.abs(mine.h.values - paper.h.values).max() < 1e-9 * paper.h.values.max()
    assert np.abs(mine.x.values - paper.x.values).max() < 1e-9 * paper.x.values.max()
    assert np.abs(mine.surfactant.values).max() < 1e-8


@pytest.mark.slow
def test_regrids_keep_the_surfactant_amount():
    """mesh='regrid': the transfer onto each new grid keeps int Gamma (a conservative
    interpolation, like h's and Psi's)."""
    params = SurfactantParameters(
        softness=1e4, growth_rate=5.3e-6, production_rate=0.0, initial_surfactant=0.2
    )
    ds = osmofilm.simulate(
        params, 3e6, model="surfactant", mesh="regrid", domain=osmofilm.Domain(600.0)
    )
    assert ds.attrs["stats_regrids"] >= 2
    amount = ds.surfactant_amount.values
    np.testing.assert_allclose(amount, 0.2 * 600.0, rtol=1e-12)
