"""Observables of a result: front position, contact angle, ridge height, ...

Functions on single profiles take node arrays ``x`` (N,) and field arrays (N,);
:func:`observables` applies them to every time of a result Dataset (also one
loaded from netCDF) and returns a Dataset over ``time``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from . import physics
from .front import LAYER_HEIGHT, front_position, stationary_front
from .parameters import Parameters, parameters_of

__all__ = [
    "front_position", "contact_angle", "apex_contact_angle", "ridge", "observables",
    "spreading_speed", "classify", "SpreadingSpeed", "DEFAULT_FIT_WINDOW", "LAYER_HEIGHT",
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


def apex_contact_angle(h_max: float, apex_pressure: float) -> float:
    """Cross-check of the contact angle from the apex: sqrt(2 p_c (h_max - 1))."""
    return float(np.sqrt(max(2.0 * apex_pressure * (h_max - LAYER_HEIGHT), 0.0)))


def ridge(x: np.ndarray, xi: np.ndarray) -> tuple[float, float]:
    """Wetting ridge (height, position): ``max(xi) - xi(far end)`` and where the max is."""
    xi = np.asarray(xi, float)
    k = int(np.argmax(xi))
    return float(xi[k] - xi[-1]), float(np.asarray(x)[k])


def observables(ds: xr.Dataset, window: float = DEFAULT_FIT_WINDOW) -> xr.Dataset:
    """The paper's observables at every time of a result Dataset.

    Returns a Dataset over ``time`` with front_position, contact_angle,
    apex_contact_angle, ridge_height, ridge_position, h_max, volume, biomass,
    free_energy and the osmotic pressure difference at the contact line
    (osmotic_pressure_difference and its entropic and interfacial parts).
    """

    params: Parameters = parameters_of(ds)
    x = ds["x"].values
    h, xi = ds["h"].values, ds["xi"].values
    phi, p = ds["phi"].values, ds["pressure"].values
    n = h.shape[0]
    out = {k: np.full(n, np.nan) for k in (
        "front_position", "contact_angle", "apex_contact_angle", "ridge_height",
        "ridge_position", "h_max", "osmotic_pressure_difference", "osmotic_pressure_entropic",
        "osmotic_pressure_interface")}
    for i in range(n):
        r = front_position(x, h[i])
        out["front_position"][i] = r
        out["contact_angle"][i] = contact_angle(x, h[i], window)
        apex = int(np.argmax(h[i]))
        out["h_max"][i] = h[i, apex]
        out["apex_contact_angle"][i] = apex_contact_angle(h[i, apex], p[i, apex])
        out["ridge_height"][i], out["ridge_position"][i] = ridge(x, xi[i])
        if np.isfinite(r):
            phi_r = np.interp(r, x, phi[i])
            p_r = np.interp(r, x, p[i])
            entropic, interface = physics.osmotic_pressure_parts(p_r, phi_r, params)
            out["osmotic_pressure_entropic"][i] = entropic
            out["osmotic_pressure_interface"][i] = interface
            out["osmotic_pressure_difference"][i] = entropic + interface
    meta = {
        "front_position": ("front position r (inflection point of h)", "L"),
        "contact_angle": (f"contact angle 2 sqrt(a c) of the parabola fit (window {window})", "h_a/L"),
        "apex_contact_angle": ("contact angle sqrt(2 p_c (h_max - 1)) from the apex", "h_a/L"),
        "ridge_height": ("wetting ridge height max(xi) - xi(far end)", "h_a"),
        "ridge_position": ("position of max(xi)", "L"),
        "h_max": ("maximal film height", "h_a"),
        "osmotic_pressure_difference": ("Pi - Pi_s at the contact line", "gamma_h h_a / L^2"),
        "osmotic_pressure_entropic": ("entropic part of Pi - Pi_s at the contact line",
                                      "gamma_h h_a / L^2"),
        "osmotic_pressure_interface": ("interfacial part of Pi - Pi_s at the contact line",
                                       "gamma_h h_a / L^2"),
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
    difference.
    """

    speed: float
    error: float
    steady: bool
    window_start: float
    window_end: float
    samples: int


def _slope(t, r):
    A = np.vstack([t, np.ones_like(t)]).T
    coef, residual, *_ = np.linalg.lstsq(A, r, rcond=None)
    dof = max(t.size - 2, 1)
    sigma2 = float(residual[0]) / dof if residual.size else 0.0
    stderr = np.sqrt(sigma2 / max(np.sum((t - t.mean()) ** 2), 1e-300))
    return float(coef[0]), float(stderr)


def spreading_speed(obs: xr.Dataset, window: float = 0.5, steadiness: float = 0.05) -> SpreadingSpeed:
    """Slope of front_position(t) over the late window ``t >= (1 - window) t_last``.

    Parameters
    ----------
    obs : xarray.Dataset
        Output of :func:`observables` (``front_position`` over ``time``), or a
        simulation result, whose observables are taken first.
    window : float
        Fraction of the elapsed time, at its end, used for the fit, in (0, 1].
    steadiness : float
        Largest relative difference between the half-window slopes for ``steady``.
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
        return SpreadingSpeed(float("nan"), float("nan"), False, float("nan"), float("nan"), int(t.size))
    late = t >= (1.0 - window) * t[-1]
    tl, rl = t[late], r[late]
    if tl.size < 4:
        return SpreadingSpeed(float("nan"), float("nan"), False, float(tl[0]), float(t[-1]), int(tl.size))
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
    return SpreadingSpeed(speed, max(stderr, 0.5 * spread), steady, float(tl[0]), float(tl[-1]),
                          int(tl.size))


def classify(obs: xr.Dataset, arrest_tolerance: float = 1e-3, min_advance: float = 0.02,
             min_time: float = 1e6) -> str:
    """'spreading', 'arrested' or 'undecided' from the front position over time.

    - 'arrested': the front stayed within ``arrest_tolerance * r`` of its final
      position over the last 2/3 of the elapsed time
      (:func:`osmofilm.front.stationary_front`).
    - 'spreading': the run ended because the front reached the domain end, or the
      late-window speed (:func:`spreading_speed`) is steady, positive, and moved
      the front by more than ``min_advance * r`` across the window.
    - 'undecided': neither (e.g. a front still slowing down, or a run too short).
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
    if (fit.steady and fit.speed > 0
            and fit.speed * (fit.window_end - fit.window_start) > min_advance * abs(r[-1])):
        return "spreading"
    return "undecided"
