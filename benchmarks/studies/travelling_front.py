"""Travelling fronts by osmofilm.travelling_front against time stepping, at the cells of
issue 22: speed, truncation independence, Newton iterations, wall times.

For each (s, g): a moving-mesh run on the reference mesh (spacing 0.125 in the band) to
T_END, its late spreading speed (osmofilm.spreading_speed), and the travelling front
from that run (first call and best of 3), with the truncation behind the front at its
default and 1.5x; then the front from the default guess (a default moving-mesh run to
3e7, timed separately).  One JSON line per cell.

    python benchmarks/studies/travelling_front.py [>> benchmarks/studies/results/travelling_front.jsonl]

``--quick``: the first cell, its reference run to 4e6, the solves once.
"""

import json
import time

import numpy as np
from _harness import quick_flag

import osmofilm

quick = quick_flag()

#: (s, g, t_end of the reference run); s = 1e4's converged time-stepped speed is
#: 1.937865e-5 (benchmarks/convergence/REPORT.md, Richardson over four levels).
CELLS = [(1e4, 5.3e-6, 4e7), (1e-2, 6e-6, 4e7), (1e2, 1.3e-6, 1e8), (1e3, 2.5e-6, 6e7)]
CONVERGED = {(1e4, 5.3e-6): 1.937865e-5}
FINE = osmofilm.MeshSettings(
    "moving", fine_spacing=0.125, max_spacing=8, behind_spacing=32, growth=1.1
)


def timed(function, *args, **kwargs):
    t0 = time.perf_counter()
    out = function(*args, **kwargs)
    return out, time.perf_counter() - t0


for s, g, t_end in [(1e4, 5.3e-6, 4e6)] if quick else CELLS:
    params = osmofilm.Parameters(softness=s, growth_rate=g)
    run, run_s = timed(
        osmofilm.simulate, params, t_end, times=np.linspace(t_end / 20, t_end, 40), mesh=FINE
    )
    stepped = osmofilm.spreading_speed(osmofilm.observables(run))
    front, first_s = timed(osmofilm.travelling_front, params, guess=run)
    repeats = 1 if quick else 3
    repeat_s = min(timed(osmofilm.travelling_front, params, guess=run)[1] for _ in range(repeats))
    behind = front.dataset.attrs["front_behind"]
    longer = osmofilm.travelling_front(params, guess=run, behind=1.5 * behind)
    default, default_s = timed(osmofilm.travelling_front, params)
    record = {
        "s": s,
        "g": g,
        "t_end": t_end,
        "run_s": round(run_s, 2),
        "speed_time_stepped": stepped.speed,
        "speed_front": front.speed,
        "relative": front.speed / stepped.speed - 1,
        "speed_converged_time_stepped": CONVERGED.get((s, g)),
        "relative_converged": front.speed / CONVERGED[(s, g)] - 1 if (s, g) in CONVERGED else None,
        "iterations": front.iterations,
        "residual": front.residual,
        "nodes": front.dataset.sizes["x"],
        "behind": behind,
        "ahead": front.dataset.attrs["front_ahead"],
        "speed_behind_1.5x": longer.speed,
        "truncation_relative": longer.speed / front.speed - 1,
        "front_s_first": round(first_s, 3),
        "front_s_best_of_3": round(repeat_s, 3),
        "default_guess_total_s": round(default_s, 2),
        "speed_from_default_guess": default.speed,
        "default_guess_relative": default.speed / front.speed - 1,
        "osmofilm_version": osmofilm.__version__,
        "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    print(json.dumps(record), flush=True)
