"""Every arrested cell of the time-stepped phase diagram solved directly (issue 22,
item 1): osmofilm.arrested_state from its default guess run (the default mesh to
t = 1e8), against the last front of the cell's time-stepped run to 1e9 in
data/fig4-full.nc (and its last time).  Also the undecided cells that the boundary
answers 'arrested' (data/fig4-boundary-full.nc).

    python benchmarks/studies/arrested_cells.py [FIG4_FULL] [BOUNDARY_FULL] [--quick]

One line per cell: s, g, time-stepped class, its last front and time, the pinned
front, the relative difference, the Newton iterations, the wall time and the status.
``--quick``: the first cell only.
"""

import sys
import time

import xarray as xr
from _harness import quick_flag

import osmofilm

quick = quick_flag()

diagram = xr.open_dataset(sys.argv[1] if len(sys.argv) > 1 else "data/fig4-full.nc")
boundary = xr.open_dataset(sys.argv[2] if len(sys.argv) > 2 else "data/fig4-boundary-full.nc")
regime = diagram.regime.values.astype(str)
answer = boundary.boundary_regime.values.astype(str)
print(f"# {time.strftime('%Y-%m-%dT%H:%MZ', time.gmtime())}, osmofilm {osmofilm.__version__}")
differences = []
for i, s in enumerate(diagram.softness.values):
    for j, g in enumerate(diagram.growth_rate.values):
        arrested = regime[i, j] == "arrested"
        if not (arrested or (regime[i, j] == "undecided" and answer[i, j] == "arrested")):
            continue
        if quick and differences:
            break
        params = osmofilm.Parameters(softness=float(s), growth_rate=float(g))
        stepped = float(diagram.front_final.values[i, j])
        t0 = time.perf_counter()
        try:
            state = osmofilm.arrested_state(params)
        except Exception as exc:  # report and go on: the study is a table of every cell
            print(f"s={s:g} g={g:g} {regime[i, j]} FAILED {type(exc).__name__}: {exc}", flush=True)
            continue
        wall = time.perf_counter() - t0
        pinned = float(osmofilm.observables(state).front_position[0])
        difference = pinned / stepped - 1
        if arrested:
            differences.append(abs(difference))
        print(
            f"s={s:g} g={g:g} {regime[i, j]} stepped {stepped:.3f} at t = "
            f"{float(diagram.t_final.values[i, j]):.3g}, pinned {pinned:.3f}, "
            f"difference {100 * difference:+.4f} %, iterations "
            f"{int(state.attrs['steady_iterations'])}, stable {int(state.attrs['steady_stable'])}, "
            f"{wall:.1f} s",
            flush=True,
        )
print(f"# {len(differences)} arrested cells, largest |difference| {100 * max(differences):.4f} %")
