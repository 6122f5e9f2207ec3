"""The travelling fronts' v(s) of fig4-boundary against the time-stepped speeds of the
same cells (every spreading cell at the curves' growth rates).

    python benchmarks/studies/front_speeds_vs_stepped.py [data/fig4-boundary-full.nc] [--quick]

Prints the number of cells, the median and largest relative difference (front over
time-stepped, minus 1) and the five largest.  ``--quick``: data/fig4-boundary-quick.nc
unless a file is given.
"""

import sys

import numpy as np
import xarray as xr
from _harness import ROOT, quick_flag

default = ROOT / f"data/fig4-boundary-{'quick' if quick_flag() else 'full'}.nc"
ds = xr.open_dataset(sys.argv[1] if len(sys.argv) > 1 else default)
regime = ds.regime.values.astype(str)
rows = []
for k, g in enumerate(ds.curve_growth_rate.values):
    j = int(np.flatnonzero(np.isclose(ds.growth_rate.values, g))[0])
    for i, s in enumerate(ds.softness.values):
        b = np.flatnonzero(np.isclose(ds.boundary_softness.values, s))
        if regime[i, j] == "spreading" and b.size:
            front, stepped = float(ds.front_speed.values[k, b[0]]), float(ds.speed.values[i, j])
            rows.append((float(g), float(s), front / stepped - 1))
d = np.array([r[2] for r in rows])
print(f"curves: {ds.curve_status.values.tolist()}")
print(
    f"{len(rows)} spreading cells: median {100 * np.median(d):+.3f} %, "
    f"largest |difference| {100 * np.abs(d).max():.3f} %"
)
for g, s, e in sorted(rows, key=lambda r: -abs(r[2]))[:5]:
    print(f"  g = {g:g}, s = {s:g}: {100 * e:+.3f} %")
