"""Round colonies against planar films at the same parameters (issue #23).

    python benchmarks/studies/radial_colony.py spreading   # s = 1e4, g = 5.3e-6: R(t), dR/dt
    python benchmarks/studies/radial_colony.py arrested    # arrested radius vs size, steady solver
    python benchmarks/studies/radial_colony.py cap         # rigid cap's angle vs size
    python benchmarks/studies/radial_colony.py convergence # whole-mapping refinement, radial
    python benchmarks/studies/radial_colony.py budget      # where the arrested film grows/decays

Each part prints JSON lines (one per case, then a summary) labelled with the UTC
time and the osmofilm version; the committed outputs are
``benchmarks/studies/results/radial_<part>.jsonl``.  Default settings unless
stated: IDA rtol 1e-6, atol 1e-8, the moving mesh with fine spacing 0.25, the
h0max = 20 initial cap (of revolution in radial geometry), domain [0, 2000].
``PART --quick``: the part on short runs and one case (``QUICK`` below).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
from _harness import quick_flag

import osmofilm
from osmofilm.model.initial import drop_radius

#: The arguments of each part in its quick mode (seconds, not the committed results).
QUICK = {
    "spreading": {"t_end": 3e6},
    "arrested": {"growth_rates": (1.3e-6,), "t_end": 1e8},
    "cap": {"h0maxes": (5.0,), "t_end": 1e5},
    "convergence": {"t_end": 1e6},
    "budget": {"t_end": 1e8},
}


def _emit(record: dict) -> None:
    record = {
        **record,
        "osmofilm_version": osmofilm.__version__,
        "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    print(json.dumps(record, default=float), flush=True)


def spreading(t_end: float = 9e7) -> None:
    """s = 1e4, g = 5.3e-6 in both geometries: the planar steady speed and the
    round colony's dR/dt as its radius grows."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    times = np.linspace(1e6, t_end, 179)
    runs = {}
    for geometry in ("planar", "radial"):
        t0 = time.perf_counter()
        ds = osmofilm.simulate(
            params, t_end, times=times, domain=osmofilm.Domain(2000.0, geometry), mesh="moving"
        )
        obs = osmofilm.observables(ds)
        runs[geometry] = obs
        fit = osmofilm.spreading_speed(obs)
        _emit(
            {
                "case": f"spreading_{geometry}",
                "wall_s": round(time.perf_counter() - t0, 1),
                "status": ds.attrs["status"],
                "steps": ds.attrs["stats_steps"],
                "t_last": float(obs.time[-1]),
                "front_last": float(obs.front_position[-1]),
                "speed_late_half": fit.speed,
                "speed_steady": fit.steady,
                "h_max_last": float(obs.h_max[-1]),
                "contact_angle_last": float(obs.contact_angle[-1]),
            }
        )
    v_planar = osmofilm.spreading_speed(runs["planar"]).speed
    t = runs["radial"].time.values
    r = runs["radial"].front_position.values
    rp = runs["planar"].front_position.values
    v = np.gradient(r, t)
    vp = np.gradient(rp, t)
    table = []
    for k in range(4, t.size, 10):
        table.append(
            {
                "t": float(t[k]),
                "R": float(r[k]),
                "dRdt": float(v[k]),
                "ratio_to_planar_speed": float(v[k] / v_planar),
                "x_planar": float(rp[k]),
                "dxdt_planar": float(vp[k]),
            }
        )
    # The deficit 1 - v/v_planar against R: c / R (least squares in 1/R) and a free
    # power c R^-p (straight line in log-log), both over 500 <= R <= 1500 (after the
    # transient of the initial cap, before the planar front feels the domain end).
    deficit = 1.0 - v / v_planar
    late = (r >= 500.0) & (r <= 1500.0)
    if late.sum() < 3:  # a short run (--quick): its second half
        late = t >= t[t.size // 2]
    c = float(np.sum(deficit[late] / r[late]) / np.sum(1.0 / r[late] ** 2))
    slope, intercept = np.polyfit(np.log(r[late]), np.log(deficit[late]), 1)
    _emit(
        {
            "case": "spreading_summary",
            "v_planar": v_planar,
            "table": table,
            "deficit_fit_c_over_R": c,
            "deficit_power_fit": {"c": float(np.exp(intercept)), "p": float(-slope)},
            "deficit_at_R": {
                f"{R:.0f}": float(np.interp(R, r, deficit)) for R in (100, 200, 400, 800, 1600)
            },
            "radius_minus_planar_front_at_t_end": float(r[-1] - rp[-1]),
        }
    )


def arrested(growth_rates=(6e-7, 1e-6, 1.3e-6), t_end: float = 1e9) -> None:
    """s = 1e4, arresting growth rates: the time-stepped front at 1e9 and the steady
    solver's (from that state), planar and radial, with the stability verdict."""
    for g in growth_rates:
        params = osmofilm.Parameters(softness=1e4, growth_rate=g)
        for geometry in ("planar", "radial"):
            t0 = time.perf_counter()
            run = osmofilm.simulate(
                params,
                t_end,
                times=np.geomspace(1e6, t_end, 31),
                domain=osmofilm.Domain(2000.0, geometry),
                mesh="moving",
            )
            t1 = time.perf_counter()
            obs = osmofilm.observables(run)
            record = {
                "case": f"arrested_{geometry}",
                "growth_rate": g,
                "wall_s": round(t1 - t0, 1),
                "status": run.attrs["status"],
                "class": osmofilm.classify(obs),
                "front_1e8": float(np.interp(1e8, obs.time, obs.front_position)),
                "front_t_end": float(obs.front_position[-1]),
                "contact_angle_t_end": float(obs.contact_angle[-1]),
                "h_max_t_end": float(obs.h_max[-1]),
            }
            try:
                state = osmofilm.arrested_state(params, guess=run)
            except osmofilm.run.steady.SteadyStateError as exc:
                record["steady_failed"] = str(exc)
            else:
                r_steady = float(osmofilm.observables(state).front_position[0])
                record.update(
                    {
                        "front_steady": r_steady,
                        "steady_vs_time_stepped": r_steady / record["front_t_end"] - 1,
                        "steady_s": round(time.perf_counter() - t1, 2),
                        **{k: v for k, v in state.attrs.items() if k.startswith("steady_")},
                    }
                )
            _emit(record)


def cap(h0maxes=(5.0, 10.0, 20.0, 40.0, 80.0), t_end: float = 1e7) -> None:
    """Passive drops on a nearly rigid substrate (s = 1e-2, g = 0) of growing size:
    the fitted and the apex contact angle at t = 1e7 against sqrt(3/5)."""
    theta_eq = float(np.sqrt(3 / 5))
    params = osmofilm.Parameters(softness=1e-2, growth_rate=0.0)
    for h0max in h0maxes:
        radius = drop_radius(h0max)
        for geometry in ("planar", "radial"):
            grid = osmofilm.refined_grid(
                max(300.0, 3 * radius),
                centres=[radius],
                fine_spacing=0.25,
                band=15.0,
                max_spacing=2.0,
            ).with_geometry(geometry)
            t0 = time.perf_counter()
            ds = osmofilm.simulate(
                params,
                t_end,
                initial=osmofilm.parabolic_drop(grid, params, h0max=h0max),
                times=[t_end],
                mesh="fixed",
            )
            obs = osmofilm.observables(ds).isel(time=-1)
            _emit(
                {
                    "case": f"cap_{geometry}",
                    "h0max": h0max,
                    "wall_s": round(time.perf_counter() - t0, 1),
                    "status": ds.attrs["status"],
                    "front": float(obs.front_position),
                    "h_max": float(obs.h_max),
                    "contact_angle_fit": float(obs.contact_angle),
                    "fit_vs_theta_eq": float(obs.contact_angle) / theta_eq - 1,
                    "contact_angle_apex": float(obs.apex_contact_angle),
                    "apex_vs_theta_eq": float(obs.apex_contact_angle) / theta_eq - 1,
                }
            )


def budget(g: float = 1.3e-6, t_end: float = 1e9) -> None:
    """Where the arrested film (s = 1e4) produces and loses biomass, planar and radial:
    the sign changes of j_g and j_o relative to the front r, and their integrals
    (per unit width planar, over the disc radial) split by sign."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=g)
    for geometry in ("planar", "radial"):
        run = osmofilm.simulate(
            params,
            t_end,
            times=[1e6, t_end],
            domain=osmofilm.Domain(2000.0, geometry),
            mesh="moving",
        )
        state = osmofilm.arrested_state(params, guess=run)
        x = state.x.values
        r = float(osmofilm.observables(state).front_position[0])
        grid = osmofilm.Grid(x, geometry=geometry)
        record = {"case": f"budget_{geometry}", "growth_rate": g, "front": r}
        for name in ("growth", "osmotic_flux"):
            f = state[name].values[0]
            sign = np.sign(f)
            changes = x[1:][np.diff(sign) != 0]
            record[name] = {
                "positive": float(grid.integrate(np.where(f > 0, f, 0.0))),
                "negative": float(grid.integrate(np.where(f < 0, f, 0.0))),
                "sign_changes_over_front": [float(c / r) for c in changes if c < 1.5 * r][:8],
                "value_at_centre": float(f[0]),
            }
        h, psi = state.h.values[0], state.psi.values[0]
        record["h_centre"], record["psi_centre"] = float(h[0]), float(psi[0])
        record["film_area"] = float(grid.integrate((h > 2.0).astype(float)))
        _emit(record)


LEVELS = {  # whole mapping: fine, max, behind spacing, growth - 1
    1: (0.5, 8.0, 32.0, 0.1),
    2: (0.25, 4.0, 16.0, 0.05),
    3: (0.125, 2.0, 8.0, 0.025),
}


def convergence(t_end: float = 1e7) -> None:
    """Active colony s = 1e4, g = 5.3e-6 to t = 1e7 (moving mesh, domain 1500) at three
    levels of the whole mapping, radial and planar; observed orders of the front, h_max
    and volume at t_end (the passive radial case is tests/physics/test_radial.py)."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    for geometry in ("radial", "planar"):
        values = {}
        for level, (fine, coarse, behind, g1) in LEVELS.items():
            mesh = osmofilm.MeshSettings(
                "moving",
                fine_spacing=fine,
                max_spacing=coarse,
                behind_spacing=behind,
                growth=1 + g1,
            )
            t0 = time.perf_counter()
            ds = osmofilm.simulate(
                params,
                t_end,
                times=[t_end / 10, t_end],
                domain=osmofilm.Domain(1500.0, geometry),
                mesh=mesh,
            )
            obs = osmofilm.observables(ds).isel(time=-1)
            values[level] = {
                "front": float(obs.front_position),
                "h_max": float(obs.h_max),
                "volume": float(obs.volume),
            }
            _emit(
                {
                    "case": f"convergence_{geometry}_L{level}",
                    "mapping": [fine, coarse, behind, g1],
                    "wall_s": round(time.perf_counter() - t0, 1),
                    "steps": ds.attrs["stats_steps"],
                    **values[level],
                }
            )
        orders = {
            k: float(
                np.log2(
                    abs(values[1][k] - values[2][k]) / max(abs(values[2][k] - values[3][k]), 1e-300)
                )
            )
            for k in values[1]
        }
        _emit({"case": f"convergence_{geometry}_orders", "orders": orders})


if __name__ == "__main__":
    quick = quick_flag()
    part = sys.argv[1] if len(sys.argv) > 1 else "spreading"
    {
        "spreading": spreading,
        "arrested": arrested,
        "cap": cap,
        "convergence": convergence,
        "budget": budget,
    }[part](**(QUICK[part] if quick else {}))
