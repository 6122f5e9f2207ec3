"""The arrested front of s = 1e4, g = 1.3e-6 by band layout (which layout to make default).

    python benchmarks/studies/arrest_by_layout.py > benchmarks/studies/results/arrest_by_layout.txt

One guess run (the default mesh to t = 1e8), then `arrested_state` (the front an
unknown, on the moving mesh's mapping) with the mapping of each layout
(fine, max, behind spacing, growth), and the time-stepped default run to 1e9.
Converged value under refinement of the mapping: 380.733 (results/arrested_state.jsonl).
``--quick``: the first two layouts, the time-stepped run to 1e8.
"""

import time

from _harness import quick_flag

import osmofilm
from osmofilm.run import steady
from osmofilm.solve.mesh import BandMapping

CONVERGED = 380.733
LAYOUTS = [
    (0.125, 8.0, 16.0, 1.05),  # the default of 0.3
    (0.125, 8.0, 32.0, 1.05),
    (0.125, 4.0, 16.0, 1.05),
    (0.125, 8.0, 32.0, 1.1),  # the far field of level 1
    (0.125, 8.0, 16.0, 1.1),
    (0.1, 8.0, 32.0, 1.1),
    (0.25, 4.0, 16.0, 1.05),  # 0.2's default
    (0.0625, 2.0, 4.0, 1.025),
]
quick = quick_flag()
if quick:
    LAYOUTS = LAYOUTS[:2]
T_RUN = 1e8 if quick else 1e9
params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
print(
    f"# taken {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}, osmofilm {osmofilm.__version__}"
)
guess = osmofilm.simulate(params, 1e8, times=[1e6, 1e8])
print("fine max behind growth  front  error_vs_converged  seconds")
for fine, top, behind, growth in LAYOUTS:
    mapping = BandMapping(
        length=2000.0,
        fine_spacing=fine,
        max_spacing=top,
        behind_spacing=behind,
        growth=growth,
        far_field="stretch",
    )
    t0 = time.perf_counter()
    state = steady.arrested_state(params, guess=guess, mapping=mapping)
    front = float(osmofilm.observables(state).front_position[0])
    print(
        f"{fine} {top} {behind} {growth}  {front:.4f}  {100 * (front / CONVERGED - 1):+.3f} %"
        f"  {time.perf_counter() - t0:.2f}"
    )
run = osmofilm.simulate(params, T_RUN, times=[1e6, T_RUN])
front = float(osmofilm.observables(run).front_position[-1])
print(
    f"time-stepped, default mesh, t = {T_RUN:g}: {front:.4f}  {100 * (front / CONVERGED - 1):+.3f} %"
)
