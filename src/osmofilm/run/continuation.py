"""Branches of arrested states and travelling fronts, continued in a model parameter.

:func:`continuation` follows the solution of :func:`osmofilm.arrested_state
<osmofilm.run.steady.arrested_state>` (the pinned problem: band centre c an
unknown) or of :func:`osmofilm.travelling_front <osmofilm.run.fronts.travelling_front>`
(the co-moving problem: speed v an unknown) in one field of
:class:`~osmofilm.Parameters`, by the pseudo-arclength stepper of
:mod:`osmofilm.solve.continuation` on the bordered sparse system (the solver's own
unknowns plus the parameter; dR/dlambda one forward difference).  The grid (the
band mapping and cell count of an arrested state, the co-moving grid of a front)
stays that of the start along the branch.  Units: lengths in L, speeds in L / T,
growth rates in 1 / T.
"""

from __future__ import annotations

import math
import time

import numpy as np
import xarray as xr

from ..io.results import netcdf_attrs
from ..model.grid import Grid
from ..model.initial import State
from ..model.parameters import Parameters, parameters_of
from ..run.front import front_position
from ..run.fronts import TravellingFront
from ..run.steady import stability
from ..solve.continuation import SCALES, ParameterFamily, pseudo_arclength
from ..solve.dae import PSI, XI, H
from ..solve.mesh import BandMapping
from ..solve.pinned import NVAR, CoMovingProblem, PinnedProblem, bordered_newton, growth_rates
from ..version import __version__

__all__ = ["ContinuationError", "continuation", "start_of"]


class ContinuationError(RuntimeError):
    """A branch that could not be continued to its end.

    Attributes
    ----------
    branch : xarray.Dataset
        The branch computed so far (as :func:`continuation` returns it, with
        ``status = 'failed'``).
    value : float
        The parameter value of the last point reached.
    residual : float
        The scaled residual norm of the last point.

    Examples
    --------
    >>> from osmofilm.run.continuation import ContinuationError
    >>> error = ContinuationError("stopped", None, 2e-6, 1e-4)
    >>> error.value, error.residual
    (2e-06, 0.0001)
    """

    def __init__(self, message: str, branch=None, value: float = math.nan, residual=math.nan):
        super().__init__(message)
        self.branch, self.value, self.residual = branch, value, residual


def _mapping_of(attrs: dict) -> BandMapping:
    names = ("length", "fine_spacing", "band", "max_spacing", "growth", "behind_spacing")
    values = {k: float(attrs[f"grid_{k}"]) for k in names if f"grid_{k}" in attrs}
    return BandMapping(**values, far_field=str(attrs.get("grid_far_field", "stretch")))


def start_of(solution):
    """(kind, params, factory, z) of a solution to continue.

    ``factory(params)`` builds the discrete problem (a
    :class:`~osmofilm.solve.pinned.PinnedProblem` or
    :class:`~osmofilm.solve.pinned.CoMovingProblem`) on the solution's grid, and
    z solves it (polished by Newton to the solver's tolerance).

    Parameters
    ----------
    solution : xarray.Dataset or TravellingFront
        A result of :func:`osmofilm.arrested_state
        <osmofilm.run.steady.arrested_state>` with ``steady_method = 'pinned'``
        (g > 0), or of :func:`osmofilm.travelling_front
        <osmofilm.run.fronts.travelling_front>` (the TravellingFront or its
        ``.dataset``).

    Raises
    ------
    ValueError
        Anything else (a simulation result, a fixed-grid or passive arrested state).

    Examples
    --------
    >>> from osmofilm.run.continuation import start_of
    >>> start_of("a drop")
    Traceback (most recent call last):
    ...
    ValueError: continuation starts from a result of arrested_state or travelling_front, got str
    """
    if isinstance(solution, TravellingFront):
        p = solution.problem

        def factory(params):
            return CoMovingProblem(params, p.grid, p.pin, p.level, p.speed_scale)

        return "travelling_front", p.params, factory, np.array(solution.z, float)
    kind = solution.attrs.get("kind") if isinstance(solution, xr.Dataset) else None
    if kind == "branch":  # its last point
        solution = _end_of(solution)
        kind = solution.attrs["kind"]
    if kind not in ("arrested_state", "travelling_front"):
        what = type(solution).__name__
        if isinstance(solution, xr.Dataset):
            what = f"a Dataset of kind {kind!r}"
        raise ValueError(
            f"continuation starts from a result of arrested_state or travelling_front, got {what}"
        )
    attrs, params = solution.attrs, parameters_of(solution)
    fields = State(*(np.atleast_2d(solution[k].values)[-1] for k in ("h", "psi", "xi")))
    if kind == "arrested_state":
        if attrs.get("steady_method") != "pinned":
            raise ValueError(
                "continuation needs an arrested state of the pinned solver (front an unknown, "
                f"g > 0), got steady_method = {attrs.get('steady_method')!r}"
            )
        mapping = _mapping_of(attrs)
        centre, level = float(attrs["steady_centre"]), float(attrs["steady_level"])
        cells, geometry = solution.sizes["x"] - 1, str(attrs.get("grid_geometry", "planar"))

        def factory(params):
            return PinnedProblem(params, mapping, cells, level, geometry=geometry)

        problem = factory(params)
        y, _ = problem.dae(centre).consistent_initial(fields)
        z = problem.pack(y, centre)
    else:
        x = solution.x.values
        grid = Grid(x, settings={"kind": "comoving"}, geometry="planar")
        pin = int(np.argmin(np.abs(x - float(attrs["front_pin"]))))
        level, speed = float(attrs["front_level"]), float(attrs["front_speed"])
        scale = 10.0 ** math.floor(math.log10(abs(speed)))

        def factory(params):
            return CoMovingProblem(params, grid, pin, level, scale)

        problem = factory(params)
        y, _ = problem.dae.consistent_initial(fields)
        z = problem.pack(y, speed)
    z = bordered_newton(problem, z, max_iter=20).z
    return kind, params, factory, z


def _end_of(branch: xr.Dataset) -> xr.Dataset:
    """The last point of a branch as the solution Dataset :func:`start_of` reads."""
    attrs = {k[4:]: v for k, v in branch.attrs.items() if k.startswith("end_")}
    fields = {k: ("x", branch[f"end_{k}"].values) for k in ("h", "psi", "xi")}
    return xr.Dataset(fields, coords={"x": branch.x.values}, attrs=attrs)


def _end_record(kind, params, problem, z):
    """Variables and attributes (``end_*``) of the branch's last solution."""
    y = problem.state(z)
    attrs = {"kind": kind, "param": params.as_dict()}
    if kind == "arrested_state":
        c = problem.centre(z)
        x = problem.dae(c).grid.nodes
        attrs["grid"] = dict(problem.mapping.as_dict(), geometry=problem.geometry)
        attrs["steady"] = {"method": "pinned", "centre": c, "level": problem.level}
    else:
        x = problem.grid.nodes
        attrs["front"] = {
            "pin": float(x[problem.pin]),
            "level": problem.level,
            "speed": problem.speed(z),
        }
    variables = {
        f"end_{name}": ("x", y[var::NVAR], {"units": "h_a"})
        for name, var in (("h", H), ("psi", PSI), ("xi", XI))
    }
    return variables, {"x": x}, netcdf_attrs(attrs, prefix="end_")


def _weights(z: np.ndarray) -> np.ndarray:
    """1 / (K scale^2) per unknown: scale the largest |value| of each field (the
    extra unknown: max(|value|, 1)), so the state counts as its relative RMS change."""
    w = np.empty(z.size)
    n_state = z.size - 1
    for k in range(NVAR):
        scale = max(float(np.abs(z[k:-1:NVAR]).max()), 1e-12)
        w[k:-1:NVAR] = 1.0 / (n_state * scale**2)
    w[-1] = 1.0 / max(abs(float(z[-1])), 1.0) ** 2
    return w


def continuation(
    solution,
    parameter: str,
    stop: float,
    *,
    step: float = 0.02,
    max_step: float = 0.1,
    min_step: float = 1e-4,
    max_steps: int = 100,
    scale: str | None = None,
    stability_every: int = 1,
    stop_at_fold: bool = False,
    tol: float = 1e-3,
    raise_on_failure: bool = True,
    log=None,
) -> xr.Dataset:
    """Continue an arrested state or a travelling front in ``parameter`` towards ``stop``.

    Pseudo-arclength continuation (:func:`osmofilm.solve.continuation.pseudo_arclength`)
    on the bordered sparse system of the solver: the nodal unknowns and the front
    position c (arrested states) or the speed v (fronts), plus the parameter.
    Steps grow after fast corrector convergence and shrink after a failure; a
    fold (the parameter's tangent component changing sign) is located between
    the two points that bracket it and marked.

    Parameters
    ----------
    solution : xarray.Dataset or TravellingFront
        The start: a result of :func:`osmofilm.arrested_state
        <osmofilm.run.steady.arrested_state>` (pinned, g > 0) or of
        :func:`osmofilm.travelling_front <osmofilm.run.fronts.travelling_front>`.
    parameter : str
        A field of :class:`~osmofilm.Parameters` ('growth_rate', 'softness', 'phi_eq', ...).
    stop : float
        The target value of the parameter (its units, dimensionless).
    step, max_step, min_step : float
        First, largest and smallest arclength step, in units of the continuation
        coordinate: decades of the parameter (scale 'log') or multiples of its
        starting value ('linear'), the state counted as its relative RMS change.
    max_steps : int
        Cap on the steps.
    scale : {'log', 'linear'}, optional
        Default 'log' for softness and growth_rate, 'linear' otherwise.
    stability_every : int
        The leading growth rate at every n-th point (and at folds and the last
        point); 0: never.  Arrested states: :func:`osmofilm.run.steady.stability`
        on the nodes X(c); fronts: the bordered eigenproblem, the translation mode
        removed (:func:`osmofilm.run.fronts.front_stability`).  0.1-0.5 s a point.
    stop_at_fold : bool
        End at the first fold.
    tol : float
        Corrector tolerance on the scaled residual
        (:func:`osmofilm.solve.pinned.row_scales`).
    raise_on_failure : bool
        Raise :class:`ContinuationError` (with ``.branch``) if the branch stops
        short of ``stop`` by a failure; False: return it with ``status = 'failed'``.
    log : callable, optional
        Called with one line of text per point (e.g. ``print``).

    Returns
    -------
    xarray.Dataset
        Over ``point`` (in arclength order): ``<parameter>`` (the value),
        ``arclength``, ``speed`` (L/T; fronts) or ``centre`` (band centre, L;
        arrested), ``front`` (the inflection, :func:`osmofilm.run.front.front_position`,
        L: lab frame for arrested states, co-moving for fronts), ``h_max`` (h_a),
        ``leading_growth_rate`` (1/T, NaN where not computed), ``stable`` (1, 0, or
        -1 where not computed), ``fold`` (1 at a located fold), ``newton_iterations``
        and ``residual`` (scaled).  Attributes: ``kind = 'branch'``, ``branch_of``
        ('arrested_state' or 'travelling_front'), ``parameter``, ``scale``,
        ``stop``, ``status`` ('reached', 'fold', 'max_steps' or 'failed'),
        ``message``, ``folds`` (the parameter at the folds), ``elapsed`` (s), the
        settings (``setting_*``), the fixed parameters (``param_*``) and
        ``osmofilm_version``.

    Raises
    ------
    ValueError
        An unknown parameter (with the closest name), a start that is no result
        of arrested_state / travelling_front or not a solution, a 'log' scale of a
        parameter <= 0, a stop out of the parameter's range.
    ContinuationError
        The branch could not be continued (``.branch`` the points so far,
        ``.value`` and ``.residual`` where it stopped).

    Examples
    --------
    The receding front of a semi-infinite film at s = 1e4 continued in g: its speed
    rises through zero (see :func:`phase_boundary`):

    >>> from osmofilm.run.continuation import continuation
    >>> continuation("a drop", "growth_rate", 2e-6)
    Traceback (most recent call last):
    ...
    ValueError: continuation starts from a result of arrested_state or travelling_front, got str
    """
    if parameter not in Parameters.names():
        from ..model.parameters import unknown_parameter_message

        raise ValueError(unknown_parameter_message(parameter))
    scale = scale or ("log" if parameter in ("softness", "growth_rate") else "linear")
    if scale not in SCALES:
        raise ValueError(f"scale must be one of {SCALES}, got {scale!r}")
    kind, params, factory, z0 = start_of(solution)
    params.replace(**{parameter: float(stop)})  # validates the target
    family = ParameterFamily(factory, params, parameter, scale)
    lam0 = family.coordinate(getattr(params, parameter))
    lam_stop = family.coordinate(float(stop))
    count = {"n": 0}

    def measure(z, lam):
        problem = family.problem(lam)
        out = {}
        if kind == "arrested_state":
            c = problem.centre(z)
            dae = problem.dae(c)
            y = problem.state(z)
            out["centre"] = c
            out["front"] = float(front_position(dae.grid.nodes, y[H::NVAR]))
        else:
            out["speed"] = problem.speed(z)
            y = problem.state(z)
            out["front"] = float(front_position(problem.grid.nodes, y[H::NVAR]))
        out["h_max"] = float(y[H::NVAR].max())
        rate = math.nan
        if stability_every and count["n"] % stability_every == 0:
            if kind == "arrested_state":
                rate = stability(problem.dae(problem.centre(z)), problem.state(z))
            else:
                sigma = growth_rates(problem.jacobian(z), problem.mass())
                rate = float(np.max(sigma.real))
        count["n"] += 1
        out["leading_growth_rate"] = rate
        return out

    started = time.perf_counter()
    branch = pseudo_arclength(
        family,
        z0,
        lam0,
        lam_stop,
        weights=_weights(z0),
        step=step,
        min_step=min_step,
        max_step=max_step,
        max_steps=max_steps,
        tol=tol,
        stop_at_fold=stop_at_fold,
        measure=measure,
        log=log,
    )
    elapsed = time.perf_counter() - started
    points = branch.points
    data = {
        parameter: [family.value(p.lam) for p in points],
        "arclength": [p.arclength for p in points],
        "fold": [int(p.fold) for p in points],
        "newton_iterations": [p.iterations for p in points],
        "residual": [p.residual for p in points],
    }
    names = ["centre", "front", "h_max", "leading_growth_rate"]
    if kind == "travelling_front":
        names[0] = "speed"
    for name in names:
        data[name] = [p.extra.get(name, math.nan) for p in points]
    rates = np.array(data["leading_growth_rate"], float)
    data["stable"] = np.where(np.isfinite(rates), (rates < 0).astype(int), -1)
    units = {
        parameter: "1",
        "arclength": "1",
        "fold": "1",
        "centre": "L",
        "front": "L",
        "speed": "L T-1",
        "h_max": "h_a",
        "leading_growth_rate": "T-1",
        "stable": "1",
        "newton_iterations": "1",
        "residual": "1",
    }
    end_lam = points[-1].lam
    end_vars, end_coords, end_attrs = _end_record(
        kind, family.parameters(end_lam), family.problem(end_lam), points[-1].z
    )
    ds = xr.Dataset(
        {k: ("point", np.asarray(v), {"units": units.get(k, "1")}) for k, v in data.items()},
        coords={"point": np.arange(len(points)), **end_coords},
    )
    ds = ds.assign(end_vars)
    ds.x.attrs["units"] = "L"
    folds = [family.value(p.lam) for p in branch.folds]
    fixed = {k: v for k, v in params.as_dict().items() if k != parameter}
    attrs = {
        "kind": "branch",
        "branch_of": kind,
        "parameter": parameter,
        "scale": scale,
        "stop": float(stop),
        "status": branch.status,
        "message": branch.message,
        "folds": folds if folds else "none",
        "elapsed": round(elapsed, 3),
        "setting": {
            "step": step,
            "max_step": max_step,
            "min_step": min_step,
            "max_steps": max_steps,
            "tol": tol,
            "stability_every": stability_every,
        },
        "param": fixed,
        "osmofilm_version": __version__,
    }
    ds.attrs.update(netcdf_attrs(attrs))
    ds.attrs.update(end_attrs)
    if branch.status == "failed" and raise_on_failure:
        last = points[-1]
        raise ContinuationError(
            f"{branch.message} ({parameter} = {family.value(last.lam):.6g})",
            ds,
            family.value(last.lam),
            last.residual,
        )
    return ds
