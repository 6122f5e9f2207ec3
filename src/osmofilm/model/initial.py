"""Initial states: the film (h, Psi), the substrate (xi) and a model's further fields on the
nodes of a grid."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from ..defaults import ACTIVE_H0MAX
from ..model.grid import Grid
from ..model.parameters import Parameters, _plain, require_positive
from ..model.physics import equilibrium_contact_angle
from ..model.spec import DEFAULT_MODEL

__all__ = ["State", "parabolic_drop", "drop_radius"]


@dataclass(frozen=True, eq=False)
class State:
    """Film height h, biomass Psi, substrate displacement xi and further fields, each (N,).

    The fields on the nodes of a grid, as :func:`osmofilm.run.driver.simulate`
    takes them (``initial=``).  The constructor stores each field as a float
    copy of what it is given and validates the state; a State is frozen (its
    fields cannot be rebound, the arrays stay writeable) and compares by
    identity.  Each parameter is also an attribute of the same name, and
    :attr:`fields` has every field by name (h, psi, xi and those of ``extra``).

    Parameters
    ----------
    h : array_like, shape (N,)
        Film height on the nodes (units of h_a), > 0 (h = 1 is the adsorption
        layer).
    psi : array_like, shape (N,)
        Effective biomass height Psi on the nodes (units of h_a), with
        0 < Psi / h < 1.
    xi : array_like, shape (N,)
        Vertical substrate displacement on the nodes (units of h_a), any sign.
    grid : Grid, optional
        The grid the fields live on (N nodes); a run started from this state
        (``simulate(initial=state)``) computes on it.
    extra : dict of str to array_like, shape (N,), optional
        The fields of a model beyond h, Psi and xi, by name (e.g. ``surfactant`` of
        :mod:`osmofilm.model.variants.surfactant`); a model's field that a State
        lacks starts at its ``Field.initial``.

    Raises
    ------
    ValueError
        If a field is not 1-D and finite, the shapes differ, h <= 0 somewhere,
        phi = psi / h is not in (0, 1) everywhere, or ``grid`` has another
        number of nodes.

    Examples
    --------
    >>> from osmofilm.model.initial import State
    >>> h = np.array([3.0, 2.0, 1.0, 1.0])
    >>> state = State(h=h, psi=0.5 * h, xi=np.zeros(4))
    >>> (state.psi / state.h).tolist()
    [0.5, 0.5, 0.5, 0.5]
    >>> State(h=h, psi=h, xi=np.zeros(4))
    Traceback (most recent call last):
        ...
    ValueError: initial phi = psi/h must lie in (0, 1); phi[0] = ...
    """

    h: np.ndarray
    psi: np.ndarray
    xi: np.ndarray
    grid: Grid | None = None
    extra: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        def checked(name, value):
            arr = np.array(value, dtype=float)
            if arr.ndim != 1:
                raise ValueError(f"initial {name} must be a 1-D array, got shape {arr.shape}")
            if not np.all(np.isfinite(arr)):
                i = int(np.argmax(~np.isfinite(arr)))
                raise ValueError(f"initial {name} must be finite; {name}[{i}] = {arr[i]!r}")
            return arr

        for name in ("h", "psi", "xi"):
            object.__setattr__(self, name, checked(name, getattr(self, name)))
        if not (self.h.shape == self.psi.shape == self.xi.shape):
            raise ValueError(
                f"initial h, psi, xi must have one shape, got {self.h.shape}, "
                f"{self.psi.shape}, {self.xi.shape}"
            )
        extra = {}
        for name, value in dict(self.extra).items():
            if name in ("h", "psi", "xi") or not str(name).isidentifier():
                raise ValueError(f"extra field {name!r}: not a name of a further field")
            extra[name] = checked(name, value)
            if extra[name].shape != self.h.shape:
                raise ValueError(
                    f"initial {name} has shape {extra[name].shape}, h has {self.h.shape}"
                )
        object.__setattr__(self, "extra", extra)
        if np.any(self.h <= 0):
            i = int(np.argmax(self.h <= 0))
            raise ValueError(f"initial h must be > 0 everywhere; h[{i}] = {_plain(self.h[i])}")
        phi = self.psi / self.h
        bad = (phi <= 0) | (phi >= 1)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ValueError(
                f"initial phi = psi/h must lie in (0, 1); phi[{i}] = {_plain(phi[i])} "
                f"(psi = {_plain(self.psi[i])}, h = {_plain(self.h[i])})"
            )
        if self.grid is not None:
            if not isinstance(self.grid, Grid):
                raise ValueError(f"grid must be an osmofilm Grid, got {type(self.grid).__name__}")
            self.check_grid(self.grid)

    @property
    def fields(self) -> dict:
        """Every field by name: h, psi, xi, then those of ``extra`` (the arrays themselves).

        Examples
        --------
        >>> h = np.array([2.0, 1.0])
        >>> state = State(h, 0.5 * h, 0 * h, extra={"surfactant": np.array([0.1, 0.0])})
        >>> list(state.fields), state.fields["surfactant"].tolist()
        (['h', 'psi', 'xi', 'surfactant'], [0.1, 0.0])
        """
        return {"h": self.h, "psi": self.psi, "xi": self.xi, **self.extra}

    @classmethod
    def from_fields(cls, fields: dict, grid: Grid | None = None, model=DEFAULT_MODEL) -> "State":
        """A State from fields by name: h, psi, xi and ``model``'s further fields.

        Parameters
        ----------
        fields : dict of str to array_like, shape (N,)
            The fields (units of their model: h_a for h, psi, xi); other names (``x``,
            the potentials, ``exchange``) are left out, and so is a further field of
            the model that ``fields`` lacks (it then starts at its ``Field.initial``).
        grid : Grid, optional
        model : str
            A registered model (default the paper's).

        Examples
        --------
        >>> h = np.array([2.0, 1.0])
        >>> state = State.from_fields({"h": h, "psi": h / 2, "xi": 0 * h, "x": h})
        >>> list(state.fields)
        ['h', 'psi', 'xi']
        """
        from ..model.spec import get_model

        names = [f.name for f in get_model(model).fields if f.name not in ("h", "psi", "xi")]
        extra = {k: fields[k] for k in names if k in fields}
        return cls(fields["h"], fields["psi"], fields["xi"], grid=grid, extra=extra)

    def check_grid(self, grid: Grid) -> None:
        """Raise ``ValueError`` unless the state has one value per node of ``grid``.

        Parameters
        ----------
        grid : Grid
            The grid the state is meant for.

        Returns
        -------
        None
            Returns nothing if ``h.size == grid.size``.

        Raises
        ------
        ValueError
            If the number of points differs from the number of nodes.

        Examples
        --------
        >>> state = osmofilm.parabolic_drop(osmofilm.uniform_grid(100.0, 1.0))
        >>> state.check_grid(osmofilm.uniform_grid(100.0, 1.0))
        >>> state.check_grid(osmofilm.uniform_grid(100.0, 2.0))
        Traceback (most recent call last):
            ...
        ValueError: initial state has 101 points but the grid has 51 nodes
        """
        if self.h.size != grid.size:
            raise ValueError(
                f"initial state has {self.h.size} points but the grid has {grid.size} nodes"
            )


def drop_radius(h0max: float, model: str = DEFAULT_MODEL) -> float:
    """Where the parabola h0max - theta_eq^2 x^2 / (4 h0max) meets the adsorption layer h = 1.

    ``2 sqrt(h0max (h0max - 1)) / theta_eq`` with theta_eq = sqrt(3/5)
    (:func:`osmofilm.model.physics.equilibrium_contact_angle`): the edge of the drop
    of :func:`parabolic_drop`, where a grid needs its fine band.

    Parameters
    ----------
    h0max : float
        Apex height (units of h_a), >= 1.
    model : str
        A registered model: its equilibrium angle (default the paper's).

    Returns
    -------
    float
        The drop radius (units of L).

    Examples
    --------
    >>> from osmofilm.model.initial import drop_radius
    >>> round(drop_radius(20.0), 2)  # active runs
    50.33
    >>> round(drop_radius(100.0), 1)  # the passive drops of Fig. 2
    256.9
    >>> round(drop_radius(20.0, model="wetting-23"), 2)  # theta_eq = 1
    38.99
    """
    theta = equilibrium_contact_angle(model)
    return 2.0 * math.sqrt(h0max * (h0max - 1.0)) / theta


def parabolic_drop(
    grid: Grid,
    params: Parameters | None = None,
    h0max: float = ACTIVE_H0MAX,
    smoothing: float = 0.2,
    model: str = DEFAULT_MODEL,
) -> State:
    """The initial drop of the SI: h0 = h0max - theta_eq^2 x^2 / (4 h0max) on the layer h = 1.

    The floor at h = 1 is smoothed over ``smoothing`` height units (a softplus) so
    that the curvature is resolved; Psi0 = phi_eq h0 and xi0 = 0.

    Precisely ``h0 = 1 + smoothing * ln(1 + exp((h0max - theta_eq^2 x^2 /
    (4 h0max) - 1) / smoothing))``; the drop meets the layer at
    :func:`drop_radius` ``(h0max)``.

    On a radial grid (``grid.geometry == 'radial'``, x the radius r) the same
    formula is the cap of revolution ``h0 = h0max - theta_eq^2 r^2 / (4 h0max)``:
    it meets the layer at the same radius with the same slope theta_eq (the
    equilibrium angle, as in planar geometry), its apex curvature is twice the
    planar one (the pressure ``theta_eq^2 / h0max`` instead of
    ``theta_eq^2 / (2 h0max)``), and its volume above the layer is
    ``pi R^2 (h0max - 1) / 2`` (units of h_a L^2) instead of ``2/3 (h0max - 1) R``
    per unit width.

    Parameters
    ----------
    grid : Grid
        Nodes x (units of L), mirror end at x = 0 (the drop's apex); on a radial
        grid the radii from the colony's centre.
    params : Parameters, optional
        Supplies phi_eq (default Parameters()).
    h0max : float
        Apex height (units of h_a), > 1.  Default 20 (the SI's active runs).
    smoothing : float
        Height range (units of h_a) over which the cap joins the layer, > 0.
        Default 0.2.
    model : str
        A registered model: its equilibrium angle theta_eq (default the paper's).

    Returns
    -------
    State
        h0, Psi0 = phi_eq h0 and xi0 = 0, each an (N,) array on the nodes of
        ``grid`` (units of h_a).

    Raises
    ------
    ValueError
        If ``h0max`` is not a finite Python number > 1 or ``smoothing`` is not
        > 0.

    Examples
    --------
    >>> from osmofilm.model.initial import drop_radius
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> drop = osmofilm.parabolic_drop(grid, osmofilm.Parameters(phi_eq=0.5), h0max=20.0)
    >>> round(float(drop.h[0]), 6), round(float(drop.h[-1]), 6)  # apex and adsorption layer
    (20.0, 1.0)
    >>> float(drop.psi[0]), float(abs(drop.xi).max())
    (10.0, 0.0)
    >>> cap = float(grid.integrate(drop.h - 1.0))  # volume above the layer, half domain
    >>> abs(cap / (2.0 / 3.0 * 19.0 * drop_radius(20.0)) - 1) < 5e-4  # that of the parabola
    True

    The cap of revolution on a radial grid (volume in h_a L^2):

    >>> disc = grid.with_geometry("radial")
    >>> colony = osmofilm.parabolic_drop(disc, h0max=20.0)
    >>> bool(np.all(colony.h == drop.h))  # the same profile, now in r
    True
    >>> paraboloid = np.pi * drop_radius(20.0) ** 2 * 19.0 / 2.0
    >>> abs(float(disc.integrate(colony.h - 1.0)) / paraboloid - 1.0) < 1e-3
    True
    """
    params = params or Parameters()
    if not (
        isinstance(h0max, numbers.Real)
        and not isinstance(h0max, (bool, np.bool_))
        and math.isfinite(h0max)
        and h0max > 1.0
    ):
        raise ValueError(
            f"h0max must be a finite number > 1 (the adsorption layer), got {_plain(h0max)}"
        )
    require_positive("smoothing", smoothing)
    theta = equilibrium_contact_angle(model)
    x = grid.nodes
    cap = h0max - theta**2 * x**2 / (4.0 * h0max) - 1.0
    h = 1.0 + smoothing * np.logaddexp(0.0, cap / smoothing)
    return State(h=h, psi=params.phi_eq * h, xi=np.zeros_like(h), grid=grid)
