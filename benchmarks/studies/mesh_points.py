"""Moving mesh against regridding at single (s, g) points, at a given fine spacing.

    python benchmarks/studies/mesh_points.py S G FINE_SPACING MESH:BEHIND[,MESH:BEHIND...]

e.g. ``1e6 8e-6 0.5 regrid:4,moving:4,moving:16``.  Runs to t = 3e7 with 60 outputs
(the quick phase diagram's settings) and prints one JSON line per run (speed from
osmofilm.spreading_speed, final front, steps, wall time, time taken).
"""

import json
import sys
import time

import osmofilm
from osmofilm.study.analysis import spreading_speed

s, g, fine = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
params = osmofilm.Parameters(softness=s, growth_rate=g)
times = osmofilm.default_times(3e7, 60)
for item in sys.argv[4].split(","):
    mesh, behind = item.split(":")
    t0 = time.perf_counter()
    ds = osmofilm.simulate(
        params,
        3e7,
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
