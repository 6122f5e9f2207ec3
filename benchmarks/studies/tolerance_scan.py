"""Steps and fronts of the headline (0 -> 4e7) and arrest (0 -> 1e9) runs on the
default mesh at other IDA tolerances (the time error against the steps it costs).

    python benchmarks/studies/tolerance_scan.py '{"rtol": 2e-6}' [--quick]

The argument sets SolverSettings fields.  Prints one line per run: the settings, g,
steps, wall time, and the fronts at 1e7 / 2e7 / 4e7 (headline) or 1e9 (arrest).
Results: results/tolerance_scan_20261217T1220Z.txt.  ``--quick``: both runs to 1e5.
"""

import json
import sys

from _harness import quick_flag, timed_runs

import osmofilm as o

quick = quick_flag()
solver = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
for g, ds, wall, fronts in timed_runs(quick, solver=o.SolverSettings(residual="numba", **solver)):
    print(
        f"{json.dumps(solver)} g={g:g} steps={ds.attrs['stats_steps']} wall={wall:.1f}s"
        f" status={ds.attrs['status']} fronts {fronts}",
        flush=True,
    )
