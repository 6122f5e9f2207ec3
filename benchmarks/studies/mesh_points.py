"""Moving mesh against regridding at single (s, g) points, at a given fine spacing.

    python benchmarks/studies/mesh_points.py S G FINE_SPACING MESH:BEHIND[,MESH:BEHIND...]

e.g. ``1e6 8e-6 0.5 regrid:4,moving:4,moving:16``.  Runs to t = 3e7 with 60 outputs
(the quick phase diagram's settings) and prints one JSON line per run (speed from
osmofilm.spreading_speed, final front, steps, wall time, time taken).
``--quick``: to 1e6 (and, without arguments, ``1e4 5.3e-6 0.5 regrid:4,moving:4``).
"""

import json
import sys
import time

from _harness import quick_flag

import osmofilm
from osmofilm.study.analysis import spreading_speed

quick = quick_flag()
if quick and len(sys.argv) < 5:
    sys.argv[1:] = ["1e4", "5.3e-6", "0.5", "regrid:4,moving:4"]
t_end = 1e6 if quick else 3e7
s, g, fine = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
params = osmofilm.Parameters(softness=s, growth_rate=g)
times = osmofilm.default_times(t_end, 60)
for item in sys.argv[4].split(","):
    mesh, behind = item.split(":")
    t0 = time.perf_counter()
    ds = osmofilm.simulate(
        params,
        t_end,
        times=times,
        mesh=osmofilm.MeshSettings(mesh, fine_spacing=fine, behind_spacing=float(behind)),
    )
    obs = osmofilm.observables(ds)
    print(
        json.dumps(
            {
                "s": s,
                "g": g,
                "fine_spacing": fine,
                "mesh": mesh,
                "behind_spacing": float(behind),
                "steps": int(ds.attrs["stats_steps"]),
                "wall_s": round(time.perf_counter() - t0, 1),
                "speed": spreading_speed(obs).speed,
                "front": float(obs.front_position[-1]),
                "osmofilm_version": osmofilm.__version__,
                "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            }
        ),
        flush=True,
    )
