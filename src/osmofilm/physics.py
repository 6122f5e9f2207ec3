"""Model physics for users: energies, potentials and fluxes as functions of fields.

Every function takes dimensionless node arrays of one shape (or broadcastable
shapes) and a :class:`~osmofilm.parameters.Parameters`, and returns an array of
that shape; functions that need spatial derivatives take a
:class:`~osmofilm.grid.Grid` (planar or radial).  The terms of the equations are
those of :mod:`osmofilm.model` (the one definition the solver uses); this module
adds the free energy and the grand potential, of which the equations are the
gradient dynamics (docs/model.md), and convenience signatures.  Heights are in
units of the adsorption layer h_a, lengths in L, times in T.

Free energy::

    F = int [ (h+xi)_x^2 / 2 + sigma xi_x^2 / 2 + xi^2 / (2 s) + f_w(h)
              + (h / Wm) (phi ln phi + (1 - phi) ln(1 - phi)) ] dx
"""

from __future__ import annotations

import numpy as np

from . import model
from .grid import Grid
from .model import disjoining_curvature, disjoining_slope
from .parameters import Parameters

__all__ = [
    "wetting_energy", "disjoining_slope", "disjoining_curvature", "mixing_energy",
    "pressure", "biomass_potential", "osmotic_flux", "osmotic_pressure_parts", "growth_flux",
    "free_energy", "grand_potential", "equilibrium_contact_angle",
]


def wetting_energy(h):
    """f_w(h) = -1/(2 h^2) + 1/(5 h^5); minimum -3/10 at the adsorption layer h = 1."""
    inv2 = 1.0 / (h * h)
    return -0.5 * inv2 + 0.2 * inv2 * inv2 / h


def equilibrium_contact_angle() -> float:
    """Contact angle on a rigid substrate, sqrt(-2 f_w(1)) = sqrt(3/5)."""
    return float(np.sqrt(-2.0 * wetting_energy(1.0)))


def mixing_energy(h, phi, wetting_parameter: float):
    """Entropic mixing energy per area, (h/Wm) (phi ln phi + (1-phi) ln(1-phi))."""
    return h / wetting_parameter * (phi * np.log(phi) + (1.0 - phi) * np.log1p(-phi))


def pressure(grid: Grid, h, xi):
    """p = f_w'(h) - (h + xi)_xx, the film pressure (the convective driving potential)."""
    return disjoining_slope(h) - grid.laplacian(h + xi)


def biomass_potential(phi, wetting_parameter: float):
    """mu_Psi = dF/dPsi = ln(phi / (1 - phi)) / Wm."""
    phi = np.asarray(phi, dtype=float)
    c = np.zeros(model.N_CONSTANTS)
    c[model.C_INV_WM] = 1.0 / wetting_parameter
    return model.biomass_potential(phi, np.log1p(-phi), c)


def osmotic_flux(p, phi, params: Parameters):
    """j_o = Qo (Pi - Pi_s) = Qo [-p - ln((1 - phi)/(1 - phi_eq)) / Wm] (into the film > 0)."""
    return model.osmotic_flux(np.asarray(p, dtype=float), np.log1p(-np.asarray(phi, dtype=float)),
                              model.constants(params))


def osmotic_pressure_parts(p, phi, params: Parameters):
    """Split Pi - Pi_s into (entropic, interfacial) parts; their sum is j_o / Qo.

    entropic = [ln(1 - phi_eq) - ln(1 - phi)] / Wm, interfacial = (h+xi)_xx - f_w'(h) = -p.
    """
    entropic = (np.log1p(-params.phi_eq) - np.log1p(-np.asarray(phi, dtype=float))
                ) / params.wetting_parameter
    return entropic, -np.asarray(p, dtype=float)


def growth_flux(h, psi, params: Parameters):
    """Logistic biomass production j_g (per unit area and time), see
    :func:`osmofilm.model.growth_flux`."""
    h, psi = np.broadcast_arrays(np.asarray(h, dtype=float), np.asarray(psi, dtype=float))
    if params.growth_rate == 0.0:
        return np.zeros(h.shape)
    return model.growth_flux(h, psi / h, model.constants(params))


def free_energy(grid: Grid, h, psi, xi, params: Parameters):
    """Total free energy F of each state; h, psi, xi of shape (..., N) give shape (...).

    The gradient terms are summed over faces (each weighted by its area times its
    length), which makes the grid Laplacian the exact variational derivative of
    this discrete energy: dF/du_i = -V_i L(u)_i for the gradient terms.
    """
    h, psi, xi = np.asarray(h), np.asarray(psi), np.asarray(xi)
    surface = np.diff(h + xi, axis=-1) * grid.inverse_spacing
    solid = np.diff(xi, axis=-1) * grid.inverse_spacing
    gradient = 0.5 * (surface**2 + params.tension_ratio * solid**2) @ (
        grid.spacing * grid.face_areas)
    local = (xi**2 / (2.0 * params.softness) + wetting_energy(h)
             + mixing_energy(h, psi / h, params.wetting_parameter))
    return gradient + local @ grid.volumes


def grand_potential(grid: Grid, h, psi, xi, params: Parameters):
    """Omega = F + Pi_s int h dx: the Lyapunov functional of the passive (g = 0) dynamics."""
    return (free_energy(grid, h, psi, xi, params)
            + params.substrate_osmotic_pressure * (np.asarray(h) @ grid.volumes))
