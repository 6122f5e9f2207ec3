"""The pinned arrested state of s = 1e4, g = 1.3e-6 under refinement of the band mapping:
the front of osmofilm.arrested_state(method='pinned') from the default guess (the
moving-mesh run to 1e8), on the default map and three halvings of fine spacing, far-field
spacings and growth - 1 together, against the time-stepped fronts.

    python benchmarks/studies/arrested_pinned_convergence.py [>> results/arrested_state.jsonl]

``--quick``: the default map and one halving.
"""

import json
import time

from _harness import quick_flag

import osmofilm
from osmofilm.solve.mesh import BandMapping

quick = quick_flag()

params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
t0 = time.perf_counter()
run = osmofilm.simulate(params, 1e8, times=[1e6, 1e8], mesh="moving")
guess_s = time.perf_counter() - t0
fronts = []
for level in (1, 2) if quick else (1, 2, 4, 8):
    mapping = BandMapping(
        length=2000.0,
        fine_spacing=0.25 / level,
        band=30.0,
        max_spacing=4.0 / level,
        growth=1 + 0.05 / level,
        behind_spacing=16.0 / level,
        far_field="stretch",
    )
    t0 = time.perf_counter()
    state = osmofilm.arrested_state(params, guess=run, mapping=mapping, method="pinned")
    fronts.append(float(osmofilm.observables(state).front_position[0]))
    print(
        json.dumps(
            {
                "study": "pinned arrested state under refinement",
                "s": 1e4,
                "g": 1.3e-6,
                "t_guess": 1e8,
                "guess_run_s": round(guess_s, 2),
                "refinement": level,
                "fine_spacing": mapping.fine_spacing,
                "nodes": state.sizes["x"],
                "front_steady": fronts[-1],
                "centre": state.attrs["steady_centre"],
                "iterations": state.attrs["steady_iterations"],
                "residual": state.attrs["steady_residual"],
                "steady_s": round(time.perf_counter() - t0, 2),
                "stable": state.attrs["steady_stable"],
                "osmofilm_version": osmofilm.__version__,
                "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            }
        ),
        flush=True,
    )
