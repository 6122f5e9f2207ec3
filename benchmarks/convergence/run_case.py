"""One convergence case: python run_case.py NAME g t_end fine_spacing rtol atol [s].

Writes NAME.nc (observables only) and NAME.json (summary) next to this script's
output folder given by OSMOFILM_OUT (default: data/convergence).
"""
import json
import os
import sys
import time
from pathlib import Path


import osmofilm
from osmofilm.observables import classify, spreading_speed

name, g, t_end, fs, rtol, atol = sys.argv[1], *map(float, sys.argv[2:7])
s = float(sys.argv[7]) if len(sys.argv) > 7 else 1e4
out = Path(os.environ.get("OSMOFILM_OUT", "data/convergence"))
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
times = osmofilm.integrate.default_times(t_end, 80)
ds = osmofilm.simulate(osmofilm.Parameters(softness=s, growth_rate=g), t_end, times=times,
                       fine_spacing=fs, rtol=rtol, atol=atol)
wall = time.perf_counter() - t0
obs = osmofilm.observables(ds)
fit = spreading_speed(obs)
summary = {
    "name": name, "softness": s, "growth_rate": g, "t_end": float(ds.time[-1]),
    "fine_spacing": fs, "rtol": rtol, "atol": atol, "status": ds.attrs["status"],
    "regime": classify(obs), "speed": fit.speed, "speed_error": fit.error,
    "speed_steady": fit.steady, "front_final": float(obs.front_position[-1]),
    "front_at": {f"{t:.3g}": float(obs.front_position.sel(time=t, method="nearest"))
                 for t in (1e7, 4e7, 1e8, 2e8, 4.4e8, 1e9) if t <= float(ds.time[-1]) * 1.0001},
    "h_max_final": float(obs.h_max[-1]), "ridge_final": float(obs.ridge_height[-1]),
    "steps": int(ds.attrs["stats_steps"]), "regrids": int(ds.attrs["stats_regrids"]),
    "wall_s": wall, "nodes": int(ds.attrs["solver_neq"]) // 5,
}
keep = obs.drop_vars([v for v in obs.data_vars if obs[v].dims != ("time",)])
osmofilm.save(keep, out / f"{name}.nc") if "osmofilm_version" in keep.attrs else None
(out / f"{name}.json").write_text(json.dumps(summary, indent=1))
print(json.dumps(summary))
