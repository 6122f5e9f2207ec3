"""The semi-discrete model as a DAE ``F(t, y, y') = 0`` for SUNDIALS IDA.

The terms of the equations live in :mod:`osmofilm.model.terms`; this module lays them
out as a DAE: which unknown and equation sit where, the vectorised (numpy)
assembly of the residual, the analytic Jacobian assembled from the derivatives
in :mod:`osmofilm.model.terms`, and consistent initial values.

Unknowns and equations are interleaved per node (block-tridiagonal Jacobian) in
the order of :mod:`osmofilm.solve.layout`, whose position constants ``H, PSI, XI,
P, M, E`` and ``EQ_H, ...`` are re-exported here.

h, Psi, xi are differential; the pressure ``p = f_w'(h) - (h+xi)_xx`` and the
biomass chemical potential ``m = mu_Psi = ln(phi/(1-phi))/Wm`` are algebraic.
With ``track_exchange=True`` a sixth, differential unknown ``e`` per node
integrates the osmotic flux, ``e' = j_o``, so that the solvent budget
``int h(t) - int h(0) = int e(t)`` can be checked to the integration tolerance.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..model import physics
from ..model import terms as model
from ..model.grid import Grid, divergence, face_difference, laplacian
from ..model.initial import State
from ..model.parameters import Parameters
from .geometry import FixedGeometry, MovingGeometry
from .layout import EQ_E, EQ_H, EQ_M, EQ_P, EQ_PSI, EQ_XI, PSI, XI, E, H, Layout, M, P

#: Jacobian patterns by (size, track_exchange): they depend on the layout only.
_PATTERNS: dict = {}

__all__ = [
    "FilmDAE",
    "H",
    "PSI",
    "XI",
    "P",
    "M",
    "E",
    "EQ_H",
    "EQ_PSI",
    "EQ_XI",
    "EQ_P",
    "EQ_M",
    "EQ_E",
]


class FilmDAE:
    """Residual, Jacobian and consistent initial values of the discretised model.

    The state vector ``y`` (shape (NEQ,), NEQ = ``size`` = N ``nvar``) holds the
    ``nvar`` unknowns of each of the N nodes, interleaved node by node at the
    positions ``H, PSI, XI, P, M`` (and ``E``) of this module; the residual ``F``
    holds the equations likewise at ``EQ_H, ...``.  The Jacobian is banded with
    half-bandwidths ``lband``, ``uband`` (block tridiagonal, blocks nvar x nvar).

    Parameters
    ----------
    params : Parameters
        The model parameters.
    grid : Grid
        Nodes and geometry (planar or radial), N nodes.
    track_exchange : bool
        Add the per-node cumulative osmotic exchange ``e`` (units of h_a; see the
        module docstring).  Default False.
    mesh : osmofilm.solve.mesh.MovingMesh, optional
        Moving nodes (ALE): ``grid`` is then the mesh at ``start`` and the
        unknowns of h, Psi (and e) are cell contents per unit start volume,
        ``h V(t) / V0`` with V0 the volumes at ``start`` (see
        :mod:`osmofilm.model.terms`).  Default None (fixed nodes).
    start : float
        Time of ``grid`` on a moving mesh (units of T).  Default 0.

    Raises
    ------
    ValueError
        With ``mesh``, if ``grid`` is not the mesh at ``start``.

    Attributes
    ----------
    params, grid, mesh, start, track_exchange :
        As given (``start`` a float, ``track_exchange`` a bool).
    layout : osmofilm.solve.layout.Layout
        Where each unknown and equation sits; ``nvar``, ``size``, ``lband`` and
        ``uband`` are its own.
    moving : bool
        Whether there is a moving mesh.
    nvar : int
        Unknowns per node: 5 (m, Psi, p, h, xi), or 6 with the exchange e.
    size : int
        NEQ = N * nvar, the length of ``y`` and of the residual.
    lband, uband : int
        Lower and upper half-bandwidths of the Jacobian: (5, 8), or (6, 9) with
        the exchange.
    constants : ndarray, shape (N_CONSTANTS,)
        :func:`osmofilm.model.terms.constants` of ``params``.
    growth : bool
        Whether the growth rate g is non-zero (the growth term is skipped
        otherwise).
    mesh_geometry : osmofilm.solve.geometry.FixedGeometry or MovingGeometry
        The cells at time t (``mesh_geometry.at(t)``), with everything that
        depends on whether the nodes move.
    reference_volumes, inverse_reference_volumes : ndarray, shape (N,)
        The volumes V0 of the cells at ``start`` (units of L, L^2 radial) and
        their inverses (on fixed nodes, the grid's volumes).

    Examples
    --------
    >>> from osmofilm.solve.dae import M, P, FilmDAE
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> dae = FilmDAE(params, grid)
    >>> dae.nvar, dae.size == 5 * grid.size, (dae.lband, dae.uband)
    (5, True, (5, 8))
    >>> y0, yp0 = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> res = np.empty(dae.size)
    >>> dae.residual(0.0, y0, yp0, res)
    >>> bool(np.abs(res).max() < 1e-12)  # a consistent state solves F(t, y, y') = 0
    True
    >>> fields = dae.unpack(y0)  # views of y, one (N,) array per field
    >>> fields["h"].shape == (grid.size,), round(float(fields["h"].max()), 6)
    (True, 20.0)
    >>> sorted(set(dae.algebraic_indices % dae.nvar)) == sorted([P, M])  # p and m
    True
    >>> jac = dae.jacobian_matrix(y0, cj=1.0)  # dF/dy + cj dF/dy', sparse (NEQ, NEQ)
    >>> rows, cols = jac.nonzero()
    >>> int((rows - cols).max()) <= dae.lband, int((cols - rows).max()) <= dae.uband
    (True, True)
    >>> FilmDAE(params, grid, track_exchange=True).nvar
    6
    """

    def __init__(
        self,
        params: Parameters,
        grid: Grid,
        track_exchange: bool = False,
        mesh=None,
        start: float = 0.0,
    ):
        self.start = float(start)
        self.params = params
        self.grid = grid
        self.mesh = mesh
        self.mesh_geometry = (
            FixedGeometry(grid) if mesh is None else MovingGeometry(mesh, grid, self.start)
        )
        self.moving = self.mesh_geometry.moving
        self.reference_volumes = self.mesh_geometry.reference_volumes
        self.inverse_reference_volumes = self.mesh_geometry.inverse_reference_volumes
        self.track_exchange = bool(track_exchange)
        self.layout = Layout(grid.size, self.track_exchange)
        self.nvar, self.size = self.layout.nvar, self.layout.size
        self.lband, self.uband = self.layout.lband, self.layout.uband
        self.constants = model.constants(params)
        self.growth = params.growth_rate != 0.0
        self._lap = grid.laplacian_stencil()
        self._pattern = None

    # -- layout ---------------------------------------------------------------
    def pack(self, h, psi, xi, p, m, e=None) -> np.ndarray:
        """The state vector (NEQ,) of node fields, each shape (N,) (e: default zeros);
        see :meth:`osmofilm.solve.layout.Layout.pack`."""
        return self.layout.pack(h, psi, xi, p, m, e)

    def unpack(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Views of the fields in ``y`` (shape (..., NEQ)) as ``{name: (..., N)}``; see
        :meth:`osmofilm.solve.layout.Layout.unpack`."""
        return self.layout.unpack(y)

    @property
    def algebraic_indices(self) -> np.ndarray:
        """Sorted positions in ``y`` of the algebraic unknowns p and m, shape (2N,)."""
        return self.layout.algebraic_indices

    def geometry(self, t: float) -> tuple[Grid, np.ndarray | None]:
        """(grid, node velocities or None) at time t; the grid a validated
        :class:`~osmofilm.model.grid.Grid` (for output)."""
        return self.mesh_geometry.grid_at(t), self.mesh_geometry.at(t).velocities

    def nodes(self, t: float) -> np.ndarray:
        """Node positions (N,) at time t."""
        return self.mesh_geometry.at(t).cells.nodes

    def height(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(nodes, film height h) of a state ``y`` at time t; h a copy, shapes (N,)."""
        frame = self.mesh_geometry.at(t)
        return frame.cells.nodes, np.array(frame.reported_values(y[H :: self.nvar]))

    def fields(self, t: float, y: np.ndarray) -> dict[str, np.ndarray]:
        """Physical node fields (copies) of a state ``y`` at time t, and the nodes ``x``.

        The conserved unknowns h, Psi (and e) are returned as node values
        (:meth:`osmofilm.solve.geometry.FixedGeometry.reported_values`)."""
        frame = self.mesh_geometry.at(t)
        out = {k: np.array(v) for k, v in self.unpack(y).items()}
        for name in ("h", "psi", "exchange"):
            if name in out:
                out[name] = np.array(frame.reported_values(out[name]))
        out["x"] = np.array(frame.cells.nodes)
        return out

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
        self.residual(self.start, y0, yp0, res)
        # With yp = 0 the differential residuals are -(right-hand side).
        n = self.nvar
        for var, eq in self.layout.differential:
            yp0[var::n] = -res[eq::n]
        return y0, yp0

    # -- residual -----------------------------------------------------------------
    def residual(self, t: float, y: np.ndarray, yp: np.ndarray, res: np.ndarray) -> None:
        """IDA residual callback: fills ``res`` (NEQ,) in place.

        The hot path (called once or twice per step and lband + uband + 1 = 14 times,
        16 with the exchange, per difference-quotient Jacobian): the terms come from
        :mod:`osmofilm.model.terms`,
        evaluated on whole arrays; only the discrete operators are written here.  On a
        moving mesh the cells are those at time t, the h and Psi unknowns are cell
        contents (scaled by the start volumes V0), the face fluxes are taken
        relative to the moving faces and xi' follows the nodes.
        """
        c, n = self.constants, self.nvar
        frame = self.mesh_geometry.at(t)
        grid = frame.cells
        h, phi = model.evaluation_point(frame.node_values(y[H::n]), frame.node_values(y[PSI::n]), c)
        xi, p, m = y[XI::n], y[P::n], y[M::n]
        disjoining = model.disjoining_slope(h)
        q_conv, q_cross, q_diff = model.mobilities(h, phi, c)
        log_solvent = np.log1p(-phi)
        j_o = model.osmotic_flux(p, log_solvent, c)
        inv_dx, inv_vol = grid.inverse_spacing, grid.inverse_volumes
        flux_h, flux_psi = model.face_fluxes(
            q_conv[:-1],
            q_conv[1:],
            q_cross[:-1],
            q_cross[1:],
            q_diff[:-1],
            q_diff[1:],
            face_difference(p[:-1], p[1:], inv_dx),
            face_difference(m[:-1], m[1:], inv_dx),
        )
        frame.add_mesh_fluxes(flux_h, flux_psi, h, phi)
        if grid.geometry != "planar":
            flux_h *= grid.face_areas
            flux_psi *= grid.face_areas
        # Sources are per unit area of the current cells (per unit of V0 on a moving mesh).
        j_o_cell = frame.cell_sources(j_o)
        out = res[EQ_H::n]
        np.add(divergence(flux_h, frame.inverse_content), yp[H::n], out=out)
        out -= j_o_cell
        out = res[EQ_PSI::n]
        np.add(divergence(flux_psi, frame.inverse_content), yp[PSI::n], out=out)
        if self.growth:
            out -= frame.cell_sources(model.growth_flux(h, phi, c))
        face_weight = grid.face_weights
        rate_xi = model.substrate_rate(disjoining, p, laplacian(xi, face_weight, inv_vol), xi, c)
        frame.add_node_following(rate_xi, xi)
        res[EQ_XI::n] = yp[XI::n] - rate_xi
        res[EQ_P::n] = model.pressure_residual(
            p, disjoining, laplacian(h + xi, face_weight, inv_vol)
        )
        res[EQ_M::n] = m - model.biomass_potential(phi, log_solvent, c)
        if self.track_exchange:
            res[EQ_E::n] = yp[E::n] - j_o_cell

    # -- Jacobian -------------------------------------------------------------------
    def jacobian_blocks(self, y: np.ndarray, cj: float) -> np.ndarray:
        """dF/dy + cj dF/dy' as blocks, shape (3, N, nvar, nvar).

        ``blocks[0, i]`` couples node i to node i-1, ``blocks[1, i]`` to itself and
        ``blocks[2, i]`` to node i+1 (rows: equations, columns: unknowns).  Every
        entry is the derivative of a term of :mod:`osmofilm.model.terms` (the evaluation
        floors are ignored).
        """
        grid = self.mesh_geometry.fixed_cells()  # NotImplementedError on a moving mesh
        c, n, N = self.constants, self.nvar, grid.size
        h, phi = model.evaluation_point(y[H::n], y[PSI::n], c)
        p, m = y[P::n], y[M::n]
        q_conv, q_cross, q_diff = model.mobilities(h, phi, c)
        dqc_dh, dqc_dpsi, dqx_dh, dqx_dpsi, dqd_dh, dqd_dpsi = model.mobility_derivatives(h, phi, c)
        weight = grid.face_weights  # A / dx per face
        area = grid.face_areas
        dfh_dq, dfh_ddp, dfpsi_dqx, dfpsi_dqd, dfpsi_ddp, dfpsi_ddm = model.face_flux_derivatives(
            q_conv[:-1],
            q_conv[1:],
            q_cross[:-1],
            q_cross[1:],
            q_diff[:-1],
            q_diff[1:],
            grid.face_gradient(p),
            grid.face_gradient(m),
        )

        def face_derivatives(rows):
            """d(A F)/d(unknowns) at the left (L) and right (R) node of each face."""
            left = np.zeros((N - 1, n))
            right = np.zeros((N - 1, n))
            for var, (d_left, d_right) in rows.items():
                left[:, var] = d_left
                right[:, var] = d_right
            return left, right

        # A face gradient d = (u_R - u_L) / dx: dd/du_L = -1/dx, dd/du_R = 1/dx.
        fh = face_derivatives(
            {
                H: (area * dfh_dq * dqc_dh[:-1], area * dfh_dq * dqc_dh[1:]),
                PSI: (area * dfh_dq * dqc_dpsi[:-1], area * dfh_dq * dqc_dpsi[1:]),
                P: (-dfh_ddp * weight, dfh_ddp * weight),
            }
        )
        fpsi = face_derivatives(
            {
                H: (
                    area * (dfpsi_dqx * dqx_dh[:-1] + dfpsi_dqd * dqd_dh[:-1]),
                    area * (dfpsi_dqx * dqx_dh[1:] + dfpsi_dqd * dqd_dh[1:]),
                ),
                PSI: (
                    area * (dfpsi_dqx * dqx_dpsi[:-1] + dfpsi_dqd * dqd_dpsi[:-1]),
                    area * (dfpsi_dqx * dqx_dpsi[1:] + dfpsi_dqd * dqd_dpsi[1:]),
                ),
                P: (-dfpsi_ddp * weight, dfpsi_ddp * weight),
                M: (-dfpsi_ddm * weight, dfpsi_ddm * weight),
            }
        )

        blocks = np.zeros((3, N, n, n))
        inv_vol = grid.inverse_volumes
        # Divergence: row i gets +G_{i+1/2}/V_i and -G_{i-1/2}/V_i (G = A F).
        for eq, (left, right) in ((EQ_H, fh), (EQ_PSI, fpsi)):
            blocks[1, :-1, eq, :] += left * inv_vol[:-1, None]
            blocks[2, :-1, eq, :] += right * inv_vol[:-1, None]
            blocks[1, 1:, eq, :] -= right * inv_vol[1:, None]
            blocks[0, 1:, eq, :] -= left * inv_vol[1:, None]

        # Local sources (residual rows carry -j_o and -j_g).
        djo_dp, djo_dh, djo_dpsi = model.osmotic_flux_derivatives(h, phi, c)
        blocks[1, :, EQ_H, P] -= djo_dp
        blocks[1, :, EQ_H, H] -= djo_dh
        blocks[1, :, EQ_H, PSI] -= djo_dpsi
        if self.growth:
            djg_dh, djg_dpsi = model.growth_flux_derivatives(h, phi, c)
            blocks[1, :, EQ_PSI, H] -= djg_dh
            blocks[1, :, EQ_PSI, PSI] -= djg_dpsi

        lower, diagonal, upper = self._lap
        curvature = model.disjoining_curvature(h)
        # xi equation: xi' - rate(f_w'(h), p, L xi, xi).
        dr_ddis, dr_dp, dr_dlap, dr_dxi = model.substrate_rate_derivatives(c)
        blocks[1, :, EQ_XI, H] = -dr_ddis * curvature
        blocks[1, :, EQ_XI, P] = -dr_dp
        blocks[1, :, EQ_XI, XI] = -(dr_dlap * diagonal + dr_dxi)
        blocks[0, :, EQ_XI, XI] = -dr_dlap * lower
        blocks[2, :, EQ_XI, XI] = -dr_dlap * upper
        # pressure equation: residual(p, f_w'(h), L(h + xi)).
        de_dp, de_ddis, de_dlap = model.pressure_residual_derivatives()
        blocks[1, :, EQ_P, P] = de_dp
        blocks[1, :, EQ_P, H] = de_ddis * curvature + de_dlap * diagonal
        blocks[1, :, EQ_P, XI] = de_dlap * diagonal
        blocks[0, :, EQ_P, H] = blocks[0, :, EQ_P, XI] = de_dlap * lower
        blocks[2, :, EQ_P, H] = blocks[2, :, EQ_P, XI] = de_dlap * upper
        # chemical potential equation: m - mu_Psi(h, Psi).
        dmu_dh, dmu_dpsi = model.biomass_potential_derivatives(h, phi, c)
        blocks[1, :, EQ_M, M] = 1.0
        blocks[1, :, EQ_M, H] = -dmu_dh
        blocks[1, :, EQ_M, PSI] = -dmu_dpsi
        # d/dy' terms.
        for eq, var in ((EQ_H, H), (EQ_PSI, PSI), (EQ_XI, XI)):
            blocks[1, :, eq, var] += cj
        if self.track_exchange:
            blocks[1, :, EQ_E, E] = cj
            blocks[1, :, EQ_E, P] = -djo_dp
            blocks[1, :, EQ_E, H] = -djo_dh
            blocks[1, :, EQ_E, PSI] = -djo_dpsi
        return blocks

    def sparsity(self) -> sp.csc_matrix:
        """Block-tridiagonal CSC pattern of the Jacobian (cached, and shared by all DAEs
        of the same layout: steady solvers and continuation build many)."""
        key = (self.size, self.track_exchange)
        if self._pattern is None and key in _PATTERNS:
            self._pattern, self._csc_order = _PATTERNS[key]
        if self._pattern is None:
            rows, cols, valid = self.layout.block_coordinates()
            order = np.flatnonzero(valid.ravel())
            # Number the entries, convert to CSC, read off where each one went.
            coo = sp.coo_matrix(
                (order.astype(float) + 1.0, (rows.ravel()[order], cols.ravel()[order])),
                shape=(self.size, self.size),
            )
            csc = coo.tocsc()
            csc.sort_indices()
            self._csc_order = csc.data.astype(np.int64) - 1  # index into the flat blocks
            csc.data[:] = 1.0
            self._pattern = csc
            if len(_PATTERNS) > 8:
                _PATTERNS.clear()
            _PATTERNS[key] = (self._pattern, self._csc_order)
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
        # copies: the pattern's index arrays are shared by every DAE of this layout
        return sp.csc_matrix(
            (values, pattern.indices.copy(), pattern.indptr.copy()), shape=pattern.shape
        )
