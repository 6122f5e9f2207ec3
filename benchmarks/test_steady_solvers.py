"""The steady solvers (issue 22, item 6): one front solve, one arrested solve, a
19-point v(s) curve and the three phase boundaries over s, each with a baseline in this process.

Run:  .venv/bin/python -m pytest benchmarks/test_steady_solvers.py -n 0 --benchmark-only -s
Targets on 2 cores: a front solve under 1 s, v(s) under 20 s, the three boundaries
(g_c, g_arrest_max, g_front) at the 19 softnesses under 3 minutes on 2 workers.
pytest-benchmark times the solves and curves themselves (its table and JSON are the
measurement); the baselines (the guess run, the curve with SuperLU's factors) are
timed beside them in this process and kept, with the ratios, in ``extra_info``.
The summaries land in ``benchmarks/results/steady_*.json``.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import osmofilm
from osmofilm.solve import continuation as continuation_module
from osmofilm.solve import pinned as pinned_module

sys.path.insert(0, str(Path(__file__).parent))
from timing import recording  # noqa: E402

QUICK = os.environ.get("OSMOFILM_BENCH_QUICK") == "1"
RESULTS = Path(__file__).parent / "results"
#: The softnesses of the curves: 1e-2 ... 1e7 in half decades (3 in the smoke test).
SOFTNESS = 10.0 ** np.arange(-2.0, 7.01, 4.5 if QUICK else 0.5)


def _report(name, info):
    info = {
        "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "osmofilm_version": osmofilm.__version__,
        **info,
    }
    if not QUICK:
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / f"{name}.json").write_text(json.dumps(info, indent=1, default=float))
    print(f"\n{name}: " + ", ".join(f"{k} = {v}" for k, v in info.items()))


def _timed(function, *args, **kwargs):
    t0 = time.perf_counter()
    out = function(*args, **kwargs)
    return out, time.perf_counter() - t0


def _superlu(matrix):
    return spla.splu(sp.csc_matrix(matrix))


def test_front_solve(benchmark):
    """The travelling front at s = 1e4, g = 5.3e-6 from a default guess run, against
    the time-stepped run that gave the guess."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    t_end = 3e6 if QUICK else 3e7
    guess, run_s = _timed(osmofilm.simulate, params, t_end, times=np.linspace(t_end / 2, t_end, 11))
    seconds = []
    front = benchmark.pedantic(
        recording(osmofilm.travelling_front, seconds),
        args=(params,),
        kwargs={"guess": guess},
        rounds=3,
        iterations=1,
    )
    solve_s = min(seconds)
    info = {
        "guess_run_s": run_s,
        "solve_s_best_of_3": solve_s,
        "speed": front.speed,
        "iterations": front.iterations,
        "nodes": int(front.dataset.sizes["x"]),
        "solve_over_guess_run": solve_s / run_s,
    }
    benchmark.extra_info.update(info)
    _report("steady_front", info)
    assert front.speed > 0


def test_arrested_solve(benchmark):
    """The arrested state at s = 1e4, g = 1.3e-6 from a default guess run to 1e8 (front
    30 L short of its place), against that run."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
    t_end = 2e6 if QUICK else 1e8
    guess, run_s = _timed(osmofilm.simulate, params, t_end, times=[t_end / 100, t_end])
    seconds = []
    state = benchmark.pedantic(
        recording(osmofilm.arrested_state, seconds),
        args=(params,),
        kwargs={"guess": guess},
        rounds=3,
        iterations=1,
    )
    solve_s = min(seconds)
    info = {
        "guess_run_s": run_s,
        "solve_s_best_of_3": solve_s,
        "front": float(osmofilm.observables(state).front_position[0]),
        "iterations": int(state.attrs["steady_iterations"]),
        "solve_over_guess_run": solve_s / run_s,
    }
    benchmark.extra_info.update(info)
    _report("steady_arrested", info)


def _speed_curve():
    """v(s) at g = 8e-6 over the softnesses (osmofilm.speed_curve: one front at s = 1e-2
    continued in log s on a grid eight decay lengths long at s = 1e7, far field graded
    to spacing 32)."""
    return osmofilm.speed_curve(8e-6, SOFTNESS)


def test_speed_softness_curve(benchmark, monkeypatch):
    """The 19-point v(s) curve with the band-border LU (osmofilm.solve.linear), against
    the same curve with SuperLU's factors of the bordered Jacobians (before)."""
    seconds = []
    curve = benchmark.pedantic(recording(_speed_curve, seconds), rounds=1, iterations=1)
    band_s = seconds[0]
    with monkeypatch.context() as patch:  # the baseline, beside it in this process
        patch.setattr(continuation_module, "factorize", _superlu)
        patch.setattr(pinned_module, "factorize", _superlu)
        before, superlu_s = _timed(_speed_curve)
    speeds = curve.speed.values
    info = {
        "g": 8e-6,
        "seconds": band_s,
        "seconds_superlu": superlu_s,
        "superlu_over_band": superlu_s / band_s,
        "points": int(curve.attrs["points"]),
        "nodes": int(curve.attrs["nodes"]),
        "softness": curve.softness.values.tolist(),
        "speed": speeds.tolist(),
        "largest_speed_difference_to_superlu": float(
            np.max(np.abs(speeds / before.speed.values - 1))
        ),
    }
    benchmark.extra_info.update(info)
    _report("steady_speed_softness", info)
    assert curve.attrs["status"] == "reached" and np.all(np.isfinite(speeds))


def test_arrest_boundary_curve(benchmark):
    """The three boundaries over the 19 softnesses (osmofilm.phase_boundary, workers=2:
    g_c, g_arrest_max and g_front, every fold), against the sum of the per-softness times
    (what one process would take; their ratio is the pool's speed-up)."""
    timings = []
    boundary = benchmark.pedantic(
        recording(osmofilm.phase_boundary, timings),
        args=(SOFTNESS,),
        kwargs={"workers": 2},
        rounds=1,
        iterations=1,
    )
    seconds = timings[0]
    serial = float(np.sum(boundary.elapsed_softness.values))
    info = {
        "seconds": seconds,
        "workers": 2,
        "seconds_per_softness": seconds / SOFTNESS.size,
        "sum_of_softness_seconds": serial,
        "speed_up_over_one_process": serial / seconds,
        "softness": SOFTNESS.tolist(),
        "growth_rate_critical": boundary.growth_rate_critical.values.tolist(),
        "growth_rate_arrest_max": boundary.growth_rate_arrest_max.values.tolist(),
        "growth_rate_front_stops": boundary.growth_rate_front_stops.values.tolist(),
        "band": [str(x) for x in boundary.band.values],
        "status": [str(x) for x in boundary.status.values],
    }
    benchmark.extra_info.update(info)
    _report("steady_boundary", info)
    for name in ("growth_rate_critical", "growth_rate_arrest_max", "growth_rate_front_stops"):
        assert np.all(np.isfinite(boundary[name].values))
