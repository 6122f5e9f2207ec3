"""The growth flux j_g pinned to numbers worked out from its formula, not from the code.

docs/model.md (and /work/shared/MODEL.md):

    j_g = g Psi (1 - phi) (1 - Psi/(h* phi_eq)) (1 - h_u phi_eq/Psi) (1 - exp(phi_eq - Psi))

with phi = Psi/h.  The values below were computed with sympy from that line (exact
rationals for the parameters, 17 digits), and its derivatives by sympy.diff; e.g. at
h = 10, Psi = 5: g 5 (1/2) (3/4) (0.76) (1 - e^-4.6) = 2.8213522681e-5.  A wrong
factor in the code's value and the same one in its derivative (which the
finite-difference checks cannot see) fails here.
"""

import numpy as np
import pytest

from helpers import EQ_PSI, PSI, H
from osmofilm import Parameters
from osmofilm.model import physics
from osmofilm.model.grid import uniform_grid
from osmofilm.model.pointwise import evaluation_arguments, numpy_module
from osmofilm.solve.dae import FilmDAE

#: Every parameter j_g reads, away from its default, so that each one is pinned:
#: h* phi_eq = 20, h_u phi_eq = 1.2.
PARAMS = Parameters(growth_rate=2e-5, phi_eq=0.4, onset_height=3.0, max_height=50.0)

# (h, Psi, j_g, dj_g/dh at fixed Psi, dj_g/dPsi at fixed h)
POINTS = np.array(
    [
        # growing film: between onset (1.2) and saturation (20)
        (10.0, 5.0, 2.8213522681277943e-5, 2.8213522681277943e-6, 1.8748250229652043e-7),
        (30.0, 12.0, 5.1839524830011753e-5, 1.1519894406669278e-6, -4.5594830326516756e-6),
        (4.0, 1.5, 2.3141034284222865e-6, 3.4711551426334298e-7, 7.8175966231431439e-6),
        # above saturation (Psi > h* phi_eq): biomass decays
        (40.0, 25.0, -4.4624999999075442e-5, -1.8593749999614768e-6, -7.8250000007624363e-6),
        # below onset (Psi < h_u phi_eq): the logistic form is negative there too
        (3.0, 1.0, -1.1430105218951330e-6, -1.9050175364918884e-7, 4.9563935075058279e-6),
    ]
)
h, psi, j_g, dj_dh, dj_dpsi = POINTS.T


def test_the_term_and_its_derivatives_have_the_worked_out_values():
    """The generated term and its generated derivatives (osmofilm.model.pointwise)."""
    terms = numpy_module("paper")
    c = np.array([float(getattr(PARAMS, n)) for n in terms.PARAMETERS])
    args = evaluation_arguments(terms, {"h": h, "psi": psi, "xi": 0 * h})
    zeros = [0 * h] * (len(terms.POTENTIALS) + terms.GRADIENTS)
    rows = dict(zip(terms.ROW_TERMS, terms.row_terms(*args, *zeros, c)))
    np.testing.assert_allclose(rows["source:growth"], j_g, rtol=1e-12)
    derivatives = dict(zip(terms.ROW_DERIVATIVES, terms.row_derivatives(*args, *zeros, c)))
    np.testing.assert_allclose(derivatives[("source:growth", "h")], dj_dh, rtol=1e-10)
    np.testing.assert_allclose(derivatives[("source:growth", "psi")], dj_dpsi, rtol=1e-10)


def test_the_physics_function_has_the_worked_out_values():
    np.testing.assert_allclose(physics.growth_flux(h, psi, PARAMS), j_g, rtol=1e-12)
    # j_g is proportional to g: half the rate, half the flux.
    half = PARAMS.replace(growth_rate=1e-5)
    np.testing.assert_allclose(physics.growth_flux(h, psi, half), j_g / 2, rtol=1e-12)


def test_the_residual_and_the_jacobian_carry_exactly_j_g():
    """The Psi equation reads Psi' + div(...) - j_g = 0: the residual of a growing film
    minus that of a passive one at the same state is -j_g, node by node, and the
    Jacobian's local Psi-row entries differ by -dj_g/dh and -dj_g/dPsi."""
    grid = uniform_grid(4.0, 1.0)  # one node per point
    rng = np.random.default_rng(0)
    xi, p, m = (0.1 * rng.standard_normal(grid.size) for _ in range(3))
    yp = rng.standard_normal(5 * grid.size)
    res, jac = {}, {}
    for g in (PARAMS.growth_rate, 0.0):
        dae = FilmDAE(PARAMS.replace(growth_rate=g), grid)
        y = dae.pack(h, psi, xi, p, m)
        assert dae.size == yp.size  # h, psi, xi, p, m per node
        res[g] = np.empty(dae.size)
        dae.residual(0.0, y, yp, res[g])
        jac[g] = dae.jacobian_blocks(y, 1.0)
    n = dae.nvar
    growing, passive = res[PARAMS.growth_rate], res[0.0]
    np.testing.assert_allclose((growing - passive)[EQ_PSI::n], -j_g, rtol=1e-9, atol=0)
    diag = jac[PARAMS.growth_rate][1] - jac[0.0][1]
    np.testing.assert_allclose(diag[:, EQ_PSI, H], -dj_dh, rtol=1e-9)
    np.testing.assert_allclose(diag[:, EQ_PSI, PSI], -dj_dpsi, rtol=1e-9)


def test_zeros_at_the_layer_onset_and_saturation():
    """j_g vanishes where each factor does: Psi = phi_eq, h_u phi_eq, h* phi_eq."""
    for zero in (0.4, 1.2, 20.0):
        assert physics.growth_flux(50.0, zero, PARAMS) == pytest.approx(0.0, abs=1e-20)
