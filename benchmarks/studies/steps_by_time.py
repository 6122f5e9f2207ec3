"""Cumulative IDA steps at t = 1e3 ... 1e9 of one run (from the progress callback).

python benchmarks/studies/steps_by_time.py MESH GROWTH_RATE T_END [SETTINGS]     (s = 1e4)
python benchmarks/studies/steps_by_time.py --quick       (moving 5.3e-6 1e5)

SETTINGS: optional JSON of further MeshSettings fields, e.g. '{"far_field": "fixed"}'.
Prints the steps by time, then the run's steps, wall time, ms per step and the
front at the output times 1e6, 1e7, 2e7, 4e7, 1e8, 4e8, 1e9 (those <= T_END).
"""

import json
import sys
import time

import numpy as np
from _harness import quick_flag

import osmofilm

if quick_flag() and len(sys.argv) < 4:
    sys.argv[1:] = ["moving", "5.3e-6", "1e5"]
p = osmofilm.Parameters(softness=1e4, growth_rate=float(sys.argv[2]))
settings = json.loads(sys.argv[4]) if len(sys.argv) > 4 else {}
log = []
start = time.perf_counter()
ds = osmofilm.simulate(
    p,
    float(sys.argv[3]),
    mesh=osmofilm.MeshSettings(sys.argv[1], **settings),
    solver=osmofilm.SolverSettings(residual="numba"),
    trackers=[osmofilm.run.trackers.ProgressTracker(lambda t, te, s: log.append((t, s)))],
)
wall = time.perf_counter() - start
for T in [1e3, 1e4, 1e5, 1e6, 3e6, 1e7, 2e7, 4e7, 1e8, 4e8, 1e9]:
    k = [s for t, s in log if t <= T * 1.0001]
    if k:
        print("%g %d" % (T, k[-1]), end="; ")
print()
steps = int(ds.attrs["stats_steps"])
print(
    f"steps {steps}  wall {wall:.2f} s  {1e3 * wall / steps:.3f} ms/step  status {ds.attrs['status']}"
)
front = osmofilm.observables(ds).front_position
times = front[front.dims[0]].values
for T in [1e6, 1e7, 2e7, 4e7, 1e8, 4e8, 1e9]:
    if T <= times[-1]:  # linear between the neighbouring output times
        print("front(%g) = %.4f" % (T, np.interp(T, times, front.values)), end="; ")
print()
