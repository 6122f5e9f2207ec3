"""Biomass diffusion against its formula: on a flat film (h = h0, no exchange, no growth) a
small wave of the biomass fraction phi = phi0 + eps cos(k x) has no pressure gradient, so
only the diffusive biomass flux acts,

    d Psi / dt = d/dx [ D h phi_x / (eta (1 - phi)) ],   eta = 1 + (mu - 1) phi

(from the mobility Wm D Psi / eta and the potential ln(phi / (1 - phi)) / Wm of
docs/model.md), i.e. -D h0 k^2 eps cos(k x) / (eta0 (1 - phi0)) to first order in eps; on
a uniform grid with k = n pi / L the cosine is an eigenvector of the discrete Laplacian,
with k^2 replaced by (2 / dx)^2 sin^2(k dx / 2).  A wrong diffusion mobility, viscosity
or biomass potential changes this rate; the Jacobian checks cannot see such a fault, as
the derivatives are generated from the same terms."""

import numpy as np
import pytest

import osmofilm
from osmofilm import Parameters
from osmofilm.solve.dae import FilmDAE


@pytest.mark.parametrize("diffusivity, viscosity_ratio, phi0", [(0.16, 1e4, 0.5), (2.0, 3.0, 0.3)])
def test_a_wave_of_the_biomass_fraction_decays_at_the_diffusion_rate(
    diffusivity, viscosity_ratio, phi0
):
    params = Parameters(
        growth_rate=0.0,
        osmotic_mobility=0.0,
        diffusivity=diffusivity,
        viscosity_ratio=viscosity_ratio,
        softness=10.0,
    )
    length, dx, h0, eps = 50.0, 0.25, 8.0, 1e-6
    grid = osmofilm.uniform_grid(length, dx)
    k = 3 * np.pi / length
    x = grid.nodes
    phi = phi0 + eps * np.cos(k * x)
    h = np.full(x.size, h0)
    state = osmofilm.State(h, phi * h, np.zeros(x.size), grid=grid)
    dae = FilmDAE(params, grid)
    _, yp = dae.consistent_initial(state)
    n, index = dae.nvar, dae.layout.index
    eta0 = 1 + (viscosity_ratio - 1) * phi0
    k2 = (2 / dx) ** 2 * np.sin(k * dx / 2) ** 2
    expected = -diffusivity * h0 * k2 * eps * np.cos(k * x) / (eta0 * (1 - phi0))
    np.testing.assert_allclose(
        yp[index["psi"] :: n], expected, rtol=0, atol=3e-5 * np.abs(expected).max()
    )
    assert np.abs(yp[index["h"] :: n]).max() < 1e-18  # no flow of the film
