"""Issue 24, claim 4(b): the slowdown on soft substrates is not viscoelastic braking.
The travelling front's speed at fixed s and g with the substrate relaxation time tau
varied over six orders of magnitude (continuation in log tau from the default 7.6), on a
soft (s = 1e4) and a very soft (s = 1e6) substrate, g = 5.3e-6 and 8e-6; and one
time-stepped check at tau = 760.

    python benchmarks/studies/claims_relaxation_time.py [> results/claims_relaxation_time_<time>.txt]

``--quick``: s = 1e4 only, tau from 0.76 to 76, the time-stepped check to 4e6.
"""

import time

import numpy as np
from _harness import quick_flag

import osmofilm

quick = quick_flag()
TAUS = 7.6 * 10.0 ** np.arange(-1.0 if quick else -3.0, (1 if quick else 3) + 0.01, 1.0)
T_CHECK = 4e6 if quick else 4e7
print(f"# {time.strftime('%Y-%m-%dT%H:%MZ', time.gmtime())}, osmofilm {osmofilm.__version__}")
for s, g in ((1e4, 5.3e-6),) if quick else ((1e4, 5.3e-6), (1e6, 8e-6)):
    params = osmofilm.Parameters(softness=s, growth_rate=g)
    front = osmofilm.travelling_front(params)
    speeds = {7.6: front.speed}
    for stop in (TAUS[0], TAUS[-1]):
        branch = osmofilm.continuation(
            front,
            "relaxation_time",
            float(stop),
            scale="log",
            values=[t for t in TAUS if min(7.6, stop) < t < max(7.6, stop)],
            stability_every=0,
            step=0.1,
            max_step=0.5,
        )
        kept = (branch.on_value.values == 1) | (branch.point.values == branch.point.values[-1])
        for tau, v in zip(branch.relaxation_time.values[kept], branch.speed.values[kept]):
            speeds[float(tau)] = float(v)
    print(f"s = {s:g}, g = {g:g}: v(tau = 7.6) = {front.speed:.5e} L/T")
    for tau in sorted(speeds):
        print(
            f"  tau = {tau:9.4g}: v = {speeds[tau]:.5e}, v / v(7.6) - 1 = {speeds[tau] / front.speed - 1:+.2e}"
        )
params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6, relaxation_time=760.0)
run = osmofilm.simulate(params, T_CHECK, times=np.linspace(T_CHECK / 2, T_CHECK, 21))
r = osmofilm.observables(run).front_position.values
t = run.time.values
slope = np.polyfit(t, r, 1)[0]
print(
    f"time stepped, s = 1e4, g = 5.3e-6, tau = 760: late speed {slope:.5e} L/T "
    f"({T_CHECK / 2:g} ... {T_CHECK:g})"
)
