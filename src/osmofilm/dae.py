"""The semi-discrete model as a DAE ``F(t, y, y') = 0`` for SUNDIALS IDA.

Unknowns and equations are interleaved per node so that the Jacobian is block
tridiagonal.  Within a node the unknowns are stored as ``(m, Psi, p, h, xi)`` and
the equations as ``(Psi, h, xi, p, m)``: of all 120 x 120 orderings this one gives
the narrowest band (lower 5, upper 8; the natural order h, Psi, xi, p, m has 8 + 8),
which cuts the difference-quotient Jacobian from 17 to 14 residual evaluations and
halves the band LU work.  Code never relies on the order: it indexes with the
position constants ``H, PSI, XI, P, M, E`` (unknowns) and ``EQ_H, ...`` (equations).

h, Psi, xi are differential; the pressure ``p = f_w'(h) - (h+xi)_xx`` and the
biomass chemical potential ``m = mu_Psi = ln(phi/(1-phi))/Wm`` are algebraic.
With ``track_exchange=True`` a sixth, differential unknown ``e`` per node
integrates the osmotic flux, ``e' = j_o``, so that the solvent budget
``int h(t) - int h(0) = int e(t)`` can be checked to the integration tolerance.

Equations at node i (D: face-flux divergence, L: Laplacian of :mod:`grid`)::

    h'   + D[-Q_hh dp/dx]                        - j_o = 0
    Psi' + D[-Q_hPsi dp/dx - Q_diff dm/dx]       - j_g = 0
    xi'  - k (f_w'(h) - p + sigma L xi - xi/s)         = 0,   k = sqrt(s)/tau
    p    - f_w'(h) + L(h + xi)                         = 0
    m    - ln(phi/(1-phi))/Wm                          = 0

The xi equation uses ``(h+xi)_xx = f_w'(h) - p`` so that it is local in h and
p; that keeps the band narrow.  Face mobilities are arithmetic means of node
values.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import physics
from .grid import Grid
from .initial import State
from .parameters import Parameters

__all__ = ["FilmDAE", "H", "PSI", "XI", "P", "M", "E",
           "EQ_H", "EQ_PSI", "EQ_XI", "EQ_P", "EQ_M", "EQ_E"]

#: Positions of the unknowns within a node's block of ``y`` (see module docstring).
M, PSI, P, H, XI, E = range(6)
#: Positions of the equations within a node's block of ``F``.
EQ_PSI, EQ_H, EQ_XI, EQ_P, EQ_M, EQ_E = range(6)

#: Which unknowns each equation couples to, at the nodes i-1, i, i+1.
_COUPLING = {
    EQ_H: ((H, PSI, P), (H, PSI, P), (H, PSI, P)),
    EQ_PSI: ((H, PSI, P, M), (H, PSI, P, M), (H, PSI, P, M)),
    EQ_XI: ((XI,), (H, P, XI), (XI,)),
    EQ_P: ((H, XI), (H, XI, P), (H, XI)),
    EQ_M: ((), (H, PSI, M), ()),
    EQ_E: ((), (E, H, PSI, P), ()),
}


def _bandwidths(nvar: int) -> tuple[int, int]:
    """(lower, upper) half-bandwidths of the Jacobian for ``nvar`` unknowns per node."""
    offsets = [(offset - 1) * nvar + var - eq
               for eq, stencil in _COUPLING.items() if eq < nvar
               for offset, variables in enumerate(stencil) for var in variables]
    return -min(offsets), max(offsets)

#: Evaluation floors: the residual is evaluated at h >= H_FLOOR and
#: PHI_EPS <= phi <= 1 - PHI_EPS so that trial Newton iterates outside the
#: physical range give large finite residuals instead of NaN.
H_FLOOR = 1e-2
PHI_EPS = 1e-12


class ResidualConstants:
    """Numbers the residual needs at every call, computed once per grid.

    Shared by :meth:`FilmDAE.residual` and the compiled residual of
    :mod:`osmofilm.kernels`; per-face arrays have shape (N-1,), per-node (N,).
    """

    def __init__(self, params: Parameters, grid: Grid):
        self.ratio = params.viscosity_ratio - 1.0
        self.wd = params.wetting_parameter * params.diffusivity
        self.qo = params.osmotic_mobility
        self.inv_wm = 1.0 / params.wetting_parameter
        self.log_solvent_eq = float(np.log1p(-params.phi_eq))
        self.growth = params.growth_rate != 0.0
        self.g = params.growth_rate
        self.psi_onset = params.onset_height * params.phi_eq
        self.inv_psi_max = 1.0 / (params.max_height * params.phi_eq)
        self.phi_eq = params.phi_eq
        self.k = params.substrate_mobility
        self.sigma = params.tension_ratio
        self.inv_s = 1.0 / params.softness
        self.inv_dx = grid.inverse_spacing
        self.inv_vol = grid.inverse_volumes
        self.half_inv_vol = 0.5 * grid.inverse_volumes


def _neg_half_divergence(twice_neg_flux: np.ndarray, half_inv_vol: np.ndarray,
                         out: np.ndarray) -> None:
    """out = divergence of the face flux F, given -2F (no-flux ends)."""
    out[0] = -twice_neg_flux[0]
    out[1:-1] = twice_neg_flux[:-1] - twice_neg_flux[1:]
    out[-1] = twice_neg_flux[-1]
    out *= half_inv_vol


def _laplacian(u: np.ndarray, inv_dx: np.ndarray, inv_vol: np.ndarray) -> np.ndarray:
    """Grid Laplacian with zero-slope ends (as Grid.laplacian, inlined for speed)."""
    grad = (u[1:] - u[:-1]) * inv_dx
    out = np.empty_like(u)
    out[0] = grad[0]
    out[1:-1] = grad[1:] - grad[:-1]
    out[-1] = -grad[-1]
    out *= inv_vol
    return out


class FilmDAE:
    """Residual, Jacobian and consistent initial values of the discretised model.

    Parameters
    ----------
    params : Parameters
    grid : Grid
    track_exchange : bool
        Add the per-node cumulative osmotic exchange ``e`` (see module docstring).
    """

    def __init__(self, params: Parameters, grid: Grid, track_exchange: bool = False):
        self.params = params
        self.grid = grid
        self.track_exchange = bool(track_exchange)
        self.nvar = 6 if track_exchange else 5
        self.size = grid.size * self.nvar
        self.lband, self.uband = _bandwidths(self.nvar)
        lower, diagonal, upper = grid.laplacian_stencil()
        self._lap = (lower, diagonal, upper)
        self._k = params.substrate_mobility
        self._log_solvent_eq = float(np.log1p(-params.phi_eq))
        self._pattern = None
        self.constants = ResidualConstants(params, grid)

    # -- layout ---------------------------------------------------------------
    def pack(self, h, psi, xi, p, m, e=None) -> np.ndarray:
        y = np.empty(self.size)
        n = self.nvar
        y[H::n], y[PSI::n], y[XI::n], y[P::n], y[M::n] = h, psi, xi, p, m
        if self.track_exchange:
            y[E::n] = 0.0 if e is None else e
        return y

    def unpack(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Views of the fields in ``y`` (shape (..., NEQ)) as ``{name: (..., N)}``."""
        n = self.nvar
        out = {"h": y[..., H::n], "psi": y[..., PSI::n], "xi": y[..., XI::n],
               "pressure": y[..., P::n], "chemical_potential": y[..., M::n]}
        if self.track_exchange:
            out["exchange"] = y[..., E::n]
        return out

    @property
    def algebraic_indices(self) -> np.ndarray:
        n, N = self.nvar, self.grid.size
        return np.sort(np.concatenate([np.arange(P, N * n, n), np.arange(M, N * n, n)]))

    # -- consistent initial values ----------------------------------------------
    def consistent_initial(self, state: State) -> tuple[np.ndarray, np.ndarray]:
        """(y0, yp0) with the algebraic unknowns solved exactly from (h, Psi, xi)."""
        state.check_grid(self.grid)
        h, psi, xi = state.h, state.psi, state.xi
        p = physics.pressure(self.grid, h, xi)
        m = physics.biomass_potential(psi / h, self.params.wetting_parameter)
        y0 = self.pack(h, psi, xi, p, m)
        yp0 = np.zeros(self.size)
        res = np.empty(self.size)
        self.residual(0.0, y0, yp0, res)
        # With yp = 0 the differential residuals are -(right-hand side).
        n = self.nvar
        pairs = [(H, EQ_H), (PSI, EQ_PSI), (XI, EQ_XI)]
        if self.track_exchange:
            pairs.append((E, EQ_E))
        for var, eq in pairs:
            yp0[var::n] = -res[eq::n]
        return y0, yp0

    # -- residual -----------------------------------------------------------------
    def _fields(self, y):
        n = self.nvar
        h = np.maximum(y[H::n], H_FLOOR)
        phi = np.clip(y[PSI::n] / h, PHI_EPS, 1.0 - PHI_EPS)
        psi = phi * h
        return h, psi, phi, y[XI::n], y[P::n], y[M::n]

    def rates(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Face fluxes and local source terms of a state vector ``y``."""
        g, prm = self.grid, self.params
        h, psi, phi, xi, p, m = self._fields(y)
        eta = 1.0 + (prm.viscosity_ratio - 1.0) * phi
        inv_eta = 1.0 / eta
        q_conv = h**3 * inv_eta
        q_cross = h * h * psi * inv_eta
        q_diff = (prm.wetting_parameter * prm.diffusivity) * psi * inv_eta
        dp = g.face_gradient(p)
        dm = g.face_gradient(m)
        flux_h = -g.face_average(q_conv) * dp
        flux_psi = -g.face_average(q_cross) * dp - g.face_average(q_diff) * dm
        j_o = prm.osmotic_mobility * (-p - (np.log1p(-phi) - self._log_solvent_eq)
                                      / prm.wetting_parameter)
        j_g = physics.growth_flux(h, psi, prm)
        return {"flux_h": flux_h, "flux_psi": flux_psi, "osmotic_flux": j_o, "growth": j_g}

    def residual(self, t: float, y: np.ndarray, yp: np.ndarray, res: np.ndarray) -> None:
        """IDA residual callback: fills ``res`` (NEQ,) in place.

        This is the hot path (called once or twice per step and lband + uband + 1 = 14
        times per difference-quotient Jacobian), so it is written out with few
        temporaries; :meth:`reference_residual` states the same equations through
        :meth:`rates` and the grid operators, and the tests hold the two equal.
        """
        c = self.constants
        n = self.nvar
        h = np.maximum(y[H::n], H_FLOOR)
        phi = y[PSI::n] / h
        np.clip(phi, PHI_EPS, 1.0 - PHI_EPS, out=phi)
        xi, p, m = y[XI::n], y[P::n], y[M::n]
        hh = h * h
        inv_h3 = 1.0 / (hh * h)
        fw1 = inv_h3 - inv_h3 * inv_h3                       # f_w'(h)
        inv_eta = 1.0 / (1.0 + c.ratio * phi)
        q_conv = hh * h * inv_eta                            # h^3 / eta
        q_cross = q_conv * phi                               # h^2 Psi / eta
        q_diff = (c.wd * h) * phi * inv_eta                  # Wm D Psi / eta
        inv_dx = c.inv_dx
        dp = (p[1:] - p[:-1]) * inv_dx
        dm = (m[1:] - m[:-1]) * inv_dx
        flux_h = (q_conv[1:] + q_conv[:-1]) * dp             # = -2 j_conv
        flux_psi = (q_cross[1:] + q_cross[:-1]) * dp
        flux_psi += (q_diff[1:] + q_diff[:-1]) * dm
        log_solvent = np.log1p(-phi)
        j_o = c.qo * (-p - (log_solvent - c.log_solvent_eq) * c.inv_wm)
        out = res[EQ_H::n]
        _neg_half_divergence(flux_h, c.half_inv_vol, out)
        out += yp[H::n]
        out -= j_o
        out = res[EQ_PSI::n]
        _neg_half_divergence(flux_psi, c.half_inv_vol, out)
        out += yp[PSI::n]
        if c.growth:
            psi = phi * h
            out -= (c.g * (psi - c.psi_onset) * (1.0 - phi) * (1.0 - psi * c.inv_psi_max)
                    * -np.expm1(c.phi_eq - psi))
        surface = h + xi
        res[EQ_XI::n] = yp[XI::n] - c.k * (fw1 - p + c.sigma * _laplacian(xi, inv_dx, c.inv_vol)
                                        - xi * c.inv_s)
        res[EQ_P::n] = p - fw1 + _laplacian(surface, inv_dx, c.inv_vol)
        res[EQ_M::n] = m - (np.log(phi) - log_solvent) * c.inv_wm
        if self.track_exchange:
            res[EQ_E::n] = yp[E::n] - j_o

    def reference_residual(self, y: np.ndarray, yp: np.ndarray) -> np.ndarray:
        """The residual assembled from :meth:`rates` and the grid operators (for tests)."""
        g, prm, n = self.grid, self.params, self.nvar
        h, psi, phi, xi, p, m = self._fields(y)
        r = self.rates(y)
        res = np.empty(self.size)
        res[EQ_H::n] = yp[H::n] + g.divergence(r["flux_h"]) - r["osmotic_flux"]
        res[EQ_PSI::n] = yp[PSI::n] + g.divergence(r["flux_psi"]) - r["growth"]
        res[EQ_XI::n] = yp[XI::n] - self._k * (physics.disjoining_slope(h) - p
                                            + prm.tension_ratio * g.laplacian(xi)
                                            - xi / prm.softness)
        res[EQ_P::n] = p - physics.disjoining_slope(h) + g.laplacian(h + xi)
        res[EQ_M::n] = m - (np.log(phi) - np.log1p(-phi)) / prm.wetting_parameter
        if self.track_exchange:
            res[EQ_E::n] = yp[E::n] - r["osmotic_flux"]
        return res

    # -- Jacobian -------------------------------------------------------------------
    def jacobian_blocks(self, y: np.ndarray, cj: float) -> np.ndarray:
        """dF/dy + cj dF/dy' as blocks, shape (3, N, nvar, nvar).

        ``blocks[0, i]`` couples node i to node i-1, ``blocks[1, i]`` to itself and
        ``blocks[2, i]`` to node i+1 (rows: equations, columns: unknowns).
        """
        g, prm, n, N = self.grid, self.params, self.nvar, self.grid.size
        h, psi, phi, xi, p, m = self._fields(y)
        ratio = prm.viscosity_ratio - 1.0
        inv_eta = 1.0 / (1.0 + ratio * phi)
        wd = prm.wetting_parameter * prm.diffusivity
        # Node mobilities and their derivatives (dphi/dh = -phi/h, dphi/dPsi = 1/h).
        q_conv = h**3 * inv_eta
        q_cross = h * h * psi * inv_eta
        q_diff = wd * psi * inv_eta
        deta_dh = -ratio * phi / h
        deta_dpsi = ratio / h
        dqc_dh = 3 * h * h * inv_eta - q_conv * inv_eta * deta_dh
        dqc_dpsi = -q_conv * inv_eta * deta_dpsi
        dqx_dh = 2 * h * psi * inv_eta - q_cross * inv_eta * deta_dh
        dqx_dpsi = h * h * inv_eta - q_cross * inv_eta * deta_dpsi
        dqd_dh = -q_diff * inv_eta * deta_dh
        dqd_dpsi = wd * inv_eta - q_diff * inv_eta * deta_dpsi

        inv_dx = g.inverse_spacing
        dp = g.face_gradient(p)
        dm = g.face_gradient(m)
        qc_f = g.face_average(q_conv)
        qx_f = g.face_average(q_cross)
        qd_f = g.face_average(q_diff)

        # Derivatives of each face flux w.r.t. unknowns at its left (L) and right (R) node.
        def face_derivs(rows):  # rows: dict var -> (dL, dR) each (N-1,)
            dL = np.zeros((N - 1, n))
            dR = np.zeros((N - 1, n))
            for var, (left, right) in rows.items():
                dL[:, var] = left
                dR[:, var] = right
            return dL, dR

        fh = face_derivs({
            H: (-0.5 * dqc_dh[:-1] * dp, -0.5 * dqc_dh[1:] * dp),
            PSI: (-0.5 * dqc_dpsi[:-1] * dp, -0.5 * dqc_dpsi[1:] * dp),
            P: (qc_f * inv_dx, -qc_f * inv_dx),
        })
        fpsi = face_derivs({
            H: (-0.5 * (dqx_dh[:-1] * dp + dqd_dh[:-1] * dm),
                -0.5 * (dqx_dh[1:] * dp + dqd_dh[1:] * dm)),
            PSI: (-0.5 * (dqx_dpsi[:-1] * dp + dqd_dpsi[:-1] * dm),
                  -0.5 * (dqx_dpsi[1:] * dp + dqd_dpsi[1:] * dm)),
            P: (qx_f * inv_dx, -qx_f * inv_dx),
            M: (qd_f * inv_dx, -qd_f * inv_dx),
        })

        blocks = np.zeros((3, N, n, n))
        inv_vol = g.inverse_volumes
        # Divergence: row i gets +F_{i}/V_i (face right of i) and -F_{i-1}/V_i.
        for eq, (dL, dR) in ((EQ_H, fh), (EQ_PSI, fpsi)):
            blocks[1, :-1, eq, :] += dL * inv_vol[:-1, None]
            blocks[2, :-1, eq, :] += dR * inv_vol[:-1, None]
            blocks[1, 1:, eq, :] -= dR * inv_vol[1:, None]
            blocks[0, 1:, eq, :] -= dL * inv_vol[1:, None]

        # Local sources.
        Qo, Wm = prm.osmotic_mobility, prm.wetting_parameter
        djo_dphi = Qo / (Wm * (1.0 - phi))
        blocks[1, :, EQ_H, P] += Qo                        # - dj_o/dp
        blocks[1, :, EQ_H, H] -= djo_dphi * (-phi / h)
        blocks[1, :, EQ_H, PSI] -= djo_dphi / h
        if prm.growth_rate != 0.0:
            c = prm.onset_height * prm.phi_eq
            ps = prm.max_height * prm.phi_eq
            a, b, cc = psi - c, 1.0 - phi, 1.0 - psi / ps
            ex = np.exp(prm.phi_eq - psi)
            e = 1.0 - ex
            gr = prm.growth_rate
            djg_dpsi = gr * (b * cc * e - a * cc * e / h - a * b * e / ps + a * b * cc * ex)
            djg_dh = gr * a * cc * e * phi / h
            blocks[1, :, EQ_PSI, PSI] -= djg_dpsi
            blocks[1, :, EQ_PSI, H] -= djg_dh

        lower, diagonal, upper = self._lap
        k, sigma, s = self._k, prm.tension_ratio, prm.softness
        fw2 = physics.disjoining_curvature(h)
        # xi equation.
        blocks[1, :, EQ_XI, H] = -k * fw2
        blocks[1, :, EQ_XI, P] = k
        blocks[1, :, EQ_XI, XI] = -k * (sigma * diagonal - 1.0 / s)
        blocks[0, :, EQ_XI, XI] = -k * sigma * lower
        blocks[2, :, EQ_XI, XI] = -k * sigma * upper
        # pressure equation.
        blocks[1, :, EQ_P, P] = 1.0
        blocks[1, :, EQ_P, H] = -fw2 + diagonal
        blocks[1, :, EQ_P, XI] = diagonal
        blocks[0, :, EQ_P, H] = blocks[0, :, EQ_P, XI] = lower
        blocks[2, :, EQ_P, H] = blocks[2, :, EQ_P, XI] = upper
        # chemical potential equation.
        blocks[1, :, EQ_M, M] = 1.0
        blocks[1, :, EQ_M, H] = 1.0 / (Wm * (1.0 - phi) * h)
        blocks[1, :, EQ_M, PSI] = -1.0 / (Wm * (1.0 - phi) * psi)
        # d/dy' terms.
        for eq, var in ((EQ_H, H), (EQ_PSI, PSI), (EQ_XI, XI)):
            blocks[1, :, eq, var] += cj
        if self.track_exchange:
            blocks[1, :, EQ_E, E] = cj
            blocks[1, :, EQ_E, P] = Qo
            blocks[1, :, EQ_E, H] = -djo_dphi * (-phi / h)
            blocks[1, :, EQ_E, PSI] = -djo_dphi / h
        return blocks

    def _block_coordinates(self):
        """Row and column of every entry of :meth:`jacobian_blocks` (same order)."""
        n, N = self.nvar, self.grid.size
        node = np.arange(N)[None, :, None, None]
        offset = np.array([-1, 0, 1])[:, None, None, None]
        eq = np.arange(n)[None, None, :, None]
        var = np.arange(n)[None, None, None, :]
        rows = np.broadcast_to(node * n + eq, (3, N, n, n))
        cols = np.broadcast_to((node + offset) * n + var, (3, N, n, n))
        valid = (cols >= 0) & (cols < N * n)
        return rows, cols, valid

    def sparsity(self) -> sp.csc_matrix:
        """Block-tridiagonal CSC pattern of the Jacobian (cached)."""
        if self._pattern is None:
            rows, cols, valid = self._block_coordinates()
            order = np.flatnonzero(valid.ravel())
            # Number the entries, convert to CSC, read off where each one went.
            coo = sp.coo_matrix((order.astype(float) + 1.0,
                                 (rows.ravel()[order], cols.ravel()[order])),
                                shape=(self.size, self.size))
            csc = coo.tocsc()
            csc.sort_indices()
            self._csc_order = csc.data.astype(np.int64) - 1  # index into the flat blocks
            csc.data[:] = 1.0
            self._pattern = csc
        return self._pattern

    def jacobian_sparse(self, t, y, yp, res, cj, JJ) -> None:
        """IDA sparse Jacobian callback: fills the CSC data array ``JJ`` in place."""
        if self._pattern is None:
            self.sparsity()
        JJ[:] = self.jacobian_blocks(y, cj).ravel()[self._csc_order]

    def jacobian_matrix(self, y: np.ndarray, cj: float) -> sp.csc_matrix:
        """The Jacobian dF/dy + cj dF/dy' as a sparse matrix (for checks and baselines)."""
        pattern = self.sparsity()
        values = self.jacobian_blocks(y, cj).ravel()[self._csc_order]
        return sp.csc_matrix((values, pattern.indices, pattern.indptr), shape=pattern.shape)
