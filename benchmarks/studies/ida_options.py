"""The headline (0 -> 4e7) and arrest (0 -> 1e9) runs on the default mesh with IDA
options patched into SolverSettings.ida_options (fewer steps?).

    python benchmarks/studies/ida_options.py '{"max_nonlin_iters": 6}' [--quick]

Prints the options, g, status, steps, residual and Jacobian evaluations, wall time and
the last front.  Results: results/ida_options_20261217T1053Z.txt.
``--quick``: both runs to 1e5.
"""

import json
import sys

from _harness import quick_flag, timed_runs

import osmofilm as o
from osmofilm.solve import stepper

quick = quick_flag()
orig = stepper.SolverSettings.ida_options
extra = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}


def patched(self, dae):
    d = orig(self, dae)
    d.update(extra)
    return d


stepper.SolverSettings.ida_options = patched
o.simulate(o.Parameters(softness=1e4, growth_rate=5.3e-6), 10.0)
for g, ds, wall, _ in timed_runs(quick):
    a = ds.attrs
    print(
        extra,
        g,
        a["status"],
        a["stats_steps"],
        a["stats_residual_evaluations"],
        a["stats_jacobian_evaluations"],
        f"{wall:.2f}s",
        f"front {float(o.observables(ds).front_position[-1]):.4f}",
        flush=True,
    )
