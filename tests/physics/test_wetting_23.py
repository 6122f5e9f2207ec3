"""The variant ``wetting-23`` (osmofilm.model.variants.wetting_23): the paper's model with
f_w(h) = -1/h + 1/(2 h^2).  theta^2 = -2 f_w(1) = 1, so passive drops on a rigid substrate
settle at the angle 1 (the paper's model: sqrt(3/5)); the longer-ranged wetting energy
(f_w' ~ 1/h^2 against 1/h^3) makes finite drops flatter by a deficit ~ 1/h_max, which the
drop sizes below show halving with each doubling
(benchmarks/studies/wetting_23_angle.py prints the table)."""

import numpy as np
import pytest

import osmofilm
from osmofilm.model.initial import drop_radius
from osmofilm.model.physics import equilibrium_contact_angle, free_energy

RIGID = osmofilm.Parameters(softness=1e-2, growth_rate=0.0)


def _settled_drop(h0max, model):
    radius = drop_radius(h0max, model)
    grid = osmofilm.refined_grid(
        max(300.0, 3 * radius), centres=[radius], fine_spacing=0.25, band=15, max_spacing=2.0
    )
    initial = osmofilm.parabolic_drop(grid, RIGID, h0max=h0max, model=model)
    return osmofilm.simulate(RIGID, 1e7, initial=initial, model=model, times=[1e6, 1e7])


@pytest.fixture(scope="module")
def drops():
    return {h0max: _settled_drop(h0max, "wetting-23") for h0max in (30.0, 60.0, 120.0)}


def test_the_variant_has_its_own_wetting_energy_and_angle():
    assert equilibrium_contact_angle("wetting-23") == 1.0
    assert equilibrium_contact_angle("paper") == pytest.approx(np.sqrt(3 / 5))
    assert osmofilm.model.physics.disjoining_slope(2.0, "wetting-23") == pytest.approx(1 / 8)
    assert osmofilm.model.physics.disjoining_slope(1.0, "wetting-23") == 0.0


def test_passive_drops_on_a_rigid_substrate_approach_the_angle_1(drops):
    apex = {}
    for h0max, ds in drops.items():
        assert ds.attrs["status"] == "completed" and ds.attrs["model"] == "wetting-23"
        apex[h0max] = float(osmofilm.observables(ds).apex_contact_angle[-1])
    # Below 1, the deficit halving with each doubling of the drop (~1/h_max) ...
    deficit = [1.0 - apex[h] for h in (30.0, 60.0, 120.0)]
    assert all(d > 0 for d in deficit)
    assert 0.35 < deficit[1] / deficit[0] < 0.65 and 0.35 < deficit[2] / deficit[1] < 0.65
    # ... to within 1 % of 1 at h_max = 120; far from the paper's sqrt(3/5) = 0.775.
    assert apex[120.0] == pytest.approx(1.0, abs=0.01)


def test_the_run_is_the_variant_s_gradient_dynamics(drops):
    """Its free energy, from the variant's own energy terms, decreases (the grand
    potential: the chemostat term is the paper's), and differs from the paper's
    energy of the same states by the wetting energies' difference."""
    ds = drops[60.0]
    omega = ds.grand_potential.values
    assert omega[-1] < omega[0]
    grid = osmofilm.Grid(ds.x.values, geometry="planar")
    h, psi, xi = (ds[k].values[-1] for k in ("h", "psi", "xi"))
    mine = free_energy(grid, h, psi, xi, RIGID, model="wetting-23")
    assert mine == pytest.approx(float(ds.free_energy[-1]), rel=1e-12)
    paper = free_energy(grid, h, psi, xi, RIGID)
    f_23, f_paper = -1 / h + 1 / (2 * h**2), -1 / (2 * h**2) + 1 / (5 * h**5)
    assert mine - paper == pytest.approx(grid.integrate(f_23 - f_paper), rel=1e-9)


def test_an_unknown_model_and_parameters_of_another_class_are_refused():
    with pytest.raises(ValueError, match="model must be one of .*'wetting-23'.*got 'wetting-32'"):
        osmofilm.simulate(RIGID, 10.0, model="wetting-32")
    with pytest.raises(ValueError, match="params must be an osmofilm.Parameters"):
        osmofilm.simulate({"softness": 1.0}, 10.0, model="wetting-23")


def test_a_checkpoint_of_the_variant_resumes_as_the_variant(tmp_path):
    path = tmp_path / "ck.nc"
    grid = osmofilm.refined_grid(200.0, centres=[drop_radius(20.0, "wetting-23")])
    initial = osmofilm.parabolic_drop(grid, RIGID, model="wetting-23")
    kwargs = dict(initial=initial, model="wetting-23", times=[10.0, 100.0])
    first = osmofilm.simulate(RIGID, 100.0, trackers=[osmofilm.Checkpoint(path, every=0)], **kwargs)
    assert osmofilm.load(path).attrs["model"] == "wetting-23"
    resumed = osmofilm.resume(path, t_end=1e3)
    assert resumed.attrs["model"] == "wetting-23" and resumed.attrs["status"] == "completed"
    # the variant's dynamics continue: the paper's would give another free energy
    grid_out = osmofilm.Grid(resumed.x.values, geometry="planar")
    h, psi, xi = (resumed[k].values[-1] for k in ("h", "psi", "xi"))
    assert float(resumed.free_energy[-1]) == pytest.approx(
        free_energy(grid_out, h, psi, xi, RIGID, model="wetting-23"), rel=1e-12
    )
    assert float(first.time[-1]) == 100.0
