"""Observables of a result: front position, contact angle, ridge height, ...

Functions on single profiles take node arrays ``x`` (N,) and field arrays (N,);
:func:`observables` applies them to every time of a result Dataset (also one
loaded from netCDF) and returns a Dataset over ``time``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .front import LAYER_HEIGHT, front_position
from .parameters import Parameters

__all__ = [
    "front_position", "contact_angle", "apex_contact_angle", "ridge", "observables",
    "DEFAULT_FIT_WINDOW", "LAYER_HEIGHT",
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
    from .results import parameters_of

    params: Parameters = parameters_of(ds)
    x = ds["x"].values
    h, xi = ds["h"].values, ds["xi"].values
    phi, p = ds["phi"].values, ds["pressure"].values
    n = h.shape[0]
    out = {k: np.full(n, np.nan) for k in (
        "front_position", "contact_angle", "apex_contact_angle", "ridge_height",
        "ridge_position", "h_max", "osmotic_pressure_difference", "osmotic_pressure_entropic",
        "osmotic_pressure_interface")}
    log_eq = np.log1p(-params.phi_eq)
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
            entropic = (log_eq - np.log1p(-phi_r)) / params.wetting_parameter
            out["osmotic_pressure_entropic"][i] = entropic
            out["osmotic_pressure_interface"][i] = -p_r
            out["osmotic_pressure_difference"][i] = entropic - p_r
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
