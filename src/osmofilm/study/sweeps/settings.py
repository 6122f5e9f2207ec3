"""The run settings every point of a sweep shares (:class:`SweepSettings`)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace

from ...model.parameters import require_positive
from ...model.spec import DEFAULT_MODEL, model_parameters
from ...run.config import RunConfig, StopRules, default_times
from ...solve.kernels import resolve_backend

__all__ = ["SweepSettings"]


def _sweep_config() -> RunConfig:
    # Arrested points stop early: that saves most of the time of a phase diagram.
    return RunConfig(stop=StopRules(when_arrested=True))


@dataclass(frozen=True)
class SweepSettings:
    """Run settings shared by all points of a sweep.

    Every setting is part of the key of a point in the store
    (:func:`~osmofilm.study.sweeps.store.point_name`).

    Parameters
    ----------
    t_end : float
        Final time of each run (units of T), > 0.
    config : osmofilm.run.config.RunConfig
        The configuration of every point (domain, mesh, solver, stop rules, the
        output ``count``, the initial drop); default ``RunConfig`` with
        ``StopRules(when_arrested=True)``.  Its output times are the default
        ones to ``t_end`` (:func:`~osmofilm.run.config.default_times`).
    profile_spacing : float
        Spacing of the common x grid of the final profiles kept in the result
        (units of L), > 0.
    verdict : bool
        Class each point by :func:`osmofilm.verdict <osmofilm.study.analysis.verdict>`
        (time stepping, then the steady solvers from the run's last state, with the
        evidence kept) instead of :func:`~osmofilm.study.analysis.classify` alone.
        Default False; part of the key only when True (the keys of sweeps without
        it are those of earlier versions).
    model : str
        The model every point runs (:func:`osmofilm.model.spec.available_models`;
        default ``"paper"``); part of the key only when it is another (the keys of the
        paper's sweeps are those of earlier versions).

    Raises
    ------
    ValueError
        A non-positive ``t_end`` or ``profile_spacing``, a ``config`` that is not a
        RunConfig, or one without the default initial drop (sweeps start every point
        from it).

    Examples
    --------
    >>> quick = osmofilm.SweepSettings(
    ...     t_end=1e3,
    ...     config=osmofilm.RunConfig(domain=osmofilm.Domain(300.0),
    ...                               output=osmofilm.OutputSettings(count=8)))
    >>> quick.length, quick.outputs, quick.config.stop.when_arrested
    (300.0, 8, False)
    >>> osmofilm.SweepSettings.from_dict(quick.as_dict()) == quick
    True
    >>> osmofilm.SweepSettings().config.stop.when_arrested  # the sweep's default
    True
    """

    t_end: float = 4e7
    config: RunConfig = field(default_factory=_sweep_config)
    profile_spacing: float = 1.0
    verdict: bool = False
    model: str = DEFAULT_MODEL

    def __post_init__(self) -> None:
        model_parameters(self.model)  # ValueError naming the models
        require_positive("t_end", self.t_end)
        require_positive("profile_spacing", self.profile_spacing)
        if not isinstance(self.config, RunConfig):
            raise ValueError(
                f"config must be an osmofilm RunConfig, got {type(self.config).__name__}"
            )
        if self.config.initial is None:
            raise ValueError("config.initial must be an InitialDrop: every point starts from it")
        if self.config.output.times is not None:
            # The points' output times follow t_end; a fixed list would be a second route.
            object.__setattr__(
                self, "config", self.config.replace(output=replace(self.config.output, times=None))
            )

    # -- views the sweep's own code uses (derived, not settings of their own) ----------
    @property
    def length(self) -> float:
        """The domain length (units of L)."""
        return self.config.domain.length

    @property
    def outputs(self) -> int:
        """The ``count`` of :func:`~osmofilm.run.config.default_times`."""
        return self.config.output.count

    def run_config(self) -> RunConfig:
        """The configuration of one point's run, with its output times (units of T)."""
        return self.config.until(self.t_end)

    def sample_times(self):
        """The output times of every point (units of T), shape (K,)."""
        return default_times(self.t_end, self.config.output.count)

    # -- serialisation ------------------------------------------------------------------
    def as_dict(self) -> dict:
        """Plain values (the configuration as its JSON blocks); :meth:`from_dict`
        rebuilds it."""
        out = {
            "t_end": float(self.t_end),
            "config": self.config.to_attrs(),
            "profile_spacing": float(self.profile_spacing),
        }
        if self.verdict:
            out["verdict"] = True
        if self.model != DEFAULT_MODEL:
            out["model"] = self.model
        return out

    @classmethod
    def from_dict(cls, values: dict) -> SweepSettings:
        """The inverse of :meth:`as_dict` (e.g. in a worker process)."""
        return cls(
            t_end=values["t_end"],
            config=RunConfig.from_attrs(values["config"]),
            profile_spacing=values["profile_spacing"],
            verdict=bool(values.get("verdict", False)),
            model=str(values.get("model", DEFAULT_MODEL)),
        )

    def attrs(self) -> dict:
        """The settings as attributes of a netCDF file: ``sweep_t_end``,
        ``sweep_profile_spacing``, ``sweep_residual_backend`` and the configuration's
        own JSON blocks ``config_*`` (:meth:`RunConfig.to_attrs
        <osmofilm.run.config.RunConfig.to_attrs>`, read back by ``from_attrs``)."""
        return {
            "sweep_t_end": float(self.t_end),
            "sweep_profile_spacing": float(self.profile_spacing),
            "sweep_residual_backend": resolve_backend(self.config.solver.residual),
            "sweep_verdict": int(self.verdict),
            "sweep_model": self.model,
            **self.config.to_attrs(),
        }

    def effective(self) -> dict:
        """Every setting that changes results: :meth:`as_dict` with the blocks decoded
        and the residual backend the solver resolves to on this machine."""
        out = self.as_dict()
        out["config"] = {k.removeprefix("config_"): json.loads(v) for k, v in out["config"].items()}
        out["residual_backend"] = resolve_backend(self.config.solver.residual)
        return out
