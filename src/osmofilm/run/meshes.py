"""Mesh strategies: how the computational mesh follows the contact line during a run.

One small protocol, :class:`MeshStrategy`, with one class per strategy of
:class:`~osmofilm.run.config.MeshSettings`:

- :class:`FixedMesh` ('fixed'): the grid of the initial state, unchanged;
- :class:`RegridMesh` ('regrid'): a new grid centred on the front once it has left
  the band (IDA restarts on it; the state is moved conservatively);
- :class:`MovingMesh` ('moving'): nodes that move with the front
  (:class:`osmofilm.solve.mesh.MovingMesh`, ALE equations, no restarts).

The driver (:class:`osmofilm.run.driver.Run`) asks a strategy for the default
grid, for the mesh of the first state, for the moving geometry handed to the DAE,
to act between steps (:meth:`MeshStrategy.check`), and for what a checkpoint
needs to continue; it never tests which strategy it has.
"""

from __future__ import annotations

import math

import numpy as np

from ..defaults import COARSEST_FRONT_SPACING, FRONT_SPACING_SLACK
from ..model.grid import Grid, refined_grid
from ..model.initial import State, drop_radius
from ..run.config import Domain, MeshSettings
from ..run.front import front_position, front_spacing
from ..solve import mesh as moving
from ..solve.regrid import RegridPolicy, interpolate_conservative, transfer
from ..solve.stepper import SimulationError

__all__ = ["MeshStrategy", "FixedMesh", "RegridMesh", "MovingMesh", "mesh_strategy"]


class MeshStrategy:
    """The protocol of a mesh strategy (and the behaviour of a fixed grid).

    Parameters
    ----------
    settings : osmofilm.run.config.MeshSettings
        The strategy's name and the band layout.

    Attributes
    ----------
    settings : MeshSettings
        As given.
    layout : osmofilm.solve.regrid.RegridPolicy
        The band layout of ``settings`` (spacings in units of L).
    geometry : osmofilm.solve.mesh.MovingMesh or None
        What the DAE receives as its ``mesh``: the moving geometry, or None on a
        grid that is fixed between restarts.

    Examples
    --------
    >>> from osmofilm.run.config import Domain, MeshSettings
    >>> from osmofilm.run.meshes import mesh_strategy
    >>> strategy = mesh_strategy(MeshSettings("fixed"))
    >>> type(strategy).__name__, strategy.geometry
    ('FixedMesh', None)
    >>> grid = strategy.default_grid(Domain(300.0), h0max=20.0)
    >>> float(grid.nodes[-1]), grid.geometry
    (300.0, 'planar')
    """

    name = "fixed"

    def __init__(self, settings: MeshSettings):
        self.settings = settings
        # Built once: the regrid check asks for it every check_every steps.
        self.layout: RegridPolicy = settings.layout()
        self.geometry: moving.MovingMesh | None = None

    def default_grid(self, domain: Domain, h0max: float) -> Grid:
        """The grid of the default initial drop of apex ``h0max`` (units of h_a)."""
        grid = refined_grid(domain.length, centres=[drop_radius(h0max)])
        return grid.with_geometry(domain.geometry)

    def place(self, grid: Grid, state: State, t0: float, history=None) -> tuple[Grid, State]:
        """The computational mesh at ``t0`` (units of T) and ``state`` on it; a regrid
        this makes is noted in ``history`` (:class:`~osmofilm.run.history.History`)."""
        return grid, state

    def restore(self, checkpoint) -> Grid:
        """The mesh of a :class:`~osmofilm.io.checkpoint.CheckpointState` at its time."""
        return checkpoint.grid

    def check(self, run, front: float) -> None:
        """Act on the run between steps, knowing the front (units of L; NaN without a
        film).  A fixed grid does nothing."""

    def centre(self, t: float, current: float) -> float:
        """The band centre at ``t`` (units of L); ``current`` is the run's last one."""
        return current

    def motion_at(self, t: float):
        """What a checkpoint at ``t`` stores to continue the motion: (plan, cells)."""
        return None, 0

    def attrs(self) -> dict:
        """Attributes of the run that this strategy contributes (``run_*``)."""
        return {}

    def failure(self, run, error: Exception) -> SimulationError:
        """The :class:`~osmofilm.solve.stepper.SimulationError` a run raises when its
        mesh could not be laid out during a step (``error``, e.g. a
        :class:`~osmofilm.solve.mesh.BandPlacementError`)."""
        return SimulationError(str(error), status="mesh_failure", time=run.t)


class FixedMesh(MeshStrategy):
    """'fixed': the grid stays as given (the initial state's, or the default grid).

    Examples
    --------
    >>> from osmofilm.run.config import MeshSettings
    >>> from osmofilm.run.meshes import FixedMesh
    >>> FixedMesh(MeshSettings("fixed")).name
    'fixed'
    """


class RegridMesh(MeshStrategy):
    """'regrid': a new grid centred on the front once ``|front - centre|`` exceeds
    ``trigger * band``; the state moves conservatively and IDA restarts.  A given
    grid too coarse at the front is replaced at the start (:meth:`place`).

    Examples
    --------
    >>> from osmofilm.run.config import Domain, MeshSettings
    >>> from osmofilm.run.meshes import RegridMesh
    >>> strategy = RegridMesh(MeshSettings(fine_spacing=0.5))
    >>> grid = strategy.default_grid(Domain(300.0), h0max=20.0)
    >>> round(grid.min_spacing, 2), grid.settings["centres"][0] > 40
    (0.5, True)
    """

    name = "regrid"

    def default_grid(self, domain: Domain, h0max: float) -> Grid:
        grid = self.layout.grid_for(domain.length, drop_radius(h0max))
        return grid.with_geometry(domain.geometry)

    def place(self, grid: Grid, state: State, t0: float, history=None) -> tuple[Grid, State]:
        """The given grid, or, if it is coarser at the front than both the layout's
        fine spacing and :data:`~osmofilm.defaults.COARSEST_FRONT_SPACING`, the
        layout's grid around the front with the state moved onto it (the front would
        stick to the coarse cells, and regridding only follows a front that moves)."""
        front, spacing = front_spacing(grid.nodes, state.h)
        limit = max(COARSEST_FRONT_SPACING, self.layout.fine_spacing)
        if not spacing > limit * FRONT_SPACING_SLACK:  # also False without a film (NaN)
            return grid, state
        new = self.layout.grid_for(grid.length, front).with_geometry(grid.geometry)
        if history is not None:
            centres = grid.settings.get("centres")
            old = float(centres[0]) if centres else math.nan  # no band (e.g. uniform)
            history.add_regrid(t0, old, front, new.size)
        return new, transfer(grid, new, state)

    def check(self, run, front: float) -> None:
        layout = self.layout
        if not layout.needs_regrid(front, run.centre):
            return
        old = run.dae.grid
        fields = run.dae.fields(run.t, run.y)
        new = layout.grid_for(old.length, front).with_geometry(old.geometry)
        state = transfer(old, new, State.from_fields(fields, model=run.dae.model))
        exchange = None
        if run.config.output.track_exchange:
            exchange = interpolate_conservative(old, new, fields["exchange"], multiplicative=False)
        run.history.add_regrid(run.t, run.centre, float(front), new.size)
        run.start(new, state, run.t, exchange, centre=float(front))


class MovingMesh(MeshStrategy):
    """'moving': the nodes follow the front (closed-form band mapping around a
    centre c(t) that a controller replans from the measured front).

    Examples
    --------
    >>> from osmofilm.run.config import Domain, MeshSettings
    >>> from osmofilm.run.meshes import MovingMesh
    >>> strategy = MovingMesh(MeshSettings("moving"))
    >>> grid = strategy.default_grid(Domain(300.0), h0max=20.0)
    >>> from osmofilm.model.initial import parabolic_drop
    >>> placed, state = strategy.place(grid, parabolic_drop(grid), t0=0.0)
    >>> strategy.geometry is not None, placed.size == state.h.size
    (True, True)
    """

    name = "moving"

    def __init__(self, settings: MeshSettings):
        super().__init__(settings)
        hold = settings.hold
        if hold is None:  # a band that keeps pace follows the first contraction too
            hold = 0.0 if settings.plan == "power" else 0.05
        self.controller = moving.BandController(band=settings.band, hold=hold, plan=settings.plan)

    default_grid = RegridMesh.default_grid

    def _attach(
        self, length: float, geometry: str, motion, cells: int = 0, far_field: str | None = None
    ) -> None:
        layout = self.layout
        mapping = moving.BandMapping(
            length=length,
            fine_spacing=layout.fine_spacing,
            band=layout.band,
            max_spacing=layout.max_spacing,
            growth=layout.growth,
            behind_spacing=max(layout.behind_spacing, layout.max_spacing),
            far_field=far_field or self.settings.far_field,
        )
        self.geometry = moving.MovingMesh(mapping, motion, cells=cells, geometry=geometry)

    def place(self, grid: Grid, state: State, t0: float, history=None) -> tuple[Grid, State]:
        centre = float(front_position(grid.nodes, state.h))
        if not math.isfinite(centre):
            # The band's mapping needs its centre inside the domain (c = 0 cannot be
            # laid out): a state without a contact line parks the band a band
            # half-width from the axis, where a film would appear first.
            centre = min(self.layout.band, 0.25 * grid.length)
        motion = moving.BandMotion(start=t0, centre=centre)
        try:
            self._attach(grid.length, grid.geometry, motion)
            moved = self.geometry.grid(t0)
        except ValueError as exc:
            raise SimulationError(
                f"the moving mesh cannot start: its band cannot be laid out around the "
                f"front at x = {centre:.6g} of the initial state ({exc}); use "
                f"mesh='regrid', or a state whose front lies well inside [0, {grid.length:g}]",
                status="mesh_failure",
                time=t0,
                position=centre,
            ) from exc
        return moved, transfer(grid, moved, state)

    def restore(self, checkpoint) -> Grid:
        grid = checkpoint.grid
        # A checkpoint written before MeshSettings.far_field existed (0.2: 'fixed') is
        # continued on the map it was written with: the one whose nodes it holds.
        for far_field in dict.fromkeys((self.settings.far_field,) + moving.FAR_FIELDS):
            self._attach(grid.length, grid.geometry, checkpoint.motion, checkpoint.cells, far_field)
            try:
                moved = self.geometry.grid(checkpoint.time)
            except ValueError:  # no such map with these cells
                continue
            if moved.size == grid.size and np.allclose(moved.nodes, grid.nodes, rtol=0, atol=1e-9):
                break
        return moved

    def check(self, run, front: float) -> None:
        self.controller.update(self.geometry.motion, run.t, front)

    def centre(self, t: float, current: float) -> float:
        return self.geometry.motion.position(t)[0]

    def motion_at(self, t: float):
        plan = self.geometry.motion.plan_at(t)
        if plan.decay:
            # A checkpoint stores the five numbers of a constant-speed plan: re-base a
            # decaying one at t (same centre and speed there, so the same nodes).
            centre, speed = plan.position(t)
            plan = moving.BandMotion(start=t, centre=centre, speed=speed, target=speed)
        return plan, self.geometry.cells

    def attrs(self) -> dict:
        return {"run_band_replans": int(self.controller.replans)}

    def failure(self, run, error: Exception) -> SimulationError:
        if not isinstance(error, moving.BandPlacementError):
            return super().failure(run, error)
        front = run.front()
        where = f"the front is at x = {front:.6g}" if math.isfinite(front) else "no front"
        return SimulationError(
            f"the moving mesh lost the front: its band centre reached c = {error.centre:.6g} "
            f"at t = {error.time:.6g} ({where}), where its {self.geometry.cells} cells cannot "
            f"be laid out ({error.reason}); use mesh='regrid', or a state whose front "
            f"the band can follow from where it starts",
            status="mesh_failure",
            time=run.t,
            position=error.centre,
        )


_STRATEGIES = {cls.name: cls for cls in (FixedMesh, RegridMesh, MovingMesh)}


def mesh_strategy(settings: MeshSettings) -> MeshStrategy:
    """The strategy object of ``settings.strategy`` (a new one for every run).

    Examples
    --------
    >>> from osmofilm.run.config import MeshSettings
    >>> from osmofilm.run.meshes import mesh_strategy
    >>> type(mesh_strategy(MeshSettings("moving"))).__name__
    'MovingMesh'
    """
    if settings.strategy not in _STRATEGIES:  # 'auto' depends on the parameters
        raise ValueError(
            f"mesh strategy {settings.strategy!r} must be resolved first: settings.resolved(params)"
        )
    return _STRATEGIES[settings.strategy](settings)
