"""Steps and fronts of the headline (0 -> 4e7) and arrest (0 -> 1e9) runs on the
default mesh at other IDA tolerances (issue 21, item 2: the time error against the
steps it costs).

    python benchmarks/studies/tolerance_scan.py '{"rtol": 2e-6}'

The argument sets SolverSettings fields.  Prints one line per run: the settings, g,
steps, wall time, and the fronts at 1e7 / 2e7 / 4e7 (headline) or 1e9 (arrest).
Results: results/tolerance_scan_20261217T1220Z.txt.
"""

import json
import sys
import time

import numpy as np

import osmofilm as o

solver = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
for g, t_end in ((5.3e-6, 4e7), (1.3e-6, 1e9)):
    start = time.perf_counter()
    ds = o.simulate(
        o.Parameters(softness=1e4, growth_rate=g),
        t_end,
        solver=o.SolverSettings(residual="numba", **solver),
    )
    wall = time.perf_counter() - start
    front = o.observables(ds).front_position
    times = front[front.dims[0]].values
    marks = [1e7, 2e7, 4e7] if g > 2e-6 else [t_end]
    fronts = " / ".join("%.4f" % np.interp(T, times, front.values) for T in marks)
    print(
        f"{json.dumps(solver)} g={g:g} steps={ds.attrs['stats_steps']} wall={wall:.1f}s"
        f" status={ds.attrs['status']} fronts {fronts}",
        flush=True,
    )
