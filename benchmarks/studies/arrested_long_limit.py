"""The long-time limit of time stepping at s = 1e4, g = 1.3e-6 against the pinned steady
state: moving-mesh runs to 3e9 on the default band layout and on one halving of it
(fine 0.125, max 2, growth 1.025, behind 8), and osmofilm.arrested_state from each run
(on the run's own band mapping and cells).

    python benchmarks/studies/arrested_long_limit.py [>> results/arrested_state.jsonl]

``--quick``: the default layout only, to 1e8.
"""

import json
import time

from _harness import quick_flag

import osmofilm

quick = quick_flag()

params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
meshes = [
    osmofilm.MeshSettings("moving"),
    osmofilm.MeshSettings(
        "moving", fine_spacing=0.125, max_spacing=2, growth=1.025, behind_spacing=8
    ),
]
times = [1e7, 1e8] if quick else [1e8, 5e8, 1e9, 2e9, 3e9]
for mesh in meshes[:1] if quick else meshes:
    t0 = time.perf_counter()
    run = osmofilm.simulate(params, times[-1], times=times, mesh=mesh)
    wall = time.perf_counter() - t0
    t0 = time.perf_counter()
    state = osmofilm.arrested_state(params, guess=run)
    steady_s = time.perf_counter() - t0
    fronts = osmofilm.observables(run).front_position.values
    front = float(osmofilm.observables(state).front_position[0])
    print(
        json.dumps(
            {
                "study": "long-time limit vs pinned steady state",
                "s": 1e4,
                "g": 1.3e-6,
                "fine_spacing": mesh.fine_spacing,
                "times": run.time.values.tolist(),
                "fronts_time_stepped": fronts.tolist(),
                "run_s": round(wall, 1),
                "front_steady": front,
                f"relative_to_{times[-1]:g}": front / float(fronts[-1]) - 1,
                "steady_iterations": state.attrs["steady_iterations"],
                "steady_s": round(steady_s, 2),
                "steady_method": state.attrs["steady_method"],
                "osmofilm_version": osmofilm.__version__,
                "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            }
        ),
        flush=True,
    )
