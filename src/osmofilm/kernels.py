"""The DAE residual compiled with numba (optional: ``pip install 'osmofilm[fast]'``).

Same equations, same floors and the same order of floating-point operations as
:meth:`osmofilm.dae.FilmDAE.residual` (the tests hold the two equal to
round-off), written as one loop over the nodes.  The numpy residual is a chain of
about 45 array operations on ~800-element arrays, so its cost is mostly
per-call overhead (65-76 us at 790 nodes); the loop costs 22-28 us, most of it
the three logarithms/exponentials per node.  IDA calls the residual 3-4 times per
step (including the difference-quotient Jacobian), so this is the largest single
saving left on top of SUNDIALS' own per-step cost.

numba is imported only when a compiled residual is first asked for, so that
``import osmofilm`` stays light; the machine code is cached on disk
(``cache=True``) and compiles once per installation (about 1 s).
"""

from __future__ import annotations

import importlib.util
from typing import Callable

import numpy as np

from .dae import (E, EQ_E, EQ_H, EQ_M, EQ_P, EQ_PSI, EQ_XI, H, H_FLOOR, M, P, PHI_EPS, PSI, XI,
                  FilmDAE)

__all__ = ["numba_available", "compiled_residual", "resolve_backend", "BACKENDS"]

#: Accepted values of ``SolverSettings.residual``.
BACKENDS = ("auto", "numpy", "numba")

_kernel = None  # the compiled kernel, built on first use


def numba_available() -> bool:
    """True if numba can be imported (without importing it)."""
    return importlib.util.find_spec("numba") is not None


def resolve_backend(requested: str) -> str:
    """'numpy' or 'numba' for a requested backend; ValueError if it cannot be had."""
    if requested not in BACKENDS:
        raise ValueError(f"residual must be one of {BACKENDS}, got {requested!r}")
    if requested == "auto":
        return "numba" if numba_available() else "numpy"
    if requested == "numba" and not numba_available():
        raise ValueError("residual='numba' needs numba, which is not installed: "
                         "pip install 'osmofilm[fast]' (or use residual='numpy')")
    return requested


def _build_kernel():
    import math

    import numba

    def residual_kernel(y, yp, res, layout, constants, inv_dx, half_inv_vol, inv_vol, work):
        # layout: nvar, positions of (h, Psi, xi, p, m, e), rows of their equations,
        # track_exchange, growth on/off (see FilmDAE); constants: see _constants_array.
        n = layout[0]
        i_h, i_psi, i_xi, i_p, i_m, i_e = (layout[1], layout[2], layout[3], layout[4],
                                           layout[5], layout[6])
        r_h, r_psi, r_xi, r_p, r_m, r_e = (layout[7], layout[8], layout[9], layout[10],
                                           layout[11], layout[12])
        track, growth = layout[13], layout[14]
        ratio, wd, qo, inv_wm, log_solvent_eq = (constants[0], constants[1], constants[2],
                                                 constants[3], constants[4])
        g, psi_onset, inv_psi_max, phi_eq = constants[5], constants[6], constants[7], constants[8]
        k, sigma, inv_s = constants[9], constants[10], constants[11]
        h_floor, phi_eps = constants[12], constants[13]
        size = inv_vol.size
        h_node, phi_node = work[0], work[1]
        q_conv, q_cross, q_diff = work[2], work[3], work[4]
        disjoining, log_solvent = work[5], work[6]
        for i in range(size):
            b = i * n
            h = max(y[b + i_h], h_floor)
            phi = y[b + i_psi] / h
            phi = min(max(phi, phi_eps), 1.0 - phi_eps)
            hh = h * h
            inv_h3 = 1.0 / (hh * h)
            inv_eta = 1.0 / (1.0 + ratio * phi)
            h_node[i] = h
            phi_node[i] = phi
            q_conv[i] = hh * h * inv_eta
            q_cross[i] = q_conv[i] * phi
            q_diff[i] = (wd * h) * phi * inv_eta
            disjoining[i] = inv_h3 - inv_h3 * inv_h3
            log_solvent[i] = math.log1p(-phi)
        # Sweep the nodes carrying the flux through the face on the left (zero at the
        # no-flux ends); fluxes are kept as -2 F like the numpy residual.
        left_h = left_psi = left_xi = left_surface = 0.0
        for i in range(size):
            b = i * n
            if i < size - 1:
                c = b + n
                inv = inv_dx[i]
                dp = (y[c + i_p] - y[b + i_p]) * inv
                dm = (y[c + i_m] - y[b + i_m]) * inv
                right_h = (q_conv[i + 1] + q_conv[i]) * dp
                right_psi = (q_cross[i + 1] + q_cross[i]) * dp + (q_diff[i + 1] + q_diff[i]) * dm
                right_xi = (y[c + i_xi] - y[b + i_xi]) * inv
                right_surface = ((h_node[i + 1] + y[c + i_xi]) - (h_node[i] + y[b + i_xi])) * inv
            else:
                right_h = right_psi = right_xi = right_surface = 0.0
            h, phi = h_node[i], phi_node[i]
            p, m, xi = y[b + i_p], y[b + i_m], y[b + i_xi]
            j_o = qo * (-p - (log_solvent[i] - log_solvent_eq) * inv_wm)
            res[b + r_h] = (left_h - right_h) * half_inv_vol[i] + yp[b + i_h] - j_o
            value = (left_psi - right_psi) * half_inv_vol[i] + yp[b + i_psi]
            if growth:
                psi = phi * h
                value -= (g * (psi - psi_onset) * (1.0 - phi) * (1.0 - psi * inv_psi_max)
                          * -math.expm1(phi_eq - psi))
            res[b + r_psi] = value
            laplacian_xi = (right_xi - left_xi) * inv_vol[i]
            laplacian_surface = (right_surface - left_surface) * inv_vol[i]
            res[b + r_xi] = yp[b + i_xi] - k * (disjoining[i] - p + sigma * laplacian_xi
                                                - xi * inv_s)
            res[b + r_p] = p - disjoining[i] + laplacian_surface
            res[b + r_m] = m - (math.log(phi) - log_solvent[i]) * inv_wm
            if track:
                res[b + r_e] = yp[b + i_e] - j_o
            left_h, left_psi, left_xi, left_surface = right_h, right_psi, right_xi, right_surface

    try:
        return numba.njit(cache=True)(residual_kernel)
    except RuntimeError:
        # numba refuses to cache where neither the package folder nor a user cache
        # folder is writable; compile on every start (about 1 s) rather than fail.
        return numba.njit(cache=False)(residual_kernel)


def _constants_array(dae: FilmDAE) -> np.ndarray:
    c = dae.constants
    return np.array([c.ratio, c.wd, c.qo, c.inv_wm, c.log_solvent_eq, c.g, c.psi_onset,
                     c.inv_psi_max, c.phi_eq, c.k, c.sigma, c.inv_s, H_FLOOR, PHI_EPS])


def compiled_residual(dae: FilmDAE) -> Callable[[float, np.ndarray, np.ndarray, np.ndarray], None]:
    """An IDA residual callback ``f(t, y, yp, res)`` for ``dae``, compiled with numba.

    Raises ValueError if numba is not installed.
    """
    global _kernel
    resolve_backend("numba")
    if _kernel is None:
        _kernel = _build_kernel()
    kernel = _kernel
    layout = np.array([dae.nvar, H, PSI, XI, P, M, E, EQ_H, EQ_PSI, EQ_XI, EQ_P, EQ_M, EQ_E,
                       int(dae.track_exchange), int(dae.constants.growth)], dtype=np.int64)
    constants = _constants_array(dae)
    c = dae.constants
    inv_dx, half_inv_vol, inv_vol = (np.ascontiguousarray(a, dtype=float)
                                     for a in (c.inv_dx, c.half_inv_vol, c.inv_vol))
    work = np.empty((7, dae.grid.size))

    def residual(t, y, yp, res):
        kernel(y, yp, res, layout, constants, inv_dx, half_inv_vol, inv_vol, work)

    return residual
