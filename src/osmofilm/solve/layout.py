"""Where each unknown and each equation of the DAE sits in ``y`` and ``F``.

Unknowns and equations are interleaved per node so that the Jacobian is block
tridiagonal.  Within a node the unknowns are stored as ``(m, Psi, p, h, xi)`` and
the equations as ``(Psi, h, xi, p, m)``: of all 120 x 120 orderings this one gives
the narrowest band (lower 5, upper 8; the natural order h, Psi, xi, p, m has 8 + 8),
which cuts the difference-quotient Jacobian from 17 to 14 residual evaluations and
halves the band LU work.  Code never relies on the order: it indexes with the
position constants ``H, PSI, XI, P, M, E`` (unknowns) and ``EQ_H, ...`` (equations)
of this module, and the bandwidths follow from which unknowns each equation
couples to (:data:`COUPLING`).  With the exchange (``track_exchange``) a sixth
unknown ``e`` and its equation close each node's block.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "Layout",
    "COUPLING",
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

#: Positions of the unknowns within a node's block of ``y`` (see module docstring).
M, PSI, P, H, XI, E = range(6)
#: Positions of the equations within a node's block of ``F``.
EQ_PSI, EQ_H, EQ_XI, EQ_P, EQ_M, EQ_E = range(6)

#: Which unknowns each equation couples to, at the nodes i-1, i, i+1.
COUPLING = {
    EQ_H: ((H, PSI, P), (H, PSI, P), (H, PSI, P)),
    EQ_PSI: ((H, PSI, P, M), (H, PSI, P, M), (H, PSI, P, M)),
    EQ_XI: ((XI,), (H, P, XI), (XI,)),
    EQ_P: ((H, XI), (H, XI, P), (H, XI)),
    EQ_M: ((), (H, PSI, M), ()),
    EQ_E: ((), (E, H, PSI, P), ()),
}

# The fields by name, with the position of their unknown and of their equation, in the
# order of the integer codes the compiled residual reads (see Layout.codes).
_FIELDS = (
    ("h", H, EQ_H),
    ("psi", PSI, EQ_PSI),
    ("xi", XI, EQ_XI),
    ("pressure", P, EQ_P),
    ("chemical_potential", M, EQ_M),
    ("exchange", E, EQ_E),
)
#: Positions in :meth:`Layout.codes`: nvar, the six unknowns' positions (h, Psi, xi, p,
#: m, e), the six equations' rows in the same order, then the 0/1 flags.
CODE_NVAR, CODE_UNKNOWNS, CODE_EQUATIONS, CODE_FLAGS = 0, 1, 7, 13
#: The flags of :meth:`Layout.codes`, in order, from ``CODE_FLAGS`` on.
FLAGS = ("track_exchange", "growth", "radial", "moving")


class Layout:
    """The layout of the unknowns of N nodes: positions, packing and bandwidths.

    Parameters
    ----------
    nodes : int
        Number of nodes N, >= 3.
    track_exchange : bool
        Whether each node carries the cumulative osmotic exchange ``e`` (a sixth
        unknown and equation).  Default False.

    Attributes
    ----------
    nodes : int
        N.
    track_exchange : bool
        As given.
    nvar : int
        Unknowns per node: 5 (m, Psi, p, h, xi), or 6 with the exchange e.
    size : int
        NEQ = N * nvar, the length of ``y`` and of the residual.
    lband, uband : int
        Lower and upper half-bandwidths of the Jacobian, from :data:`COUPLING`:
        (5, 8), or (6, 9) with the exchange.
    names : tuple of str
        The fields of :meth:`unpack`, in the order of :meth:`pack`'s arguments.

    Examples
    --------
    >>> from osmofilm.solve.layout import H, M, P, Layout
    >>> layout = Layout(4)
    >>> layout.nvar, layout.size, (layout.lband, layout.uband)
    (5, 20, (5, 8))
    >>> y = layout.pack(h=np.ones(4), psi=np.full(4, 0.5), xi=np.zeros(4),
    ...                 p=np.zeros(4), m=np.zeros(4))
    >>> layout.unpack(y)["psi"].tolist(), float(y[2 * layout.nvar + H])
    ([0.5, 0.5, 0.5, 0.5], 1.0)
    >>> layout.algebraic_indices[:2].tolist() == sorted([P, M])  # p and m of node 0
    True
    >>> Layout(4, track_exchange=True).nvar, Layout(4, track_exchange=True).lband
    (6, 6)
    """

    def __init__(self, nodes: int, track_exchange: bool = False):
        self.nodes = int(nodes)
        self.track_exchange = bool(track_exchange)
        self.nvar = 6 if self.track_exchange else 5
        self.size = self.nodes * self.nvar
        self.lband, self.uband = self._bandwidths()
        self.names = tuple(name for name, _, _ in _FIELDS[: self.nvar])

    def _bandwidths(self) -> tuple[int, int]:
        nvar = self.nvar
        offsets = [
            (offset - 1) * nvar + var - eq
            for eq, stencil in COUPLING.items()
            if eq < nvar
            for offset, variables in enumerate(stencil)
            for var in variables
        ]
        return -min(offsets), max(offsets)

    def pack(self, h, psi, xi, p, m, e=None) -> np.ndarray:
        """The state vector of node fields.

        Parameters
        ----------
        h, psi, xi : array_like, shape (N,)
            Film height, biomass height, substrate displacement (units of h_a;
            on a moving mesh h and Psi as stored, see :mod:`osmofilm.solve.dae`).
        p, m : array_like, shape (N,)
            Pressure and biomass potential (units of gamma_h h_a / L^2).
        e : array_like, shape (N,), optional
            Cumulative exchange (units of h_a); default zeros; ignored without
            the exchange.

        Returns
        -------
        ndarray, shape (NEQ,)
            ``y`` with every field at its position.

        Examples
        --------
        >>> from osmofilm.solve.layout import H, Layout
        >>> y = Layout(3).pack(h=[1, 2, 3], psi=0, xi=0, p=0, m=0)
        >>> y[H::5].tolist()
        [1.0, 2.0, 3.0]
        """
        y = np.empty(self.size)
        n = self.nvar
        y[H::n], y[PSI::n], y[XI::n], y[P::n], y[M::n] = h, psi, xi, p, m
        if self.track_exchange:
            y[E::n] = 0.0 if e is None else e
        return y

    def unpack(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Views of the fields of ``y``, by name (:attr:`names`).

        Parameters
        ----------
        y : ndarray, shape (..., NEQ)
            State vectors (a leading axis, e.g. time, is kept).

        Returns
        -------
        dict of str to ndarray, each shape (..., N)
            ``h``, ``psi``, ``xi``, ``pressure``, ``chemical_potential`` (and
            ``exchange``): views into ``y``, in the units of :meth:`pack`.

        Examples
        --------
        >>> from osmofilm.solve.layout import Layout
        >>> layout = Layout(3)
        >>> fields = layout.unpack(np.arange(2.0 * layout.size).reshape(2, -1))
        >>> list(fields), fields["h"].shape
        (['h', 'psi', 'xi', 'pressure', 'chemical_potential'], (2, 3))
        """
        n = self.nvar
        return {name: y[..., var::n] for name, var, _ in _FIELDS[:n]}

    @property
    def algebraic_indices(self) -> np.ndarray:
        """Sorted positions in ``y`` of the algebraic unknowns p and m, shape (2N,).

        Examples
        --------
        >>> from osmofilm.solve.layout import M, P, Layout
        >>> layout = Layout(3)
        >>> sorted(set(layout.algebraic_indices % layout.nvar)) == sorted([P, M])
        True
        """
        n, size = self.nvar, self.size
        return np.sort(np.concatenate([np.arange(P, size, n), np.arange(M, size, n)]))

    @property
    def differential(self) -> tuple[tuple[int, int], ...]:
        """(unknown, equation) positions of the differential fields h, Psi, xi (and e).

        Examples
        --------
        >>> from osmofilm.solve.layout import EQ_H, H, Layout
        >>> (H, EQ_H) in Layout(3).differential, len(Layout(3, track_exchange=True).differential)
        (True, 4)
        """
        pairs = ((H, EQ_H), (PSI, EQ_PSI), (XI, EQ_XI))
        return pairs + (((E, EQ_E),) if self.track_exchange else ())

    def block_coordinates(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Row and column in the Jacobian of every entry of its blocks.

        The blocks have shape (3, N, nvar, nvar): ``blocks[0, i]`` couples node
        i to node i-1, ``blocks[1, i]`` to itself, ``blocks[2, i]`` to node i+1
        (rows: equations, columns: unknowns).

        Returns
        -------
        rows, cols : ndarray of int, shape (3, N, nvar, nvar)
            Positions in F and y.
        valid : ndarray of bool, shape (3, N, nvar, nvar)
            False for the couplings beyond the ends.

        Examples
        --------
        >>> from osmofilm.solve.layout import Layout
        >>> rows, cols, valid = Layout(3).block_coordinates()
        >>> rows.shape, int(valid.sum())  # 3 nodes: 7 blocks of 5 x 5
        ((3, 3, 5, 5), 175)
        """
        n, N = self.nvar, self.nodes
        node = np.arange(N)[None, :, None, None]
        offset = np.array([-1, 0, 1])[:, None, None, None]
        eq = np.arange(n)[None, None, :, None]
        var = np.arange(n)[None, None, None, :]
        rows = np.broadcast_to(node * n + eq, (3, N, n, n))
        cols = np.broadcast_to((node + offset) * n + var, (3, N, n, n))
        valid = (cols >= 0) & (cols < N * n)
        return rows, cols, valid

    def codes(self, growth: bool, radial: bool, moving: bool) -> np.ndarray:
        """The integers the compiled residual reads the layout from.

        Parameters
        ----------
        growth, radial, moving : bool
            Whether the growth term is on (g != 0), the grid is radial and the
            nodes move.

        Returns
        -------
        ndarray of int64, shape (17,)
            At ``CODE_NVAR`` nvar; from ``CODE_UNKNOWNS`` the positions of (h,
            Psi, xi, p, m, e) in a node's block; from ``CODE_EQUATIONS`` the rows
            of their equations; from ``CODE_FLAGS`` the 0/1 flags :data:`FLAGS`.

        Examples
        --------
        >>> from osmofilm.solve import layout as L
        >>> codes = L.Layout(3).codes(growth=True, radial=False, moving=False)
        >>> int(codes[L.CODE_NVAR]), int(codes[L.CODE_UNKNOWNS]) == L.H
        (5, True)
        >>> codes[L.CODE_FLAGS:].tolist()  # track_exchange, growth, radial, moving
        [0, 1, 0, 0]
        """
        return np.array(
            [self.nvar]
            + [var for _, var, _ in _FIELDS]
            + [eq for _, _, eq in _FIELDS]
            + [int(self.track_exchange), int(growth), int(radial), int(moving)],
            dtype=np.int64,
        )
