"""The configuration of a run: one tree of small frozen dataclasses, written in one place.

A run is the model's :class:`~osmofilm.model.parameters.Parameters` plus a
:class:`RunConfig`, whose blocks are

- :class:`Domain`: the length of [0, length] (units of L) and the geometry;
- :class:`MeshSettings`: the mesh strategy ('fixed', 'regrid' or 'moving') and the
  spacings of the refined band that follows the contact line;
- :class:`~osmofilm.solve.stepper.SolverSettings`: IDA's tolerances and options;
- :class:`StopRules`: when a run ends before its last output time;
- :class:`OutputSettings`: the output times and the optional exchange record;
- :class:`InitialDrop`: the default initial drop (or None for a state given by hand).

:func:`osmofilm.simulate <osmofilm.run.driver.simulate>`, :func:`~osmofilm.run.driver.resume`,
checkpoints, sweeps and the command line all read and write this one object.  In a
netCDF file each block is one JSON attribute ``config_<block>``;
:meth:`RunConfig.to_attrs` and :meth:`RunConfig.from_attrs` are exact inverses, so a
file's settings rebuild its run.  The defaults live here and nowhere else.
"""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .. import defaults
from ..io.results import FileVersionWarning, written_by
from ..model.parameters import require_positive
from ..solve import kernels
from ..solve.mesh import BAND_PLANS, FAR_FIELDS
from ..solve.regrid import RegridPolicy
from ..solve.stepper import SolverSettings

__all__ = [
    "Domain",
    "MeshSettings",
    "StopRules",
    "OutputSettings",
    "InitialDrop",
    "RunConfig",
    "default_times",
    "grid_nodes",
    "check_node_count",
    "check_file_parameters",
    "numerics_summary",
    "GEOMETRIES",
    "MESH_STRATEGIES",
]

#: The geometries of a domain: a planar film (x) or an axisymmetric colony (radius r).
GEOMETRIES = ("planar", "radial")
#: How the refined band follows the contact line ('auto': chosen per run, see
#: :meth:`MeshSettings.resolved`).
MESH_STRATEGIES = ("auto", "fixed", "regrid", "moving")


def _choice(name: str, value, choices) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")


@dataclass(frozen=True)
class Domain:
    """The domain [0, length] with the mirror (or axis) end at 0.

    Parameters
    ----------
    length : float
        Domain length (units of L), > 0; the paper's "L = 2000".
    geometry : {'planar', 'radial'}
        A planar film over x, or an axisymmetric colony over the radius r.

    Raises
    ------
    ValueError
        A non-positive length or an unknown geometry.

    Examples
    --------
    >>> from osmofilm.run.config import Domain
    >>> Domain(), Domain(300, "radial").geometry
    (Domain(length=2000.0, geometry='planar'), 'radial')
    >>> Domain(geometry="spherical")
    Traceback (most recent call last):
    ...
    ValueError: geometry must be one of 'planar', 'radial', got 'spherical'
    """

    length: float = defaults.DOMAIN_LENGTH
    geometry: str = "planar"

    def __post_init__(self) -> None:
        require_positive("length", self.length)
        object.__setattr__(self, "length", float(self.length))
        _choice("geometry", self.geometry, GEOMETRIES)


#: The layouts that fill a ``fine_spacing`` / ``max_spacing`` of None (MeshSettings).
_ACTIVE_LAYOUT = {"fine_spacing": defaults.FINE_SPACING, "max_spacing": defaults.MAX_SPACING}
_PASSIVE_LAYOUT = {
    "fine_spacing": defaults.PASSIVE_FINE_SPACING,
    "max_spacing": defaults.PASSIVE_MAX_SPACING,
}


@dataclass(frozen=True)
class MeshSettings:
    """The mesh strategy and the layout of the refined band around the contact line.

    Parameters
    ----------
    strategy : {'auto', 'moving', 'regrid', 'fixed'}
        'auto' (the default): 'moving' for active films (growth_rate > 0) and
        'regrid' for passive ones (:meth:`resolved`; a file records the strategy
        it was resolved to).
        'regrid': a new grid centred on the front whenever it has moved
        ``trigger * band`` (IDA restarts; the state is moved conservatively).
        'moving': the nodes move with the front (ALE form of the equations, no
        restarts, :mod:`osmofilm.solve.mesh`).  'fixed': the grid of the initial
        state stays as it is.
    fine_spacing : float or None
        Spacing in the band (units of L), > 0.  None (the default): chosen with the
        strategy by :meth:`resolved`, 0.125 for active films (their fronts within
        0.07 % of converged, ``benchmarks/convergence/REPORT.md``) and 0.25 for
        passive drops (whose contact line barely moves; 0.2's layout, which keeps
        them as fast as before).  Unresolved settings use the active value.
    band : float
        Half-width of the band (units of L), > 0.
    max_spacing : float or None
        Coarsest spacing outside the band (units of L), > 0.  None (the default):
        8 for active films and 4 for passive drops, as ``fine_spacing``.
    growth : float
        Largest ratio of neighbouring spacings outside the band.
    trigger : float
        'regrid': regrid once ``|front - centre| > trigger * band``, in (0, 1).
    check_every : int
        Internal steps between checks of the front (all strategies' stop rules too).
    behind_spacing : float
        'moving': largest spacing behind the front, inside the film (units of L).
    far_field : {'stretch', 'fixed'}
        'moving': what the far field ahead of the band does as the band moves
        (:class:`osmofilm.solve.mesh.BandMapping`).  'stretch' (the default): the
        cells ahead of the centre keep their number and the far-field spacing
        ahead changes with the length left, so nodes cross the band only at the
        rate the film interior behind gains cells (fine_spacing / behind_spacing
        of the band speed).  'fixed': ``max_spacing`` ahead at all times (the
        nodes drift backwards through the band at about fine_spacing /
        max_spacing of its speed; the map of osmofilm 0.2).
    hold : float or None
        'moving': before the band's first re-plan, the lead of the front over the
        band centre, as a fraction of ``band``, below which the band stays at rest
        (dimensionless, in [0, 0.5); :class:`osmofilm.solve.mesh.BandController`).
        None (the default): 0 with ``plan='power'`` (the band follows the first
        contraction of the drop), 0.05 with ``plan='constant'``.
    plan : {'power', 'constant'}
        'moving': the speed plan of the band centre.  'power' (the default): the
        band keeps pace with the front, its speed decaying like the power of the
        time fitted to the measured front, re-planned when the front would drift
        ``pace * band`` from the band over a fifth of the elapsed time; offsets are
        made up slowly.  'constant': piecewise-constant speeds that re-centre the
        front once it is, or would be, ``tolerance * band`` off (the controller
        before the power plan).

    Raises
    ------
    ValueError
        An unknown strategy, or a layout :class:`~osmofilm.solve.regrid.RegridPolicy`
        rejects (non-positive spacings, ``trigger * band`` below 4 fine spacings, ...).

    Examples
    --------
    >>> from osmofilm.run.config import MeshSettings
    >>> mesh = MeshSettings("moving", fine_spacing=0.125)
    >>> mesh.strategy, mesh.policy().fine_spacing, MeshSettings("fixed").policy()
    ('moving', 0.125, None)
    >>> MeshSettings(band=0.8)
    Traceback (most recent call last):
    ...
    ValueError: trigger * band (0.4) must exceed 4 fine spacings (0.5)
    """

    strategy: str = defaults.MESH_STRATEGY
    fine_spacing: float | None = None
    band: float = RegridPolicy.band
    max_spacing: float | None = None
    growth: float = RegridPolicy.growth
    trigger: float = RegridPolicy.trigger
    check_every: int = RegridPolicy.check_every
    behind_spacing: float = RegridPolicy.behind_spacing
    far_field: str = "stretch"
    hold: float | None = None
    plan: str = "power"

    def __post_init__(self) -> None:
        _choice("strategy", self.strategy, MESH_STRATEGIES)
        _choice("far_field", self.far_field, FAR_FIELDS)
        _choice("plan", self.plan, BAND_PLANS)
        if self.hold is not None and not (
            isinstance(self.hold, (int, float)) and 0.0 <= self.hold < 0.5
        ):
            raise ValueError(f"hold must be in [0, 0.5), got {self.hold!r}")
        self.layout()  # the layout's own checks, with its messages

    def layout(self) -> RegridPolicy:
        """The band layout (also that of the moving mesh and of the fixed default grid);
        a ``fine_spacing`` or ``max_spacing`` left None takes the active films' value."""
        values = {f.name: getattr(self, f.name) for f in fields(RegridPolicy)}
        for name, value in _ACTIVE_LAYOUT.items():
            if values[name] is None:
                values[name] = value
        return RegridPolicy(**values)

    def resolved(self, params, jacobian: str = "band") -> MeshSettings:
        """These settings with 'auto' replaced by the strategy it stands for, and a
        ``fine_spacing`` or ``max_spacing`` left None by the film's layout: 0.125 and 8
        for an active film, 0.25 and 4 for a passive drop.

        'moving' for an active film (``params.growth_rate > 0``) with the banded
        Jacobian: its front travels, and the moving mesh follows it in 7-14x fewer
        steps than regridding (the arrest and headline runs, BENCHMARKS.md).
        'regrid' otherwise: a passive drop barely moves, so regridding seldom
        restarts and its steps are cheaper (the
        moving mesh took 1.7-2.5x the wall time on passive drops), and the analytic
        ('sparse') Jacobian is written for fixed grids.  Other strategies are
        returned unchanged.

        >>> from osmofilm.run.config import MeshSettings
        >>> active = osmofilm.Parameters(growth_rate=5.3e-6)
        >>> MeshSettings().resolved(active).strategy, MeshSettings().resolved(
        ...     osmofilm.Parameters()).strategy
        ('moving', 'regrid')
        >>> MeshSettings("regrid").resolved(active).strategy
        'regrid'
        >>> passive = MeshSettings().resolved(osmofilm.Parameters())
        >>> passive.fine_spacing, passive.max_spacing, MeshSettings().resolved(active).fine_spacing
        (0.25, 4.0, 0.125)
        """
        layout = _ACTIVE_LAYOUT if params.growth_rate > 0 else _PASSIVE_LAYOUT
        filled = {k: v for k, v in layout.items() if getattr(self, k) is None}
        if self.strategy == "auto":
            active = params.growth_rate > 0 and jacobian == "band"
            filled["strategy"] = "moving" if active else "regrid"
        return replace(self, **filled) if filled else self

    def policy(self) -> RegridPolicy | None:
        """The layout of a band that follows the front; None on a fixed grid."""
        return None if self.strategy == "fixed" else self.layout()


def grid_nodes(length: float, layout, centre: float | None = None) -> int:
    """About how many nodes the band ``layout`` lays out on [0, length], without
    building the grid.

    The integral of 1/spacing of :func:`~osmofilm.model.grid.refined_grid` with one
    band: ``2 band / fine_spacing`` in the band, the graded cells beside it and
    ``length / max_spacing`` in the far field.  The moving mesh lays out no more
    (its film interior is coarser).

    Parameters
    ----------
    length : float
        Domain length (units of L).
    layout : osmofilm.solve.regrid.RegridPolicy or MeshSettings
        The band layout (``fine_spacing``, ``band``, ``max_spacing``, ``growth``).
    centre : float, optional
        Band centre (units of L); default ``band`` (the count hardly depends on it).

    Returns
    -------
    int
        The estimated node count.

    Examples
    --------
    >>> from osmofilm.run.config import MeshSettings, grid_nodes
    >>> layout = MeshSettings().layout()
    >>> estimate = grid_nodes(2000.0, layout, centre=50.0)
    >>> actual = layout.grid_for(2000.0, 50.0).size
    >>> abs(estimate - actual) <= 2
    True
    >>> grid_nodes(1e12, layout) > 1e11
    True
    """
    if isinstance(layout, MeshSettings):
        layout = layout.layout()
    fine, band = float(layout.fine_spacing), float(layout.band)
    coarse, rate = float(layout.max_spacing), float(layout.growth) - 1.0
    length = float(length)
    centre = band if centre is None else float(centre)
    lo, hi = min(max(0.0, centre - band), length), min(max(0.0, centre + band), length)
    ramp = (coarse - fine) / rate  # distance over which the spacing grows to max_spacing

    def beside(distance: float) -> float:
        graded = min(distance, ramp)
        count = math.log((fine + rate * graded) / fine) / rate
        return count + max(distance - ramp, 0.0) / coarse

    return int(round((hi - lo) / fine + beside(lo) + beside(length - hi))) + 1


def check_node_count(length: float, layout, centre: float | None = None) -> int:
    """The node count of :func:`grid_nodes`, or a ValueError above
    :data:`osmofilm.defaults.MAX_NODES`.

    A grid that large does not fit in memory (or would take years): the run is
    refused before anything is allocated, with the count and the limit.

    Parameters
    ----------
    length, layout, centre :
        As for :func:`grid_nodes`.

    Returns
    -------
    int
        The estimated node count.

    Raises
    ------
    ValueError
        The count exceeds ``osmofilm.defaults.MAX_NODES`` (the message names the
        layout, the count and the limit).

    Examples
    --------
    >>> from osmofilm.run.config import MeshSettings, check_node_count
    >>> check_node_count(2000.0, MeshSettings().layout()) < 2000
    True
    >>> check_node_count(2000.0, MeshSettings(fine_spacing=1e-9).layout())
    Traceback (most recent call last):
    ...
    ValueError: fine_spacing = 1e-09, ... would give a grid of about 6e+10 nodes, more than ...
    """
    if isinstance(layout, MeshSettings):
        layout = layout.layout()
    count = grid_nodes(length, layout, centre)
    if count > defaults.MAX_NODES:
        raise ValueError(
            f"fine_spacing = {layout.fine_spacing:g}, band = {layout.band:g} and max_spacing "
            f"= {layout.max_spacing:g} on a domain of length {length:g} would give a grid of "
            f"about {count:.2g} nodes, more than the limit of {defaults.MAX_NODES:,} "
            "(osmofilm.defaults.MAX_NODES): use a coarser spacing or a shorter domain"
        )
    return count


@dataclass(frozen=True)
class StopRules:
    """When a run ends before its last output time.

    Parameters
    ----------
    front_distance : float or None
        Stop (status 'front_reached_end') once the front is this close to the far
        end of the domain (units of L), >= 0; None: never.
    when_arrested : bool
        Stop (status 'arrested') at an output time where the front has been
        stationary to ``arrest_tolerance`` over the last 2/3 of the elapsed time
        (:func:`osmofilm.run.front.stationary_front`; never before t = 1e6).
    arrest_tolerance : float
        Relative tolerance of that test, > 0.

    Examples
    --------
    >>> from osmofilm.run.config import StopRules
    >>> StopRules().front_distance, StopRules(None, when_arrested=True).when_arrested
    (50.0, True)
    >>> StopRules(front_distance=-1)
    Traceback (most recent call last):
    ...
    ValueError: front_distance must be >= 0 and finite or None, got -1
    """

    front_distance: float | None = defaults.STOP_DISTANCE
    when_arrested: bool = False
    arrest_tolerance: float = 1e-3

    def __post_init__(self) -> None:
        d = self.front_distance
        if d is not None and not (
            isinstance(d, (int, float)) and math.isfinite(d) and d >= 0 and d is not True
        ):
            raise ValueError(f"front_distance must be >= 0 and finite or None, got {d!r}")
        if not isinstance(self.when_arrested, bool):
            raise ValueError(f"when_arrested must be True or False, got {self.when_arrested!r}")
        require_positive("arrest_tolerance", self.arrest_tolerance)
        if d is not None:
            object.__setattr__(self, "front_distance", float(d))


def default_times(t_end: float, count: int = 60) -> np.ndarray:
    """The default output times of a run to ``t_end``.

    0, then ``count`` log-spaced times from min(1, t_end/1e6) to t_end merged with
    ``count // 2`` evenly spaced ones (late times need even sampling to fit speeds).
    Times closer than 1e-3 (relative) to the previous one are dropped, and the
    last time is exactly ``t_end``.

    Parameters
    ----------
    t_end : float
        Final time (units of T), > 0.
    count : int
        Number of log-spaced times; ``count // 2`` evenly spaced ones are added.

    Returns
    -------
    numpy.ndarray, shape (K,)
        Strictly increasing times (units of T) from 0 to ``t_end``, with
        K <= 1 + count + count // 2 (91 for the default ``count = 60``, fewer
        where the two sets share values).

    Examples
    --------
    >>> from osmofilm.run.config import default_times
    >>> t = default_times(1e3, count=8)
    >>> t.size, float(t[0]), float(t[-1])
    (12, 0.0, 1000.0)
    >>> np.round(t[-4:], 1)  # the evenly spaced late samples
    array([ 250.,  500.,  750., 1000.])
    """
    start = min(1.0, t_end * 1e-6)
    log = np.geomspace(start, t_end, count)
    even = np.linspace(0.0, t_end, count // 2 + 1)[1:]
    merged = np.unique(np.concatenate([log, even]))
    # Drop near-duplicates that would force needlessly tiny steps.
    keep = np.concatenate([[True], np.diff(merged) > 1e-3 * merged[1:]])
    merged = merged[keep]
    merged[-1] = t_end
    return np.concatenate([[0.0], merged])


def _validated_times(t_end, times) -> tuple[float, ...]:
    if times is None:
        raise ValueError("times must be given")
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size == 0:
        raise ValueError(f"times must be a non-empty 1-D sequence, got shape {times.shape}")
    if not np.all(np.isfinite(times)):
        raise ValueError("times must be finite")
    if np.any(times < 0):
        raise ValueError(f"times must be >= 0, got min {times.min()!r}")
    if np.any(np.diff(times) <= 0):
        i = int(np.argmax(np.diff(times) <= 0))
        raise ValueError(
            f"times must be strictly increasing; times[{i}] = {times[i]!r} >= "
            f"times[{i + 1}] = {times[i + 1]!r}"
        )
    if t_end is not None and times[-1] > t_end * (1 + 1e-12):
        raise ValueError(f"times must not exceed t_end = {t_end!r}, got {times[-1]!r}")
    if times[0] > 0:
        times = np.concatenate([[0.0], times])
    return tuple(float(t) for t in times)


@dataclass(frozen=True)
class OutputSettings:
    """Output times and optional records of a run.

    Parameters
    ----------
    times : tuple of float, optional
        Output times (units of T), strictly increasing from 0; the last is the
        run's end.  None until a run is asked for a ``t_end``
        (:meth:`RunConfig.until`).
    count : int
        Number of log-spaced times of :func:`default_times` (used when no times
        are given), >= 1.
    track_exchange : bool
        Integrate the cumulative osmotic exchange per node (variables
        ``exchange``, ``exchanged_volume``), for budget checks.

    Examples
    --------
    >>> from osmofilm.run.config import OutputSettings
    >>> OutputSettings(times=[10.0, 100.0]).times
    (0.0, 10.0, 100.0)
    """

    times: tuple[float, ...] | None = None
    count: int = 60
    track_exchange: bool = False

    def __post_init__(self) -> None:
        if self.times is not None:
            object.__setattr__(self, "times", _validated_times(None, self.times))
        if not (isinstance(self.count, int) and not isinstance(self.count, bool)) or self.count < 1:
            raise ValueError(f"count must be an int >= 1, got {self.count!r}")
        if not isinstance(self.track_exchange, bool):
            raise ValueError(f"track_exchange must be True or False, got {self.track_exchange!r}")


@dataclass(frozen=True)
class InitialDrop:
    """The default initial state: a parabolic drop of apex height ``h0max`` at x = 0.

    Parameters
    ----------
    h0max : float
        Apex height (units of h_a), > 1 (above the precursor); the paper's 20.

    Examples
    --------
    >>> from osmofilm.run.config import InitialDrop
    >>> InitialDrop().h0max
    20.0
    """

    h0max: float = defaults.ACTIVE_H0MAX

    def __post_init__(self) -> None:
        require_positive("h0max", self.h0max)
        if not self.h0max > 1.0:
            raise ValueError(f"h0max must exceed the precursor height 1, got {self.h0max!r}")
        object.__setattr__(self, "h0max", float(self.h0max))


#: The JSON blocks of a configuration, by attribute name.
_BLOCKS = {
    "domain": Domain,
    "mesh": MeshSettings,
    "solver": SolverSettings,
    "stop": StopRules,
    "output": OutputSettings,
    "initial": InitialDrop,
}


@dataclass(frozen=True)
class RunConfig:
    """Everything about a run besides the model parameters and the initial state.

    Parameters
    ----------
    domain : Domain
    mesh : MeshSettings
    solver : osmofilm.solve.stepper.SolverSettings
    stop : StopRules
    output : OutputSettings
    initial : InitialDrop or None
        The default initial drop; None when the initial state was given by hand
        (a file then holds it as its first output).

    Examples
    --------
    The defaults, a copy to another end time, and the round trip through the
    attributes of a netCDF file:

    >>> from osmofilm.run.config import MeshSettings, RunConfig
    >>> config = RunConfig(mesh=MeshSettings("moving")).until(1e3)
    >>> config.t_end, config.mesh.strategy, len(config.output.times)
    (1000.0, 'moving', 90)
    >>> attrs = config.to_attrs()
    >>> sorted(attrs)  # doctest: +NORMALIZE_WHITESPACE
    ['config_domain', 'config_initial', 'config_mesh', 'config_output', 'config_solver',
     'config_stop']
    >>> attrs["config_domain"]
    '{"length": 2000.0, "geometry": "planar"}'
    >>> RunConfig.from_attrs(attrs) == config
    True
    """

    domain: Domain = field(default_factory=Domain)
    mesh: MeshSettings = field(default_factory=MeshSettings)
    solver: SolverSettings = field(default_factory=SolverSettings)
    stop: StopRules = field(default_factory=StopRules)
    output: OutputSettings = field(default_factory=OutputSettings)
    initial: InitialDrop | None = field(default_factory=InitialDrop)

    def __post_init__(self) -> None:
        for name, kind in _BLOCKS.items():
            value = getattr(self, name)
            if value is None and name == "initial":
                continue
            if not isinstance(value, kind):
                raise ValueError(
                    f"{name} must be an osmofilm {kind.__name__}, got {type(value).__name__}"
                )

    # -- derived ------------------------------------------------------------------
    @property
    def times(self) -> np.ndarray:
        """The output times (units of T), shape (K,); ValueError before :meth:`until`."""
        if self.output.times is None:
            raise ValueError("the configuration has no output times yet: use config.until(t_end)")
        return np.asarray(self.output.times)

    @property
    def t_end(self) -> float:
        """The last output time (units of T)."""
        return float(self.times[-1])

    def until(self, t_end: float, times=None) -> RunConfig:
        """A copy that runs to ``t_end`` (units of T), with ``times`` as its output
        times or :func:`default_times` (``output.count``) when None."""
        try:
            t_end = float(t_end)
        except (TypeError, ValueError):
            raise ValueError(f"t_end must be a number > 0, got {t_end!r}") from None
        if not (math.isfinite(t_end) and t_end > 0):
            raise ValueError(f"t_end must be > 0 and finite, got {t_end!r}")
        if times is None:
            resolved = tuple(float(t) for t in default_times(t_end, self.output.count))
        else:
            resolved = _validated_times(t_end, times)
        return replace(self, output=replace(self.output, times=resolved))

    def replace(self, **blocks) -> RunConfig:
        """A copy with some blocks replaced (``config.replace(mesh=MeshSettings(...))``)."""
        unknown = sorted(set(blocks) - set(_BLOCKS))
        if unknown:
            raise ValueError(
                f"RunConfig has no block {unknown[0]!r} (blocks: {', '.join(_BLOCKS)})"
            )
        return replace(self, **blocks)

    # -- files ----------------------------------------------------------------------
    def to_attrs(self) -> dict[str, str]:
        """One JSON attribute ``config_<block>`` per block (``config_initial`` is
        ``null`` for a state given by hand)."""
        out = {}
        for name in _BLOCKS:
            value = getattr(self, name)
            out[f"config_{name}"] = json.dumps(None if value is None else dataclasses.asdict(value))
        return out

    @classmethod
    def from_attrs(cls, attrs, source=None) -> RunConfig:
        """The inverse of :meth:`to_attrs` (``attrs``: a mapping such as ``ds.attrs``).

        A run asked for with ``residual='numba'`` continues with 'auto' where numba is
        not installed (the residuals agree to round-off), so a file never becomes
        unusable on another machine.  A file of another osmofilm version is read as
        far as this version understands it: a setting this version does not know (a
        newer version wrote it) is ignored with a
        :class:`~osmofilm.io.results.FileVersionWarning` naming it, one it lacks (an
        older version wrote it) takes its default.

        Parameters
        ----------
        attrs : mapping
            The attributes (``config_<block>`` JSON strings).
        source : str or path, optional
            The file they come from, named in warnings and errors.

        Raises
        ------
        ValueError
            A ``config_*`` attribute is missing or is not a JSON object (the message
            names it and the version that wrote the file), or a setting is invalid.

        Examples
        --------
        >>> import json, warnings
        >>> from osmofilm.run.config import RunConfig
        >>> attrs = RunConfig().until(10.0).to_attrs()
        >>> attrs["config_mesh"] = json.dumps({**json.loads(attrs["config_mesh"]), "spin": 1})
        >>> with warnings.catch_warnings(record=True) as caught:
        ...     warnings.simplefilter("always")
        ...     config = RunConfig.from_attrs(attrs, source="new.nc")
        >>> config.mesh == RunConfig().mesh
        True
        >>> print(caught[0].message)  # doctest: +ELLIPSIS
        new.nc (written by osmofilm unknown; ...): unknown setting 'spin' of config_mesh, ignored
        >>> del attrs["config_mesh"]
        >>> RunConfig.from_attrs(attrs, source="old.nc")
        Traceback (most recent call last):
        ...
        ValueError: old.nc has no attribute 'config_mesh' (written by osmofilm unknown; ...): ...
        """
        where = "the configuration" if source is None else str(source)
        missing = [f"config_{name}" for name in _BLOCKS if f"config_{name}" not in attrs]
        if missing:
            raise ValueError(
                f"{where} has no attribute {', '.join(map(repr, missing))} "
                f"({written_by(attrs)}): the file is incomplete, or not a run's result"
            )
        extra = sorted(
            k for k in attrs if k.startswith("config_") and k[len("config_") :] not in _BLOCKS
        )
        if extra:
            warnings.warn(
                f"{where} ({written_by(attrs)}): unknown configuration block "
                f"{', '.join(map(repr, extra))}, ignored",
                FileVersionWarning,
                stacklevel=2,
            )
        blocks = {}
        for name, kind in _BLOCKS.items():
            try:
                value = json.loads(attrs[f"config_{name}"])
            except (TypeError, ValueError):
                value = ...
            if value is None and name == "initial":
                blocks[name] = None
                continue
            if not isinstance(value, dict):
                raise ValueError(
                    f"{where}: attribute 'config_{name}' is not a JSON object of settings "
                    f"({written_by(attrs)}): {attrs[f'config_{name}']!r}"
                )
            known = {f.name for f in fields(kind)}
            unknown = sorted(set(value) - known)
            if unknown:
                warnings.warn(
                    f"{where} ({written_by(attrs)}): unknown setting "
                    f"{', '.join(map(repr, unknown))} of config_{name}, ignored",
                    FileVersionWarning,
                    stacklevel=2,
                )
                value = {k: v for k, v in value.items() if k in known}
            if name == "output" and value.get("times") is not None:
                value["times"] = tuple(value["times"])
            if name == "solver":
                value["residual"] = _resumable_residual(value.get("residual", "auto"))
                # files from before atol_substrate ran with atol on xi too: continue so
                if "atol" in value:
                    value.setdefault("atol_substrate", value["atol"])
            blocks[name] = kind(**value)
        return cls(**blocks)

    @classmethod
    def from_dataset(cls, ds, source=None) -> RunConfig:
        """The configuration stored in a result file (an :class:`xarray.Dataset`):
        :meth:`from_attrs`, or, in files written before the ``config_*``
        attributes, the flattened ``solver_*``, ``regrid_*`` and ``run_*`` ones
        (``source``, the file, is named in warnings and errors).

        Examples
        --------
        >>> ds = osmofilm.simulate(osmofilm.Parameters(), t_end=10.0, domain=osmofilm.Domain(300),
        ...                        mesh="moving")
        >>> config = osmofilm.RunConfig.from_dataset(ds)
        >>> config.mesh.strategy, config.domain.length, config.t_end
        ('moving', 300.0, 10.0)
        """
        if any(k.startswith("config_") for k in ds.attrs):
            return cls.from_attrs(ds.attrs, source)
        try:
            return _legacy_config(ds)
        except KeyError as exc:
            where = "the dataset" if source is None else str(source)
            raise ValueError(
                f"{where} has no configuration: neither 'config_*' attributes nor the "
                f"{exc.args[0]!r} of a file of osmofilm 0.2 ({written_by(ds.attrs)})"
            ) from None


def check_file_parameters(attrs, source=None) -> list[str]:
    """Warn about parameters in a file's attributes that this osmofilm version does
    not know (``param_<name>`` written by a newer version); they are ignored.

    Parameters
    ----------
    attrs : mapping
        The file's global attributes.
    source : str or path, optional
        The file, named in the warning.

    Returns
    -------
    list of str
        The unknown parameter names (a :class:`~osmofilm.io.results.FileVersionWarning`
        was issued if any).

    Examples
    --------
    >>> import warnings
    >>> from osmofilm.run.config import check_file_parameters
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     check_file_parameters({"param_softness": 1e4, "param_spin": 2.0}, "new.nc")
    ['spin']
    """
    from ..model.spec import DEFAULT_MODEL, available_models, model_parameters

    model = str(attrs.get("model", DEFAULT_MODEL))
    known = model_parameters(model if model in available_models() else DEFAULT_MODEL).names()
    unknown = sorted(
        k[len("param_") :]
        for k in attrs
        if k.startswith("param_") and k[len("param_") :] not in known
    )
    if unknown:
        where = "the dataset" if source is None else str(source)
        warnings.warn(
            f"{where} ({written_by(attrs)}): unknown parameter "
            f"{', '.join(map(repr, unknown))}, ignored",
            FileVersionWarning,
            stacklevel=2,
        )
    return unknown


def _legacy_config(ds) -> RunConfig:
    """The configuration of a file written before the ``config_*`` attributes
    (0.2 and earlier: flattened ``solver_*``, ``regrid_*`` and ``run_*`` blocks)."""
    a = ds.attrs
    solver = SolverSettings(
        rtol=float(a["solver_rtol"]),
        atol=float(a["solver_atol"]),
        atol_potentials=float(a["solver_atol_potentials"]),
        atol_substrate=float(a["solver_atol"]),  # 0.2 had one atol for h, Psi and xi
        jacobian=str(a["solver_jacobian"]),
        residual=_resumable_residual(str(a.get("solver_residual", "auto"))),
        max_step=float(a["solver_max_step"]),
        stall_steps=int(a["solver_stall_steps"]),
        stall_fraction=float(a["solver_stall_fraction"]),
    )
    kinds = {f.name: f.type for f in fields(MeshSettings)}
    if "regrid_band" in a:
        layout = {
            k: (int if kinds[k] == "int" else float)(a[f"regrid_{k}"])
            for k in kinds
            if k != "strategy" and f"regrid_{k}" in a
        }
        strategy = str(a.get("run_mesh", "regrid"))
    else:
        layout, strategy = {}, "fixed"
    stop = float(a["run_stop_distance"])
    times = tuple(float(t) for t in ds["requested_time"].values)
    return RunConfig(
        domain=Domain(float(ds["x"].values[-1]), str(a.get("grid_geometry", "planar"))),
        # 0.2's moving mesh: the fixed far-field map, the constant-speed plan, no hold
        # (so a resume continues with the numerics the file was made with).
        mesh=MeshSettings(
            strategy=strategy, far_field="fixed", hold=0.0, plan="constant", **layout
        ),
        solver=solver,
        stop=StopRules(
            front_distance=None if stop < 0 else stop,
            when_arrested=bool(a["run_stop_when_arrested"]),
            arrest_tolerance=float(a["run_arrest_tolerance"]),
        ),
        output=OutputSettings(times=times, track_exchange=bool(a["run_track_exchange"])),
        initial=None,
    )


def _resumable_residual(requested: str) -> str:
    """The residual backend a resumed run uses: the original request, except that a
    run asked for numba continues with numpy where numba is missing (the two agree
    to round-off, so a checkpoint never becomes unusable on another machine)."""
    return "auto" if requested == "numba" and not kernels.numba_available() else requested


def numerics_summary(t_end: float, config) -> str:
    """One line on the numerics of a run configuration: t_end, mesh and tolerances.

    Parameters
    ----------
    t_end : float
        The runs' last output time (units of T).
    config : osmofilm.RunConfig
        Their configuration (a sweep's settings' or a file's).

    Examples
    --------
    >>> from osmofilm.run.config import numerics_summary
    >>> numerics_summary(1e9, osmofilm.RunConfig())
    't_end 1e+09, mesh auto (fine spacing 0.125 active / 0.25 passive), rtol 1e-06, atol 1e-06'
    """
    mesh, solver = config.mesh, config.solver
    if mesh.strategy == "fixed":
        layout = "the initial grid"
    elif mesh.fine_spacing is None:
        layout = "fine spacing 0.125 active / 0.25 passive"
    else:
        layout = f"fine spacing {mesh.fine_spacing:g}"
    return (
        f"t_end {t_end:g}, mesh {mesh.strategy} ({layout}), "
        f"rtol {solver.rtol:g}, atol {solver.atol:g}"
    )
