"""The semi-discrete model as a DAE ``F(t, y, y') = 0`` for SUNDIALS IDA, for any model.

A model (:mod:`osmofilm.model.spec`) comes in as its generated pointwise terms
(:mod:`osmofilm.model.pointwise`); this module lays them out as a DAE and
assembles, once for every model, grid and mesh: which unknown and equation sit
where (:mod:`osmofilm.solve.layout`), the vectorised (numpy) residual, the
analytic Jacobian from the generated derivatives, and consistent initial values.
The compiled residual of :mod:`osmofilm.solve.kernels` is generated from the same
terms.

The equations, with D the face-flux divergence and L the Laplacian (taken with
the cell volumes V and face areas A of the geometry, :mod:`osmofilm.model.grid`)::

    (V u)' / V0 + D0[A (F_u - w u)] - S_u V / V0 = 0,   F_u = -sum_b Q[u, b] d pi_b / dx
    r' - w dr/dx - R_r(u, pi, L s) = 0                  (relaxing fields: the substrate)
    pi_b - delta E_b / delta u_b (u, L s) = 0            (the potentials)

for the conserved fields u (h, Psi), their sources S_u (osmotic exchange, growth),
the relaxing fields r (xi) with their rates R_r = -K delta F / delta r, and the
potentials pi_b (p, mu_Psi); w is the node (mesh) velocity, zero on a fixed grid.
On a moving mesh the conserved unknowns are the cell contents V u scaled by the
volumes V0 at the start of the integration (D0 is the divergence over V0), so
int u changes only through the sources, to round-off, however the cells move;
on a fixed grid V = V0 and the unknowns are the fields themselves.  Face
mobilities are arithmetic means of node values.  Terms are evaluated at the
fields' floors (``Field.floor``, the fraction clip), so that trial Newton iterates
outside the physical range give large finite residuals instead of NaN (the
Jacobian ignores the floors).

With ``track_exchange=True`` an extra, differential unknown ``e`` per node
integrates the model's tracked source (the osmotic flux), ``e' = j_o``, so that the
solvent budget ``int h(t) - int h(0) = int e(t)`` can be checked to the
integration tolerance.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..model.grid import Grid, divergence, face_difference, square_gradient_operators
from ..model.initial import State
from ..model.parameters import Parameters
from ..model.pointwise import evaluation_arguments, first_unphysical, numpy_module
from ..model.spec import DEFAULT_MODEL, get_model
from .geometry import FixedGeometry, MovingGeometry
from .layout import EXCHANGE, Layout

#: Jacobian patterns by (model, size, track_exchange): they depend on the layout only.
_PATTERNS: dict = {}

__all__ = ["FilmDAE", "initial_fields"]


def initial_fields(state: State, params, model: str = DEFAULT_MODEL) -> dict:
    """Every field of ``model`` at the start, by name, each shape (N,): those ``state``
    gives, the others at their ``Field.initial`` (a number or a parameter's value).

    Raises
    ------
    ValueError
        If ``state`` lacks a field that has no ``Field.initial``.

    Examples
    --------
    >>> from osmofilm.model.variants.surfactant import SurfactantParameters
    >>> from osmofilm.solve.dae import initial_fields
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> drop = osmofilm.parabolic_drop(grid)
    >>> params = SurfactantParameters(initial_surfactant=0.25)
    >>> fields = initial_fields(drop, params, "surfactant")
    >>> list(fields), float(fields["surfactant"][0])
    (['h', 'psi', 'xi', 'surfactant'], 0.25)
    """
    given = state.fields
    out = {}
    for f in get_model(model).fields:
        if f.name in given:
            out[f.name] = np.asarray(given[f.name], dtype=float)
        elif f.initial is None:
            raise ValueError(f"the initial state lacks the field {f.name!r} of model {model!r}")
        else:
            value = getattr(params, f.initial) if isinstance(f.initial, str) else f.initial
            out[f.name] = np.full(state.h.size, float(value))
    return out


def _shift_down(values):
    """values[i - 1] at node i (0 at node 0), for couplings to the left neighbour."""
    out = np.zeros_like(values)
    out[1:] = values[:-1]
    return out


def _shift_up(values):
    """values[i + 1] at node i (0 at the last node)."""
    out = np.zeros_like(values)
    out[:-1] = values[1:]
    return out


class FilmDAE:
    """Residual, Jacobian and consistent initial values of the discretised model.

    The state vector ``y`` (shape (NEQ,), NEQ = ``size`` = N ``nvar``) holds the
    ``nvar`` unknowns of each of the N nodes, interleaved node by node at the
    positions ``layout.index[name]``; the residual ``F`` holds the equations
    likewise at ``layout.row[name]`` (an equation named by its unknown).  The
    Jacobian is banded with half-bandwidths ``lband``, ``uband`` (block
    tridiagonal, blocks nvar x nvar).

    Parameters
    ----------
    params : Parameters
        The model parameters (of the model's parameter class).
    grid : Grid
        Nodes and geometry (planar or radial), N nodes.
    track_exchange : bool
        Add the per-node cumulative exchange ``e`` of the model's tracked source
        (the osmotic flux; units of h_a; see the module docstring).  Default False.
    mesh : osmofilm.solve.mesh.MovingMesh, optional
        Moving nodes (ALE): ``grid`` is then the mesh at ``start`` and the
        unknowns of the conserved fields (and e) are cell contents per unit
        start volume, ``u V(t) / V0`` with V0 the volumes at ``start``.
        Default None (fixed nodes).
    start : float
        Time of ``grid`` on a moving mesh (units of T).  Default 0.
    model : str
        A registered model (:func:`osmofilm.model.spec.available_models`);
        default the paper's.

    Raises
    ------
    ValueError
        With ``mesh``, if ``grid`` is not the mesh at ``start``.

    Attributes
    ----------
    params, grid, mesh, start, track_exchange, model :
        As given (``start`` a float, ``track_exchange`` a bool).
    terms : module
        The model's generated pointwise terms (:func:`osmofilm.model.pointwise.numpy_module`).
    layout : osmofilm.solve.layout.Layout
        Where each unknown and equation sits; ``nvar``, ``size``, ``lband`` and
        ``uband`` are its own.
    moving : bool
        Whether there is a moving mesh.
    nvar : int
        Unknowns per node: 5 for the paper's model (m, Psi, h, p, xi), 6 with the
        exchange e.
    size : int
        NEQ = N * nvar, the length of ``y`` and of the residual.
    lband, uband : int
        Lower and upper half-bandwidths of the Jacobian: (5, 8), or (6, 9) with
        the exchange, for the paper's model.
    constants : ndarray
        The parameters the terms read, in the order of ``terms.PARAMETERS``.
    active : dict of str to bool
        Per source: False when its switch parameter is zero (it is skipped).
    growth : bool
        Whether the paper's growth term is on (g != 0).
    mesh_geometry : osmofilm.solve.geometry.FixedGeometry or MovingGeometry
        The cells at time t (``mesh_geometry.at(t)``), with everything that
        depends on whether the nodes move.
    reference_volumes, inverse_reference_volumes : ndarray, shape (N,)
        The volumes V0 of the cells at ``start`` (units of L, L^2 radial) and
        their inverses (on fixed nodes, the grid's volumes).

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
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
    >>> sorted(set(dae.algebraic_indices % dae.nvar)) == sorted(
    ...     [dae.layout.index["pressure"], dae.layout.index["chemical_potential"]])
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
        model: str = DEFAULT_MODEL,
    ):
        self.start = float(start)
        self.params = params
        self.grid = grid
        self.mesh = mesh
        self.model = model
        self.terms = numpy_module(model)
        self.mesh_geometry = (
            FixedGeometry(grid) if mesh is None else MovingGeometry(mesh, grid, self.start)
        )
        self.moving = self.mesh_geometry.moving
        self.reference_volumes = self.mesh_geometry.reference_volumes
        self.inverse_reference_volumes = self.mesh_geometry.inverse_reference_volumes
        self.track_exchange = bool(track_exchange)
        self.layout = Layout(grid.size, self.track_exchange, model)
        self.nvar, self.size = self.layout.nvar, self.layout.size
        self.lband, self.uband = self.layout.lband, self.layout.uband
        self.constants = np.array([float(getattr(params, n)) for n in self.terms.PARAMETERS])
        self.active = {
            name: switch is None or getattr(params, switch) != 0.0
            for name, _, switch, *_ in self.terms.SOURCES
        }
        self.growth = self.active.get("growth", False)
        self._tracked = next((s[0] for s in self.terms.SOURCES if s[3]), None)
        self._mobility = [
            (key, *key.split(":")[1:]) for key in self.terms.NODE_TERMS if key.startswith("Q:")
        ]
        self._pattern = None

    # -- layout ---------------------------------------------------------------
    def pack(self, *values, **named) -> np.ndarray:
        """The state vector (NEQ,) of node fields, each shape (N,) (the exchange: default
        zeros); see :meth:`osmofilm.solve.layout.Layout.pack`."""
        return self.layout.pack(*values, **named)

    def unpack(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Views of the fields in ``y`` (shape (..., NEQ)) as ``{name: (..., N)}``; see
        :meth:`osmofilm.solve.layout.Layout.unpack`."""
        return self.layout.unpack(y)

    @property
    def algebraic_indices(self) -> np.ndarray:
        """Sorted positions in ``y`` of the algebraic unknowns (the potentials)."""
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
        h = y[self.layout.index[self.layout.conserved[0]] :: self.nvar]
        return frame.cells.nodes, np.array(frame.reported_values(h))

    def fields(self, t: float, y: np.ndarray) -> dict[str, np.ndarray]:
        """Physical node fields (copies) of a state ``y`` at time t, and the nodes ``x``.

        The conserved unknowns (and e) are returned as node values
        (:meth:`osmofilm.solve.geometry.FixedGeometry.reported_values`)."""
        frame = self.mesh_geometry.at(t)
        out = {k: np.array(v) for k, v in self.unpack(y).items()}
        for name in self.layout.conserved + (EXCHANGE,):
            if name in out:
                out[name] = np.array(frame.reported_values(out[name]))
        out["x"] = np.array(frame.cells.nodes)
        return out

    def first_unphysical(self, y: np.ndarray):
        """(name, node) of the first unknown of ``y`` outside the physical range, or None
        (:func:`osmofilm.model.pointwise.first_unphysical`)."""
        n, index = self.nvar, self.layout.index
        return first_unphysical(
            {name: y[index[name] :: n] for name in self.layout.fields}, self.model
        )

    # -- consistent initial values ----------------------------------------------
    def consistent_initial(self, state: State) -> tuple[np.ndarray, np.ndarray]:
        """(y0, yp0) with the algebraic unknowns solved exactly from the fields of ``state``.

        Every potential's equation is ``pi - (its variation)``, linear in pi with
        coefficient 1, so pi is minus that residual at pi = 0.
        """
        state.check_grid(self.grid)
        n, layout = self.nvar, self.layout
        fields = initial_fields(state, self.params, self.model)
        zeros = np.zeros(self.grid.size)
        y0 = self.pack(**fields, **{b: zeros for b in layout.potentials})
        yp0 = np.zeros(self.size)
        res = np.empty(self.size)
        self.residual(self.start, y0, yp0, res)
        for b in layout.potentials:
            y0[layout.index[b] :: n] = -res[layout.row[b] :: n]
        self.residual(self.start, y0, yp0, res)
        # With yp = 0 the differential residuals are -(right-hand side).
        for var, eq in layout.differential:
            yp0[var::n] = -res[eq::n]
        return y0, yp0

    # -- the terms at the nodes ------------------------------------------------------
    def _node_state(self, frame, y):
        """(node values of the fields, evaluation arguments, potentials) at a frame."""
        n, index, terms = self.nvar, self.layout.index, self.terms
        values = {}
        for name, kind, _ in terms.FIELDS:
            raw = y[index[name] :: n]
            values[name] = frame.node_values(raw) if kind == "conserved" else raw
        arguments = evaluation_arguments(terms, values)
        potentials = [y[index[b] :: n] for b in self.layout.potentials]
        return values, arguments, potentials

    def _operators(self, grid, node):
        """The row operators of the square-gradient terms (div_k, then sq_k of the
        field-dependent ones: :func:`osmofilm.model.grid.square_gradient_operators`)."""
        terms = self.terms
        return square_gradient_operators(
            node, terms.GRADIENTS, terms.VARIABLE_GRADIENTS, grid.face_weights, grid.inverse_volumes
        )

    # -- residual -----------------------------------------------------------------
    def residual(self, t: float, y: np.ndarray, yp: np.ndarray, res: np.ndarray) -> None:
        """IDA residual callback: fills ``res`` (NEQ,) in place.

        The hot path (called once or twice per step and lband + uband + 1 = 14 times,
        16 with the exchange, per difference-quotient Jacobian): the terms come from
        the model's generated functions evaluated on whole arrays; only the discrete
        operators are written here.  On a moving mesh the cells are those at time t,
        the conserved unknowns are cell contents (scaled by the start volumes V0),
        the face fluxes are taken relative to the moving faces and the relaxing
        fields follow the nodes.
        """
        terms, c, n = self.terms, self.constants, self.nvar
        index, row = self.layout.index, self.layout.row
        frame = self.mesh_geometry.at(t)
        grid = frame.cells
        _, arguments, potentials = self._node_state(frame, y)
        node = dict(zip(terms.NODE_TERMS, terms.node_terms(*arguments, c)))
        operators = self._operators(grid, node)
        rows = dict(zip(terms.ROW_TERMS, terms.row_terms(*arguments, *potentials, *operators, c)))
        inv_dx = grid.inverse_spacing
        gradient = {
            b: face_difference(pi[:-1], pi[1:], inv_dx)
            for b, pi in zip(self.layout.potentials, potentials)
        }
        radial = grid.geometry != "planar"
        for u in self.layout.conserved:
            total = None
            for key, field, b in self._mobility:
                if field != u:
                    continue
                q = node[key]
                term = (q[1:] + q[:-1]) * gradient[b]
                total = term if total is None else total + term
            flux = -0.5 * total
            frame.add_mesh_flux(flux, node[f"value:{u}"])
            if radial:
                flux *= grid.face_areas
            out = res[row[u] :: n]
            np.add(divergence(flux, frame.inverse_content), yp[index[u] :: n], out=out)
            for name, field, *_ in terms.SOURCES:
                if field == u and self.active[name]:
                    out -= frame.cell_sources(rows[f"source:{name}"])
        for r in self.layout.relaxing:
            rate = rows[f"rate:{r}"]
            rate = rate + np.zeros(grid.size) if np.ndim(rate) == 0 else np.array(rate)
            frame.add_node_following(rate, y[index[r] :: n])
            res[row[r] :: n] = yp[index[r] :: n] - rate
        for b in self.layout.potentials:
            res[row[b] :: n] = rows[f"potential:{b}"]
        if self.track_exchange:
            res[row[EXCHANGE] :: n] = yp[index[EXCHANGE] :: n] - frame.cell_sources(
                rows[f"source:{self._tracked}"]
            )

    # -- Jacobian -------------------------------------------------------------------
    def jacobian_blocks(self, y: np.ndarray, cj: float, t: float | None = None) -> np.ndarray:
        """dF/dy + cj dF/dy' as blocks, shape (3, N, nvar, nvar).

        ``blocks[0, i]`` couples node i to node i-1, ``blocks[1, i]`` to itself and
        ``blocks[2, i]`` to node i+1 (rows: equations, columns: unknowns).  Every
        entry comes from the model's generated derivatives and the discrete
        operators (the evaluation floors are ignored), on fixed and moving
        meshes alike (``t``: the time of the mesh, default ``start``).
        """
        terms, c, n = self.terms, self.constants, self.nvar
        index, row = self.layout.index, self.layout.row
        frame = self.mesh_geometry.at(self.start if t is None else t)
        grid = frame.cells
        N = grid.size
        _, arguments, potentials = self._node_state(frame, y)
        node = dict(zip(terms.NODE_TERMS, terms.node_terms(*arguments, c)))
        operators = self._operators(grid, node)
        full = np.ones(N)
        d_node = {
            key: value * full
            for key, value in zip(terms.NODE_DERIVATIVES, terms.node_derivatives(*arguments, c))
        }
        d_row = {
            key: value * full
            for key, value in zip(
                terms.ROW_DERIVATIVES, terms.row_derivatives(*arguments, *potentials, *operators, c)
            )
        }
        conserved = set(self.layout.conserved)
        chain = {
            name: (frame.to_node if self.moving and name in conserved else full)
            for name in self.layout.names
        }
        weight, area, inv_dx = grid.face_weights, grid.face_areas, grid.inverse_spacing
        inv_vol, inv_content = grid.inverse_volumes, frame.inverse_content
        # The Laplacian's stencil on the current cells: L(s)_i = lo s_{i-1} + di s_i + up s_{i+1}.
        lower = np.zeros(N)
        upper = np.zeros(N)
        lower[1:] = weight * inv_vol[1:]
        upper[:-1] = weight * inv_vol[:-1]
        diagonal = -(lower + upper)
        stencils = self._operator_stencils(grid, node, (lower, diagonal, upper))
        to_cell = frame.to_cell if self.moving else full
        velocities = frame.velocities if self.moving else None
        blocks = np.zeros((3, N, n, n))

        def by_field(term):
            return [(var, d) for (name, var), d in d_node.items() if name == term]

        # Face fluxes: d(A F)/d(unknowns) at the left and right node of each face.
        for u in self.layout.conserved:
            left = np.zeros((N - 1, n))
            right = np.zeros((N - 1, n))
            for key, field, b in self._mobility:
                if field != u:
                    continue
                q = node[key]
                q_face = 0.5 * (q[:-1] + q[1:])
                pi = potentials[self.layout.potentials.index(b)]
                gradient = face_difference(pi[:-1], pi[1:], inv_dx)
                # F = -q_face (pi_R - pi_L) / dx
                left[:, index[b]] += q_face * weight
                right[:, index[b]] -= q_face * weight
                for var, dq in by_field(key):
                    factor = -0.5 * gradient * area
                    left[:, index[var]] += factor * dq[:-1] * chain[var][:-1]
                    right[:, index[var]] += factor * dq[1:] * chain[var][1:]
            if self.moving:
                w_face = 0.5 * (velocities[:-1] + velocities[1:])
                for var, dv in by_field(f"value:{u}"):
                    factor = -0.5 * w_face * area
                    left[:, index[var]] += factor * dv[:-1] * chain[var][:-1]
                    right[:, index[var]] += factor * dv[1:] * chain[var][1:]
            r = row[u]
            # Divergence: row i gets +G_{i+1/2}/V_i and -G_{i-1/2}/V_i (G = A F).
            blocks[1, :-1, r, :] += left * inv_content[:-1, None]
            blocks[2, :-1, r, :] += right * inv_content[:-1, None]
            blocks[1, 1:, r, :] -= right * inv_content[1:, None]
            blocks[0, 1:, r, :] -= left * inv_content[1:, None]
            for name, field, *_ in terms.SOURCES:
                if field == u and self.active[name]:
                    self._add_local(
                        blocks,
                        r,
                        f"source:{name}",
                        -to_cell,
                        d_row,
                        d_node,
                        chain,
                        stencils,
                    )
            blocks[1, :, r, index[u]] += cj
        for r_name in self.layout.relaxing:
            r = row[r_name]
            self._add_local(blocks, r, f"rate:{r_name}", -full, d_row, d_node, chain, stencils)
            blocks[1, :, r, index[r_name]] += cj
            if self.moving:  # the row holds -w (r_{i+1} - r_{i-1}) / (x_{i+1} - x_{i-1})
                x = grid.nodes
                slope = np.zeros(N)
                slope[1:-1] = velocities[1:-1] / (x[2:] - x[:-2])
                blocks[2, :, r, index[r_name]] -= slope
                blocks[0, :, r, index[r_name]] += slope
        for b in self.layout.potentials:
            self._add_local(blocks, row[b], f"potential:{b}", full, d_row, d_node, chain, stencils)
        if self.track_exchange:
            r = row[EXCHANGE]
            self._add_local(
                blocks, r, f"source:{self._tracked}", -to_cell, d_row, d_node, chain, stencils
            )
            blocks[1, :, r, index[EXCHANGE]] += cj
        return blocks

    def _operator_stencils(self, grid, node, stencil):
        """The operators' stencils: ``{(operator, node term): (lower, diagonal, upper)}``,
        the derivatives of the node values of div_k and sq_k (:meth:`_operators`) with
        respect to the node terms s_k and a_k at nodes i-1, i and i+1."""
        weight, inv_vol = grid.face_weights, grid.inverse_volumes
        N = grid.size
        out = {}
        for k in range(self.terms.GRADIENTS):
            if k not in self.terms.VARIABLE_GRADIENTS:
                out[(f"div_{k}", f"s:{k}")] = stencil
                continue
            s, a = node[f"s:{k}"], node[f"a:{k}"]
            step = s[1:] - s[:-1]
            a_face = 0.5 * (a[:-1] + a[1:])
            lower, upper = np.zeros(N), np.zeros(N)
            lower[1:] = a_face * weight * inv_vol[1:]
            upper[:-1] = a_face * weight * inv_vol[:-1]
            out[(f"div_{k}", f"s:{k}")] = (lower, -(lower + upper), upper)
            # div_i = [a_R w_R (s_{i+1} - s_i) - a_L w_L (s_i - s_{i-1})] / V_i, a_R = mean
            half_right, half_left = np.zeros(N), np.zeros(N)
            half_right[:-1] = 0.5 * weight * step * inv_vol[:-1]
            half_left[1:] = 0.5 * weight * step * inv_vol[1:]
            out[(f"div_{k}", f"a:{k}")] = (-half_left, half_right - half_left, half_right)
            # sq_i = [w_R (s_{i+1} - s_i)^2 + w_L (s_i - s_{i-1})^2] / (2 V_i)
            q_right, q_left = np.zeros(N), np.zeros(N)
            q_right[:-1] = weight * step * inv_vol[:-1]
            q_left[1:] = weight * step * inv_vol[1:]
            out[(f"sq_{k}", f"s:{k}")] = (-q_left, q_left - q_right, q_right)
        return out

    def _add_local(self, blocks, r, term, sign, d_row, d_node, chain, stencils):
        """Add ``sign`` times the derivatives of the node term ``term`` to the rows ``r``;
        its operators (div_k, sq_k) through their stencils (:meth:`_operator_stencils`)."""
        index = self.layout.index
        for (name, var), d in d_row.items():
            if name != term:
                continue
            if var.startswith(("div_", "sq_")):
                for (operator, node_term), (lower, diagonal, upper) in stencils.items():
                    if operator != var:
                        continue
                    for (s_name, field), ds in d_node.items():
                        if s_name != node_term:
                            continue
                        weighted = ds * chain[field]
                        col = index[field]
                        blocks[0, :, r, col] += sign * d * lower * _shift_down(weighted)
                        blocks[1, :, r, col] += sign * d * diagonal * weighted
                        blocks[2, :, r, col] += sign * d * upper * _shift_up(weighted)
            else:
                blocks[1, :, r, index[var]] += sign * d * chain[var]

    def sparsity(self) -> sp.csc_matrix:
        """Block-tridiagonal CSC pattern of the Jacobian (cached, and shared by all DAEs
        of the same layout: steady solvers and continuation build many)."""
        key = (self.model, self.size, self.track_exchange)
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
        JJ[:] = self.jacobian_blocks(y, cj, t).ravel()[self._csc_order]

    def jacobian_matrix(self, y: np.ndarray, cj: float, t: float | None = None) -> sp.csc_matrix:
        """The Jacobian dF/dy + cj dF/dy' as a sparse matrix (``t``: the time of a moving
        mesh, default ``start``)."""
        pattern = self.sparsity()
        values = self.jacobian_blocks(y, cj, t).ravel()[self._csc_order]
        # copies: the pattern's index arrays are shared by every DAE of this layout
        return sp.csc_matrix(
            (values, pattern.indices.copy(), pattern.indptr.copy()), shape=pattern.shape
        )
