"""Observables of a result: front position, contact angle, ridge height, ...

Functions on single profiles take node arrays ``x`` (N,) and field arrays (N,);
:func:`observables` applies them to every time of a result Dataset (also one
loaded from netCDF) and returns a Dataset over ``time``.  :func:`spreading_speed`
and :func:`classify` judge the front over time; :func:`verdict` adds the steady
solvers' answer from a run's last state.  ``front_position`` and
``LAYER_HEIGHT`` are those of :mod:`osmofilm.run.front`, importable from here too.
Units: lengths in L, heights in h_a, times in T, slopes (contact angles) in
h_a / L.  A radial result (axisymmetric colony, x the radius r) gets the same
observables in radial terms: the colony radius, the angle of a cap of revolution
and integrals over the disc (see :func:`observables`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.stats import linregress

from ..model import physics
from ..model.parameters import Parameters, parameters_of
from ..run.front import LAYER_HEIGHT, front_position, stationary_front

__all__ = [
    "front_position",
    "contact_angle",
    "apex_contact_angle",
    "geometry_of",
    "ridge",
    "observables",
    "spreading_speed",
    "classify",
    "verdict",
    "Verdict",
    "SpreadingSpeed",
    "DEFAULT_FIT_WINDOW",
    "LAYER_HEIGHT",
    "STEADY_MATCH",
]

#: Contact-angle fit window: the outer part of the cap where
#: ``h - 1 >= DEFAULT_FIT_WINDOW * (h_max - 1)``, from the apex outwards.
DEFAULT_FIT_WINDOW = 0.5


def contact_angle(x: np.ndarray, h: np.ndarray, window: float = DEFAULT_FIT_WINDOW) -> float:
    """Macroscopic contact angle from the parabola fit of the SI.

    Fits ``f(x) = -a (x - b)^2 + c`` by least squares to the outermost cap,
    the connected region ending at the front where
    ``h - 1 >= window * (h_max - 1)``, and returns ``theta_h = 2 sqrt(a c)``
    (the slope where the parabola meets h = 0, as the paper defines it).

    For a pancake (a spreading film with a long plateau) only the front region
    is fitted: points within ``2 (h_max - 1) / s_max`` of the front, where
    ``s_max`` is the steepest slope there; for a cap-shaped drop that span
    covers the whole window.

    Parameters
    ----------
    x : array_like, shape (N,)
        Nodes (units of L), increasing.
    h : array_like, shape (N,)
        Film height on the nodes (units of h_a).
    window : float
        Fit window as a fraction of the cap height, in (0, 1) (dimensionless).
        Default :data:`DEFAULT_FIT_WINDOW` (0.5).

    Returns
    -------
    float
        theta_h (a slope, units of h_a / L), or NaN if there is no film
        (``h.max() < 1.5``), ``window`` is outside (0, 1), fewer than 5 nodes
        are in the fit, or the fitted parabola does not open downwards above
        h = 0.

    Examples
    --------
    The initial drop is a parabola of slope theta_eq at h = 0, which the fit
    recovers:

    >>> from osmofilm.study import analysis
    >>> from osmofilm.model import physics
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> drop = osmofilm.parabolic_drop(grid, h0max=20.0)
    >>> round(analysis.contact_angle(grid.nodes, drop.h), 6)
    0.774597
    >>> round(physics.equilibrium_contact_angle(), 6)
    0.774597
    """
    x, h = np.asarray(x, float), np.asarray(h, float)
    top = h.max()
    if top < LAYER_HEIGHT + 0.5 or not (0 < window < 1):
        return float("nan")
    threshold = LAYER_HEIGHT + window * (top - LAYER_HEIGHT)
    above = h >= threshold
    last = int(np.flatnonzero(above)[-1])
    first = last
    while first > 0 and above[first - 1]:
        first -= 1
    front = front_position(x, h)
    steepest = np.max(-np.diff(h) / np.diff(x))
    if np.isfinite(front) and steepest > 0:
        reach = 2.0 * (top - LAYER_HEIGHT) / steepest
        first = max(first, int(np.searchsorted(x, front - reach)))
    sel = slice(first, last + 1)
    xs, hs = x[sel], h[sel]
    if xs.size < 5:
        return float("nan")
    coeff = np.polyfit(xs, hs, 2)  # h ~ A x^2 + B x + C
    a = -coeff[0]
    if a <= 0:
        return float("nan")
    b = coeff[1] / (2 * a)
    c = coeff[2] + a * b * b
    return float(2.0 * np.sqrt(a * c)) if c > 0 else float("nan")


def apex_contact_angle(h_max: float, apex_pressure: float, geometry: str = "planar") -> float:
    """Cross-check of the contact angle from the apex: sqrt(2 p_c (h_max - 1)) (planar).

    For a parabolic cap ``h = h_max - a x^2`` meeting the layer h = 1, the apex
    pressure is minus the curvature, ``p_c = 2 a``, and
    ``theta = 2 sqrt(a (h_max - 1)) = sqrt(2 p_c (h_max - 1))``.  For a cap of
    revolution ``h = h_max - a r^2`` (``geometry='radial'``) the curvature is the
    axisymmetric Laplacian (1/r) d/dr (r dh/dr) = -4 a, so ``p_c = 4 a`` and
    ``theta = sqrt(p_c (h_max - 1))``.

    Parameters
    ----------
    h_max : float
        Apex height (units of h_a).
    apex_pressure : float
        Film pressure p_c at the apex (units of gamma_h h_a / L^2).
    geometry : {'planar', 'radial'}
        The cap's geometry: a ridge (planar) or a cap of revolution (radial).

    Returns
    -------
    float
        The contact angle (units of h_a / L); 0 if ``p_c (h_max - 1) <= 0``.

    Raises
    ------
    ValueError
        An unknown ``geometry``.

    Examples
    --------
    >>> from osmofilm.study import analysis
    >>> round(analysis.apex_contact_angle(20.0, 0.015), 6)  # sqrt(2 * 0.015 * 19)
    0.754983
    >>> round(analysis.apex_contact_angle(20.0, 0.03, "radial"), 6)  # sqrt(0.03 * 19)
    0.754983
    >>> analysis.apex_contact_angle(20.0, -0.01)
    0.0
    """
    factor = {"planar": 2.0, "radial": 1.0}.get(geometry)
    if factor is None:
        raise ValueError(f"geometry must be one of 'planar', 'radial', got {geometry!r}")
    return float(np.sqrt(max(factor * apex_pressure * (h_max - LAYER_HEIGHT), 0.0)))


def geometry_of(ds: xr.Dataset) -> str:
    """The geometry of a result, a sweep or a figure's dataset: 'planar' or 'radial'.

    From the ``grid_geometry`` attribute (results), else the ``config_domain``
    block (sweeps: :meth:`SweepSettings.attrs
    <osmofilm.study.sweeps.settings.SweepSettings.attrs>`); files written before
    the geometry was recorded are planar.

    Parameters
    ----------
    ds : xarray.Dataset
        A result, its observables, a sweep or a figure's dataset.

    Returns
    -------
    str
        ``'planar'`` or ``'radial'``.

    Raises
    ------
    ValueError
        The attribute names another geometry.

    Examples
    --------
    >>> import xarray as xr
    >>> from osmofilm.study.analysis import geometry_of
    >>> geometry_of(xr.Dataset()), geometry_of(xr.Dataset(attrs={"grid_geometry": "radial"}))
    ('planar', 'radial')
    >>> geometry_of(xr.Dataset(attrs={"config_domain": '{"length": 1500.0, "geometry": "radial"}'}))
    'radial'
    """
    if "grid_geometry" in ds.attrs:
        geometry = str(ds.attrs["grid_geometry"])
    elif "config_domain" in ds.attrs:
        geometry = str(json.loads(ds.attrs["config_domain"]).get("geometry", "planar"))
    else:
        geometry = "planar"
    if geometry not in ("planar", "radial"):
        raise ValueError(f"grid_geometry must be 'planar' or 'radial', got {geometry!r}")
    return geometry


def ridge(x: np.ndarray, xi: np.ndarray) -> tuple[float, float]:
    """Wetting ridge (height, position): ``max(xi) - xi(far end)`` and where the max is.

    Parameters
    ----------
    x : array_like, shape (N,)
        Nodes (units of L).
    xi : array_like, shape (N,)
        Substrate displacement on the nodes (units of h_a).

    Returns
    -------
    height : float
        ``max(xi) - xi[-1]`` (units of h_a), the paper's xi_max - xi(L).
    position : float
        The node of ``max(xi)`` (units of L; the first one if several).

    Examples
    --------
    >>> from osmofilm.study import analysis
    >>> x = np.linspace(0.0, 100.0, 101)
    >>> xi = 0.2 + np.maximum(0.0, 1.0 - np.abs(x - 50.0) / 3.0)  # a ridge on a raised gel
    >>> analysis.ridge(x, xi)
    (1.0, 50.0)
    """
    xi = np.asarray(xi, float)
    k = int(np.argmax(xi))
    return float(xi[k] - xi[-1]), float(np.asarray(x)[k])


def observables(ds: xr.Dataset, window: float = DEFAULT_FIT_WINDOW) -> xr.Dataset:
    """The paper's observables at every time of a result Dataset.

    Returns a Dataset over ``time`` with front_position, contact_angle,
    apex_contact_angle, ridge_height, ridge_position, h_max, volume, biomass,
    free_energy and the osmotic pressure difference at the contact line
    (osmotic_pressure_difference and its entropic and interfacial parts).

    Each profile is analysed by :func:`~osmofilm.run.front.front_position`,
    :func:`contact_angle`, :func:`apex_contact_angle` and :func:`ridge`; the
    pressure differences are :func:`osmofilm.model.physics.osmotic_pressure_parts`
    with phi and p linearly interpolated at x = r (NaN where there is no
    front).  volume, biomass, free_energy and grand_potential are copied from
    ``ds`` where it has them (integrals on the computational grids).

    In radial geometry (``grid_geometry = 'radial'``, :func:`geometry_of`) x is the
    radius: front_position is the colony radius, the parabola fit is that of a
    cap of revolution (``h = h0 - theta^2 r^2 / (4 h0)`` has the profile of the
    planar cap in r, so the same ``2 sqrt(a c)`` is its angle), the apex estimate
    uses the axisymmetric curvature (``p_c = 4 a``, :func:`apex_contact_angle`),
    and the copied integrals are over the disc (volume and biomass in h_a L^2,
    energies in gamma_h h_a^2).

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.run.driver.simulate` (or loaded with
        :func:`osmofilm.io.results.load`): ``h``, ``xi``, ``phi`` and ``pressure``
        over ``(time, x)``, and the ``param_*`` attributes.
    window : float
        Contact-angle fit window (see :func:`contact_angle`), in (0, 1).
        Default :data:`DEFAULT_FIT_WINDOW`.

    Returns
    -------
    xarray.Dataset
        One ``(time,)`` variable per observable, each with ``long_name`` and
        ``units`` attributes: front_position and ridge_position (L),
        contact_angle and apex_contact_angle (h_a / L), ridge_height and h_max
        (h_a), the three osmotic pressure differences (gamma_h h_a / L^2), and
        the copied integrals.  The attributes are those of ``ds`` plus
        ``contact_angle_window``.

    Examples
    --------
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> obs = osmofilm.observables(ds)
    >>> obs.sizes["time"] == ds.sizes["time"]
    True
    >>> round(float(obs["contact_angle"][0]), 3)  # the initial drop: theta_eq = 0.7746
    0.775
    >>> print(f"r = {float(obs['front_position'][-1]):.0f} L, "
    ...       f"ridge {float(obs['ridge_height'][-1]):.1f} h_a at t = {float(obs['time'][-1]):g} T")
    r = 48 L, ridge 3.1 h_a at t = 1000 T
    >>> obs["front_position"].attrs["units"]
    'L'
    """

    params: Parameters = parameters_of(ds)
    geometry = geometry_of(ds)
    radial = geometry == "radial"
    x = ds["x"].values
    h, xi = ds["h"].values, ds["xi"].values
    phi, p = ds["phi"].values, ds["pressure"].values
    n = h.shape[0]
    out = {
        k: np.full(n, np.nan)
        for k in (
            "front_position",
            "contact_angle",
            "apex_contact_angle",
            "ridge_height",
            "ridge_position",
            "h_max",
            "osmotic_pressure_difference",
            "osmotic_pressure_entropic",
            "osmotic_pressure_interface",
        )
    }
    for i in range(n):
        r = front_position(x, h[i])
        out["front_position"][i] = r
        out["contact_angle"][i] = contact_angle(x, h[i], window)
        apex = int(np.argmax(h[i]))
        out["h_max"][i] = h[i, apex]
        out["apex_contact_angle"][i] = apex_contact_angle(h[i, apex], p[i, apex], geometry)
        out["ridge_height"][i], out["ridge_position"][i] = ridge(x, xi[i])
        if np.isfinite(r):
            phi_r = np.interp(r, x, phi[i])
            p_r = np.interp(r, x, p[i])
            entropic, interface = physics.osmotic_pressure_parts(p_r, phi_r, params)
            out["osmotic_pressure_entropic"][i] = entropic
            out["osmotic_pressure_interface"][i] = interface
            out["osmotic_pressure_difference"][i] = entropic + interface
    meta = {
        "front_position": (
            "colony radius r (inflection point of h)"
            if radial
            else "front position r (inflection point of h)",
            "L",
        ),
        "contact_angle": (
            f"contact angle 2 sqrt(a c) of the parabola fit (window {window})",
            "h_a/L",
        ),
        "apex_contact_angle": (
            "contact angle sqrt(p_c (h_max - 1)) from the apex of a cap of revolution"
            if radial
            else "contact angle sqrt(2 p_c (h_max - 1)) from the apex",
            "h_a/L",
        ),
        "ridge_height": ("wetting ridge height max(xi) - xi(far end)", "h_a"),
        "ridge_position": ("position of max(xi)", "L"),
        "h_max": ("maximal film height", "h_a"),
        "osmotic_pressure_difference": ("Pi - Pi_s at the contact line", "gamma_h h_a / L^2"),
        "osmotic_pressure_entropic": (
            "entropic part of Pi - Pi_s at the contact line",
            "gamma_h h_a / L^2",
        ),
        "osmotic_pressure_interface": (
            "interfacial part of Pi - Pi_s at the contact line",
            "gamma_h h_a / L^2",
        ),
    }
    result = xr.Dataset(coords={"time": ds["time"]})
    for name, values in out.items():
        long_name, units = meta[name]
        result[name] = ("time", values, {"long_name": long_name, "units": units})
    for name in ("volume", "biomass", "free_energy", "grand_potential"):
        if name in ds:
            result[name] = ds[name]
    result.attrs = dict(ds.attrs)
    result.attrs["contact_angle_window"] = float(window)
    return result


@dataclass(frozen=True)
class SpreadingSpeed:
    """A fitted front speed (units of L/T) over ``[window_start, window_end]``.

    ``steady`` is True when the slopes fitted separately to the two halves of
    the window differ by at most ``steadiness`` (relative) of the overall slope;
    ``error`` is the larger of the slope's standard error and half that
    difference.  Returned by :func:`spreading_speed`; all fields are scalars
    and attributes of the same name.

    Parameters
    ----------
    speed : float
        Least-squares slope of the front position over the window (units of
        L / T); NaN if fewer than 4 finite front positions are available.
    error : float
        Uncertainty of ``speed`` (units of L / T).
    steady : bool
        Whether the two half-window slopes agree to ``steadiness`` (and the
        speed is not zero).
    window_start : float
        Time of the first sample in the fit (units of T).
    window_end : float
        Time of the last sample in the fit (units of T).
    samples : int
        Number of samples (finite front positions) in the fit.

    Examples
    --------
    >>> import xarray as xr
    >>> t = np.linspace(0.0, 1e6, 41)
    >>> obs = xr.Dataset({"front_position": ("time", 50.0 + 1e-4 * t)}, coords={"time": t})
    >>> fit = osmofilm.spreading_speed(obs)
    >>> round(fit.speed, 10), fit.steady, fit.window_start, fit.window_end, fit.samples
    (0.0001, True, 500000.0, 1000000.0, 21)
    """

    speed: float
    error: float
    steady: bool
    window_start: float
    window_end: float
    samples: int


def _slope(t, r):
    """(slope, its standard error) of the least-squares line through (t, r)."""
    fit = linregress(t, r)
    return float(fit.slope), float(fit.stderr)


def spreading_speed(
    obs: xr.Dataset, window: float = 0.5, steadiness: float = 0.05
) -> SpreadingSpeed:
    """Slope of front_position(t) over the late window ``t >= (1 - window) t_last``.

    Only finite front positions are used; the window holds the samples with
    ``t >= (1 - window) t_last`` of those.  The two half-window slopes (each
    half split at the window's midpoint time) decide ``steady``.

    Parameters
    ----------
    obs : xarray.Dataset
        Output of :func:`observables` (``front_position`` over ``time``), or a
        simulation result, whose observables are taken first.
    window : float
        Fraction of the elapsed time, at its end, used for the fit, in (0, 1]
        (dimensionless).  Default 0.5.
    steadiness : float
        Largest relative difference between the half-window slopes for ``steady``
        (dimensionless).  Default 0.05.

    Returns
    -------
    SpreadingSpeed
        The fit (speed in L / T, window in T); speed and error NaN if fewer
        than 4 samples are available.

    Raises
    ------
    ValueError
        If ``window`` is not in (0, 1].

    Examples
    --------
    A front moving at 1e-4 L/T from x = 50:

    >>> import xarray as xr
    >>> t = np.linspace(0.0, 1e6, 41)
    >>> obs = xr.Dataset({"front_position": ("time", 50.0 + 1e-4 * t)}, coords={"time": t})
    >>> fit = osmofilm.spreading_speed(obs)
    >>> print(f"{fit.speed:.2e} L/T, steady: {fit.steady}")
    1.00e-04 L/T, steady: True
    >>> fit.error < 1e-12
    True
    """
    if "front_position" not in obs:  # a simulation result: take its observables first
        obs = observables(obs)
    if not (0 < window <= 1):
        raise ValueError(f"window must be in (0, 1], got {window!r}")
    t = obs["time"].values.astype(float)
    r = obs["front_position"].values.astype(float)
    ok = np.isfinite(r)
    t, r = t[ok], r[ok]
    if t.size < 4:
        return SpreadingSpeed(
            float("nan"), float("nan"), False, float("nan"), float("nan"), int(t.size)
        )
    late = t >= (1.0 - window) * t[-1]
    tl, rl = t[late], r[late]
    if tl.size < 4:
        return SpreadingSpeed(
            float("nan"), float("nan"), False, float(tl[0]), float(t[-1]), int(tl.size)
        )
    speed, stderr = _slope(tl, rl)
    mid = 0.5 * (tl[0] + tl[-1])
    first, second = tl <= mid, tl >= mid
    if np.count_nonzero(first) >= 2 and np.count_nonzero(second) >= 2:
        v1, _ = _slope(tl[first], rl[first])
        v2, _ = _slope(tl[second], rl[second])
        spread = abs(v2 - v1)
    else:
        spread = float("inf")
    steady = bool(np.isfinite(spread) and spread <= steadiness * abs(speed) and speed != 0)
    return SpreadingSpeed(
        speed, max(stderr, 0.5 * spread), steady, float(tl[0]), float(tl[-1]), int(tl.size)
    )


def classify(
    obs: xr.Dataset,
    arrest_tolerance: float = 1e-3,
    min_advance: float = 0.02,
    min_time: float = 1e6,
) -> str:
    """'spreading', 'arrested' or 'undecided' from the front position over time.

    - 'arrested': the front stayed within ``arrest_tolerance * r`` of its final
      position over the last 2/3 of the elapsed time
      (:func:`osmofilm.run.front.stationary_front`).
    - 'spreading': the run ended because the front reached the domain end, or the
      late-window speed (:func:`spreading_speed`) is steady, positive, and moved
      the front by more than ``min_advance * r`` across the window.
    - 'undecided': neither (e.g. a front still slowing down, or a run too short).

    The rules are tried in the order 'front reached the end' (the attribute
    ``status == 'front_reached_end'`` of a result), 'arrested', 'spreading'.

    Parameters
    ----------
    obs : xarray.Dataset
        Output of :func:`observables` (``front_position`` over ``time``), or a
        simulation result, whose observables are taken first.
    arrest_tolerance : float
        Relative tolerance of the arrest test (dimensionless).  Default 1e-3.
    min_advance : float
        Least advance across the fit window, relative to the final front
        position, for 'spreading' (dimensionless).  Default 0.02.
    min_time : float
        Earliest final time (units of T) at which a run can be 'arrested'.
        Default 1e6.

    Returns
    -------
    str
        One of ``'spreading'``, ``'arrested'``, ``'undecided'``.

    Examples
    --------
    >>> import xarray as xr
    >>> t = np.linspace(0.0, 1e7, 41)
    >>> moving = xr.Dataset({"front_position": ("time", 50.0 + 1e-5 * t)}, coords={"time": t})
    >>> osmofilm.classify(moving)
    'spreading'
    >>> osmofilm.classify(moving.assign(front_position=("time", np.full(t.size, 60.0))))
    'arrested'

    A short simulation cannot be judged yet:

    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> osmofilm.classify(ds)
    'undecided'
    """
    if "front_position" not in obs:  # a simulation result: take its observables first
        obs = observables(obs)
    t = obs["time"].values.astype(float)
    r = obs["front_position"].values.astype(float)
    if obs.attrs.get("status") == "front_reached_end":
        return "spreading"
    if stationary_front(t, r, tolerance=arrest_tolerance, min_time=min_time):
        return "arrested"
    fit = spreading_speed(obs)
    if (
        fit.steady
        and fit.speed > 0
        and fit.speed * (fit.window_end - fit.window_start) > min_advance * abs(r[-1])
    ):
        return "spreading"
    return "undecided"


#: Largest distance (units of L) between the front of a steady state and a run's
#: last front for the run to be "at" that state (:func:`verdict`).
STEADY_MATCH = 1.0


@dataclass(frozen=True)
class Verdict:
    """One run's class and the evidence for it (:func:`verdict`).

    Parameters
    ----------
    regime : str
        'arrested', 'spreading' or 'undecided'.
    source : str
        What decided it: 'time stepping' (the front over time, :func:`classify`;
        the steady solvers agreed, were not asked or did not converge) or
        'steady solver' (they decided a run time stepping left undecided, or
        overruled a class they contradict).
    stepped : str
        The class from time stepping alone (:func:`classify`).
    reason : str
        The rule that decided, in words.
    time : float
        The run's last time (units of T).
    front : float
        The run's last front position (units of L).
    speed : float
        The run's late front speed (:func:`spreading_speed`, units of L/T).
    decelerating : bool
        The slope of the second half of the late window is below that of the
        first half (the front slows down).
    steady_front : float
        Front of the steady state Newton converged to from the run's last state
        (:func:`osmofilm.arrested_state`; units of L), NaN if not asked or failed.
    steady_stability : str
        Its stability verdict: 'stable', 'unstable' or 'marginal' (``|rate|``
        within ``steady_stability_scale``), '' if none.
    steady_leading_growth_rate : float
        Its leading growth rate of perturbations (units of 1/T), NaN if none.
    steady_residual : float
        Newton's scaled residual norm at the steady state, NaN if none.
    steady_error : str
        Why the steady solve failed ('' if it converged or was not asked).
    front_speed : float
        Speed of the travelling front at the run's parameters
        (:func:`osmofilm.travelling_front` from the run's last state; units of
        L/T): > 0 a spreading front exists, < 0 the film's edge recedes; NaN if
        not asked or failed.
    front_error : str
        Why the travelling front failed ('' if it converged or was not asked).

    Examples
    --------
    >>> v = osmofilm.Verdict("arrested", "time stepping", "arrested", "stationary front",
    ...                      1e9, 380.8, 0.0, False)
    >>> v.as_attrs()["verdict_regime"], v.as_attrs()["verdict_steady_front"]
    ('arrested', nan)
    """

    regime: str
    source: str
    stepped: str
    reason: str
    time: float
    front: float
    speed: float
    decelerating: bool
    steady_front: float = float("nan")
    steady_stability: str = ""
    steady_leading_growth_rate: float = float("nan")
    steady_residual: float = float("nan")
    steady_error: str = ""
    front_speed: float = float("nan")
    front_error: str = ""

    def as_attrs(self, prefix: str = "verdict_") -> dict:
        """The fields as netCDF attributes ``<prefix><field>`` (booleans as 0/1)."""
        out = {}
        for name, value in self.__dict__.items():
            out[prefix + name] = int(value) if isinstance(value, bool) else value
        return out


def _late_slopes(t: np.ndarray, r: np.ndarray, window: float = 0.5) -> tuple[float, float]:
    """Slopes of r(t) over the two halves of the late window (NaN if too few)."""
    ok = np.isfinite(r)
    t, r = t[ok], r[ok]
    if t.size < 4:
        return float("nan"), float("nan")
    late = t >= (1.0 - window) * t[-1]
    tl, rl = t[late], r[late]
    mid = 0.5 * (tl[0] + tl[-1]) if tl.size else 0.0
    first, second = tl <= mid, tl >= mid
    if np.count_nonzero(first) < 2 or np.count_nonzero(second) < 2:
        return float("nan"), float("nan")
    return _slope(tl[first], rl[first])[0], _slope(tl[second], rl[second])[0]


def _short(exc: Exception) -> str:
    text = f"{type(exc).__name__}: {exc}"
    return text if len(text) <= 300 else text[:297] + "..."


def verdict(
    run: xr.Dataset,
    params: Parameters | None = None,
    *,
    steady: bool = True,
    match: float = STEADY_MATCH,
    min_time: float = 1e6,
    arrested=None,
    front=None,
) -> Verdict:
    """One class per run that never contradicts the steady solvers.

    Time stepping (:func:`classify`) gives the run's first class; then, unless the
    run's front reached the domain end or the run is shorter than ``min_time``,
    the steady solvers are asked from the run's **own last state**:
    :func:`osmofilm.arrested_state` (Newton on the pinned problem, the front an
    unknown) and, where that gives no arrested state for this run,
    :func:`osmofilm.travelling_front` (the front travelling at constant speed v).
    They are asked for every such run, not only for creeping ones: the default
    drop at s = 1e4, g = 1.3e-6 spreads at a steady 1.2e-5 L/T at t = 1e7 yet
    arrests at 380.8 L (no travelling front spreads there: v = -5.4e-7 L/T).

    With r the run's last front (L), v its late speed (:func:`spreading_speed`,
    L/T), r_s the front of the steady state Newton converges to and v_f the
    travelling front's speed, the rules, in order:

    1. The front reached the domain end (``status == 'front_reached_end'``):
       'spreading' (time stepping; no steady solve).
    2. Newton converged to a 'stable' or 'marginal' state (its
       ``steady_stability``; marginal: ``|rate|`` within the stability scale, say
       1e-10 / T) with ``|r_s - r| <= match`` (L): 'arrested' -- the run is at
       that state.
    3. It converged to such a state ahead of the run's front in the direction the
       front moves (``(r_s - r) v > 0``), and either no travelling front spreads
       (v_f <= 0, or it failed) or the front decelerates (the late window's second
       half slope below its first): 'arrested' -- the run relaxes into that state.
    4. Otherwise, a travelling front with v_f > 0: 'spreading'.
    5. Otherwise the time-stepped class stands, except that 'spreading' against a
       travelling front that converged with v_f <= 0 (no spreading front exists)
       and 'arrested' at an unstable state (``|r_s - r| <= match``) become
       'undecided'.

    'arrested' from time stepping (front stationary, :func:`classify`) is kept
    whenever Newton does not find an unstable state at its front; Newton only
    confirms it.  ``source`` is 'steady solver' where the steady solvers changed
    or decided the class, else 'time stepping'; 'undecided' remains only where
    neither route decides.

    Parameters
    ----------
    run : xarray.Dataset
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` with its
        checkpoint state (``checkpoint_h``; also one loaded with
        :func:`osmofilm.load`); with ``steady=False`` also its observables
        (:func:`observables`).
    params : Parameters, optional
        The run's parameters (default: those of its ``param_*`` attributes).
    steady : bool
        Ask the steady solvers (default True); False gives :func:`classify`'s
        class with source 'time stepping'.
    match : float
        Largest ``|r_s - r|`` (units of L) at which the run is at the steady
        state, > 0.  Default :data:`STEADY_MATCH` (1 L).
    min_time : float
        Runs shorter than this (units of T) keep their time-stepped class: their
        state is too early for Newton.  Default 1e6.
    arrested, front : callable, optional
        The steady solvers (default :func:`osmofilm.arrested_state`, called
        ``(params, guess=run, method='pinned')``, and
        :func:`osmofilm.travelling_front`, ``(params, guess=run, speed=v0)``);
        stand-ins for tests.

    Returns
    -------
    Verdict
        The class, its source, the rule and the evidence (``as_attrs()`` for
        netCDF attributes).

    Raises
    ------
    ValueError
        ``run`` is not a Dataset of a simulation with its checkpoint state (with
        ``steady``), ``params`` is not a Parameters, ``match`` is not > 0 or
        ``min_time`` is negative.

    Examples
    --------
    A short run is judged by time stepping alone (too early for Newton):

    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> v = osmofilm.verdict(ds)
    >>> v.regime, v.source, v.reason
    ('undecided', 'time stepping', 'run shorter than min_time = 1e+06 T')
    >>> osmofilm.verdict(ds.h)
    Traceback (most recent call last):
    ...
    ValueError: run must be a result of osmofilm.simulate (an xarray.Dataset), got DataArray
    """
    if not isinstance(run, xr.Dataset):
        raise ValueError(
            f"run must be a result of osmofilm.simulate (an xarray.Dataset), "
            f"got {type(run).__name__}"
        )
    if steady and "checkpoint_h" not in run:
        raise ValueError(
            "run must be a result of osmofilm.simulate with its checkpoint state "
            "(checkpoint_h); observables or a sweep's point are not enough"
        )
    if params is None:
        params = parameters_of(run)
    elif not isinstance(params, Parameters):
        raise ValueError(f"params must be an osmofilm.Parameters, got {type(params).__name__}")
    if not (np.isfinite(match) and match > 0):
        raise ValueError(f"match must be > 0 (units of L), got {match!r}")
    if not (np.isfinite(min_time) and min_time >= 0):
        raise ValueError(f"min_time must be >= 0 (units of T), got {min_time!r}")
    obs = run if "front_position" in run else observables(run)
    stepped = classify(obs)
    t = obs["time"].values.astype(float)
    r_all = obs["front_position"].values.astype(float)
    fit = spreading_speed(obs)
    v1, v2 = _late_slopes(t, r_all)
    base = dict(
        stepped=stepped,
        time=float(t[-1]),
        front=float(r_all[-1]),
        speed=float(fit.speed),
        decelerating=bool(np.isfinite(v1) and np.isfinite(v2) and v2 < v1),
    )
    if not steady:
        return Verdict(stepped, "time stepping", reason="steady solvers not asked", **base)
    if run.attrs.get("status") == "front_reached_end":
        return Verdict(
            "spreading", "time stepping", reason="the front reached the domain end", **base
        )
    if t[-1] < min_time:
        return Verdict(
            stepped, "time stepping", reason=f"run shorter than {min_time = :g} T", **base
        )
    if arrested is None:
        from ..run.steady import arrested_state as arrested
    if front is None:
        from ..run.fronts import travelling_front as front
    r, v = base["front"], base["speed"]
    evidence: dict = {}
    try:
        state = arrested(params, guess=run, method="pinned")
    except Exception as exc:  # no arrested state from here: a spreading film, or no film
        evidence["steady_error"] = _short(exc)
        state = None
    at = ahead = False
    stability = ""
    if state is not None:
        a = state.attrs
        if a.get("status") != "steady":
            evidence["steady_error"] = f"status {a.get('status')!r}"
        else:
            r_s = float(a.get("steady_front", np.nan))
            if not np.isfinite(r_s) and "h" in state:
                r_s = float(front_position(state["x"].values, state["h"].values[0]))
            if not np.isfinite(r_s):
                r_s = float(a.get("steady_centre", np.nan))
            stability = str(a.get("steady_stability", ""))
            if not stability and "steady_stable" in a:
                stability = "stable" if int(a["steady_stable"]) == 1 else "unstable"
            evidence.update(
                steady_front=r_s,
                steady_stability=stability,
                steady_leading_growth_rate=float(a.get("steady_leading_growth_rate", np.nan)),
                steady_residual=float(a.get("steady_residual", np.nan)),
            )
            near = bool(abs(r_s - r) <= match)
            attracting = stability in ("stable", "marginal")
            at = near and attracting
            ahead = attracting and not near and np.isfinite(v) and (r_s - r) * v > 0
            if near and stability == "unstable" and stepped == "arrested":
                return Verdict(
                    "undecided",
                    "steady solver",
                    reason=f"the front is stationary at an unstable steady state "
                    f"(|r_s - r| = {abs(r_s - r):.3g} L)",
                    **base,
                    **evidence,
                )
    if stepped == "arrested" and not at:
        return Verdict(
            "arrested",
            "time stepping",
            reason="stationary front (the steady solver did not confirm it)",
            **base,
            **evidence,
        )
    if at:
        source = "time stepping" if stepped == "arrested" else "steady solver"
        return Verdict(
            "arrested",
            source,
            reason=f"at a {stability} steady state: |r_s - r| = "
            f"{abs(evidence['steady_front'] - r):.3g} L <= {match:g} L",
            **base,
            **evidence,
        )
    v_f = float("nan")
    try:
        v0 = v if np.isfinite(v) and v > 1e-6 else 1e-6
        v_f = float(front(params, guess=run, speed=v0).speed)
        evidence["front_speed"] = v_f
    except Exception as exc:  # no travelling front (radial, no film, no convergence)
        evidence["front_error"] = _short(exc)
    gap = f"r_s - r = {evidence.get('steady_front', np.nan) - r:.3g} L"
    if ahead and not v_f > 0:
        return Verdict(
            "arrested",
            "steady solver",
            reason=f"moving towards a {stability} steady state ({gap}, v = {v:.3g} L/T) "
            f"and no travelling front spreads (v_f = {v_f:.3g} L/T)",
            **base,
            **evidence,
        )
    if ahead and base["decelerating"]:
        return Verdict(
            "arrested",
            "steady solver",
            reason=f"slowing down towards a {stability} steady state ({gap}, "
            f"v = {v:.3g} L/T; a travelling front spreads at v_f = {v_f:.3g} L/T)",
            **base,
            **evidence,
        )
    if v_f > 0:
        source = "time stepping" if stepped == "spreading" else "steady solver"
        return Verdict(
            "spreading",
            source,
            reason=f"a travelling front spreads at v_f = {v_f:.3g} L/T and no stable steady "
            f"state lies at or ahead of the front",
            **base,
            **evidence,
        )
    if stepped == "spreading" and np.isfinite(v_f):
        return Verdict(
            "undecided",
            "steady solver",
            reason=f"no travelling front spreads (v_f = {v_f:.3g} L/T) and no stable "
            "steady state lies at or ahead of the front",
            **base,
            **evidence,
        )
    return Verdict(
        stepped,
        "time stepping",
        reason="the steady solvers did not decide",
        **base,
        **evidence,
    )
