"""The arrested state of s = 1e4, g = 1.3e-6 by osmofilm.arrested_state, from the
moving-mesh state at t = 1e9, against that time-stepped state; its stability.

    python benchmarks/studies/arrested_state.py [T_GUESS] [--quick]

``--quick``: T_GUESS 1e8 (unless given).
"""

import json
import sys
import time

from _harness import quick_flag

import osmofilm

quick = quick_flag()
t_guess = float(sys.argv[1]) if len(sys.argv) > 1 else 1e8 if quick else 1e9
params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
t0 = time.perf_counter()
run = osmofilm.simulate(params, t_guess, times=[1e6, t_guess], mesh="moving")
t1 = time.perf_counter()
try:
    state = osmofilm.arrested_state(params, guess=run)
except osmofilm.run.steady.SteadyStateError as exc:
    print(json.dumps({"t_guess": t_guess, "failed": str(exc)}))
    raise SystemExit(0)
t2 = time.perf_counter()
r_run = float(osmofilm.observables(run).front_position[-1])
r_steady = float(osmofilm.observables(state).front_position[0])
print(
    json.dumps(
        {
            "t_guess": t_guess,
            "guess_run_s": round(t1 - t0, 2),
            "steady_s": round(t2 - t1, 2),
            "front_time_stepped": r_run,
            "front_steady": r_steady,
            "relative": r_steady / r_run - 1,
            **{k: v for k, v in state.attrs.items() if k.startswith("steady_")},
            "osmofilm_version": osmofilm.__version__,
            "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        },
        default=float,
    )
)
