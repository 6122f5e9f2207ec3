"""Arrested states and travelling fronts at cells of the phase diagram, from one short run
each: a moving-mesh run to 1e8, osmofilm.arrested_state from it and
osmofilm.travelling_front from it (initial speed: the run's last front speed, at least
1e-6).  A spreading cell has no arrested state near its run (the solver fails); an
arresting cell has one, and its semi-infinite film's front recedes (v < 0).

    python benchmarks/studies/steady_cells.py [>> results/steady_cells.jsonl]

``--quick``: the first cell only.
"""

import json
import time

from _harness import quick_flag

import osmofilm

CELLS = [
    (1e3, 1.3e-6),
    (1e5, 1.3e-6),
    (1e7, 1.3e-6),
    (1e4, 5e-7),
    (1e6, 2.5e-6),
    (1e6, 5.3e-6),
    (1e4, 2.5e-6),
]
for s, g in CELLS[:1] if quick_flag() else CELLS:
    params = osmofilm.Parameters(softness=s, growth_rate=g)
    t0 = time.perf_counter()
    run = osmofilm.simulate(params, 1e8, times=[1e6, 5e7, 1e8], mesh="moving")
    t1 = time.perf_counter()
    r = osmofilm.observables(run).front_position.values
    out = {
        "s": s,
        "g": g,
        "run_s": round(t1 - t0, 1),
        "fronts_run": [round(float(v), 2) for v in r],
    }
    try:
        state = osmofilm.arrested_state(params, guess=run)
        out.update(
            arrest_method=state.attrs["steady_method"],
            arrest_front=float(osmofilm.observables(state).front_position[0]),
            arrest_iterations=int(state.attrs["steady_iterations"]),
            arrest_stable=int(state.attrs["steady_stable"]),
            arrest_s=round(time.perf_counter() - t1, 2),
        )
    except osmofilm.run.steady.SteadyStateError as exc:
        out.update(arrest_error=str(exc)[:120])
    t2 = time.perf_counter()
    try:
        front = osmofilm.travelling_front(params, guess=run, speed=max((r[-1] - r[-2]) / 5e7, 1e-6))
        out.update(
            front_speed=front.speed,
            front_iterations=front.iterations,
            front_s=round(time.perf_counter() - t2, 2),
        )
    except osmofilm.run.steady.SteadyStateError as exc:
        out.update(front_error=str(exc)[:120])
    out.update(
        osmofilm_version=osmofilm.__version__,
        taken_at=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    )
    print(json.dumps(out), flush=True)
