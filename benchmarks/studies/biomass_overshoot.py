"""Why h_max and Psi rise above h* = 120 and Psi* = h* phi_eq = 60, planar and radial (issue #34).

    python benchmarks/studies/biomass_overshoot.py peaks        # where and when, 6 runs
    python benchmarks/studies/biomass_overshoot.py steady       # the arrested caps' biomass budget
    python benchmarks/studies/biomass_overshoot.py convergence  # radial peak: grid and tolerances
    python benchmarks/studies/biomass_overshoot.py flat         # a flat film: no transport, no excess

``peaks``: s = 1e4 (and 1e6) in both geometries, g = 1.3e-6 (arrest, to 2e8) and
g = 5.3e-6 (spreading, to 4e7): the largest h_max and max Psi over the run, when and
where they occur, phi there, and the values at the end.  ``steady``: the arrested caps
of s = 1e4, g = 1.3e-6 by Newton (``osmofilm.arrested_state`` from the runs), where
j_g changes sign, the biomass produced in the rim (Psi < Psi*) and lost in the centre
(Psi > Psi*), and the biomass flux through the circle (planar: the point) where
Psi = Psi*.  ``convergence``: the radial arrest run at fine spacings 0.25, 0.125,
0.0625, with the far field refined (max spacing 2, behind the front 4, against 8 and
16: the peak sits on the axis, far from the band) and at rtol = atol = 1e-8.  ``flat``: a uniform thick film (no gradients, so
no transport) in radial geometry relaxes to Psi = Psi* and h = h* exactly.

Each part prints JSON lines labelled with the UTC time and the osmofilm version; the
committed output is ``benchmarks/studies/results/biomass_overshoot.jsonl``.  Default
settings otherwise (the default mesh, IDA rtol = atol = 1e-6, domain [0, 2000]).
``PART --quick``: short runs (seconds; not the committed results).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
from _harness import quick_flag, taken_at

import osmofilm
from osmofilm.model.initial import State

S = 1e4
#: (growth rate, t_end) of the arrest and the spreading case.
CASES = {"arrest": (1.3e-6, 2e8), "spreading": (5.3e-6, 4e7)}
QUICK = {
    "peaks": {"t_scale": 0.01},
    "steady": {"t_end": 1e8},
    "convergence": {"t_end": 1e6, "spacings": (0.25,)},
    "flat": {"t_end": 1e6},
}


def _emit(record: dict) -> None:
    record = {**record, "osmofilm_version": osmofilm.__version__, "taken_at": taken_at()}
    print(json.dumps(record, default=float), flush=True)


def _peaks(ds) -> dict:
    """The largest h_max and max Psi over the run, when, where, phi there; the last ones."""
    h, psi, x, t = ds.h.values, ds.psi.values, ds.x.values, ds.time.values
    psi_star = ds.attrs["param_max_height"] * ds.attrs["param_phi_eq"]
    k, i = np.unravel_index(np.argmax(h), h.shape)
    kp, ip = np.unravel_index(np.argmax(psi), psi.shape)
    front = osmofilm.observables(ds).front_position.values
    return {
        "h_max_peak": float(h[k, i]),
        "h_max_peak_t": float(t[k]),
        "h_max_peak_x": float(x[i]),
        "h_max_peak_front": float(front[k]),
        "phi_at_h_max_peak": float(psi[k, i] / h[k, i]),
        "psi_max_peak": float(psi[kp, ip]),
        "psi_max_peak_over_psi_star": float(psi[kp, ip] / psi_star),
        "psi_max_peak_t": float(t[kp]),
        "h_max_last": float(h[-1].max()),
        "psi_max_last": float(psi[-1].max()),
        "front_last": float(front[-1]),
        "t_last": float(t[-1]),
    }


def peaks(t_scale: float = 1.0) -> None:
    """Where and when h_max and Psi peak, planar and radial."""
    runs = [(S, name, geometry) for name in CASES for geometry in ("planar", "radial")]
    runs += [(1e6, "arrest", "radial"), (1e6, "arrest", "planar")]
    for s, name, geometry in runs:
        g, t_end = CASES[name]
        t0 = time.perf_counter()
        ds = osmofilm.simulate(
            osmofilm.Parameters(softness=s, growth_rate=g),
            t_end * t_scale,
            domain=osmofilm.Domain(2000.0, geometry),
        )
        _emit(
            {
                "case": f"peaks_{name}_{geometry}_s{s:g}",
                "softness": s,
                "growth_rate": g,
                "wall_s": round(time.perf_counter() - t0, 1),
                **_peaks(ds),
            }
        )


def steady(t_end: float = 2e8) -> None:
    """The arrested caps (Newton) of s = 1e4, g = 1.3e-6: where biomass is made and lost."""
    g = CASES["arrest"][0]
    params = osmofilm.Parameters(softness=S, growth_rate=g)
    psi_star = params.max_height * params.phi_eq
    for geometry in ("planar", "radial"):
        run = osmofilm.simulate(params, t_end, domain=osmofilm.Domain(2000.0, geometry))
        state = osmofilm.arrested_state(params, guess=run)
        x = state.x.values
        grid = osmofilm.Grid(x, geometry=geometry)
        h, psi = state.h.values[0], state.psi.values[0]
        j_g = state.growth.values[0]
        front = float(osmofilm.observables(state).front_position[0])
        above = psi > psi_star
        inner = int(np.flatnonzero(~above)[0])  # first node below Psi* (the centre is above)
        made = float(grid.integrate(np.where(j_g > 0, j_g, 0.0)))
        lost = float(grid.integrate(np.where(above, j_g, 0.0)))
        film = h > 2.0
        _emit(
            {
                "case": f"steady_{geometry}",
                "softness": S,
                "growth_rate": g,
                "steady_residual": float(state.attrs["steady_residual"]),
                "steady_stability": state.attrs["steady_stability"],
                "front": front,
                "h_max": float(h.max()),
                "psi_max": float(psi.max()),
                "psi_max_over_psi_star": float(psi.max() / psi_star),
                "phi_at_h_max": float(psi[np.argmax(h)] / h[np.argmax(h)]),
                "h_max_over_psi_max_by_phi_eq": float(h.max() / (psi.max() / params.phi_eq)),
                "psi_star_contour_over_front": float(x[inner] / front),
                "j_g_sign_change_over_front": float(x[1:][np.diff(np.sign(j_g)) != 0][0] / front),
                "biomass_made": made,
                "biomass_lost_above_psi_star": lost,
                "biomass_net": float(grid.integrate(j_g)),
                "area_above_psi_star": float(grid.integrate(above.astype(float))),
                "area_of_film": float(grid.integrate(film.astype(float))),
                "loss_per_area_above": float(-lost / grid.integrate(above.astype(float))),
            }
        )


def convergence(t_end: float = 2e8, spacings=(0.25, 0.125, 0.0625)) -> None:
    """The radial arrest run's peak at three fine spacings and at tight tolerances."""
    g = CASES["arrest"][0]
    params = osmofilm.Parameters(softness=S, growth_rate=g)
    domain = osmofilm.Domain(2000.0, "radial")
    default = osmofilm.MeshSettings("moving").resolved(params)
    settings = [(dx, default.max_spacing, default.behind_spacing, 1e-6) for dx in spacings]
    settings += [
        (0.125, 2.0, 4.0, 1e-6),
        (0.125, default.max_spacing, default.behind_spacing, 1e-8),
    ]
    for dx, coarse, behind, rtol in settings:
        t0 = time.perf_counter()
        ds = osmofilm.simulate(
            params,
            t_end,
            domain=domain,
            mesh=osmofilm.MeshSettings(
                "moving", fine_spacing=dx, max_spacing=coarse, behind_spacing=behind
            ),
            solver=osmofilm.SolverSettings(rtol=rtol, atol=rtol),
        )
        _emit(
            {
                "case": f"convergence_radial_dx{dx:g}_max{coarse:g}_behind{behind:g}_rtol{rtol:g}",
                "fine_spacing": dx,
                "max_spacing": coarse,
                "behind_spacing": behind,
                "nodes": int(ds.x.size),
                "rtol": rtol,
                "atol": rtol,
                "steps": int(ds.attrs["stats_steps"]),
                "wall_s": round(time.perf_counter() - t0, 1),
                **_peaks(ds),
            }
        )


def flat(t_end: float = 1e8) -> None:
    """A uniform film h = 150, Psi = 90 (no gradients: no transport) on a radial grid."""
    params = osmofilm.Parameters(softness=S, growth_rate=CASES["arrest"][0])
    grid = osmofilm.Grid(np.linspace(0.0, 200.0, 101), geometry="radial")
    start = State(np.full(101, 150.0), np.full(101, 90.0), np.zeros(101), grid=grid)
    ds = osmofilm.simulate(
        params,
        t_end,
        initial=start,
        domain=osmofilm.Domain(200.0, "radial"),
        mesh="fixed",
        stop=osmofilm.StopRules(front_distance=None),
    )
    last = ds.isel(time=-1)
    _emit(
        {
            "case": "flat_radial",
            "t_last": float(last.time),
            "h": [float(last.h.min()), float(last.h.max())],
            "psi": [float(last.psi.min()), float(last.psi.max())],
            "psi_star": params.max_height * params.phi_eq,
        }
    )


if __name__ == "__main__":
    quick = quick_flag()
    part = sys.argv[1] if len(sys.argv) > 1 else "peaks"
    {"peaks": peaks, "steady": steady, "convergence": convergence, "flat": flat}[part](
        **(QUICK[part] if quick else {})
    )
