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
from ..model.parameters import Parameters, parameter_units, parameters_of
from ..model.spec import DEFAULT_MODEL
from ..run.front import front_position
from ..run.fronts import TravellingFront
from ..run.steady import STABILITY_HORIZON, judge_stability, pinned_stability
from ..solve.continuation import SCALES, ParameterFamily, pseudo_arclength
from ..solve.fold import FoldFamily
from ..solve.linear import factorize
from ..solve.mesh import BandMapping
from ..solve.pinned import (
    BorderedNewtonError,
    CoMovingProblem,
    PinnedProblem,
    bordered_newton,
    eigenvalue_error,
    growth_rates,
)
from ..version import __version__

__all__ = [
    "ContinuationError",
    "continuation",
    "fold_curve",
    "speed_curve",
    "start_of",
]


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


def start_of(solution, tol: float = 1e-3):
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
        Anything else (a simulation result, a fixed-grid or passive arrested state),
        or a start that is not a solution (Newton from it fails in 20 iterations).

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
            return CoMovingProblem(params, p.grid, p.pin, p.level, p.speed_scale, p.model)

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
    model = str(attrs.get("model", DEFAULT_MODEL))  # results before 0.3: the paper's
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
            return PinnedProblem(params, mapping, cells, level, geometry=geometry, model=model)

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
            return CoMovingProblem(params, grid, pin, level, scale, model)

        problem = factory(params)
        y, _ = problem.dae.consistent_initial(fields)
        z = problem.pack(y, speed)
    try:
        z = bordered_newton(problem, z, tol=tol, max_iter=20).z
    except BorderedNewtonError as exc:
        raise ValueError(
            f"the start is not a solution of its parameters ({kind}: Newton from it ends at "
            f"scaled residual {exc.residual:.3g})"
        ) from exc
    return kind, params, factory, z


def _end_of(branch: xr.Dataset) -> xr.Dataset:
    """The last point of a branch as the solution Dataset :func:`start_of` reads."""
    attrs = {k[4:]: v for k, v in branch.attrs.items() if k.startswith("end_")}
    fields = {k: ("x", branch[f"end_{k}"].values) for k in ("h", "psi", "xi")}
    return xr.Dataset(fields, coords={"x": branch.x.values}, attrs=attrs)


def _end_record(kind, params, problem, z):
    """Variables and attributes (``end_*``) of the branch's last solution."""
    y = problem.state(z)
    attrs = {"kind": kind, "model": problem.model, "param": params.as_dict()}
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
    layout = problem.layout
    variables = {
        f"end_{name}": ("x", y[layout.index[name] :: layout.nvar], {"units": "h_a"})
        for name in layout.fields
    }
    return variables, {"x": x}, netcdf_attrs(attrs, prefix="end_")


def _weights(z: np.ndarray, nvar: int = 5) -> np.ndarray:
    """1 / (K scale^2) per unknown: scale the largest |value| of each field at z (the
    extra unknown: max(|value|, 1)), so the state counts as its relative RMS change;
    evaluated afresh at every point (xi grows like s along a branch in s).  ``nvar``:
    unknowns per node (5 for the paper's model)."""
    w = np.empty(z.size)
    n_state = z.size - 1
    for k in range(nvar):
        scale = max(float(np.abs(z[k:-1:nvar]).max()), 1e-8)
        w[k:-1:nvar] = 1.0 / (n_state * scale**2)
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
    values=(),
    tol: float = 1e-3,
    raise_on_failure: bool = True,
    horizon: float = STABILITY_HORIZON,
    log=None,
) -> xr.Dataset:
    """Continue an arrested state or a travelling front in ``parameter`` towards ``stop``.

    Pseudo-arclength continuation (:func:`osmofilm.solve.continuation.pseudo_arclength`)
    on the bordered sparse system of the solver: the nodal unknowns and the front
    position c (arrested states) or the speed v (fronts), plus the parameter.
    The grid stays that of the start: along a long branch (e.g. a front continued
    over decades of s) the front's shape drifts from the band it was pinned in and
    the corrector needs more iterations (5-7 instead of 2-3 at s ~ 10-300 for a
    front started at s = 1e-2).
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
        point); 0: never.  Arrested states: :func:`osmofilm.run.steady.pinned_stability`
        (the nodes following the front, so the rate is 0 at the folds, judged
        against the fixed-grid pencil on X(c)); fronts: the bordered
        eigenproblem, the translation mode removed
        (:func:`osmofilm.run.fronts.front_stability`).  0.1-0.5 s a point.
    stop_at_fold : bool
        End at the first fold.
    values : sequence of float
        Parameter values to land on exactly on the way (marked ``on_value = 1``):
        a curve on a chosen grid with long steps in between.
    tol : float
        Corrector tolerance on the scaled residual
        (:func:`osmofilm.solve.pinned.row_scales`).
    raise_on_failure : bool
        Raise :class:`ContinuationError` (with ``.branch``) if the branch stops
        short of ``stop`` by a failure; False: return it with ``status = 'failed'``.
    horizon : float
        Time horizon of the stability verdicts (units of T; default
        :data:`osmofilm.run.steady.STABILITY_HORIZON`, see
        :class:`osmofilm.run.steady.StabilityVerdict`).
    log : callable, optional
        Called with one line of text per point (e.g. ``print``).

    Returns
    -------
    xarray.Dataset
        Over ``point`` (in arclength order): ``<parameter>`` (the value),
        ``arclength``, ``speed`` (L/T; fronts) or ``centre`` (band centre, L;
        arrested), ``front`` (the inflection, :func:`osmofilm.run.front.front_position`,
        L: lab frame for arrested states, co-moving for fronts), ``h_max`` (h_a),
        ``leading_growth_rate`` (1/T, NaN where not computed), ``stability``
        ('stable', 'unstable', 'marginal' where ``|rate|`` is not above
        ``stability_scale``, or 'not computed'), ``stability_scale`` (1/T:
        max(1 / horizon, discretisation, round-off), see
        :class:`osmofilm.run.steady.StabilityVerdict`), ``growth_rate_fixed_grid``
        (1/T, arrested states: the fixed-grid pencil's rate the discretisation
        term compares with), ``stable`` (1 where 'stable', 0 where 'unstable'
        or 'marginal', -1 where not computed), ``fold`` (1 at a located fold), ``on_value`` (1 at
        the points landed on ``values``), ``newton_iterations``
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
    kind, params, factory, z0 = start_of(solution, tol)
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
            h = y[problem.layout.index["h"] :: problem.nvar]
            out["front"] = float(front_position(dae.grid.nodes, h))
        else:
            out["speed"] = problem.speed(z)
            y = problem.state(z)
            h = y[problem.layout.index["h"] :: problem.nvar]
            out["front"] = float(front_position(problem.grid.nodes, h))
        out["h_max"] = float(h.max())
        if stability_every and count["n"] % stability_every == 0:
            if kind == "arrested_state":
                verdict = pinned_stability(problem, z, horizon)
            else:
                jac, mass = problem.jacobian(z), problem.mass()
                lead = complex(growth_rates(jac, mass)[0])
                verdict = judge_stability(
                    lead.real, horizon, round_off=eigenvalue_error(jac, mass, lead)
                )
            out["leading_growth_rate"] = verdict.rate
            out["stability"] = verdict.verdict
            out["stability_scale"] = verdict.scale
            out["growth_rate_fixed_grid"] = verdict.fixed_grid_rate
        count["n"] += 1
        return out

    started = time.perf_counter()
    branch = pseudo_arclength(
        family,
        z0,
        lam0,
        lam_stop,
        weights=_weights,
        step=step,
        min_step=min_step,
        max_step=max_step,
        max_steps=max_steps,
        tol=tol,
        stop_at_fold=stop_at_fold,
        marks=[family.coordinate(float(v)) for v in values],
        measure=measure,
        log=log,
    )
    elapsed = time.perf_counter() - started
    points = branch.points
    data = {
        parameter: [family.value(p.lam) for p in points],
        "arclength": [p.arclength for p in points],
        "fold": [int(p.fold) for p in points],
        "on_value": [int(p.mark) for p in points],
        "newton_iterations": [p.iterations for p in points],
        "residual": [p.residual for p in points],
    }
    names = ["centre", "front", "h_max", "leading_growth_rate"]
    if kind == "travelling_front":
        names[0] = "speed"
    for name in names:
        data[name] = [p.extra.get(name, math.nan) for p in points]
    for name in ("stability_scale", "growth_rate_fixed_grid"):
        data[name] = [p.extra.get(name, math.nan) for p in points]
    data["stability"] = [p.extra.get("stability", "not computed") for p in points]
    verdicts = np.array(data["stability"], dtype=object)
    data["stable"] = np.where(
        verdicts == "not computed", -1, (verdicts == "stable").astype(int)
    ).astype(int)
    units = {
        parameter: parameter_units(parameter),
        "arclength": "1",
        "fold": "1",
        "on_value": "1",
        "centre": "L",
        "front": "L",
        "speed": "L/T",
        "h_max": "h_a",
        "leading_growth_rate": "1/T",
        "stable": "1",
        "stability_scale": "1/T",
        "growth_rate_fixed_grid": "1/T",
        "newton_iterations": "1",
        "residual": "1",
    }
    end_lam = points[-1].lam
    end_vars, end_coords, end_attrs = _end_record(
        kind, family.parameters(end_lam), family.problem(end_lam), points[-1].z
    )
    ds = xr.Dataset(
        {
            k: ("point", np.asarray(v), {} if k == "stability" else {"units": units.get(k, "1")})
            for k, v in data.items()
        },
        coords={"point": np.arange(len(points)), **end_coords},
    )
    ds = ds.assign(end_vars)
    ds.x.attrs["units"] = "L"
    folds = [family.value(p.lam) for p in branch.folds]
    fixed = {k: v for k, v in params.as_dict().items() if k != parameter}
    attrs = {
        "kind": "branch",
        "branch_of": kind,
        "model": family.problem(end_lam).model,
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
            "stability_horizon": horizon,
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


def _arrested_seed(
    params: Parameters,
    growth_rate: float,
    growth_rate_min: float,
    domain=None,
    log=None,
    t_guess: float = 1e8,
    model: str | None = None,
) -> xr.Dataset:
    """The pinned arrested state at ``params.softness`` and the first g of
    ``growth_rate``, ``growth_rate / 3``, ... (not below ``growth_rate_min``, units
    of 1/T) that has one.

    Above the boundary at that softness (g = 1e-6 on a rigid substrate, where g_c =
    5.1e-7) the guess run spreads and has no arrested state: g is lowered 3x, as the
    continuation in s does where its branch ends.
    """
    from ..run.steady import SteadyStateError, arrested_state
    from ..solve.stepper import SimulationError

    g = float(growth_rate)
    while True:
        try:
            return arrested_state(
                params.replace(growth_rate=g),
                method="pinned",
                domain=domain,
                t_guess=t_guess,
                model=model,
            )
        except (SteadyStateError, SimulationError, ValueError) as exc:
            if g / 3.0 < growth_rate_min:
                raise ContinuationError(
                    f"no arrested state to start from at s = {params.softness:g} for g from "
                    f"{growth_rate:g} down to {g:g} (growth_rate_min = {growth_rate_min:g}): "
                    f"{exc}",
                    value=g,
                ) from exc
            if log is not None:
                log(f"s = {params.softness:g}: no arrested state at g = {g:.6g}; g / 3")
            g /= 3.0


def speed_curve(
    growth_rate: float,
    softness,
    params: Parameters | None = None,
    *,
    max_spacing: float = 32.0,
    ahead: float | None = None,
    max_steps: int = 200,
    log=None,
    model: str | None = None,
) -> xr.Dataset:
    """The speed v(s) of the travelling front at one growth rate over softnesses.

    One front (:func:`osmofilm.travelling_front <osmofilm.run.fronts.travelling_front>`)
    at the smallest softness is continued in log s (:func:`continuation`, landing on
    every listed value) on one co-moving grid that reaches eight decay lengths
    sqrt((1 + sigma) s) ahead at the largest softness, its far field graded to
    ``max_spacing``.  Where the branch ends early (a fold in s or a failure of the
    corrector) the speeds beyond are NaN and ``status`` says why.  A speed < 0 is a
    receding front (below g*(s), where a semi-infinite film retracts).

    Measured (``benchmarks/test_steady_solvers.py``): g = 8e-6 over the 19 softnesses
    1e-2 ... 1e7 in about 15 s on 2 cores; the far field at spacing 32 instead of 8
    moves no speed by more than 1e-6 (relative).

    Parameters
    ----------
    growth_rate : float
        g (1/T), > 0.
    softness : sequence of float
        The softnesses s (> 0), any order.
    params : Parameters, optional
        The other parameters (default ``Parameters()``).
    max_spacing : float
        Coarsest spacing of the co-moving grid (units of L).
    ahead : float, optional
        Length of the grid ahead of the front (units of L); default
        max(300, 8 sqrt((1 + sigma) s_max)).
    max_steps : int
        Cap on the continuation steps.
    log : callable, optional
        Called with a line of text per continuation step.
    model : str, optional
        The model (default the paper's); ``params`` must be of its parameter class.

    Returns
    -------
    xarray.Dataset
        Over ``softness`` (ascending): ``speed`` (L/T; NaN where not reached) and
        ``stable`` (-1 not computed).  Attributes ``growth_rate``, ``status``
        ('reached', or why the branch ended), ``points`` (continuation steps),
        ``nodes``, ``elapsed`` (s), ``osmofilm_version``.

    Raises
    ------
    ValueError
        A growth rate <= 0, or no softness or one <= 0.

    Examples
    --------
    >>> from osmofilm.run.continuation import speed_curve
    >>> speed_curve(0.0, [1.0])
    Traceback (most recent call last):
    ...
    ValueError: growth_rate must be > 0 (a passive film does not spread), got 0.0
    """
    from ..run.fronts import travelling_front

    if not (growth_rate > 0):
        raise ValueError(
            f"growth_rate must be > 0 (a passive film does not spread), got {growth_rate!r}"
        )
    values = np.sort(np.asarray(softness, dtype=float).ravel())
    if values.size == 0 or not np.all(values > 0):
        raise ValueError(
            f"softness must be a non-empty sequence of values > 0, got {list(softness)!r}"
        )
    params = (params or Parameters()).replace(softness=float(values[0]), growth_rate=growth_rate)
    started = time.perf_counter()
    if ahead is None:
        ahead = max(300.0, 8.0 * math.sqrt((1.0 + params.tension_ratio) * float(values[-1])))
    speed = np.full(values.size, np.nan)
    stable = np.full(values.size, -1, dtype=int)
    start = travelling_front(params, max_spacing=max_spacing, ahead=ahead, model=model)
    speed[0] = start.speed
    status, points = "reached", 1
    if values.size > 1:
        try:
            branch = continuation(
                start,
                "softness",
                float(values[-1]),
                values=values[1:-1],
                stability_every=0,
                step=0.1,
                max_step=1.0,
                max_steps=max_steps,
                tol=1e-2,
                log=log,
            )
        except ContinuationError as exc:
            branch, status = exc.branch, f"ended at s = {exc.value:.4g}: {exc}"
        points = int(branch.sizes["point"])
        if status == "reached" and branch.attrs["status"] != "reached":
            status = str(branch.attrs["status"])
        s_branch, v_branch = branch.softness.values, branch.speed.values
        for i, s in enumerate(values[1:], start=1):
            hit = np.flatnonzero(np.isclose(s_branch, s, rtol=1e-9, atol=0.0))
            if hit.size:
                speed[i] = v_branch[hit[-1]]
    ds = xr.Dataset(
        {
            "speed": ("softness", speed, {"long_name": "front speed v", "units": "L/T"}),
            "stable": ("softness", stable),
        },
        coords={"softness": ("softness", values, {"units": "1"})},
    )
    ds.attrs.update(
        growth_rate=float(growth_rate),
        status=status,
        points=points,
        nodes=int(start.dataset.sizes["x"]),
        elapsed=time.perf_counter() - started,
        osmofilm_version=__version__,
    )
    return ds


def fold_curve(
    branch: xr.Dataset,
    parameter: str,
    stop: float,
    *,
    values=(),
    step: float = 0.05,
    max_step: float = 0.25,
    max_steps: int = 100,
    tol: float = 1e-3,
    raise_on_failure: bool = True,
    log=None,
) -> xr.Dataset:
    """Continue the fold at the end of an arrested branch in a second parameter.

    ``branch`` is a result of :func:`continuation` of an arrested state in its
    first parameter (e.g. growth_rate) stopped at a fold (``stop_at_fold=True``,
    status 'fold').  The fold is followed in ``parameter`` (e.g. softness) towards
    ``stop`` as the branch of the minimally augmented system
    (:class:`osmofilm.solve.fold.FoldFamily`): the pinned problem plus the condition
    that its Jacobian be singular, with the first parameter an unknown.  This is
    the arrest boundary as one curve, g_c(s) where the first parameter is
    growth_rate, instead of one fold search per softness (:func:`phase_boundary`).
    Both parameters are continued on a log scale; the grid stays that of the branch.

    Parameters
    ----------
    branch : xarray.Dataset
        An arrested-state branch ending at its fold.
    parameter : str
        The second parameter (a field of :class:`~osmofilm.Parameters` > 0).
    stop : float
        Its target value.
    values : sequence of float
        Values of ``parameter`` to land on exactly.
    step, max_step, max_steps, tol :
        As for :func:`continuation` (steps in decades and the state's relative change).
    raise_on_failure : bool
        Raise :class:`ContinuationError` (with the curve so far) when the curve
        cannot be continued; else return it with ``status = 'failed'``.
    log : callable, optional
        Called with a line of text per step.

    Returns
    -------
    xarray.Dataset
        Over ``point``: ``parameter`` (the second parameter), the first parameter
        at the fold (e.g. ``growth_rate`` = g_c), ``front`` (the cap's front at the
        fold, L), ``h_max`` (h_a), ``on_value``, ``arclength``, ``newton_iterations``.
        Attributes ``kind = 'fold_curve'``, ``first_parameter``, ``parameter``,
        ``status``, ``message``, ``elapsed`` (s), ``osmofilm_version``.

    Raises
    ------
    ValueError
        A branch that is not an arrested-state branch ending at a fold, an unknown
        parameter, or a parameter or stop <= 0.
    ContinuationError
        The curve could not be continued (with ``raise_on_failure``).

    Examples
    --------
    >>> from osmofilm.run.continuation import fold_curve
    >>> fold_curve(xr.Dataset(attrs={"kind": "branch", "status": "reached"}), "softness", 1e5)
    Traceback (most recent call last):
    ...
    ValueError: fold_curve needs an arrested-state branch ending at a fold ...
    """
    ok = (
        isinstance(branch, xr.Dataset)
        and branch.attrs.get("kind") == "branch"
        and branch.attrs.get("status") == "fold"
        and branch.attrs.get("branch_of") == "arrested_state"
    )
    if not ok:
        attrs = branch.attrs if isinstance(branch, xr.Dataset) else {}
        raise ValueError(
            "fold_curve needs an arrested-state branch ending at a fold ("
            "continuation(..., stop_at_fold=True)), got kind "
            f"{attrs.get('kind')!r}, status {attrs.get('status')!r}"
        )
    if parameter not in Parameters.names():
        from ..model.parameters import unknown_parameter_message

        raise ValueError(unknown_parameter_message(parameter))
    first = str(branch.attrs["parameter"])
    if parameter == first:
        raise ValueError(f"the second parameter must differ from the first ({first!r})")
    if not (float(stop) > 0):
        raise ValueError(f"stop must be > 0 (log scale), got {stop!r}")
    kind, params, factory, z = start_of(branch)
    a0 = math.log10(float(getattr(params, first)))
    lam0 = math.log10(float(getattr(params, parameter)))
    cache: dict = {}

    def problem(a, lam):
        key = (float(a), float(lam))
        if key not in cache:
            if len(cache) > 8:
                cache.clear()
            cache[key] = factory(params.replace(**{first: 10.0**a, parameter: 10.0**lam}))
        return cache[key]

    family = FoldFamily(problem, z, a0, lam0)
    Z = np.append(z, a0)
    norm = math.inf
    for _ in range(12):  # onto the fold exactly (the branch located it to |tl| < 1e-3)
        res = family.residual(Z, lam0)
        norm = family.norm(Z, lam0, res)
        if norm < tol:
            break
        Z = Z + factorize(family.jacobian(Z, lam0)).solve(-res)
        family.refresh()
    if not norm < tol:
        raise ValueError(f"the branch's fold does not converge (scaled residual {norm:.3g})")

    def weights(Z):
        return np.append(_weights(Z[:-1]), 1.0)

    def measure(Z, lam):
        family.refresh()
        pb = problem(float(Z[-1]), lam)
        z = Z[:-1]
        c, y = pb.centre(z), pb.state(z)
        nodes = pb.dae(c).grid.nodes
        h = y[pb.layout.index["h"] :: pb.nvar]
        return {
            "front": float(front_position(nodes, h)),
            "h_max": float(h.max()),
            first: 10.0 ** float(Z[-1]),
        }

    started = time.perf_counter()
    curve = pseudo_arclength(
        family,
        Z,
        lam0,
        math.log10(float(stop)),
        weights=weights,
        step=step,
        max_step=max_step,
        max_steps=max_steps,
        tol=tol,
        marks=[math.log10(float(v)) for v in values],
        measure=measure,
        log=log,
    )
    elapsed = time.perf_counter() - started
    points = curve.points
    data = {
        parameter: ("point", [10.0**p.lam for p in points], {"units": parameter_units(parameter)}),
        first: (
            "point",
            [p.extra.get(first, 10.0 ** float(p.z[-1])) for p in points],
            {
                "long_name": f"{first} at the fold",
                "units": parameter_units(first),
            },
        ),
        "front": ("point", [p.extra.get("front", math.nan) for p in points], {"units": "L"}),
        "h_max": ("point", [p.extra.get("h_max", math.nan) for p in points], {"units": "h_a"}),
        "on_value": ("point", [int(p.mark) for p in points], {"units": "1"}),
        "arclength": ("point", [p.arclength for p in points], {"units": "1"}),
        "newton_iterations": ("point", [p.iterations for p in points], {"units": "1"}),
    }
    ds = xr.Dataset(data, coords={"point": np.arange(len(points))})
    fixed = {k: v for k, v in params.as_dict().items() if k not in (first, parameter)}
    ds.attrs.update(
        netcdf_attrs(
            {
                "kind": "fold_curve",
                "first_parameter": first,
                "parameter": parameter,
                "stop": float(stop),
                "status": curve.status,
                "message": curve.message,
                "elapsed": round(elapsed, 3),
                "param": fixed,
                "osmofilm_version": __version__,
            }
        )
    )
    if curve.status == "failed" and raise_on_failure:
        last = points[-1]
        raise ContinuationError(
            f"{curve.message} ({parameter} = {10.0**last.lam:.6g})",
            ds,
            10.0**last.lam,
            last.residual,
        )
    return ds
