"""Passive films (g = 0): equilibrium, conservation and the Lyapunov functional."""

import numpy as np
import pytest

from osmofilm import observables
from osmofilm.model.physics import equilibrium_contact_angle


def test_contact_angle_on_rigid_substrate_is_sqrt_3_5(passive_rigid_run):
    ds = passive_rigid_run
    assert ds.attrs["status"] == "completed"
    obs = observables(ds)
    theta = float(obs.contact_angle[-1])
    assert equilibrium_contact_angle() == pytest.approx(np.sqrt(3 / 5))
    assert theta == pytest.approx(np.sqrt(3 / 5), rel=0.03)
    # The apex estimate sqrt(2 p_c (h_max - 1)) agrees too.
    assert float(obs.apex_contact_angle[-1]) == pytest.approx(np.sqrt(3 / 5), rel=0.03)
    # The drop has settled: the front no longer moves (relative change over the last decade).
    r = obs.front_position.sel(time=[1e6, 1e7], method="nearest").values
    assert abs(r[1] - r[0]) / r[1] < 0.01


def test_biomass_is_conserved(passive_rigid_run):
    # The divergence is a difference of face fluxes: int Psi is kept to round-off
    # (2.2e-16 relative over the run, benchmarks/studies/round_off.py; N eps is 7e-14).
    b = passive_rigid_run.biomass.values
    assert np.abs(b / b[0] - 1).max() <= 1e-13


def test_volume_changes_by_the_integrated_osmotic_flux(passive_rigid_run):
    ds = passive_rigid_run
    v = ds.volume.values
    change = v - v[0]
    # The drop does exchange solvent (it expels some) ...
    assert np.abs(change).max() > 1e-3 * v[0]
    # ... and exactly as much as the osmotic flux carried: e' = j_o is integrated by the
    # same BDF steps as h, so the budget closes to round-off (measured 2.6e-16 V0).
    np.testing.assert_allclose(change, ds.exchanged_volume.values, atol=1e-13 * v[0])


def test_grand_potential_never_increases(passive_rigid_run):
    omega = passive_rigid_run.grand_potential.values
    increments = np.diff(omega)
    assert np.all(increments <= 1e-9 * np.abs(omega).max()), increments.max()
    assert omega[-1] < omega[0]
