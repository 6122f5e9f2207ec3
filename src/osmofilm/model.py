"""The discrete model, written once: per-node and per-face terms of the DAE residual.

Every term of the semi-discrete equations is defined here, as a plain function of
scalars or equal-shaped arrays that uses only arithmetic and numpy ufuncs.  numpy
calls these functions on whole node/face arrays (:mod:`osmofilm.dae`); numba
compiles the very same functions into the node loop of :mod:`osmofilm.kernels`;
the analytic Jacobian is assembled from the ``*_derivatives`` functions written
next to each term.  Adding a term to the model means editing this module (its
value and, beside it, its derivative); the tests check the Jacobian against
finite differences of the residual row by row and the fluxes against the
variational derivatives of :func:`osmofilm.physics.free_energy`.

The equations (see docs/model.md; D is the face-flux divergence, L the Laplacian,
both taken with the cell volumes V and face areas A of the geometry)::

    (V h)'   / V0 + D0[A (F_h   - w h)]   - j_o V/V0 = 0,   F_h   = -Q_hh dp/dx
    (V Psi)' / V0 + D0[A (F_Psi - w Psi)] - j_g V/V0 = 0,   F_Psi = -Q_hPsi dp/dx - Q_diff dm/dx
    xi'  - w dxi/dx - k (f_w'(h) - p + sigma L xi - xi/s) = 0,    k = sqrt(s)/tau
    p    - f_w'(h) + L(h + xi) = 0
    m    - ln(phi/(1-phi))/Wm  = 0

with w the node (mesh) velocity, zero on a fixed grid.  On a moving mesh the
conserved unknowns are the cell contents V h and V Psi scaled by the volumes V0
at the start of the integration (D0 is the divergence over V0), so int h and
int Psi change only through the sources, to round-off, however the cells move;
on a fixed grid V = V0 and the unknowns are h and Psi themselves.  The xi equation uses
``(h+xi)_xx = f_w'(h) - p`` so that it is local in h and p, which keeps the band
narrow.  Face mobilities are arithmetic means of node values.  Residuals are
evaluated at ``h >= H_FLOOR`` and ``PHI_EPS <= phi <= 1 - PHI_EPS`` so that trial
Newton iterates outside the physical range give large finite residuals instead
of NaN (the Jacobian ignores the floors).

Constants travel as one float array ``c`` indexed by the ``C_*`` positions below
(numba compiles array indexing; it does not compile attribute access on Python
objects).  Units: heights in h_a, lengths in L, times in T.
"""

from __future__ import annotations

import numpy as np

from .parameters import Parameters

__all__ = [
    "H_FLOOR", "PHI_EPS", "constants", "evaluation_point", "disjoining_slope",
    "disjoining_curvature", "mobilities", "mobility_derivatives", "osmotic_flux",
    "osmotic_flux_derivatives", "growth_flux", "growth_flux_derivatives", "biomass_potential",
    "biomass_potential_derivatives", "face_fluxes", "substrate_rate", "mesh_flux",
]

#: Evaluation floors of the residual (see module docstring).
H_FLOOR = 1e-2
PHI_EPS = 1e-12

# Positions in the constants array (see :func:`constants`).
(C_RATIO, C_WD, C_QO, C_INV_WM, C_LOG_SOLVENT_EQ, C_G, C_PSI_ONSET, C_INV_PSI_MAX, C_PHI_EQ,
 C_K, C_SIGMA, C_INV_S, C_H_FLOOR, C_PHI_EPS) = range(14)
N_CONSTANTS = 14


def constants(params: Parameters) -> np.ndarray:
    """The numbers the residual needs at every call, shape (N_CONSTANTS,)."""
    c = np.empty(N_CONSTANTS)
    c[C_RATIO] = params.viscosity_ratio - 1.0
    c[C_WD] = params.wetting_parameter * params.diffusivity
    c[C_QO] = params.osmotic_mobility
    c[C_INV_WM] = 1.0 / params.wetting_parameter
    c[C_LOG_SOLVENT_EQ] = np.log1p(-params.phi_eq)
    c[C_G] = params.growth_rate
    c[C_PSI_ONSET] = params.onset_height * params.phi_eq
    c[C_INV_PSI_MAX] = 1.0 / (params.max_height * params.phi_eq)
    c[C_PHI_EQ] = params.phi_eq
    c[C_K] = params.substrate_mobility
    c[C_SIGMA] = params.tension_ratio
    c[C_INV_S] = 1.0 / params.softness
    c[C_H_FLOOR] = H_FLOOR
    c[C_PHI_EPS] = PHI_EPS
    return c


# -- per node -------------------------------------------------------------------------
def evaluation_point(h, psi, c):
    """(h, phi) at which the residual is evaluated: h floored, phi clipped into (0, 1)."""
    h = np.maximum(h, c[C_H_FLOOR])
    phi = np.minimum(np.maximum(psi / h, c[C_PHI_EPS]), 1.0 - c[C_PHI_EPS])
    return h, phi


def disjoining_slope(h):
    """f_w'(h) = 1/h^3 - 1/h^6 (minus the disjoining pressure)."""
    inv_h3 = 1.0 / (h * h * h)
    return inv_h3 - inv_h3 * inv_h3


def disjoining_curvature(h):
    """f_w''(h) = -3/h^4 + 6/h^7, the derivative of :func:`disjoining_slope`."""
    inv = 1.0 / h
    inv4 = inv * inv * inv * inv
    return -3.0 * inv4 + 6.0 * inv4 * inv * inv * inv


def mobilities(h, phi, c):
    """(Q_hh, Q_hPsi, Q_diff) = (h^3, h^2 Psi, Wm D Psi) / eta,  eta = 1 + (mu - 1) phi."""
    inv_eta = 1.0 / (1.0 + c[C_RATIO] * phi)
    q_conv = h * h * h * inv_eta
    return q_conv, q_conv * phi, (c[C_WD] * h) * phi * inv_eta


def mobility_derivatives(h, phi, c):
    """Derivatives of :func:`mobilities` with respect to h and Psi (phi = Psi/h):
    (dQhh/dh, dQhh/dPsi, dQhPsi/dh, dQhPsi/dPsi, dQdiff/dh, dQdiff/dPsi)."""
    ratio = c[C_RATIO]
    inv_eta = 1.0 / (1.0 + ratio * phi)
    psi = phi * h
    # d(1/eta) = -(1/eta)^2 deta with deta/dh = -ratio phi/h, deta/dPsi = ratio/h.
    dinv_dh = inv_eta * inv_eta * ratio * phi / h
    dinv_dpsi = -inv_eta * inv_eta * ratio / h
    return (3.0 * h * h * inv_eta + h * h * h * dinv_dh,
            h * h * h * dinv_dpsi,
            2.0 * h * psi * inv_eta + h * h * psi * dinv_dh,
            h * h * inv_eta + h * h * psi * dinv_dpsi,
            c[C_WD] * psi * dinv_dh,
            c[C_WD] * inv_eta + c[C_WD] * psi * dinv_dpsi)


def osmotic_flux(p, log_solvent, c):
    """j_o = Qo (Pi - Pi_s) = Qo [-p - (ln(1 - phi) - ln(1 - phi_eq)) / Wm], into the film > 0.

    ``log_solvent`` is ln(1 - phi) (shared with the biomass potential).
    """
    return c[C_QO] * (-p - (log_solvent - c[C_LOG_SOLVENT_EQ]) * c[C_INV_WM])


def osmotic_flux_derivatives(h, phi, c):
    """(dj_o/dp, dj_o/dh, dj_o/dPsi)."""
    djo_dphi = c[C_QO] * c[C_INV_WM] / (1.0 - phi)
    return -c[C_QO], djo_dphi * (-phi / h), djo_dphi / h


def growth_flux(h, phi, c):
    """Logistic biomass production j_g (per unit area and time).

    j_g = g Psi (1 - phi) (1 - Psi/(h* phi_eq)) (1 - h_u phi_eq / Psi) (1 - exp(phi_eq - Psi)),
    written with ``Psi (1 - h_u phi_eq / Psi) = Psi - h_u phi_eq`` so that it stays finite.
    """
    psi = phi * h
    return (c[C_G] * (psi - c[C_PSI_ONSET]) * (1.0 - phi) * (1.0 - psi * c[C_INV_PSI_MAX])
            * -np.expm1(c[C_PHI_EQ] - psi))


def growth_flux_derivatives(h, phi, c):
    """(dj_g/dh, dj_g/dPsi)."""
    psi = phi * h
    onset = psi - c[C_PSI_ONSET]
    solvent = 1.0 - phi
    logistic = 1.0 - psi * c[C_INV_PSI_MAX]
    saturation = np.exp(c[C_PHI_EQ] - psi)
    activation = 1.0 - saturation
    g = c[C_G]
    d_dh = g * onset * logistic * activation * phi / h
    d_dpsi = g * (solvent * logistic * activation - onset * logistic * activation / h
                  - onset * solvent * activation * c[C_INV_PSI_MAX]
                  + onset * solvent * logistic * saturation)
    return d_dh, d_dpsi


def biomass_potential(phi, log_solvent, c):
    """mu_Psi = dF/dPsi = ln(phi / (1 - phi)) / Wm (``log_solvent`` = ln(1 - phi))."""
    return (np.log(phi) - log_solvent) * c[C_INV_WM]


def biomass_potential_derivatives(h, phi, c):
    """(dmu_Psi/dh, dmu_Psi/dPsi)."""
    scale = c[C_INV_WM] / (1.0 - phi)
    return -scale / h, scale / (phi * h)


def substrate_rate(disjoining, p, laplacian_xi, xi, c):
    """-k mu_xi = k ((h+xi)_xx + sigma xi_xx - xi/s), with (h+xi)_xx = f_w'(h) - p."""
    return c[C_K] * (disjoining - p + c[C_SIGMA] * laplacian_xi - xi * c[C_INV_S])


# -- per face -----------------------------------------------------------------------
def face_fluxes(q_conv_l, q_conv_r, q_cross_l, q_cross_r, q_diff_l, q_diff_r, dp, dm):
    """(F_h, F_Psi) through a face from the node mobilities left and right of it and the
    face gradients dp, dm of the pressure and the biomass potential."""
    flux_h = -0.5 * (q_conv_r + q_conv_l) * dp
    flux_psi = -0.5 * ((q_cross_r + q_cross_l) * dp + (q_diff_r + q_diff_l) * dm)
    return flux_h, flux_psi


def mesh_flux(w_face, u_left, u_right):
    """Flux density of a conserved field through a face moving at w_face (ALE):
    -w (u_left + u_right) / 2; the flux relative to the moving cell is F - w u."""
    return -0.5 * w_face * (u_left + u_right)
