"""Cumulative IDA steps at t = 1e3 ... 1e9 of one run (from the progress callback).

python benchmarks/studies/steps_by_time.py MESH GROWTH_RATE T_END     (s = 1e4)
"""

import sys

import osmofilm

p = osmofilm.Parameters(softness=1e4, growth_rate=float(sys.argv[2]))
log = []
ds = osmofilm.simulate(
    p,
    float(sys.argv[3]),
    mesh=sys.argv[1],
    solver=osmofilm.SolverSettings(residual="numba"),
    trackers=[osmofilm.run.trackers.ProgressTracker(lambda t, te, s: log.append((t, s)))],
)
for T in [1e3, 1e4, 1e5, 1e6, 3e6, 1e7, 2e7, 4e7, 1e8, 4e8, 1e9]:
    k = [s for t, s in log if t <= T * 1.0001]
    if k:
        print("%g %d" % (T, k[-1]), end="; ")
print()
