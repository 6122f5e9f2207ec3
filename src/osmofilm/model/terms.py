"""The discrete model, written once: per-node and per-face terms of the DAE residual.

Every term of the semi-discrete equations is defined here, as a plain function of
scalars or equal-shaped arrays that uses only arithmetic and numpy ufuncs.  numpy
calls these functions on whole node/face arrays (:mod:`osmofilm.solve.dae`); numba
compiles the very same functions into the node loop of :mod:`osmofilm.solve.kernels`;
the analytic Jacobian is assembled from the ``*_derivatives`` functions written
next to each term.  Adding a term to the model means editing this module (its
value and, beside it, its derivative); the tests check the Jacobian against
finite differences of the residual row by row and the fluxes against the
variational derivatives of :func:`osmofilm.model.physics.free_energy`.

The equations (see docs/model.md; D is the face-flux divergence, L the Laplacian,
both taken with the cell volumes V and face areas A of the geometry and written
once, with the face differences and means, in :mod:`osmofilm.model.grid`)::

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

Units and shapes of the arguments, throughout: h, Psi and xi in h_a; phi = Psi/h
dimensionless; the pressure p, the biomass potential m = mu_Psi and f_w'(h) in
gamma_h h_a / L^2 (their face gradients dp, dm in gamma_h h_a / L^3); the node
sources j_o, j_g and the rate of xi in h_a / T; the mobilities in
h_a^3 / (3 eta_0), so that a face flux -Q dp/dx is a volume flux in h_a L / T
(per unit length of the front); the node velocity w in L / T.  Node terms take
scalars or broadcastable arrays on the nodes, shape (N,), and face terms
arrays on the interior faces, shape (N - 1,); results have the broadcast shape.
"""

from __future__ import annotations

import numpy as np

from ..model.parameters import Parameters

__all__ = [
    "H_FLOOR",
    "PHI_EPS",
    "constants",
    "evaluation_point",
    "disjoining_slope",
    "disjoining_curvature",
    "mobilities",
    "mobility_derivatives",
    "entropic_pressure",
    "osmotic_flux",
    "osmotic_flux_derivatives",
    "growth_flux",
    "growth_flux_derivatives",
    "biomass_potential",
    "biomass_potential_derivatives",
    "pressure_residual",
    "pressure_residual_derivatives",
    "substrate_rate",
    "substrate_rate_derivatives",
    "node_following",
    "face_fluxes",
    "face_flux_derivatives",
    "mesh_flux",
    "first_unphysical",
]

#: Evaluation floor of the film height (units of h_a): terms are evaluated at
#: ``max(h, H_FLOOR)`` (see the module docstring).
H_FLOOR = 1e-2
#: Evaluation floor of the biomass fraction: terms are evaluated at phi clipped to
#: ``[PHI_EPS, 1 - PHI_EPS]`` (dimensionless).
PHI_EPS = 1e-12

# Positions in the constants array (see :func:`constants`).
(
    C_RATIO,
    C_WD,
    C_QO,
    C_INV_WM,
    C_LOG_SOLVENT_EQ,
    C_G,
    C_PSI_ONSET,
    C_INV_PSI_MAX,
    C_PHI_EQ,
    C_K,
    C_SIGMA,
    C_INV_S,
    C_H_FLOOR,
    C_PHI_EPS,
) = range(14)
N_CONSTANTS = 14


def constants(params: Parameters) -> np.ndarray:
    """The numbers the residual needs at every call, shape (N_CONSTANTS,).

    Parameters
    ----------
    params : Parameters
        The model parameters.

    Returns
    -------
    ndarray, shape (N_CONSTANTS,)
        ``c`` with, at the positions ``C_*``: mu - 1 (``C_RATIO``), Wm D
        (``C_WD``), Qo, 1/Wm, ln(1 - phi_eq), g (1/T), h_u phi_eq and
        1/(``h*`` phi_eq) (h_a and 1/h_a), phi_eq, k = sqrt(s)/tau, sigma, 1/s,
        and the floors :data:`H_FLOOR` (h_a) and :data:`PHI_EPS`.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(softness=1e4))
    >>> c.shape == (terms.N_CONSTANTS,)
    True
    >>> float(c[terms.C_QO]), round(float(c[terms.C_K]), 4), float(c[terms.C_PSI_ONSET])
    (0.01, 13.1579, 1.0)
    """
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
    """(h, phi) at which the residual is evaluated: h floored, phi clipped into (0, 1).

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    psi : float or ndarray
        Effective biomass height Psi on the nodes (units of h_a),
        broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    h : float or ndarray
        ``max(h, H_FLOOR)`` (units of h_a).
    phi : float or ndarray
        ``Psi / h`` (with the floored h) clipped to ``[PHI_EPS, 1 - PHI_EPS]``,
        dimensionless.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters())
    >>> h, phi = terms.evaluation_point(np.array([1e-3, 2.0]), np.array([0.0, 1.0]), c)
    >>> h.tolist(), phi.tolist()
    ([0.01, 2.0], [1e-12, 0.5])
    """
    h = np.maximum(h, c[C_H_FLOOR])
    phi = np.minimum(np.maximum(psi / h, c[C_PHI_EPS]), 1.0 - c[C_PHI_EPS])
    return h, phi


def disjoining_slope(h):
    """f_w'(h) = 1/h^3 - 1/h^6 (minus the disjoining pressure).

    Parameters
    ----------
    h : float or ndarray
        Film height (units of h_a), > 0, any shape.

    Returns
    -------
    float or ndarray
        f_w'(h) (units of gamma_h h_a / L^2), the shape of ``h``; zero at the
        adsorption layer h = 1 and the pressure of a flat film.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.disjoining_slope(1.0), terms.disjoining_slope(2.0)  # 1/8 - 1/64
    (0.0, 0.109375)
    """
    inv_h3 = 1.0 / (h * h * h)
    return inv_h3 - inv_h3 * inv_h3


def disjoining_curvature(h):
    """f_w''(h) = -3/h^4 + 6/h^7, the derivative of :func:`disjoining_slope`.

    Parameters
    ----------
    h : float or ndarray
        Film height (units of h_a), > 0, any shape.

    Returns
    -------
    float or ndarray
        f_w''(h) (units of gamma_h / L^2, those of f_w' per h_a), the shape
        of ``h``; 3 at h = 1, where the flat adsorption layer is stable.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.disjoining_curvature(1.0)
    3.0
    >>> h, e = 2.0, 1e-6
    >>> fd = (terms.disjoining_slope(h + e) - terms.disjoining_slope(h - e)) / (2 * e)
    >>> abs(fd - terms.disjoining_curvature(h)) < 1e-8
    True
    """
    inv = 1.0 / h
    inv4 = inv * inv * inv * inv
    return -3.0 * inv4 + 6.0 * inv4 * inv * inv * inv


def mobilities(h, phi, c):
    """(Q_hh, Q_hPsi, Q_diff) = (h^3, h^2 Psi, Wm D Psi) / eta,  eta = 1 + (mu - 1) phi.

    The node mobilities; the face mobilities are arithmetic means of these
    (:func:`face_fluxes`).  mu is the viscosity ratio.

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    phi : float or ndarray
        Biomass fraction Psi / h (dimensionless), broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    q_conv, q_cross, q_diff : float or ndarray
        Q_hh, Q_hPsi = phi Q_hh and Q_diff (units of h_a^3 / (3 eta_0)), each
        of the broadcast shape of ``h`` and ``phi``.

    Examples
    --------
    Pure solvent (phi = 0) has eta = 1 and no biomass flux:

    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(viscosity_ratio=1e4))
    >>> [float(q) for q in terms.mobilities(2.0, 0.0, c)]
    [8.0, 0.0, 0.0]
    >>> q_conv, q_cross, q_diff = terms.mobilities(2.0, 0.5, c)  # eta = 5000.5
    >>> round(float(q_conv * 5000.5), 9), round(float(q_cross / q_conv), 9)
    (8.0, 0.5)
    """
    inv_eta = 1.0 / (1.0 + c[C_RATIO] * phi)
    q_conv = h * h * h * inv_eta
    return q_conv, q_conv * phi, (c[C_WD] * h) * phi * inv_eta


def mobility_derivatives(h, phi, c):
    """Derivatives of :func:`mobilities` with respect to h and Psi (phi = Psi/h):
    (dQhh/dh, dQhh/dPsi, dQhPsi/dh, dQhPsi/dPsi, dQdiff/dh, dQdiff/dPsi).

    Each derivative with respect to h is at fixed Psi and vice versa (not at
    fixed phi).

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    phi : float or ndarray
        Biomass fraction Psi / h (dimensionless), broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    tuple of 6 float or ndarray
        The six derivatives (units of the mobility per h_a), each of the
        broadcast shape of ``h`` and ``phi``.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters())
    >>> h, psi, e = 3.0, 1.2, 1e-6
    >>> q = lambda h, psi: np.array(terms.mobilities(h, psi / h, c))
    >>> by_h = (q(h + e, psi) - q(h - e, psi)) / (2 * e)
    >>> by_psi = (q(h, psi + e) - q(h, psi - e)) / (2 * e)
    >>> fd = np.column_stack([by_h, by_psi]).ravel()  # (dQhh/dh, dQhh/dPsi, ...)
    >>> np.allclose(terms.mobility_derivatives(h, psi / h, c), fd, rtol=1e-6)
    True
    """
    ratio = c[C_RATIO]
    inv_eta = 1.0 / (1.0 + ratio * phi)
    psi = phi * h
    # d(1/eta) = -(1/eta)^2 deta with deta/dh = -ratio phi/h, deta/dPsi = ratio/h.
    dinv_dh = inv_eta * inv_eta * ratio * phi / h
    dinv_dpsi = -inv_eta * inv_eta * ratio / h
    return (
        3.0 * h * h * inv_eta + h * h * h * dinv_dh,
        h * h * h * dinv_dpsi,
        2.0 * h * psi * inv_eta + h * h * psi * dinv_dh,
        h * h * inv_eta + h * h * psi * dinv_dpsi,
        c[C_WD] * psi * dinv_dh,
        c[C_WD] * inv_eta + c[C_WD] * psi * dinv_dpsi,
    )


def entropic_pressure(log_solvent, c):
    """The entropic part of Pi - Pi_s: (ln(1 - phi_eq) - ln(1 - phi)) / Wm.

    The osmotic pressure of the film's mixture relative to the substrate's; the
    osmotic flux is Qo times it minus the pressure p (:func:`osmotic_flux`).

    Parameters
    ----------
    log_solvent : float or ndarray
        ln(1 - phi) (dimensionless), any shape.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    float or ndarray
        The entropic pressure difference (units of gamma_h h_a / L^2), the shape
        of ``log_solvent``; > 0 where the film holds more biomass than phi_eq.

    Examples
    --------
    >>> import math
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(phi_eq=0.5, wetting_parameter=5.0))
    >>> float(terms.entropic_pressure(math.log(0.5), c))  # at phi_eq
    0.0
    >>> round(float(terms.entropic_pressure(math.log(0.25), c)), 6)  # phi = 3/4: ln(2) / 5
    0.138629
    """
    return (c[C_LOG_SOLVENT_EQ] - log_solvent) * c[C_INV_WM]


def osmotic_flux(p, log_solvent, c):
    """j_o = Qo (Pi - Pi_s) = Qo [-p - (ln(1 - phi) - ln(1 - phi_eq)) / Wm], into the film > 0.

    ``log_solvent`` is ln(1 - phi) (shared with the biomass potential).

    Parameters
    ----------
    p : float or ndarray
        Film pressure on the nodes (units of gamma_h h_a / L^2).
    log_solvent : float or ndarray
        ln(1 - phi) (dimensionless), broadcastable with ``p``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    float or ndarray
        j_o (units of h_a / T; > 0 into the film), the broadcast shape.

    Examples
    --------
    >>> import math
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(phi_eq=0.5, osmotic_mobility=0.01))
    >>> float(terms.osmotic_flux(0.0, math.log(0.5), c)) == 0.0  # equilibrium
    True
    >>> round(float(terms.osmotic_flux(-1.0, math.log(0.5), c)), 6)  # suction: Qo * 1
    0.01
    """
    return c[C_QO] * (-p + entropic_pressure(log_solvent, c))


def osmotic_flux_derivatives(h, phi, c):
    """(dj_o/dp, dj_o/dh, dj_o/dPsi).

    Derivatives of :func:`osmotic_flux` (h at fixed Psi, Psi at fixed h).

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    phi : float or ndarray
        Biomass fraction Psi / h (dimensionless), broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    djo_dp : float
        ``-Qo``, a scalar whatever the shapes of ``h`` and ``phi``.
    djo_dh, djo_dpsi : float or ndarray
        ``Qo / (Wm (1 - phi))`` times ``-phi / h`` and ``1 / h`` (units of
        1/T), of the broadcast shape of ``h`` and ``phi``.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters())
    >>> h, psi, e = 3.0, 1.2, 1e-6
    >>> jo = lambda h, psi: terms.osmotic_flux(0.0, np.log1p(-psi / h), c)
    >>> fd = [(jo(h + e, psi) - jo(h - e, psi)) / (2 * e),
    ...       (jo(h, psi + e) - jo(h, psi - e)) / (2 * e)]
    >>> dp, dh, dpsi = terms.osmotic_flux_derivatives(h, psi / h, c)
    >>> float(dp), np.allclose([dh, dpsi], fd)
    (-0.01, True)
    """
    djo_dphi = c[C_QO] * c[C_INV_WM] / (1.0 - phi)
    return -c[C_QO], djo_dphi * (-phi / h), djo_dphi / h


def growth_flux(h, phi, c):
    """Logistic biomass production j_g (per unit area and time).

    ``j_g = g Psi (1 - phi) (1 - Psi/(h* phi_eq)) (1 - h_u phi_eq / Psi) (1 - exp(phi_eq - Psi))``,
    written with ``Psi (1 - h_u phi_eq / Psi) = Psi - h_u phi_eq`` so that it stays finite.

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    phi : float or ndarray
        Biomass fraction Psi / h (dimensionless), broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    float or ndarray
        j_g (units of h_a / T), the broadcast shape; zero at Psi = phi_eq,
        Psi = h_u phi_eq and Psi = ``h*`` phi_eq, positive between the last two.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(growth_rate=1e-5))  # h_u 2, h* 120
    >>> j = terms.growth_flux(np.array([1.0, 2.0, 20.0, 120.0]), 0.5, c)
    >>> (j[[0, 1, 3]] == 0).tolist(), bool(j[2] > 0)
    ([True, True, True], True)
    """
    psi = phi * h
    return (
        c[C_G]
        * (psi - c[C_PSI_ONSET])
        * (1.0 - phi)
        * (1.0 - psi * c[C_INV_PSI_MAX])
        * -np.expm1(c[C_PHI_EQ] - psi)
    )


def growth_flux_derivatives(h, phi, c):
    """(dj_g/dh, dj_g/dPsi).

    Derivatives of :func:`growth_flux` (h at fixed Psi, Psi at fixed h).

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    phi : float or ndarray
        Biomass fraction Psi / h (dimensionless), broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    djg_dh, djg_dpsi : float or ndarray
        The two derivatives (units of 1/T), of the broadcast shape.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(growth_rate=1e-5))
    >>> h, psi, e = 20.0, 9.0, 1e-6
    >>> jg = lambda h, psi: terms.growth_flux(h, psi / h, c)
    >>> fd = [(jg(h + e, psi) - jg(h - e, psi)) / (2 * e),
    ...       (jg(h, psi + e) - jg(h, psi - e)) / (2 * e)]
    >>> np.allclose(terms.growth_flux_derivatives(h, psi / h, c), fd, rtol=1e-6)
    True
    """
    psi = phi * h
    onset = psi - c[C_PSI_ONSET]
    solvent = 1.0 - phi
    logistic = 1.0 - psi * c[C_INV_PSI_MAX]
    saturation = np.exp(c[C_PHI_EQ] - psi)
    activation = 1.0 - saturation
    g = c[C_G]
    d_dh = g * onset * logistic * activation * phi / h
    d_dpsi = g * (
        solvent * logistic * activation
        - onset * logistic * activation / h
        - onset * solvent * activation * c[C_INV_PSI_MAX]
        + onset * solvent * logistic * saturation
    )
    return d_dh, d_dpsi


def biomass_potential(phi, log_solvent, c):
    """mu_Psi = dF/dPsi = ln(phi / (1 - phi)) / Wm (``log_solvent`` = ln(1 - phi)).

    Parameters
    ----------
    phi : float or ndarray
        Biomass fraction Psi / h, in (0, 1) (dimensionless), on the nodes.
    log_solvent : float or ndarray
        ln(1 - phi), broadcastable with ``phi``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    float or ndarray
        mu_Psi (units of gamma_h h_a / L^2), the broadcast shape.

    Examples
    --------
    >>> import math
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(wetting_parameter=5.0))
    >>> float(terms.biomass_potential(0.5, math.log(0.5), c))
    0.0
    >>> round(float(terms.biomass_potential(0.75, math.log(0.25), c)), 6)  # ln(3) / 5
    0.219722
    """
    return (np.log(phi) - log_solvent) * c[C_INV_WM]


def biomass_potential_derivatives(h, phi, c):
    """(dmu_Psi/dh, dmu_Psi/dPsi).

    Derivatives of :func:`biomass_potential` (h at fixed Psi, Psi at fixed h).

    Parameters
    ----------
    h : float or ndarray
        Film height on the nodes (units of h_a).
    phi : float or ndarray
        Biomass fraction Psi / h (dimensionless), broadcastable with ``h``.
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    dmu_dh, dmu_dpsi : float or ndarray
        ``-1 / (Wm (1 - phi) h)`` and ``1 / (Wm phi (1 - phi) h)`` (units of
        mu_Psi per h_a), of the broadcast shape.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters())
    >>> h, psi, e = 20.0, 9.0, 1e-6
    >>> mu = lambda h, psi: terms.biomass_potential(psi / h, np.log1p(-psi / h), c)
    >>> fd = [(mu(h + e, psi) - mu(h - e, psi)) / (2 * e),
    ...       (mu(h, psi + e) - mu(h, psi - e)) / (2 * e)]
    >>> np.allclose(terms.biomass_potential_derivatives(h, psi / h, c), fd)
    True
    """
    scale = c[C_INV_WM] / (1.0 - phi)
    return -scale / h, scale / (phi * h)


def substrate_rate(disjoining, p, laplacian_xi, xi, c):
    """-k mu_xi = k ((h+xi)_xx + sigma xi_xx - xi/s), with (h+xi)_xx = f_w'(h) - p.

    The right-hand side of the substrate equation on a fixed grid, k = sqrt(s)/tau.

    Parameters
    ----------
    disjoining : float or ndarray
        f_w'(h) on the nodes (:func:`disjoining_slope`; units of
        gamma_h h_a / L^2).
    p : float or ndarray
        Film pressure on the nodes (units of gamma_h h_a / L^2).
    laplacian_xi : float or ndarray
        xi_xx on the nodes (units of h_a / L^2).
    xi : float or ndarray
        Substrate displacement on the nodes (units of h_a).
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    float or ndarray
        d xi / dt (units of h_a / T), the broadcast shape of the arguments.

    Examples
    --------
    Under a flat film the substrate rests where the Winkler spring balances the
    pressure, xi = s (f_w'(h) - p): raised under suction (p < 0); an undeformed
    substrate under a positive pressure sinks:

    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(softness=1e4))
    >>> abs(float(terms.substrate_rate(0.0, -1e-4, 0.0, 1.0, c))) < 1e-15
    True
    >>> bool(terms.substrate_rate(0.0, 1e-4, 0.0, 0.0, c) < 0)
    True
    """
    return c[C_K] * (disjoining - p + c[C_SIGMA] * laplacian_xi - xi * c[C_INV_S])


def substrate_rate_derivatives(c):
    """Derivatives of :func:`substrate_rate` with respect to its arguments
    (f_w'(h), p, xi_xx, xi).

    Parameters
    ----------
    c : ndarray, shape (N_CONSTANTS,)
        From :func:`constants`.

    Returns
    -------
    d_disjoining, d_p, d_laplacian_xi, d_xi : float
        ``k``, ``-k``, ``k sigma`` and ``-k / s`` (units of 1/T per unit of the
        argument), k = sqrt(s)/tau; the rate is linear in its arguments.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> c = terms.constants(osmofilm.Parameters(softness=1e4, tension_ratio=0.1))
    >>> args, e = np.array([0.1, -0.2, 0.3, 2.0]), 1e-3
    >>> fd = [(terms.substrate_rate(*(args + e * u), c) - terms.substrate_rate(*(args - e * u), c))
    ...       / (2 * e) for u in np.eye(4)]
    >>> np.allclose(terms.substrate_rate_derivatives(c), fd)
    True
    """
    k = c[C_K]
    return k, -k, k * c[C_SIGMA], -k * c[C_INV_S]


def pressure_residual(p, disjoining, laplacian_surface):
    """The pressure equation p - f_w'(h) + (h + xi)_xx: zero at the film pressure.

    Linear in p with coefficient 1, so the film pressure is
    ``-pressure_residual(0, f_w'(h), (h + xi)_xx)``
    (:func:`osmofilm.model.physics.pressure`).

    Parameters
    ----------
    p : float or ndarray
        Pressure unknown on the nodes (units of gamma_h h_a / L^2).
    disjoining : float or ndarray
        f_w'(h) on the nodes (:func:`disjoining_slope`; units of
        gamma_h h_a / L^2).
    laplacian_surface : float or ndarray
        (h + xi)_xx on the nodes (units of h_a / L^2).

    Returns
    -------
    float or ndarray
        The residual (units of gamma_h h_a / L^2), the broadcast shape.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.pressure_residual(0.25, 0.5, 0.25)  # p = f_w' - (h+xi)_xx solves it
    0.0
    """
    return p - disjoining + laplacian_surface


def pressure_residual_derivatives():
    """Derivatives of :func:`pressure_residual` with respect to (p, f_w'(h), (h + xi)_xx).

    Returns
    -------
    d_p, d_disjoining, d_laplacian_surface : float
        1, -1 and 1 (dimensionless): the equation is linear.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> args, e = (0.3, 0.2, 0.1), 1e-3
    >>> fd = [round((terms.pressure_residual(*(a + e * (k == j) for k, a in enumerate(args)))
    ...              - terms.pressure_residual(*args)) / e, 9) for j in range(3)]
    >>> fd == list(terms.pressure_residual_derivatives())
    True
    """
    return 1.0, -1.0, 1.0


def node_following(w, u_left, u_right, x_left, x_right):
    """w du/dx at a node moving at w: the rate of u seen by the node minus its rate at fixed x.

    ``du/dt`` at a moving node is ``u_t + w u_x``; a non-conserved field (xi)
    written in the node's frame gets ``- w u_x`` in its equation.  The slope is
    the central difference over the neighbours.

    Parameters
    ----------
    w : float or ndarray
        Node velocity (units of L / T), on the interior nodes, shape (N - 2,).
    u_left, u_right : float or ndarray
        The field (e.g. xi, units of h_a) at the left and right neighbours.
    x_left, x_right : float or ndarray
        Positions of the neighbours (units of L).

    Returns
    -------
    float or ndarray
        ``w (u_right - u_left) / (x_right - x_left)`` (units of h_a / T), the
        broadcast shape.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.node_following(0.5, 1.0, 3.0, 0.0, 4.0)  # slope 1/2 passed at 1/2 L/T
    0.25
    """
    return w * ((u_right - u_left) / (x_right - x_left))


# -- per face -----------------------------------------------------------------------
def face_fluxes(q_conv_l, q_conv_r, q_cross_l, q_cross_r, q_diff_l, q_diff_r, dp, dm):
    """(F_h, F_Psi) through a face from the node mobilities left and right of it and the
    face gradients dp, dm of the pressure and the biomass potential.

    ``F_h = -Q_hh dp`` and ``F_Psi = -Q_hPsi dp - Q_diff dm`` with the face
    mobilities the arithmetic means of the two node values.

    Parameters
    ----------
    q_conv_l, q_conv_r : float or ndarray
        Q_hh (:func:`mobilities`) at the nodes left and right of each face
        (units of h_a^3 / (3 eta_0)), shape (N - 1,) on the faces.
    q_cross_l, q_cross_r : float or ndarray
        Q_hPsi at the nodes left and right of each face, likewise.
    q_diff_l, q_diff_r : float or ndarray
        Q_diff at the nodes left and right of each face, likewise.
    dp : float or ndarray
        Face gradient of the pressure p (units of gamma_h h_a / L^3),
        shape (N - 1,).
    dm : float or ndarray
        Face gradient of the biomass potential m = mu_Psi (units of
        gamma_h h_a / L^3), shape (N - 1,).

    Returns
    -------
    flux_h, flux_psi : float or ndarray
        Volume fluxes of film and biomass (units of h_a L / T; > 0 towards
        larger x), shape (N - 1,) on the faces.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.face_fluxes(8.0, 8.0, 4.0, 4.0, 1.0, 1.0, dp=1.0, dm=0.0)  # down the gradient
    (-8.0, -4.0)
    """
    flux_h = -0.5 * (q_conv_r + q_conv_l) * dp
    flux_psi = -0.5 * ((q_cross_r + q_cross_l) * dp + (q_diff_r + q_diff_l) * dm)
    return flux_h, flux_psi


def face_flux_derivatives(q_conv_l, q_conv_r, q_cross_l, q_cross_r, q_diff_l, q_diff_r, dp, dm):
    """Derivatives of :func:`face_fluxes`: (dF_h/dQ_hh, dF_h/d(dp), dF_Psi/dQ_hPsi,
    dF_Psi/dQ_diff, dF_Psi/d(dp), dF_Psi/d(dm)).

    A derivative with respect to a node mobility is the same for the node left
    and right of the face (the face mobility is their mean).

    Parameters
    ----------
    q_conv_l, q_conv_r, q_cross_l, q_cross_r, q_diff_l, q_diff_r : float or ndarray
        The node mobilities either side of each face, as for
        :func:`face_fluxes`, shape (N - 1,).
    dp, dm : float or ndarray
        Face gradients of p and m (units of gamma_h h_a / L^3), shape (N - 1,).

    Returns
    -------
    tuple of 6 float or ndarray
        ``-dp/2``, ``-Q_hh``, ``-dp/2``, ``-dm/2``, ``-Q_hPsi`` and
        ``-Q_diff`` (face means), shape (N - 1,): per unit of node mobility
        (units of gamma_h h_a / L^3) and per unit of face gradient (units of a
        mobility).

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> args, e = np.array([8.0, 6.0, 4.0, 3.0, 1.0, 2.0, 0.5, -0.3]), 1e-4
    >>> def fd(j):  # d(F_h, F_Psi) / d(argument j)
    ...     u = e * np.eye(8)[j]
    ...     return (np.array(terms.face_fluxes(*(args + u)))
    ...             - np.array(terms.face_fluxes(*(args - u)))) / (2 * e)
    >>> dh_dq, dh_ddp, dpsi_dqx, dpsi_dqd, dpsi_ddp, dpsi_ddm = terms.face_flux_derivatives(*args)
    >>> checks = [(fd(0)[0], dh_dq), (fd(1)[0], dh_dq), (fd(6)[0], dh_ddp), (fd(2)[1], dpsi_dqx),
    ...           (fd(5)[1], dpsi_dqd), (fd(6)[1], dpsi_ddp), (fd(7)[1], dpsi_ddm)]
    >>> all(np.isclose(a, b) for a, b in checks)
    True
    """
    return (
        -0.5 * dp,
        -0.5 * (q_conv_r + q_conv_l),
        -0.5 * dp,
        -0.5 * dm,
        -0.5 * (q_cross_r + q_cross_l),
        -0.5 * (q_diff_r + q_diff_l),
    )


def mesh_flux(w_face, u_left, u_right):
    """Flux density of a conserved field through a face moving at w_face (ALE):
    -w (u_left + u_right) / 2; the flux relative to the moving cell is F - w u.

    Parameters
    ----------
    w_face : float or ndarray
        Velocity of each face (units of L / T), shape (N - 1,).
    u_left, u_right : float or ndarray
        The conserved field (h or Psi, units of h_a) at the node left,
        respectively right, of each face, shape (N - 1,).

    Returns
    -------
    float or ndarray
        ``-w u`` at the face (units of h_a L / T), shape (N - 1,).

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.mesh_flux(1.0, 2.0, 2.0)  # seen from a face moving right, h = 2 flows left
    -2.0
    """
    return -0.5 * w_face * (u_left + u_right)


# -- admissible states ----------------------------------------------------------------
def first_unphysical(h, psi):
    """(field, node) of the first node outside the physical range, or None.

    The rule every solver checks its iterates against: h > 0 everywhere, and
    then 0 < phi = Psi/h < 1 (NaN fails both).

    Parameters
    ----------
    h, psi : ndarray, shape (N,)
        Film height and effective biomass height on the nodes (units of h_a).

    Returns
    -------
    tuple of (str, int) or None
        ``('h', i)`` for the first node i with h <= 0 (or NaN), else ``('phi',
        i)`` for the first node with phi outside (0, 1), else None.

    Examples
    --------
    >>> from osmofilm.model import terms
    >>> terms.first_unphysical(np.array([1.0, 2.0]), np.array([0.5, 1.0])) is None
    True
    >>> terms.first_unphysical(np.array([1.0, 2.0]), np.array([0.5, 2.0]))  # phi = 1
    ('phi', 1)
    >>> terms.first_unphysical(np.array([np.nan, 2.0]), np.array([0.5, 3.0]))
    ('h', 0)
    """
    # Reductions first (this runs after every step); NaN fails every comparison.
    if not h.min() > 0:
        return "h", int(np.argmax(~(h > 0)))
    phi = psi / h
    if not (phi.min() > 0 and phi.max() < 1):
        return "phi", int(np.argmax(~((phi > 0) & (phi < 1))))
    return None
