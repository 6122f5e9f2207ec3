"""Steady problems with the front as an unknown: pinned arrested states, co-moving fronts.

Both are the steady residual of :class:`~osmofilm.solve.dae.FilmDAE`, F(y, y' = 0),
bordered by one unknown and one equation, and solved by :func:`bordered_newton`:

- :class:`PinnedProblem` (an arrested film): the nodes are those of the moving
  mesh's band mapping, x_i = X_i(c) (:class:`~osmofilm.solve.mesh.BandMapping`),
  and the band centre c is the extra unknown, fixed by the pinning equation
  h(c) = level (h interpolated linearly at c).  Newton then moves the refined band
  with the contact line: a translation of the front by tens of L is a change of
  c (nearly linear in the residual) rather than of the heights at hundreds of
  nodes across a steep front (strongly nonlinear), which is what makes a fixed
  grid fail from a state still creeping towards its arrest.  dF/dc is one
  central difference in c at fixed nodal values.
- :class:`CoMovingProblem` (a travelling front): a fixed grid in the co-moving
  coordinate zeta = x - c(t), c' = v.  The nodes move at w = v in the lab frame,
  so the residual gains the ALE terms of the moving mesh
  (:func:`osmofilm.solve.geometry.mesh_flux`, :func:`~osmofilm.solve.geometry.node_following`)
  with w = v everywhere, the two end faces included: there the film leaves the
  truncated domain behind the front (flux -v h_0) and the precursor enters ahead
  of it (-v h_N), and zero gradients of p, m, h and xi close the ends.  Those
  terms are v B y with a constant sparse B (:func:`comoving_operator`), so the
  bordered Jacobian is exact: J + v B, the column B y and the pinning row of
  h(zeta_0) = level at a node.

Units: lengths in L, heights in h_a, times in T, speeds in L / T.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..model.grid import Grid
from ..model.parameters import Parameters
from ..model.spec import DEFAULT_MODEL
from .dae import FilmDAE
from .layout import Layout
from .linear import factorize
from .mesh import BandMapping

__all__ = [
    "row_scales",
    "comoving_operator",
    "PinnedProblem",
    "CoMovingProblem",
    "BorderedResult",
    "BorderedNewtonError",
    "bordered_newton",
    "growth_rates",
    "eigenvalue_error",
]

#: Scale of the pinning row (units of h_a): ``abs(h(c) - level)`` below tol times this is converged.
PIN_SCALE = 1e-6


#: The smallest row scale of :func:`row_scales` relative to the size of the row's
#: terms: a residual 1e3 times smaller than this (1e-14 of the terms, about 45 units
#: of round-off; the residuals that stalled were of the order of one unit) counts as
#: converged.
ROUND_OFF = 1e-11


def row_scales(dae: FilmDAE, y: np.ndarray) -> np.ndarray:
    """Scale of each residual row of ``dae`` at ``y``, shape (NEQ,).

    Differential rows (rates, units of h_a / T) are measured against the rate
    that would change the local value by its own size over 1e9 T, (``|y_i|`` + 1)
    1e-9; algebraic rows against the size of the potentials, the largest ``|p|``
    plus the largest ``|mu_Psi|``.  A scaled residual max_i ``|F_i|`` / scale_i
    below 1e-3 is what the steady solvers call converged.  No row's scale is below
    :data:`ROUND_OFF` times the size of its terms, ``(|J| |y|)_i`` with J the
    Jacobian at y: in the thick film of a very soft substrate the fluxes are large
    and cancel, and their round-off alone left the scaled residual at 1e-3 (round
    colonies at s = 1e6, fronts at small relaxation times).

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.solve.pinned import row_scales
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> dae = FilmDAE(osmofilm.Parameters(), grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, h0max=10.0))
    >>> scale = row_scales(dae, y)
    >>> scale.shape == (dae.size,), bool(scale.min() > 0)
    (True, True)
    """
    n, layout = dae.nvar, dae.layout
    scale = np.empty(dae.size)
    for var, eq in layout.differential:
        scale[eq::n] = (np.abs(y[var::n]) + 1.0) * 1e-9
    potentials = sum(np.abs(y[layout.index[b] :: n]).max() for b in layout.potentials) + 1e-12
    for b in layout.potentials:
        scale[layout.row[b] :: n] = potentials
    jacobian = dae.jacobian_matrix(y, 0.0)
    terms = abs(jacobian) @ np.abs(y)
    return np.maximum(scale, ROUND_OFF * terms)


def comoving_operator(dae: FilmDAE) -> sp.csc_matrix:
    """B with v B y the co-moving (ALE, node velocity v) terms of ``dae``'s residual.

    For nodes that all move at w = v: the conserved fields h and Psi get the
    flux -v u through every face (the face mean of the two nodes inside, the end
    node's value at the two end faces), divided by the cell volumes; xi gets
    -v xi_x (central difference, zero at the ends where xi_x = 0).  Planar grids
    only (a translation), no exchange variable.

    Parameters
    ----------
    dae : FilmDAE
        On a fixed planar grid of N nodes.

    Returns
    -------
    scipy.sparse.csc_matrix, shape (NEQ, NEQ)
        Per unit of v (units of 1/L).

    Raises
    ------
    ValueError
        A radial grid, a moving mesh or an exchange variable.

    Examples
    --------
    A film translated at v without change: the terms are -v h_x (and -v Psi_x, -v xi_x),
    which vanish for a flat film:

    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.solve.pinned import comoving_operator
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> dae = FilmDAE(osmofilm.Parameters(), grid)
    >>> B = comoving_operator(dae)
    >>> y = np.zeros(dae.size)
    >>> h, row = dae.layout.index["h"], dae.layout.row["h"]
    >>> y[h::dae.nvar] = 3.0
    >>> float(np.abs(B @ y).max())
    0.0
    >>> y[h::dae.nvar] = grid.nodes  # h_x = 1: -v h_x in the interior
    >>> (B @ y)[row::dae.nvar][1:-1].tolist() == [-1.0] * (grid.size - 2)
    True
    """
    if dae.moving or dae.track_exchange or dae.grid.geometry != "planar":
        raise ValueError("the co-moving frame needs a fixed planar grid without the exchange")
    n, N, layout = dae.nvar, dae.grid.size, dae.layout
    inv_vol = dae.grid.inverse_volumes
    rows, cols, vals = [], [], []
    # Face fluxes G_k = -(u_k + u_{k+1}) / 2 (per unit v) for k = 0..N-2, and the end
    # faces G_left = -u_0, G_right = -u_{N-1}; row i gets (G_{i+1/2} - G_{i-1/2}) / V_i.
    for var, eq in ((layout.index[u], layout.row[u]) for u in layout.conserved):
        node = np.arange(N)
        # Right face of cell i (i < N-1): -(u_i + u_{i+1}) / 2.
        inner = node[:-1]
        for offset in (0, 1):
            rows.append(inner * n + eq)
            cols.append((inner + offset) * n + var)
            vals.append(-0.5 * inv_vol[inner])
        # Left face of cell i (i > 0): minus -(u_{i-1} + u_i) / 2.
        inner = node[1:]
        for offset in (-1, 0):
            rows.append(inner * n + eq)
            cols.append((inner + offset) * n + var)
            vals.append(0.5 * inv_vol[inner])
        # End faces: the left one carries -u_0 out of cell 0, the right one -u_{N-1}.
        rows += [np.array([eq]), np.array([(N - 1) * n + eq])]
        cols += [np.array([var]), np.array([(N - 1) * n + var])]
        vals += [np.array([inv_vol[0]]), np.array([-inv_vol[-1]])]
    # Relaxing rows (xi): residual xi' - (rate + v xi_x), so
    # -v (xi_{i+1} - xi_{i-1}) / (x_{i+1} - x_{i-1}).
    x = dae.grid.nodes
    inner = np.arange(1, N - 1)
    width = 1.0 / (x[2:] - x[:-2])
    for r in layout.relaxing:
        eq, var = layout.row[r], layout.index[r]
        rows += [inner * n + eq, inner * n + eq]
        cols += [(inner + 1) * n + var, (inner - 1) * n + var]
        vals += [-width, width]
    return sp.csc_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(dae.size, dae.size),
    )


def _interpolation(x: np.ndarray, point: float) -> tuple[int, float]:
    """(j, t) with point = (1 - t) x_j + t x_{j+1}, 0 <= t <= 1."""
    j = int(np.clip(np.searchsorted(x, point) - 1, 0, x.size - 2))
    return j, float((point - x[j]) / (x[j + 1] - x[j]))


class PinnedProblem:
    """An arrested film on the band mapping x_i = X_i(c), with c an unknown.

    The unknowns are z = (y, c): the DAE state y (NEQ,) on the nodes X(c) and the
    band centre c (units of L); the equations the steady residual F(y, 0) on
    those nodes and the pinning row (h(c) - level) (h linearly interpolated at
    c, units of h_a).

    Parameters
    ----------
    params : Parameters
        The model parameters.
    mapping : osmofilm.solve.mesh.BandMapping
        The node pattern as a function of c.
    cells : int
        The number of cells (nodes - 1), fixed.
    level : float
        The height pinned at c (units of h_a), between the precursor and the
        plateau.
    geometry : {'planar', 'radial'}
        Of the cells.
    step : float
        Half-step of the central difference in c (units of L).

    Attributes
    ----------
    params, mapping, cells, level, geometry, step :
        As given.
    size : int
        NEQ + 1.

    Examples
    --------
    >>> from osmofilm.solve.mesh import BandMapping
    >>> from osmofilm.solve.pinned import PinnedProblem
    >>> mapping = BandMapping(length=200.0, fine_spacing=0.5, band=10.0, far_field="stretch")
    >>> problem = PinnedProblem(osmofilm.Parameters(), mapping, mapping.cells(40.0), 10.0)
    >>> grid = problem.grid(40.0)
    >>> z = problem.pack(problem.dae(40.0).consistent_initial(
    ...     osmofilm.parabolic_drop(grid, h0max=20.0))[0], 40.0)
    >>> z.size == problem.size, problem.centre(z)
    (True, 40.0)
    >>> problem.residual(z).shape == (problem.size,)
    True
    """

    def __init__(
        self,
        params: Parameters,
        mapping: BandMapping,
        cells: int,
        level: float,
        geometry: str = "planar",
        step: float = 1e-3,
        model: str = DEFAULT_MODEL,
    ):
        self.params, self.mapping, self.cells = params, mapping, int(cells)
        self.level, self.geometry, self.step = float(level), geometry, float(step)
        self.model = model
        self._cache: dict[float, FilmDAE] = {}
        self.layout = Layout(self.cells + 1, model=model)
        self.nvar = self.layout.nvar
        self.size = self.layout.size + 1

    def grid(self, c: float) -> Grid:
        """The nodes X(c) as a Grid."""
        return Grid(
            self.mapping.nodes(float(c), self.cells),
            settings={"kind": "pinned", **self.mapping.as_dict(), "centre": float(c)},
            geometry=self.geometry,
        )

    def dae(self, c: float) -> FilmDAE:
        """The fixed-grid DAE on X(c) (the last few cached)."""
        c = float(c)
        if c not in self._cache:
            if len(self._cache) > 4:
                self._cache.clear()
            self._cache[c] = FilmDAE(self.params, self.grid(c), model=self.model)
        return self._cache[c]

    @staticmethod
    def pack(y: np.ndarray, c: float) -> np.ndarray:
        """z = (y, c), shape (NEQ + 1,)."""
        return np.append(y, float(c))

    @staticmethod
    def state(z: np.ndarray) -> np.ndarray:
        """y (a view), shape (NEQ,)."""
        return z[:-1]

    @staticmethod
    def centre(z: np.ndarray) -> float:
        """c (units of L)."""
        return float(z[-1])

    def _pin(self, y: np.ndarray, c: float) -> tuple[float, int, float]:
        x = self.mapping.nodes(c, self.cells)
        j, t = _interpolation(x, c)
        h = y[self.layout.index["h"] :: self.nvar]
        return (1.0 - t) * h[j] + t * h[j + 1] - self.level, j, t

    def _steady(self, y: np.ndarray, c: float) -> np.ndarray:
        dae = self.dae(c)
        res = np.empty(self.size)
        dae.residual(0.0, y, np.zeros(dae.size), res[:-1])
        res[-1] = self._pin(y, c)[0]
        return res

    def residual(self, z: np.ndarray) -> np.ndarray:
        """(F(y, 0) on X(c), h(c) - level), shape (NEQ + 1,)."""
        return self._steady(self.state(z), self.centre(z))

    def jacobian(self, z: np.ndarray, cj: float = 0.0) -> sp.csc_matrix:
        """The bordered Jacobian, shape (NEQ + 1, NEQ + 1): dF/dy + cj M (analytic, on
        X(c)), the column dF/dc (a central difference at fixed nodal values) and the
        pinning row."""
        y, c = self.state(z), self.centre(z)
        jac = self.dae(c).jacobian_matrix(y, cj)
        column = (self._steady(y, c + self.step) - self._steady(y, c - self.step)) / (
            2.0 * self.step
        )
        _, j, t = self._pin(y, c)
        row = np.zeros(jac.shape[0])
        h = self.layout.index["h"]
        row[j * self.nvar + h], row[(j + 1) * self.nvar + h] = 1.0 - t, t
        return sp.bmat(
            [
                [jac, sp.csc_matrix(column[:-1, None])],
                [sp.csr_matrix(row[None, :]), sp.csc_matrix([[column[-1]]])],
            ],
            format="csc",
        )

    def scaled_norm(self, z: np.ndarray, res: np.ndarray) -> float:
        """max over rows of ``|res|`` / scale (:func:`row_scales`; the pin row against
        :data:`PIN_SCALE`)."""
        y = self.state(z)
        scale = row_scales(self.dae(self.centre(z)), y)
        return max(float(np.max(np.abs(res[:-1]) / scale)), abs(res[-1]) / PIN_SCALE)

    def mass(self) -> sp.csc_matrix:
        """M: 1 where a differential equation meets its unknown, 0 elsewhere (the c
        column and the pinning row included), shape (NEQ + 1, NEQ + 1).

        The weight of the pseudo-time steps of :func:`bordered_newton`, not a
        stability pencil: with c massless, (``jacobian``, ``mass``) forbids the
        front's translation and its eigenvalues near a fold are spurious
        (s = 1e4: +1.8e-6 / T just before the fold of the branch in g, where the
        physical rate is -6e-10 / T).  Stability: :meth:`stability_mass`.
        """
        return _mass(self.layout, self.size)

    def stability_mass(self, z: np.ndarray) -> sp.csc_matrix:
        """B of the stability pencil (``jacobian(z)``, B), shape (NEQ + 1, NEQ + 1).

        The linearisation of the dynamics on nodes that follow the front: with
        x_i = X_i(c(t)) the nodal value changes as u_t + w_i u_x, w_i = dX_i/dc c'
        (:meth:`osmofilm.solve.mesh.BandMapping.node_shift`), so the residual is
        M (y' - (dX/dc) u_x c') + F(y, c) and B is :meth:`mass` plus, in the c
        column of the differential rows, -(dX_i/dc) (u_x)_i (u = h, Psi, xi, u_x by
        second-order differences, ``numpy.gradient``); the pinning row stays
        algebraic (c is where h crosses the level).  Perturbations obey
        B dz' = -A dz, so :func:`growth_rates` ``(jacobian(z), stability_mass(z))``
        are the physical growth rates, the front's translation included; at a
        fold A is singular and so one of them is 0 exactly where the continuation
        finds the fold.

        Examples
        --------
        >>> from osmofilm.solve.mesh import BandMapping
        >>> from osmofilm.solve.pinned import PinnedProblem
        >>> mapping = BandMapping(length=200.0, fine_spacing=0.5, band=10.0, far_field="stretch")
        >>> problem = PinnedProblem(osmofilm.Parameters(), mapping, mapping.cells(40.0), 10.0)
        >>> grid = problem.grid(40.0)
        >>> z = problem.pack(problem.dae(40.0).consistent_initial(
        ...     osmofilm.parabolic_drop(grid, h0max=20.0))[0], 40.0)
        >>> B = problem.stability_mass(z)
        >>> B.shape == (problem.size, problem.size), float(abs(B - problem.mass()).sum()) > 0
        (True, True)
        >>> bool(B[-1, :].nnz == 0)  # the pinning row: algebraic
        True
        """
        y, c = self.state(z), self.centre(z)
        x = self.mapping.nodes(c, self.cells)
        shift = self.mapping.node_shift(x, c)
        column = np.zeros(self.size)
        n = self.nvar
        for var, eq in self.layout.differential:
            column[eq:-1:n] = -shift * np.gradient(y[var::n], x)
        keep = np.flatnonzero(column)
        border = sp.csc_matrix(
            (column[keep], (keep, np.full(keep.size, self.size - 1))),
            shape=(self.size, self.size),
        )
        return sp.csc_matrix(self.mass() + border)

    def physical(self, z: np.ndarray) -> bool:
        """h > 0, 0 < phi < 1 and c inside the domain."""
        y, c = self.state(z), self.centre(z)
        inside = self.mapping.band < c < self.mapping.length - self.mapping.band
        return bool(inside and self.dae(c).first_unphysical(y) is None)

    def floor(self, z: np.ndarray) -> np.ndarray:
        """Absolute weights of the update test (1e-10 on h, Psi, xi, 1e-6 on the
        potentials, 1e-8 L on c)."""
        return _floor(self.layout, self.size)


def _mass(layout, size: int) -> sp.csc_matrix:
    """1 where a differential equation meets its unknown, shape (size, size)."""
    base = np.arange(layout.nodes) * layout.nvar
    rows = np.concatenate([base + eq for _, eq in layout.differential])
    cols = np.concatenate([base + var for var, _ in layout.differential])
    return sp.csc_matrix((np.ones(rows.size), (rows, cols)), shape=(size, size))


def _floor(layout, size: int) -> np.ndarray:
    """Absolute weights of a bordered update test: 1e-10 on the fields, 1e-6 on the
    potentials, 1e-8 on the border unknown."""
    out = np.full(size, 1e-10)
    for b in layout.potentials:
        out[layout.index[b] : -1 : layout.nvar] = 1e-6
    out[-1] = 1e-8
    return out


class CoMovingProblem:
    """A front travelling at speed v, on a fixed grid in zeta = x - c(t), v an unknown.

    The unknowns are z = (y, v / speed_scale): the DAE state on ``grid`` and the
    scaled speed; the equations F(y, 0) + v B y (:func:`comoving_operator`) and
    the pinning row h(zeta_0) - level with zeta_0 the node ``pin``.

    Parameters
    ----------
    params : Parameters
        The model parameters (growth_rate > 0: a passive film has no front that
        travels at a constant speed).
    grid : Grid
        Planar; node 0 far behind the front (inside the film), the last far ahead.
    pin : int
        Index of the node where h = level.
    level : float
        The pinned height (units of h_a).
    speed_scale : float
        Unit of the speed unknown (units of L / T), so that it is O(1).
    model : str
        A registered model (default the paper's).

    Attributes
    ----------
    params, grid, pin, level, speed_scale :
        As given.
    dae : FilmDAE
        The fixed-grid DAE.
    operator : scipy.sparse.csc_matrix
        B, per unit of v.
    size : int
        NEQ + 1.

    Examples
    --------
    >>> from osmofilm.solve.pinned import CoMovingProblem
    >>> grid = osmofilm.refined_grid(200.0, centres=[100.0], fine_spacing=0.5)
    >>> problem = CoMovingProblem(osmofilm.Parameters(growth_rate=5.3e-6), grid, 100, 60.0)
    >>> problem.size == 5 * grid.size + 1
    True
    """

    def __init__(
        self,
        params: Parameters,
        grid: Grid,
        pin: int,
        level: float,
        speed_scale: float = 1e-5,
        model: str = DEFAULT_MODEL,
    ):
        self.params, self.grid, self.pin = params, grid, int(pin)
        self.level, self.speed_scale = float(level), float(speed_scale)
        self.model = model
        self.dae = FilmDAE(params, grid, model=model)
        self.layout, self.nvar = self.dae.layout, self.dae.nvar
        self.operator = comoving_operator(self.dae)
        self.size = self.dae.size + 1
        self._zero = np.zeros(self.dae.size)

    def pack(self, y: np.ndarray, speed: float) -> np.ndarray:
        """z = (y, v / speed_scale), shape (NEQ + 1,)."""
        return np.append(y, float(speed) / self.speed_scale)

    @staticmethod
    def state(z: np.ndarray) -> np.ndarray:
        """y (a view), shape (NEQ,)."""
        return z[:-1]

    def speed(self, z: np.ndarray) -> float:
        """v (units of L / T)."""
        return float(z[-1]) * self.speed_scale

    def residual(self, z: np.ndarray) -> np.ndarray:
        """(F(y, 0) + v B y, h_pin - level), shape (NEQ + 1,)."""
        y = self.state(z)
        res = np.empty(self.size)
        self.dae.residual(0.0, y, self._zero, res[:-1])
        res[:-1] += self.speed(z) * (self.operator @ y)
        res[-1] = y[self.pin * self.nvar + self.layout.index["h"]] - self.level
        return res

    def jacobian(self, z: np.ndarray, cj: float = 0.0) -> sp.csc_matrix:
        """The bordered Jacobian (exact), shape (NEQ + 1, NEQ + 1)."""
        y = self.state(z)
        jac = self.dae.jacobian_matrix(y, cj) + self.speed(z) * self.operator
        column = (self.operator @ y) * self.speed_scale
        pin = self.pin * self.nvar + self.layout.index["h"]
        row = sp.csr_matrix(([1.0], ([0], [pin])), shape=(1, self.dae.size))
        return sp.bmat([[jac, sp.csc_matrix(column[:, None])], [row, None]], format="csc")

    def scaled_norm(self, z: np.ndarray, res: np.ndarray) -> float:
        """As :meth:`PinnedProblem.scaled_norm`."""
        scale = row_scales(self.dae, self.state(z))
        return max(float(np.max(np.abs(res[:-1]) / scale)), abs(res[-1]) / PIN_SCALE)

    def mass(self) -> sp.csc_matrix:
        """M of the differential rows (the speed column and the pin row zero)."""
        return _mass(self.layout, self.size)

    def physical(self, z: np.ndarray) -> bool:
        """h > 0 and 0 < phi < 1."""
        return self.dae.first_unphysical(self.state(z)) is None

    def floor(self, z: np.ndarray) -> np.ndarray:
        """Absolute weights of the update test (1e-10 on h, Psi, xi, 1e-6 on the
        potentials, 1e-8 on the scaled speed)."""
        return _floor(self.layout, self.size)


@dataclass(frozen=True)
class BorderedResult:
    """The solution z of :func:`bordered_newton`, its scaled residual norm, the
    Newton iterations in all and the norm after every accepted step.

    Examples
    --------
    >>> from osmofilm.solve.pinned import BorderedResult
    >>> BorderedResult(np.zeros(3), 1e-5, 4, (1.0, 1e-5)).iterations
    4
    """

    z: np.ndarray
    residual: float
    iterations: int
    history: tuple


class BorderedNewtonError(RuntimeError):
    """No convergence; ``z`` the last accepted iterate, ``residual`` its scaled norm.

    Examples
    --------
    >>> from osmofilm.solve.pinned import BorderedNewtonError
    >>> error = BorderedNewtonError("did not converge", np.ones(2), 3.5)
    >>> error.residual, error.z.shape
    (3.5, (2,))
    """

    def __init__(self, message: str, z=None, residual: float = math.nan):
        super().__init__(message)
        self.z, self.residual = z, residual


def bordered_newton(
    problem,
    z0: np.ndarray,
    tol: float = 1e-3,
    max_iter: int = 100,
    pseudo_step: float = math.inf,
    callback: Callable | None = None,
) -> BorderedResult:
    """Solve problem.residual(z) = 0: backward-Euler steps of growing length, then Newton.

    Each outer step solves M (z - z_k) / dtau + R(z) = 0 by Newton with the
    bordered Jacobian (``problem.jacobian(z, 1 / dtau)``, factorised by
    ``splu``); dtau (units of T) starts at ``pseudo_step``, grows 10x after a
    converged step and is cut 10x after a failed one (an iterate leaving the
    physical range or no convergence in 8 iterations).  ``pseudo_step = inf``
    (the default) is Newton's method from the start.  M acts on the nodal values
    only, so the extra unknown (the front position or speed) moves freely.  A
    Newton update counts as converged when it is below 1e-8 relative plus
    ``problem.floor`` absolute in every component.

    Parameters
    ----------
    problem : PinnedProblem or CoMovingProblem
        residual, jacobian, scaled_norm, mass, physical and floor.
    z0 : numpy.ndarray, shape (problem.size,)
        Initial iterate.
    tol : float
        Tolerance on ``problem.scaled_norm``.
    max_iter : int
        Cap on the Newton iterations of all steps together.
    pseudo_step : float
        First pseudo-time step (units of T), or inf.
    callback : callable, optional
        Called as ``callback(z, norm)`` after every accepted step.

    Returns
    -------
    BorderedResult

    Raises
    ------
    BorderedNewtonError
        No convergence within ``max_iter``, or pseudo-time steps failing down to 1e-3.

    Examples
    --------
    Any object with the six methods will do; here x^2 = 2 bordered by y = x:

    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.pinned import bordered_newton
    >>> class Root:
    ...     def residual(self, z): return np.array([z[0] ** 2 - 2.0, z[1] - z[0]])
    ...     def jacobian(self, z, cj=0.0):
    ...         return sp.csc_matrix([[2.0 * z[0] + cj, 0.0], [-1.0, 1.0]])
    ...     def scaled_norm(self, z, res): return float(np.abs(res).max()) / 1e-9
    ...     def mass(self): return sp.csc_matrix(([1.0], ([0], [0])), shape=(2, 2))
    ...     def physical(self, z): return bool(z[0] > 0)
    ...     def floor(self, z): return np.full(2, 1e-12)
    >>> result = bordered_newton(Root(), np.array([1.0, 0.0]))
    >>> round(float(result.z[1]), 12), result.iterations < 10
    (1.414213562373, True)
    """
    mass = problem.mass()
    z = np.array(z0, dtype=float)
    norm = problem.scaled_norm(z, problem.residual(z))
    history, iterations, dtau = [norm], 0, float(pseudo_step)
    while iterations < max_iter:
        if norm < tol:
            return BorderedResult(z, norm, iterations, tuple(history))
        cj = 0.0 if math.isinf(dtau) else 1.0 / dtau
        x, converged = z.copy(), False
        for _ in range(8):
            iterations += 1
            g = problem.residual(x)
            if cj:
                g = g + cj * (mass @ (x - z))
            step = factorize(problem.jacobian(x, cj)).solve(-g)
            x = x + step
            if not (np.all(np.isfinite(x)) and problem.physical(x)):
                break
            if np.max(np.abs(step) / (1e-8 * np.abs(x) + problem.floor(x))) < 1.0:
                converged = True
                break
            if not cj and problem.scaled_norm(x, problem.residual(x)) < tol:
                converged = True
                break
        if converged:
            z = x
            norm = problem.scaled_norm(z, problem.residual(z))
            history.append(norm)
            if callback is not None:
                callback(z, norm)
            dtau *= 10.0
        else:
            dtau = (1e12 if math.isinf(dtau) else dtau) * 0.1
            if dtau < 1e-3:
                raise BorderedNewtonError(
                    f"bordered Newton stalled: pseudo-time steps fail down to dtau = "
                    f"{dtau:.3g}; scaled residual {norm:.3g}",
                    z,
                    norm,
                )
    if norm < tol:
        return BorderedResult(z, norm, iterations, tuple(history))
    raise BorderedNewtonError(
        f"bordered Newton did not converge in {max_iter} iterations: scaled residual "
        f"{norm:.3g} (tolerance {tol:g})",
        z,
        norm,
    )


def growth_rates(
    jac: sp.spmatrix, mass: sp.spmatrix, count: int = 6, shift: float = 1e-6
) -> np.ndarray:
    """The ``count`` eigenvalues sigma of J v = -sigma M v nearest ``shift`` (units of 1/T).

    Perturbations of a steady state obey M v' = -J v; M (singular: zero rows for the
    algebraic equations and for a bordering row, and non-symmetric) goes into the
    standard-mode operator (J + shift M)^-1 M, whose largest eigenvalues
    mu = 1 / (shift - sigma) are the slow, decisive modes; the infinite eigenvalues
    of the singular M map to mu = 0 and are never selected.  For a bordered system
    (a travelling front: J with the speed column and the pinning row, M zero in
    both) the translation mode is removed: the pinning row forbids it.

    Parameters
    ----------
    jac, mass : scipy.sparse matrix, shape (K, K)
        J = dF/dy and M = dF/dy'.
    count : int
        Eigenvalues computed.
    shift : float
        Shift of the shift-invert (units of 1/T).

    Returns
    -------
    numpy.ndarray of complex, shape (<= count,)
        sigma (units of 1/T), largest real part first.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.pinned import growth_rates
    >>> jac = sp.csc_matrix(np.diag([1e-6, 2e-6, 1.0]))  # decay rates 1e-6, 2e-6
    >>> mass = sp.csc_matrix(np.diag([1.0, 1.0, 0.0]))   # the last row algebraic
    >>> np.round(growth_rates(jac, mass, count=1).real, 12).tolist()
    [-1e-06]
    """
    lu = factorize(jac + shift * mass)
    operator = spla.LinearOperator(jac.shape, matvec=lambda v: lu.solve(mass @ v), dtype=float)
    k = min(count, jac.shape[0] - 2)
    if k < 1:
        raise ValueError("too few unknowns for an eigenvalue problem")
    mu = spla.eigs(operator, k=k, which="LM", return_eigenvectors=False, tol=1e-10, maxiter=5000)
    sigma = shift - 1.0 / mu[np.abs(mu) > 0]
    return sigma[np.argsort(-sigma.real)]


#: Margin of :func:`eigenvalue_error` over the first-order bound with entry-wise
#: perturbations of size eps: for the growth of the LU factors and the round-off of
#: the assembly (cancelling fluxes, the difference quotient of the c column).
ROUND_OFF_MARGIN = 100.0


def eigenvalue_error(jac: sp.spmatrix, mass: sp.spmatrix, sigma: complex) -> float:
    """What round-off leaves of the eigenvalue sigma of J v = -sigma M v (units of 1/T).

    The first-order change of a simple eigenvalue when every entry of J and M is
    perturbed by its own size times eps (the componentwise condition number of a
    generalised eigenvalue)::

        |d sigma| <= c eps (|w|^T |J| |v| + |sigma| |w|^T |M| |v|) / |w^H M v|,

    v and w the right and left eigenvectors, c = :data:`ROUND_OFF_MARGIN`.  The
    vectors come from four steps of inverse iteration (one LU of J + tau M, tau
    next to sigma, and its transpose), about 20 ms at 4600 unknowns.  A rate
    below this cannot be told from zero in double precision, whatever the
    discretisation.  s = 1e4, g = 1.3e-6 (arrested cap): 2e-14 / T against a rate
    of -1.5e-8 / T (``|w^H M v|`` = 0.12: a well-conditioned mode).

    Parameters
    ----------
    jac, mass : scipy.sparse matrix, shape (K, K)
        The pencil, as for :func:`growth_rates`.
    sigma : complex
        An eigenvalue of it (e.g. ``growth_rates(jac, mass)[0]``).

    Returns
    -------
    float
        The bound (units of 1/T); inf if the eigenvectors do not converge.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from osmofilm.solve.pinned import eigenvalue_error
    >>> jac = sp.csc_matrix(np.diag([1e-6, 2e-6, 1.0]))
    >>> mass = sp.csc_matrix(np.diag([1.0, 1.0, 0.0]))
    >>> error = eigenvalue_error(jac, mass, -1e-6)
    >>> bool(0 < error < 1e-19)  # 2 * 100 * eps * 1e-6
    True
    """
    sigma = complex(sigma)
    jac, mass = sp.csc_matrix(jac), sp.csc_matrix(mass)
    offset = 1e-6 * abs(sigma) + 1e-300
    tau = sigma + offset
    dtype = complex if sigma.imag else float
    shifted = sp.csc_matrix(jac + (tau if sigma.imag else tau.real) * mass, dtype=dtype)
    try:
        lu = spla.splu(shifted)
    except RuntimeError:  # exactly singular: sigma is an eigenvalue to round-off
        lu = spla.splu(sp.csc_matrix(jac + (tau + offset).real * mass, dtype=dtype))
    rng = np.random.default_rng(0)
    v = rng.standard_normal(jac.shape[0]).astype(dtype)
    w = v.copy()
    for _ in range(4):
        v = lu.solve(mass @ v)
        v /= np.linalg.norm(v)
        w = lu.solve(mass.T @ w, trans="H" if sigma.imag else "T")
        w /= np.linalg.norm(w)
    overlap = abs(np.vdot(w, mass @ v))
    if not (np.isfinite(overlap) and overlap > 0):
        return math.inf
    size = abs(w) @ (abs(jac) @ abs(v)) + abs(sigma) * (abs(w) @ (abs(mass) @ abs(v)))
    return float(ROUND_OFF_MARGIN * np.finfo(float).eps * size / overlap)
