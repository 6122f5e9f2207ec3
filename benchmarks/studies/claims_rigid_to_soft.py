"""Issue 24, claim 4(a): a front grown on a rigid substrate recedes when it is continued
on a soft one at the same growth rate.

    python benchmarks/studies/claims_rigid_to_soft.py [> results/claims_rigid_to_soft_<time>.txt]

1. Time stepping: the film grown on s = 1e-2 (g = 1.3e-6, the default drop, to t = 3e7)
   is the initial state of runs on s = 1e4 and 1e5 (same g, to 3e7 more); prints the
   front at the switch and after, and its speed over the last third.
2. The steady fronts: osmofilm.speed_curve at the same g over s = 1e-2 ... 1e7 (the
   front of a semi-infinite film continued in s); v < 0 is a receding front.

``--quick``: grown to 3e6, continued on s = 1e4 only to 3e6, the curve over s = 1e-2, 1e-1.
"""

import time

import numpy as np
from _harness import quick_flag

import osmofilm
from osmofilm.io.checkpoint import read_state
from osmofilm.model.initial import State

quick = quick_flag()
G = 1.3e-6
T = 3e6 if quick else 3e7
print(f"# {time.strftime('%Y-%m-%dT%H:%MZ', time.gmtime())}, osmofilm {osmofilm.__version__}")
grown = osmofilm.simulate(osmofilm.Parameters(softness=1e-2, growth_rate=G), T)
front = osmofilm.observables(grown).front_position
print(
    f"grown on s = 1e-2 to t = {T:g}: front {float(front[-1]):.2f}, status {grown.attrs['status']}"
)
last = read_state(grown)
initial = State(*(last.fields[k] for k in ("h", "psi", "xi")), grid=last.grid)
for s in (1e4,) if quick else (1e4, 1e5):
    times = np.linspace(0.0, T, 31)
    run = osmofilm.simulate(
        osmofilm.Parameters(softness=s, growth_rate=G), T, times=times, initial=initial
    )
    r = osmofilm.observables(run).front_position.values
    late = times >= 2 * T / 3
    slope = np.polyfit(times[late], r[late], 1)[0]
    print(
        f"continued on s = {s:g}: front {r[0]:.2f} -> {r[10]:.2f} ({T / 3:g}) -> {r[-1]:.2f} ({T:g}), "
        f"minimum {r.min():.2f}, late speed {slope:.3e} L/T, status {run.attrs['status']}"
    )
softness = 10.0 ** np.arange(-2.0, -0.99 if quick else 7.01, 1.0)
curve = osmofilm.speed_curve(G, softness)
print(f"steady fronts at g = {G:g} (speed_curve, status {curve.attrs['status']}):")
for s, v in zip(curve.softness.values, curve.speed.values):
    print(f"  s = {s:g}: v = {v:+.4e} L/T")
