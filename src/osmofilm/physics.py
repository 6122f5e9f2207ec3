"""Model physics: energies, mobilities, potentials and fluxes as pure array functions.

Every function takes dimensionless node arrays of one shape (or broadcastable
shapes) and returns an array of that shape; functions that need spatial
derivatives take a :class:`~osmofilm.grid.Grid`.  Heights are in units of the
adsorption layer h_a, lengths in L, times in T (see :mod:`osmofilm.parameters`).

Free energy (MODEL.md)::

    F = int [ (h+xi)_x^2 / 2 + sigma xi_x^2 / 2 + xi^2 / (2 s) + f_w(h)
              + (h / Wm) (phi ln phi + (1 - phi) ln(1 - phi)) ] dx
"""

from __future__ import annotations

import numpy as np

from .grid import Grid
from .parameters import Parameters

__all__ = [
    "wetting_energy", "disjoining_slope", "disjoining_curvature", "viscosity",
    "mixing_energy", "convective_mobility", "cross_mobility", "diffusive_mobility",
    "pressure", "biomass_potential", "film_potential", "substrate_potential",
    "osmotic_flux", "osmotic_pressure_parts", "growth_flux", "free_energy",
    "grand_potential", "equilibrium_contact_angle",
]


def wetting_energy(h):
    """f_w(h) = -1/(2 h^2) + 1/(5 h^5); minimum -3/10 at the adsorption layer h = 1."""
    inv2 = 1.0 / (h * h)
    return -0.5 * inv2 + 0.2 * inv2 * inv2 / h


def disjoining_slope(h):
    """f_w'(h) = 1/h^3 - 1/h^6 (minus the disjoining pressure)."""
    inv3 = 1.0 / (h * h * h)
    return inv3 - inv3 * inv3


def disjoining_curvature(h):
    """f_w''(h) = -3/h^4 + 6/h^7."""
    inv = 1.0 / h
    inv4 = inv**4
    return -3.0 * inv4 + 6.0 * inv4 * inv**3


def equilibrium_contact_angle() -> float:
    """Contact angle on a rigid substrate, sqrt(-2 f_w(1)) = sqrt(3/5)."""
    return float(np.sqrt(-2.0 * wetting_energy(1.0)))


def viscosity(phi, viscosity_ratio: float):
    """Mixture viscosity eta = 1 - phi + mu phi (units of the solvent viscosity)."""
    return 1.0 + (viscosity_ratio - 1.0) * phi


def mixing_energy(h, phi, wetting_parameter: float):
    """Entropic mixing energy per area, (h/Wm) (phi ln phi + (1-phi) ln(1-phi))."""
    return h / wetting_parameter * (phi * np.log(phi) + (1.0 - phi) * np.log1p(-phi))


def convective_mobility(h, psi, viscosity_ratio: float):
    """Q_hh = h^3 / eta."""
    return h**3 / viscosity(psi / h, viscosity_ratio)


def cross_mobility(h, psi, viscosity_ratio: float):
    """Q_hPsi = h^2 Psi / eta (the biomass carried by the convective flux)."""
    return h * h * psi / viscosity(psi / h, viscosity_ratio)


def diffusive_mobility(h, psi, params: Parameters):
    """Wm D Psi / eta: the mobility of biomass diffusion against d(mu_Psi)/dx."""
    return (params.wetting_parameter * params.diffusivity * psi
            / viscosity(psi / h, params.viscosity_ratio))


def pressure(grid: Grid, h, xi):
    """p = f_w'(h) - (h + xi)_xx, the film pressure (the convective driving potential)."""
    return disjoining_slope(h) - grid.laplacian(h + xi)


def biomass_potential(phi, wetting_parameter: float):
    """mu_Psi = dF/dPsi = ln(phi / (1 - phi)) / Wm."""
    return (np.log(phi) - np.log1p(-phi)) / wetting_parameter


def film_potential(grid: Grid, h, psi, xi, params: Parameters):
    """mu_h = dF/dh = p + ln(1 - phi) / Wm; the film osmotic pressure is Pi = -mu_h."""
    return pressure(grid, h, xi) + np.log1p(-psi / h) / params.wetting_parameter


def substrate_potential(grid: Grid, h, xi, params: Parameters):
    """mu_xi = dF/dxi = -(h+xi)_xx - sigma xi_xx + xi / s."""
    return (-grid.laplacian(h + xi) - params.tension_ratio * grid.laplacian(xi)
            + xi / params.softness)


def osmotic_flux(p, phi, params: Parameters):
    """j_o = Qo (Pi - Pi_s) = Qo [-p - ln((1 - phi)/(1 - phi_eq)) / Wm] (into the film > 0)."""
    return params.osmotic_mobility * (
        -p - (np.log1p(-phi) - np.log1p(-params.phi_eq)) / params.wetting_parameter)


def osmotic_pressure_parts(p, phi, params: Parameters):
    """Split Pi - Pi_s into (entropic, interfacial) parts; their sum is j_o / Qo.

    entropic = [ln(1 - phi_eq) - ln(1 - phi)] / Wm, interfacial = (h+xi)_xx - f_w'(h) = -p.
    """
    entropic = (np.log1p(-params.phi_eq) - np.log1p(-phi)) / params.wetting_parameter
    return entropic, -np.asarray(p)


def growth_flux(h, psi, params: Parameters):
    """Logistic biomass production j_g (per unit area and time).

    j_g = g Psi (1 - phi) (1 - Psi/(h* phi_eq)) (1 - h_u phi_eq / Psi) (1 - exp(phi_eq - Psi)),
    written with ``Psi (1 - h_u phi_eq / Psi) = Psi - h_u phi_eq`` so that it stays finite.
    """
    if params.growth_rate == 0.0:
        return np.zeros(np.broadcast(h, psi).shape)
    phi = psi / h
    return (params.growth_rate * (psi - params.onset_height * params.phi_eq) * (1.0 - phi)
            * (1.0 - psi / (params.max_height * params.phi_eq))
            * -np.expm1(params.phi_eq - psi))


def free_energy(grid: Grid, h, psi, xi, params: Parameters):
    """Total free energy F of each state; h, psi, xi of shape (..., N) give shape (...).

    The gradient terms are summed over faces, which makes the grid Laplacian
    the exact variational derivative of the discrete energy.
    """
    h, psi, xi = np.asarray(h), np.asarray(psi), np.asarray(xi)
    surface = np.diff(h + xi, axis=-1) * grid.inverse_spacing
    solid = np.diff(xi, axis=-1) * grid.inverse_spacing
    gradient = 0.5 * (surface**2 + params.tension_ratio * solid**2) @ grid.spacing
    local = (xi**2 / (2.0 * params.softness) + wetting_energy(h)
             + mixing_energy(h, psi / h, params.wetting_parameter))
    return gradient + local @ grid.volumes


def grand_potential(grid: Grid, h, psi, xi, params: Parameters):
    """Omega = F + Pi_s int h dx: the Lyapunov functional of the passive (g = 0) dynamics."""
    return (free_energy(grid, h, psi, xi, params)
            + params.substrate_osmotic_pressure * (np.asarray(h) @ grid.volumes))
