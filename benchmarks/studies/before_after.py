"""The headline run (s = 1e4, g = 5.3e-6, 0 -> 4e7, regrid, numba) with the code of an
earlier commit and with the working tree, alternating, each in a fresh process.

    python benchmarks/studies/before_after.py REV [ROUNDS] [MESH] [--quick]

MESH is 'regrid' (default) or 'moving'.  ``--quick``: one round, the runs to 1e5.

Prints one JSON line per run: wall time, steps, ms per step, final tracked front.
"""

import subprocess
import sys

from _harness import quick_flag, source_of

RUN = r"""
import sys, time, json
sys.path.insert(0, sys.argv[1]) if sys.argv[1] else None
import osmofilm
p = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
mesh = sys.argv[3]
if hasattr(osmofilm, "RunConfig"):  # the run configuration (after 0.2)
    kw = {"solver": osmofilm.SolverSettings(residual="numba"), "mesh": mesh}
else:
    kw = {"residual": "numba", "mesh": mesh}
osmofilm.simulate(p, 1e3, **kw)   # warm-up: imports, numba cache
t0 = time.perf_counter()
ds = osmofilm.simulate(p, float(sys.argv[4]), **kw)
w = time.perf_counter() - t0
steps = int(ds.attrs["stats_steps"])
print(json.dumps({"code": sys.argv[2], "mesh": mesh, "wall_s": round(w, 2), "steps": steps,
                  "ms_per_step": round(1e3 * w / steps, 4),
                  "front": float(ds.tracked_front[-1]), "osmofilm": osmofilm.__version__,
                  "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}))
"""

quick = quick_flag()
rev = sys.argv[1]
rounds = 1 if quick else int(sys.argv[2]) if len(sys.argv) > 2 else 2
mesh = sys.argv[3] if len(sys.argv) > 3 else "regrid"
t_end = "1e5" if quick else "4e7"
with source_of(rev) as old:
    for _ in range(rounds):
        for code, path in ((rev, old), ("working tree", "")):
            subprocess.run([sys.executable, "-c", RUN, path, code, mesh, t_end], check=True)
