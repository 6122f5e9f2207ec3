"""The headline (0 -> 4e7) and arrest (0 -> 1e9) runs with the absolute tolerance of
one field of unknowns changed (issue 21, item 2: which atol limits the steps?).

    python benchmarks/studies/atol_by_field.py '{"h": 1e-6, "psi": 1e-6}'

Keys: h, psi, xi (units of h_a; on the moving mesh h and psi are cell contents in
units of h_a times the start volumes).  The others keep 0.2's atol, 1e-8 (the runs
start from SolverSettings(atol=1e-8, atol_substrate=1e-8)).
Results: results/atol_by_field_20261217T1208Z.txt.
Prints one line per run: the changes, g, steps, wall time and the fronts.
"""

import json
import sys
import time

import numpy as np

import osmofilm as o
from osmofilm.solve import stepper
from osmofilm.solve.layout import PSI, XI, H

changes = json.loads(sys.argv[1])
index = {"h": H, "psi": PSI, "xi": XI}
original = stepper.SolverSettings.ida_options


def patched(self, dae):
    options = original(self, dae)
    atol = options["atol"].copy()
    for name, value in changes.items():
        atol[index[name] :: dae.nvar] = value
    options["atol"] = atol
    return options


stepper.SolverSettings.ida_options = patched
for g, t_end in ((5.3e-6, 4e7), (1.3e-6, 1e9)):
    start = time.perf_counter()
    ds = o.simulate(
        o.Parameters(softness=1e4, growth_rate=g),
        t_end,
        solver=o.SolverSettings(residual="numba", atol=1e-8, atol_substrate=1e-8),
    )
    wall = time.perf_counter() - start
    front = o.observables(ds).front_position
    times = front[front.dims[0]].values
    marks = [1e7, 2e7, 4e7] if g > 2e-6 else [t_end]
    fronts = " / ".join("%.4f" % np.interp(T, times, front.values) for T in marks)
    print(
        f"{json.dumps(changes)} g={g:g} steps={ds.attrs['stats_steps']} wall={wall:.1f}s"
        f" fronts {fronts}",
        flush=True,
    )
