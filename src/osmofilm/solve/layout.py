"""Where each unknown and each equation of the DAE sits in ``y`` and ``F``, for any model.

Unknowns and equations are interleaved per node so that the Jacobian is block
tridiagonal.  The unknowns of a node are the model's fields, its potentials and,
with ``track_exchange``, the cumulative exchange ``e``; each has its equation (the
conservation law, the relaxation, the potential's definition, ``e' = j``).  Which
unknowns each equation couples to at the nodes i-1, i, i+1 is read off the
generated terms of the model (:func:`coupling`), and the order of the unknowns
and of the equations within a node is the one with the narrowest band, found by
search over all orders (:func:`node_order`): for the paper's model lower 5 and
upper 8, where the natural order h, Psi, xi, p, m has 8 + 8, which cuts the
difference-quotient Jacobian from 17 to 14 residual evaluations and halves the band
LU work.  The exchange, when tracked, closes each node's block.  Code never relies
on the order: it asks a :class:`Layout` for the position of a name
(``layout.index["h"]``, ``layout.row["h"]``).
"""

from __future__ import annotations

import functools
import itertools

import numpy as np

from ..model.pointwise import numpy_module
from ..model.spec import DEFAULT_MODEL

__all__ = [
    "Layout",
    "coupling",
    "node_order",
    "EXCHANGE",
]

#: The name of the cumulative exchange unknown (``track_exchange``).
EXCHANGE = "exchange"
#: Short names :meth:`Layout.pack` accepts for the paper's potentials and the exchange.
ALIASES = {"p": "pressure", "m": "chemical_potential", "e": EXCHANGE}


def coupling(model=DEFAULT_MODEL, track_exchange: bool = False) -> dict:
    """Which unknowns each equation couples to at the nodes i-1, i, i+1.

    Parameters
    ----------
    model : str
        A registered model.
    track_exchange : bool
        Include the exchange unknown and its equation.

    Returns
    -------
    dict of str to tuple of 3 frozensets
        By the name of the unknown whose equation it is: the unknowns (names)
        the equation at node i depends on at i-1, i and i+1.

    Examples
    --------
    >>> from osmofilm.solve.layout import coupling
    >>> left, centre, right = coupling("paper")["xi"]
    >>> sorted(left), sorted(centre)
    (['xi'], ['h', 'pressure', 'xi'])
    """
    terms = numpy_module(model)
    deps: dict[str, set] = {}
    for term, var in terms.NODE_DERIVATIVES + terms.ROW_DERIVATIVES:
        deps.setdefault(term, set()).add(var)

    operators = ("div_", "sq_")

    def local(term):
        return {v for v in deps.get(term, ()) if not v.startswith(operators)}

    def stencil(term):
        """The fields of the node terms s_k and a_k behind the operators a term uses."""
        out = set()
        for v in deps.get(term, ()):
            if v.startswith(operators):
                k = v.split("_", 1)[1]
                out |= deps.get(f"s:{k}", set()) | deps.get(f"a:{k}", set())
        return out

    out = {}
    for name, kind, _ in terms.FIELDS:
        if kind == "conserved":
            wide = set(local(f"value:{name}"))
            for term in deps:
                if term.startswith(f"Q:{name}:"):
                    wide |= local(term) | {term.split(":", 2)[2]}
            centre = set(wide) | {name}
            for source in terms.SOURCES:
                if source[1] == name:
                    centre |= local(f"source:{source[0]}")
            out[name] = (frozenset(wide), frozenset(centre), frozenset(wide))
        else:
            wide = stencil(f"rate:{name}") | {name}
            centre = wide | local(f"rate:{name}")
            out[name] = (frozenset(wide), frozenset(centre), frozenset(wide))
    for name, _, _, _ in terms.POTENTIALS:
        wide = stencil(f"potential:{name}")
        centre = wide | local(f"potential:{name}") | {name}
        out[name] = (frozenset(wide), frozenset(centre), frozenset(wide))
    if track_exchange:
        tracked = [s[0] for s in terms.SOURCES if s[3]]
        if not tracked:
            raise ValueError(f"model {terms.MODEL!r} has no tracked source to integrate")
        out[EXCHANGE] = (
            frozenset(),
            frozenset(local(f"source:{tracked[0]}")) | {EXCHANGE},
            frozenset(),
        )
    return out


def _bands(couple, unknowns, equations):
    n = len(unknowns)
    pos = {u: i for i, u in enumerate(unknowns)}
    offsets = [
        (offset - 1) * n + pos[var] - row
        for row, eq in enumerate(equations)
        for offset, variables in enumerate(couple[eq])
        for var in variables
    ]
    return -min(offsets), max(offsets)


@functools.lru_cache(maxsize=None)
def node_order(model=DEFAULT_MODEL) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The order of the unknowns and of the equations within a node: the narrowest band.

    Among all orders (exhaustively up to 6 unknowns per node, by pairwise swaps from
    every start beyond): the smallest lower + upper half-bandwidth, then the
    smallest lower one (less LU work), then the smallest profile; then the first
    in the order of the model's declaration.  Without the exchange (it closes the
    block when tracked).

    Returns
    -------
    unknowns, equations : tuple of str
        The names in node order; an equation is named by its unknown.

    Examples
    --------
    >>> from osmofilm.solve.layout import node_order
    >>> unknowns, equations = node_order("paper")
    >>> unknowns
    ('chemical_potential', 'psi', 'h', 'pressure', 'xi')
    """
    couple = coupling(model)
    names = list(couple)
    n = len(names)
    lo = {e: [(o - 1, v) for o in range(3) for v in couple[e][o]] for e in names}

    def score(unknowns):
        pos = {u: i for i, u in enumerate(unknowns)}
        top = np.array([max(o * n + pos[v] for o, v in lo[e]) for e in names])
        bottom = np.array([min(o * n + pos[v] for o, v in lo[e]) for e in names])
        upper = (top[None, :] - perms).max(axis=1)
        lower = (perms - bottom[None, :]).max(axis=1)
        profile = np.full(upper.shape, int((top - bottom).sum()))  # row order: no matter
        keys = np.stack([upper + lower, lower, profile], axis=1)
        best = np.lexsort(keys.T[::-1])[0]
        equations = [None] * n
        for e, row in zip(names, perms[best]):
            equations[row] = e
        return tuple(keys[best]), tuple(equations)

    perms = np.array(list(itertools.permutations(range(n))))
    if n <= 6:
        candidates = itertools.permutations(names)
    else:  # pragma: no cover - a model with more unknowns: local search
        candidates = _swaps(names, lambda u: score(u)[0])
    best = None
    for unknowns in candidates:
        key, equations = score(unknowns)
        if best is None or key < best[0]:
            best = (key, tuple(unknowns), equations)
    return best[1], best[2]


def _swaps(names, key):  # pragma: no cover - used by models with > 6 unknowns per node
    """Orders reached by pairwise swaps that improve ``key``, from the declared order."""
    current = list(names)
    yield tuple(current)
    improved = True
    while improved:
        improved = False
        for i, j in itertools.combinations(range(len(current)), 2):
            trial = list(current)
            trial[i], trial[j] = trial[j], trial[i]
            if key(tuple(trial)) < key(tuple(current)):
                current = trial
                improved = True
                yield tuple(current)


class Layout:
    """The layout of the unknowns of N nodes: positions, packing and bandwidths.

    Parameters
    ----------
    nodes : int
        Number of nodes N, >= 3.
    track_exchange : bool
        Whether each node carries the cumulative exchange ``e`` of the model's
        tracked source (an extra unknown and equation).  Default False.
    model : str
        A registered model (default the paper's).

    Attributes
    ----------
    nodes : int
        N.
    track_exchange : bool
        As given.
    model : str
        As given.
    nvar : int
        Unknowns per node (5 for the paper's model, 6 with the exchange).
    size : int
        NEQ = N * nvar, the length of ``y`` and of the residual.
    lband, uband : int
        Lower and upper half-bandwidths of the Jacobian, from :func:`coupling`:
        (5, 8) for the paper's model, (6, 9) with the exchange.
    names : tuple of str
        The unknowns of :meth:`unpack`, in the model's order (fields, potentials,
        exchange).
    index, row : dict of str to int
        Position of each unknown in a node's block of ``y``, and of its equation
        in a node's block of ``F``.
    fields, conserved, relaxing, potentials : tuple of str
        The model's names.

    Examples
    --------
    >>> from osmofilm.solve.layout import Layout
    >>> layout = Layout(4)
    >>> layout.nvar, layout.size, (layout.lband, layout.uband)
    (5, 20, (5, 8))
    >>> y = layout.pack(h=np.ones(4), psi=np.full(4, 0.5), xi=np.zeros(4),
    ...                 p=np.zeros(4), m=np.zeros(4))
    >>> layout.unpack(y)["psi"].tolist(), float(y[2 * layout.nvar + layout.index["h"]])
    ([0.5, 0.5, 0.5, 0.5], 1.0)
    >>> Layout(4, track_exchange=True).nvar, Layout(4, track_exchange=True).lband
    (6, 6)
    """

    def __init__(self, nodes: int, track_exchange: bool = False, model: str = DEFAULT_MODEL):
        self.nodes = int(nodes)
        self.track_exchange = bool(track_exchange)
        self.model = model
        terms = numpy_module(model)
        self.fields = tuple(name for name, _, _ in terms.FIELDS)
        self.conserved = tuple(name for name, kind, _ in terms.FIELDS if kind == "conserved")
        self.relaxing = tuple(name for name, kind, _ in terms.FIELDS if kind == "relaxing")
        self.potentials = tuple(p[0] for p in terms.POTENTIALS)
        unknowns, equations = node_order(model)
        extra = (EXCHANGE,) if self.track_exchange else ()
        self.order, self.equation_order = unknowns + extra, equations + extra
        self.names = self.fields + self.potentials + extra
        self.index = {name: i for i, name in enumerate(self.order)}
        self.row = {name: i for i, name in enumerate(self.equation_order)}
        self.nvar = len(self.order)
        self.size = self.nodes * self.nvar
        self._coupling = coupling(model, self.track_exchange)
        self.lband, self.uband = _bands(self._coupling, self.order, self.equation_order)

    def pack(self, *values, **named) -> np.ndarray:
        """The state vector of node fields.

        Parameters
        ----------
        *values : array_like, shape (N,)
            The unknowns in the order of :attr:`names` (fields, potentials;
            the exchange may be left out).
        **named : array_like, shape (N,)
            Or by name (``p``, ``m`` and ``e`` stand for ``pressure``,
            ``chemical_potential`` and ``exchange``).  Units: heights in h_a
            (on a moving mesh the conserved fields as stored, see
            :mod:`osmofilm.solve.dae`), potentials in gamma_h h_a / L^2.

        Returns
        -------
        ndarray, shape (NEQ,)
            ``y`` with every field at its position; the exchange is zero unless
            given (and ignored without it).

        Raises
        ------
        ValueError
            If an unknown is missing or a name is not the layout's.

        Examples
        --------
        >>> from osmofilm.solve.layout import Layout
        >>> layout = Layout(3)
        >>> y = layout.pack(h=[1, 2, 3], psi=0, xi=0, p=0, m=0)
        >>> y[layout.index["h"]::5].tolist()
        [1.0, 2.0, 3.0]
        """
        given = dict(zip(self.names, values))
        for key, value in named.items():
            name = ALIASES.get(key, key)
            if name not in self.names and name != EXCHANGE:
                raise ValueError(f"unknown field {key!r}: the layout has {self.names}")
            given[name] = value
        y = np.empty(self.size)
        n = self.nvar
        for name in self.names:
            value = given.get(name)
            if value is None:
                if name != EXCHANGE:
                    raise ValueError(f"pack needs {name!r}")
                value = 0.0
            y[self.index[name] :: n] = value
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
            The unknowns by name, in the order of :attr:`names`: views into ``y``,
            in the units of :meth:`pack`.

        Examples
        --------
        >>> from osmofilm.solve.layout import Layout
        >>> layout = Layout(3)
        >>> fields = layout.unpack(np.arange(2.0 * layout.size).reshape(2, -1))
        >>> list(fields), fields["h"].shape
        (['h', 'psi', 'xi', 'pressure', 'chemical_potential'], (2, 3))
        """
        n = self.nvar
        return {name: y[..., self.index[name] :: n] for name in self.names}

    @property
    def algebraic_indices(self) -> np.ndarray:
        """Sorted positions in ``y`` of the algebraic unknowns (the potentials), shape (N P,).

        Examples
        --------
        >>> from osmofilm.solve.layout import Layout
        >>> layout = Layout(3)
        >>> sorted(set(layout.algebraic_indices % layout.nvar)) == sorted(
        ...     [layout.index["pressure"], layout.index["chemical_potential"]])
        True
        """
        n, size = self.nvar, self.size
        return np.sort(np.concatenate([np.arange(self.index[b], size, n) for b in self.potentials]))

    @property
    def differential(self) -> tuple[tuple[int, int], ...]:
        """(unknown, equation) positions of the differential unknowns: the fields (and e).

        Examples
        --------
        >>> from osmofilm.solve.layout import Layout
        >>> layout = Layout(3)
        >>> (layout.index["h"], layout.row["h"]) in layout.differential
        True
        >>> len(Layout(3, track_exchange=True).differential)
        4
        """
        names = self.fields + ((EXCHANGE,) if self.track_exchange else ())
        return tuple((self.index[u], self.row[u]) for u in names)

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
