"""Near arrest: how the class of a slow film depends on the grid and the mesh.

    python benchmarks/studies/near_arrest.py

Two cases, one JSON line per run (regime from osmofilm.classify, final front,
steps, wall time, time taken):

- s = 1e6, g = 5.3e-6 to t = 1.5e8 (the full phase diagram's t_end, with its
  stop_when_arrested and 60 outputs) at fine spacing 0.5 (the diagrams' setting)
  and 0.25 (the default), regridding and moving mesh;
- s = 1e4, g = 1.3e-6 on the moving mesh to exactly t = 1e9 (the README's arrest
  snippet) and with stop_when_arrested to 3e9 (examples/plot_2).

``--quick``: one run of each case, to 1e6.
"""

import json
import time

from _harness import quick_flag

import osmofilm

quick = quick_flag()


def run(s, g, t_end, fine, mesh, stop):
    t0 = time.perf_counter()
    ds = osmofilm.simulate(
        osmofilm.Parameters(softness=s, growth_rate=g),
        t_end,
        times=osmofilm.default_times(t_end, 60),
        mesh=osmofilm.MeshSettings(mesh, fine_spacing=fine),
        stop=osmofilm.StopRules(when_arrested=stop),
    )
    obs = osmofilm.observables(ds)
    print(
        json.dumps(
            {
                "s": s,
                "g": g,
                "t_end": t_end,
                "fine_spacing": fine,
                "mesh": mesh,
                "stop_when_arrested": stop,
                "status": ds.attrs["status"],
                "t_final": float(ds.time[-1]),
                "regime": osmofilm.classify(obs),
                "front": round(float(obs.front_position[-1]), 2),
                "steps": int(ds.attrs["stats_steps"]),
                "wall_s": round(time.perf_counter() - t0, 1),
                "osmofilm_version": osmofilm.__version__,
                "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            }
        ),
        flush=True,
    )


if quick:
    run(1e6, 5.3e-6, 1e6, 0.5, "regrid", True)
    run(1e4, 1.3e-6, 1e6, 0.25, "moving", False)
    raise SystemExit(0)
for fine in (0.5, 0.25):
    for mesh in ("regrid", "moving"):
        run(1e6, 5.3e-6, 1.5e8, fine, mesh, True)
# As the README and examples/plot_2 call it (60 is the default count of default_times).
run(1e4, 1.3e-6, 1e9, 0.25, "moving", False)
run(1e4, 1.3e-6, 3e9, 0.25, "moving", True)
