"""The physical range every solver checks its iterates against
(osmofilm.model.pointwise.first_unphysical, from the fields' floors and fractions of the
paper's model): h > 0, then 0 < phi = Psi / h < 1, with each bound exact (a film at
phi = 1 is pure biomass, outside the model)."""

import numpy as np
import pytest

from osmofilm.model.pointwise import first_unphysical as _first_unphysical


def first_unphysical(h, psi):
    return _first_unphysical({"h": h, "psi": psi})


H = np.array([1.0, 2.0, 40.0, 130.0])
PSI = 0.5 * H  # phi = 1/2 everywhere


def test_a_film_inside_the_range_passes_up_to_its_bounds():
    assert first_unphysical(H, PSI) is None
    psi = PSI.copy()
    psi[1], psi[2] = (1 - 1e-12) * H[1], 1e-12 * H[2]
    assert first_unphysical(H, psi) is None


@pytest.mark.parametrize(
    "node, phi",
    [(2, 1.0), (1, 1.01), (3, 1.5), (0, 0.0), (3, -0.1), (1, np.nan)],
    ids=["phi=1", "phi=1.01", "phi=1.5", "phi=0", "phi<0", "phi=nan"],
)
def test_phi_outside_the_open_unit_interval_is_flagged_at_its_node(node, phi):
    psi = PSI.copy()
    psi[node] = phi * H[node]
    assert first_unphysical(H, psi) == ("phi", node)


@pytest.mark.parametrize("value", [0.0, -1e-12, np.nan])
def test_a_height_not_above_zero_is_flagged_before_phi(value):
    h = H.copy()
    h[2] = value
    psi = PSI.copy()
    psi[0] = 2.0 * H[0]  # phi = 2 at an earlier node: h is checked first
    assert first_unphysical(h, psi) == ("h", 2)
