"""The terms of the variant ``surfactant``, each against its formula written out here
independently (numpy, not the generated code): the surface energy, the field-dependent
capillarity in the discrete free energy, the surfactant's potential with its
|grad(h + xi)|^2 part, the fluxes of the mobility matrix (Marangoni and surface
diffusion) and the production.  The generated Jacobian cannot catch a wrong term (its
derivatives come from the same term); these checks do."""

import numpy as np
import pytest

import osmofilm
from osmofilm.model import physics
from osmofilm.model.variants.surfactant import GAMMA_EPS, SurfactantParameters
from osmofilm.solve.dae import FilmDAE

PARAMS = SurfactantParameters(
    softness=50.0,
    marangoni=3.0,
    tension_drop=0.4,
    surface_diffusivity=0.7,
    production_rate=2e-3,
    viscosity_ratio=20.0,
)


def _state(grid):
    x = grid.nodes
    h = 3.0 + np.cos(x / 4.0)
    psi = h * (0.3 + 0.1 * np.sin(x / 3.0))
    xi = 0.2 * np.sin(x / 5.0)
    gamma = 0.3 + 0.2 * np.cos(x / 6.0)
    return {"h": h, "psi": psi, "xi": xi, "surfactant": gamma}


@pytest.fixture()
def grid():
    return osmofilm.uniform_grid(30.0, 0.25)


def test_surface_energy_and_production_are_their_formulas(grid):
    f = _state(grid)
    gamma, phi = f["surfactant"], f["psi"] / f["h"]
    density = physics.energy_density(f, PARAMS, "surfactant")["surface"]
    expected = PARAMS.marangoni * ((gamma + GAMMA_EPS) * np.log(gamma + GAMMA_EPS) - gamma)
    np.testing.assert_allclose(density, expected, rtol=1e-13)
    rate = physics.source_rates(f, PARAMS, "surfactant")["production"]
    p = PARAMS
    expected = p.production_rate * (1 - np.exp(p.phi_eq - f["psi"])) * (1 - gamma)
    np.testing.assert_allclose(rate, expected, rtol=1e-12)
    assert phi.max() < 1


def test_the_capillary_energy_holds_the_tension_1_minus_b_gamma(grid):
    """F differs from the same state without surfactant by the surface energy and by
    -b Gamma |grad(h + xi)|^2 / 2 (Gamma at a face the mean of its nodes)."""
    f = _state(grid)
    bare = dict(f, surfactant=np.zeros(grid.size))
    difference = physics.model_free_energy(grid, f, PARAMS, "surfactant") - (
        physics.model_free_energy(grid, bare, PARAMS, "surfactant")
    )
    gamma, eps, m = f["surfactant"], GAMMA_EPS, PARAMS.marangoni
    surface = m * ((gamma + eps) * np.log(gamma + eps) - gamma) - m * eps * np.log(eps)
    slope = np.diff(f["h"] + f["xi"]) / np.diff(grid.nodes)
    gamma_face = 0.5 * (gamma[1:] + gamma[:-1])
    capillary = np.sum(-0.5 * PARAMS.tension_drop * gamma_face * slope**2 * np.diff(grid.nodes))
    assert difference == pytest.approx(grid.integrate(surface) + capillary, rel=1e-10)


def test_the_potentials_are_their_formulas(grid):
    """mu_Gamma = M ln(Gamma + eps) - (b/2) |grad s|^2 (the faces' squares averaged onto
    the node) and p = f_w'(h) - div((1 - b Gamma) grad s), s = h + xi."""
    f = _state(grid)
    mu = physics.potentials(grid, f, PARAMS, "surfactant")
    s, gamma, dx = f["h"] + f["xi"], f["surfactant"], np.diff(grid.nodes)
    slope2 = (np.diff(s) / dx) ** 2
    mean_square = np.empty(grid.size)
    mean_square[1:-1] = 0.5 * (slope2[1:] + slope2[:-1])
    mean_square[0], mean_square[-1] = slope2[0], slope2[-1]
    expected = (
        PARAMS.marangoni * np.log(gamma + GAMMA_EPS) - 0.5 * PARAMS.tension_drop * mean_square
    )
    np.testing.assert_allclose(mu["surfactant_potential"], expected, rtol=1e-12, atol=1e-12)
    tension = 1 - PARAMS.tension_drop * 0.5 * (gamma[1:] + gamma[:-1])
    flux = tension * np.diff(s) / dx
    div = np.empty(grid.size)
    div[1:-1] = (flux[1:] - flux[:-1]) / dx[0]
    h = f["h"]
    expected_p = 1 / h**3 - 1 / h**6 - div
    np.testing.assert_allclose(mu["pressure"][1:-1], expected_p[1:-1], rtol=1e-10, atol=1e-12)


def test_the_fluxes_are_the_mobility_matrix_of_a_surface_with_surfactant(grid):
    """With yp = 0 each conserved row is the divergence of its flux: J_h = -Q dp -
    (3 h^2 Gamma / 2 eta) dmu_Gamma, J_Psi = phi J_h - Wm D Psi / eta dmu_Psi and J_Gamma =
    -(3 h^2 Gamma / 2 eta) dp - (3 h Gamma^2 / eta + D_s Gamma / M) dmu_Gamma, face
    mobilities the means of the nodes'."""
    f = _state(grid)
    dae = FilmDAE(PARAMS.replace(production_rate=0.0), grid, model="surfactant")
    rng = np.random.default_rng(2)
    pots = {
        "pressure": 0.1 * rng.standard_normal(grid.size),
        "chemical_potential": 0.1 * rng.standard_normal(grid.size),
        "surfactant_potential": 0.1 * rng.standard_normal(grid.size),
    }
    y = dae.pack(**f, **pots)
    res = np.empty(dae.size)
    dae.residual(0.0, y, np.zeros(dae.size), res)
    h, psi, gamma = f["h"], f["psi"], f["surfactant"]
    phi = psi / h
    p = PARAMS
    eta = 1 + (p.viscosity_ratio - 1) * phi
    q = {
        ("h", "pressure"): h**3 / eta,
        ("h", "surfactant_potential"): 1.5 * h**2 * gamma / eta,
        ("psi", "pressure"): h**2 * psi / eta,
        ("psi", "chemical_potential"): p.wetting_parameter * p.diffusivity * psi / eta,
        ("psi", "surfactant_potential"): 1.5 * h * psi * gamma / eta,
        ("surfactant", "pressure"): 1.5 * h**2 * gamma / eta,
        ("surfactant", "surfactant_potential"): 3 * h * gamma**2 / eta
        + p.surface_diffusivity * gamma / p.marangoni,
    }
    dx = np.diff(grid.nodes)
    for u in ("h", "psi", "surfactant"):
        flux = np.zeros(grid.size - 1)
        for (field, b), mobility in q.items():
            if field == u:
                flux -= 0.5 * (mobility[1:] + mobility[:-1]) * np.diff(pots[b]) / dx
        expected = np.empty(grid.size)
        expected[1:-1] = (flux[1:] - flux[:-1]) / dx[0]
        row = res[dae.layout.row[u] :: dae.nvar]
        if u == "h":  # the osmotic exchange is a source of h too
            row = row + physics.source_rates(f, PARAMS, "surfactant", pots)["osmotic_flux"]
        np.testing.assert_allclose(row[1:-1], expected[1:-1], rtol=1e-9, atol=1e-12, err_msg=u)
