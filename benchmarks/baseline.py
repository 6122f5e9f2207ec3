"""The hand-written baseline: the same discretisation integrated by scipy's BDF.

What a careful user would write: the algebraic unknowns (p, mu_Psi) are
eliminated, so the model is an ODE in (h, Psi, xi); ``solve_ivp(method="BDF")``
gets the exact sparse Jacobian of that ODE, built from osmofilm's analytic DAE
Jacobian by eliminating the algebraic block (J_ode = -J_dd + J_da J_ad, since
J_aa = I).  Regridding follows the same :class:`RegridPolicy` as osmofilm: a
terminal event stops the integration when the front leaves the band, the state
is transferred by the same conservative routine and the integration restarts.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from osmofilm.model import physics
from osmofilm.model.initial import State, drop_radius, parabolic_drop
from osmofilm.run.front import front_position
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.regrid import RegridPolicy, transfer


class OdeForm:
    """The DAE with p and mu_Psi eliminated: u = [h_0, Psi_0, xi_0, h_1, ...]."""

    def __init__(self, params, grid):
        self.dae = FilmDAE(params, grid)
        self.grid = grid
        n, N = self.dae.nvar, grid.size

        def interleaved(positions):  # node-major indices, in the order given per node
            return (np.arange(N)[:, None] * n + np.array(positions)[None, :]).ravel()

        # u = [h, Psi, xi] per node; the algebraic pair in the order (p, m) for both
        # unknowns and equations, so that dF_alg/dy_alg is the identity.
        index, row = self.dae.layout.index, self.dae.layout.row
        fields, potentials = ("h", "psi", "xi"), ("pressure", "chemical_potential")
        self.diff = interleaved([index[u] for u in fields])
        self.diff_eq = interleaved([row[u] for u in fields])
        self.alg = interleaved([index[b] for b in potentials])
        self.alg_eq = interleaved([row[b] for b in potentials])
        self._res = np.empty(self.dae.size)
        self._zeros = np.zeros(self.dae.size)
        self.steps = 0

    def full_state(self, u):
        h, psi, xi = u[0::3], u[1::3], u[2::3]
        hc = np.maximum(h, 1e-2)
        phi = np.clip(psi / hc, 1e-12, 1 - 1e-12)
        p = physics.disjoining_slope(hc) - self.grid.laplacian(hc + xi)
        m = physics.biomass_potential(phi, self.dae.params.wetting_parameter)
        return self.dae.pack(h, psi, xi, p, m)

    def rhs(self, t, u):
        self.dae.residual(t, self.full_state(u), self._zeros, self._res)
        return -self._res[self.diff_eq]

    def jac(self, t, u):
        J = self.dae.jacobian_matrix(self.full_state(u), 0.0).tocsr()
        d, a, d_eq, a_eq = self.diff, self.alg, self.diff_eq, self.alg_eq
        J_dd = J[d_eq][:, d]
        J_da = J[d_eq][:, a]
        J_ad = J[a_eq][:, d]
        return (-J_dd + J_da @ J_ad).tocsc()

    def pack(self, state: State):
        u = np.empty(3 * self.grid.size)
        u[0::3], u[1::3], u[2::3] = state.h, state.psi, state.xi
        return u

    def state(self, u) -> State:
        return State(u[0::3].copy(), u[1::3].copy(), u[2::3].copy())


def scipy_run(params, t_end, length=2000.0, h0max=20.0, policy=None, rtol=1e-6, atol=1e-8):
    """Integrate with scipy BDF and the same regridding; returns a summary dict."""
    policy = policy or RegridPolicy()
    centre = drop_radius(h0max)
    grid = policy.grid_for(length, centre)
    state = parabolic_drop(grid, params, h0max=h0max)
    t, steps, nfev, njev, nlu, regrids = 0.0, 0, 0, 0, 0, 0
    wall = time.perf_counter()
    while t < t_end:
        ode = OdeForm(params, grid)
        counter = {"calls": 0}

        def leaves_band(tt, u, ode=ode, centre=centre, counter=counter):
            counter["calls"] += 1
            r = front_position(ode.grid.nodes, u[0::3])
            return abs(r - centre) - policy.trigger * policy.band if np.isfinite(r) else -1.0

        leaves_band.terminal = True
        sol = solve_ivp(
            ode.rhs,
            (t, t_end),
            ode.pack(state),
            method="BDF",
            jac=ode.jac,
            rtol=rtol,
            atol=atol,
            events=leaves_band,
            t_eval=[t_end],
        )
        if sol.status < 0:
            raise RuntimeError(f"scipy BDF failed at t = {t:g}: {sol.message}")
        nfev, njev, nlu = nfev + sol.nfev, njev + sol.njev, nlu + sol.nlu
        steps += counter["calls"]  # one event evaluation per accepted step (plus root finding)
        if sol.status == 1:  # left the band: regrid at the event
            t = float(sol.t_events[0][0])
            u = sol.y_events[0][0]
            front = front_position(grid.nodes, u[0::3])
            new = policy.grid_for(length, front)
            state = transfer(grid, new, ode.state(u))
            grid, centre, regrids = new, front, regrids + 1
        else:
            t = t_end
            state = ode.state(sol.y[:, -1])
    wall = time.perf_counter() - wall
    return {
        "front": front_position(grid.nodes, state.h),
        "wall_s": wall,
        "steps": steps,
        "nfev": nfev,
        "njev": njev,
        "nlu": nlu,
        "regrids": regrids,
        "volume": grid.integrate(state.h),
        "nodes": grid.size,
    }
