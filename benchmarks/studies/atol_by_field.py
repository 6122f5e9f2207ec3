"""The headline (0 -> 4e7) and arrest (0 -> 1e9) runs with the absolute tolerance of
one field of unknowns changed (which atol limits the steps?).

    python benchmarks/studies/atol_by_field.py '{"h": 1e-6, "psi": 1e-6}' [--quick]

Keys: h, psi, xi (units of h_a; on the moving mesh h and psi are cell contents in
units of h_a times the start volumes).  The others keep 0.2's atol, 1e-8 (the runs
start from SolverSettings(atol=1e-8, atol_substrate=1e-8)).  Patches
SolverSettings.ida_options.  Results: results/atol_by_field_20261217T1208Z.txt.
Prints one line per run: the changes, g, steps, wall time and the fronts.
``--quick``: both runs to 1e5.
"""

import json
import sys

from _harness import quick_flag, timed_runs

import osmofilm as o
from osmofilm.solve import stepper
from osmofilm.solve.layout import Layout

quick = quick_flag()
changes = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
index = {name: Layout(3).index[name] for name in ("h", "psi", "xi")}
original = stepper.SolverSettings.ida_options


def patched(self, dae):
    options = original(self, dae)
    atol = options["atol"].copy()
    for name, value in changes.items():
        atol[index[name] :: dae.nvar] = value
    options["atol"] = atol
    return options


stepper.SolverSettings.ida_options = patched
solver = o.SolverSettings(residual="numba", atol=1e-8, atol_substrate=1e-8)
for g, ds, wall, fronts in timed_runs(quick, solver=solver):
    print(
        f"{json.dumps(changes)} g={g:g} steps={ds.attrs['stats_steps']} wall={wall:.1f}s"
        f" fronts {fronts}",
        flush=True,
    )
