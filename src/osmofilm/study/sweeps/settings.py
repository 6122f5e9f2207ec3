"""The run settings every point of a sweep shares (:class:`SweepSettings`)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ...defaults import ACTIVE_H0MAX, DOMAIN_LENGTH, FINE_SPACING
from ...model.parameters import require_positive
from ...solve.kernels import resolve_backend
from ...solve.regrid import RegridPolicy
from ...solve.stepper import SolverSettings

__all__ = ["SweepSettings"]


@dataclass(frozen=True)
class SweepSettings:
    """Run settings shared by all points of a sweep.

    Attributes
    ----------
    t_end : float
        Final time of each run (units of T).
    length, h0max, fine_spacing, rtol, atol :
        As in :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` /
        :func:`osmofilm.parabolic_drop <osmofilm.model.initial.parabolic_drop>`: domain length
        (units of L), apex height of the initial drop (units of h_a, > 1), spacing at the
        front (units of L), IDA tolerances.
    stop_when_arrested : bool
        Stop arrested runs early (saves most of the time of a phase diagram).
    outputs : int
        The ``count`` of :func:`osmofilm.run.driver.default_times` (>= 4): each run
        samples at most 1 + outputs + outputs // 2 times (91 for the default 60).
    profile_spacing : float
        Spacing of the common x grid of the final profiles kept in the result
        (units of L).
    solver : SolverSettings, optional
        IDA settings of every point (residual backend, Jacobian, tolerances),
        passed as ``simulate(settings=...)``; default
        ``SolverSettings(rtol=rtol, atol=atol, atol_potentials=1e4 * atol)``.  When
        given, its tolerances replace ``rtol`` and ``atol``.
    regrid : RegridPolicy, optional
        How the fine band follows the front, passed as ``simulate(regrid=...)``;
        default ``RegridPolicy(fine_spacing=fine_spacing)``.  When given, its
        ``fine_spacing`` replaces ``fine_spacing``.
    mesh : {'regrid', 'moving'}
        How the band follows the front, passed as ``simulate(mesh=...)``.

    Every setting is part of the key of a point in the store
    (:func:`~osmofilm.study.sweeps.store.point_name`).

    Raises
    ------
    ValueError
        A non-positive length, time, spacing or tolerance, ``outputs`` < 4,
        ``h0max`` <= 1, an unknown ``mesh``, or ``solver`` / ``regrid`` of the
        wrong type.

    Examples
    --------
    >>> import osmofilm
    >>> quick = osmofilm.SweepSettings(t_end=1e3, length=300, outputs=8,
    ...                                stop_when_arrested=False)
    >>> quick.solver_settings().atol_potentials
    0.0001
    >>> quick.regrid_policy().fine_spacing
    0.25
    >>> osmofilm.SweepSettings(**quick.as_dict()) == quick
    True
    >>> coarse = osmofilm.SweepSettings(regrid=osmofilm.RegridPolicy(fine_spacing=0.5))
    >>> coarse.fine_spacing  # the policy's spacing wins
    0.5
    """

    t_end: float = 4e7
    length: float = DOMAIN_LENGTH
    h0max: float = ACTIVE_H0MAX
    fine_spacing: float = FINE_SPACING
    rtol: float = 1e-6
    atol: float = 1e-8
    stop_when_arrested: bool = True
    outputs: int = 60
    profile_spacing: float = 1.0
    solver: SolverSettings | None = None
    regrid: RegridPolicy | None = None
    mesh: str = "regrid"

    def __post_init__(self) -> None:
        if isinstance(self.solver, dict):  # from as_dict(), e.g. in a worker
            object.__setattr__(self, "solver", SolverSettings(**self.solver))
        if isinstance(self.regrid, dict):
            object.__setattr__(self, "regrid", RegridPolicy(**self.regrid))
        if self.solver is not None:
            if not isinstance(self.solver, SolverSettings):
                raise ValueError(
                    f"solver must be an osmofilm.SolverSettings, got {type(self.solver).__name__}"
                )
            object.__setattr__(self, "rtol", self.solver.rtol)
            object.__setattr__(self, "atol", self.solver.atol)
        if self.regrid is not None:
            if not isinstance(self.regrid, RegridPolicy):
                raise ValueError(
                    f"regrid must be an osmofilm.RegridPolicy, got {type(self.regrid).__name__}"
                )
            object.__setattr__(self, "fine_spacing", self.regrid.fine_spacing)
        for name in ("t_end", "length", "h0max", "fine_spacing", "rtol", "atol", "profile_spacing"):
            require_positive(name, getattr(self, name))
        if not (isinstance(self.outputs, int) and self.outputs >= 4):
            raise ValueError(f"outputs must be an int >= 4, got {self.outputs!r}")
        if self.mesh not in ("regrid", "moving"):
            raise ValueError(f"mesh must be 'regrid' or 'moving', got {self.mesh!r}")
        if self.h0max <= 1:
            raise ValueError(f"h0max must be > 1 (the adsorption layer), got {self.h0max!r}")

    def solver_settings(self) -> SolverSettings:
        """The IDA settings every point runs with."""
        return self.solver or SolverSettings(
            rtol=self.rtol, atol=self.atol, atol_potentials=1e4 * self.atol
        )

    def regrid_policy(self) -> RegridPolicy:
        """The regrid policy every point runs with."""
        return self.regrid or RegridPolicy(fine_spacing=self.fine_spacing)

    def as_dict(self) -> dict:
        """All settings as plain values (``solver`` and ``regrid`` as dicts or None);
        ``SweepSettings(**settings.as_dict())`` rebuilds it."""

        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["solver"] = dataclasses.asdict(self.solver) if self.solver is not None else None
        out["regrid"] = self.regrid.as_dict() if self.regrid is not None else None
        return out

    def effective(self) -> dict:
        """Every setting that changes results, with the solver and regrid policy
        actually used and the residual backend it resolves to on this machine."""

        out = self.as_dict()
        solver = self.solver_settings()
        out["solver"] = dataclasses.asdict(solver)
        out["solver"]["residual_backend"] = resolve_backend(solver.residual)
        out["regrid"] = self.regrid_policy().as_dict()
        return out
