"""Continuation (issue 22, items 3-6): timings and results of one arrested solve, one front
solve, the arrested branch in g at s = 1e4 to its fold, the front branch v(g) at s = 1e4
and its zero, the whole g_c(s) curve (osmofilm.phase_boundary, 19 softnesses 1e-2 ... 1e7)
and a 19-point v(s) curve at g = 8e-6 (continuation in log s of one front).

Targets on 2 cores (issue 22): front solve < 1 s, v(s) < 20 s, g_c(s) < 2 minutes.  Wall
times of a shared machine; one JSON line per case with the commit and the time taken.

    python benchmarks/studies/continuation.py [>> benchmarks/studies/results/continuation.jsonl]

``--quick``: guess runs to 1e7, branches of 4 steps, g_c(s) at 3 softnesses, v(s) to s = 1e-1.
"""

import json
import time

import numpy as np
from _harness import commit, quick_flag

import osmofilm

QUICK = quick_flag()
COMMIT = commit()
SOFTNESS = 10.0 ** np.arange(-2.0, 7.01, 4.5 if QUICK else 0.5)
T_GUESS = 1e7 if QUICK else 1e8
STEPS = 4 if QUICK else 60


def emit(case, **values):
    values = {
        "case": case,
        **values,
        "commit": COMMIT,
        "osmofilm_version": osmofilm.__version__,
        "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    print(json.dumps(values), flush=True)


def timed(function, *args, **kwargs):
    t0 = time.perf_counter()
    out = function(*args, **kwargs)
    return out, time.perf_counter() - t0


# One arrested solve (s = 1e4, g = 1.3e-6): the default guess run, then the pinned solve.
params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
guess, run_s = timed(osmofilm.simulate, params, T_GUESS, times=[1e6, T_GUESS], mesh="moving")
state, solve_s = timed(osmofilm.arrested_state, params, guess=guess)
emit(
    "arrested_solve",
    s=1e4,
    g=1.3e-6,
    guess_run_s=round(run_s, 2),
    solve_s=round(solve_s, 3),
    front=float(osmofilm.observables(state).front_position[0]),
    iterations=int(state.attrs["steady_iterations"]),
    stable=int(state.attrs["steady_stable"]),
)

# The arrested branch in g, stability at every point, to the first fold.
branch, branch_s = timed(
    osmofilm.continuation, state, "growth_rate", 3e-6, stop_at_fold=True, max_steps=STEPS
)
folds = branch.attrs.get("folds", "none")  # the string 'none' where no fold was passed
folds = np.atleast_1d([] if isinstance(folds, str) else folds)
emit(
    "arrested_branch_g",
    s=1e4,
    seconds=round(branch_s, 2),
    points=int(branch.sizes["point"]),
    fold_growth_rate=float(folds[0]) if folds.size else None,
    fold_front=float(branch.front[-1]),
    fold_leading_growth_rate=float(branch.leading_growth_rate[-1]),
    growth_rate=branch.growth_rate.values.tolist(),
    front=branch.front.values.round(3).tolist(),
    leading_growth_rate=branch.leading_growth_rate.values.tolist(),
)

# One front solve (s = 1e4, g = 5.3e-6) from a default guess run; the solve best of 3.
params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
guess, run_s = timed(
    osmofilm.simulate,
    params,
    3 * T_GUESS / 10,
    times=np.linspace(0.15, 0.3, 11) * T_GUESS,
    mesh="moving",
)
solves = [timed(osmofilm.travelling_front, params, guess=guess) for _ in range(3)]
front = solves[0][0]
emit(
    "front_solve",
    s=1e4,
    g=5.3e-6,
    guess_run_s=round(run_s, 2),
    solve_s_first=round(solves[0][1], 3),
    solve_s_best_of_3=round(min(t for _, t in solves), 3),
    speed=front.speed,
    iterations=front.iterations,
    nodes=int(front.dataset.sizes["x"]),
)

# The front branch v(g) at s = 1e4 down to g = 1.2e-6, and where v = 0.
vbranch, vbranch_s = timed(osmofilm.continuation, front, "growth_rate", 1.2e-6, max_steps=STEPS)
g, v = vbranch.growth_rate.values, vbranch.speed.values
g_zero = None
for i in np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))[:1]:
    g_zero = float(10 ** np.interp(0.0, [v[i + 1], v[i]], np.log10([g[i + 1], g[i]])))
emit(
    "front_branch_g",
    s=1e4,
    seconds=round(vbranch_s, 2),
    points=int(vbranch.sizes["point"]),
    growth_rate_speed_zero=g_zero,
    growth_rate=g.tolist(),
    speed=v.tolist(),
    stable=vbranch.stable.values.tolist(),
)

# The whole g_c(s) curve.
boundary, boundary_s = timed(osmofilm.phase_boundary, SOFTNESS)
emit(
    "phase_boundary",
    seconds=round(boundary_s, 2),
    softness=SOFTNESS.tolist(),
    growth_rate_critical=boundary.growth_rate_critical.values.tolist(),
    front_critical=boundary.front_critical.values.round(2).tolist(),
    status=[str(x) for x in boundary.status.values],
    method=boundary.attrs["method"],
)

# A 19-point v(s) curve at g = 8e-6: one front at s = 1e-2 on a co-moving grid long
# enough ahead for s = 1e7 (8 decay lengths sqrt((1 + sigma) s)), continued in log s.
params = osmofilm.Parameters(softness=1e-2, growth_rate=8e-6)
start, start_s = timed(osmofilm.travelling_front, params, max_spacing=8.0, ahead=27000.0)
curve, curve_s = timed(
    osmofilm.continuation,
    start,
    "softness",
    1e-1 if QUICK else 1e7,
    values=[] if QUICK else SOFTNESS[1:-1],
    stability_every=0,
    step=0.1,
    max_step=1.0,
    max_steps=200,
    tol=1e-2,
)
kept = (curve.on_value == 1) | (curve.point == 0) | (curve.point == curve.point[-1])
emit(
    "speed_softness",
    g=8e-6,
    front_s=round(start_s, 2),
    seconds=round(curve_s, 2),
    points=int(curve.sizes["point"]),
    nodes=int(start.dataset.sizes["x"]),
    softness=curve.softness.values[kept].tolist(),
    speed=curve.speed.values[kept].tolist(),
)
