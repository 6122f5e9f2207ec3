"""The arrest boundary as fold curves (osmofilm.fold_curve): the fold of the arrested
branch in g at s = 1e4 followed upwards in s, and that at s = 1e5 followed up to 1e7
and down towards 1e4.  Shows the cusps of the fold set between s = 1e4 and 1e5.

    python benchmarks/studies/fold_curves.py [> results/fold_curves_<time>.txt] [--quick]

Prints per curve: its start, status, points, wall time, and per point s, g_c and the
cap's front; the turning points in s (cusps) are marked.  ``--quick``: the first curve,
3 steps.
"""

import time

import numpy as np
from _harness import quick_flag

import osmofilm

quick = quick_flag()
print(f"# {time.strftime('%Y-%m-%dT%H:%MZ', time.gmtime())}, osmofilm {osmofilm.__version__}")
cases = [(1e4, 1.3e-6, 1e5, 60), (1e5, 2.5e-6, 1e7, 40), (1e5, 2.5e-6, 1e4, 40)]
if quick:
    cases = [(1e4, 1.3e-6, 1e5, 3)]
for s0, g0, stop, steps in cases:
    state = osmofilm.arrested_state(osmofilm.Parameters(softness=s0, growth_rate=g0))
    folded = osmofilm.continuation(
        state, "growth_rate", 1e-5, stop_at_fold=True, max_steps=60, stability_every=0
    )
    t0 = time.perf_counter()
    curve = osmofilm.fold_curve(folded, "softness", stop, max_steps=steps, raise_on_failure=False)
    wall = time.perf_counter() - t0
    s, g, front = curve.softness.values, curve.growth_rate.values, curve.front.values
    print(
        f"from the fold at s = {s0:g} (g_c = {float(g[0]):.6g}) towards s = {stop:g}: "
        f"status {curve.attrs['status']}, {s.size} points, {wall:.1f} s"
    )
    turn = np.flatnonzero(np.diff(np.sign(np.diff(np.log10(s)))) != 0) + 1
    for i in range(s.size):
        mark = "  <- turns in s (cusp)" if i in turn else ""
        print(f"  s = {s[i]:.5g}  g_c = {g[i]:.5g}  front = {front[i]:.1f}{mark}")
