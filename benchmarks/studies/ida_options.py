"""The headline (0 -> 4e7) and arrest (0 -> 1e9) runs on the default mesh with IDA
options patched into SolverSettings.ida_options (issue 21: fewer steps?).

    python benchmarks/studies/ida_options.py '{"max_nonlin_iters": 6}'

Prints the options, g, status, steps, residual and Jacobian evaluations, wall time and
the last front.  Results: results/ida_options_20261217T1053Z.txt.
"""

import json
import sys
import time

import osmofilm as o
from osmofilm.solve import stepper

orig = stepper.SolverSettings.ida_options
extra = json.loads(sys.argv[1])


def patched(self, dae):
    d = orig(self, dae)
    d.update(extra)
    return d


stepper.SolverSettings.ida_options = patched
o.simulate(o.Parameters(softness=1e4, growth_rate=5.3e-6), 10.0)
for g, T in ((5.3e-6, 4e7), (1.3e-6, 1e9)):
    t0 = time.perf_counter()
    ds = o.simulate(o.Parameters(softness=1e4, growth_rate=g), T)
    w = time.perf_counter() - t0
    a = ds.attrs
    print(
        extra,
        g,
        a["status"],
        a["stats_steps"],
        a["stats_residual_evaluations"],
        a["stats_jacobian_evaluations"],
        f"{w:.2f}s",
        f"front {float(o.observables(ds).front_position[-1]):.4f}",
        flush=True,
    )
