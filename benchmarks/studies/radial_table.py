"""The radial phase diagram against the planar one (scenario fig4-radial): class counts,
the cells whose class differs, each geometry's cells against its own boundary g_c(s),
the speed and size ratios and the boundary ratio.

    python benchmarks/studies/radial_table.py [data/fig4-radial-full.nc] [--quick]

``--quick``: data/fig4-radial-quick.nc unless a file is given.
"""

import sys

import numpy as np
import xarray as xr
from _harness import ROOT, quick_flag

from osmofilm.study.figures.fig4_boundary import side_of_boundary

default = ROOT / f"data/fig4-radial-{'quick' if quick_flag() else 'full'}.nc"
ds = xr.open_dataset(sys.argv[1] if len(sys.argv) > 1 else default)
S, G = ds.softness.values, ds.growth_rate.values
regime = ds.regime.values.astype(str)
for k, geometry in enumerate(ds.geometry.values):
    classes, counts = np.unique(regime[k], return_counts=True)
    side = side_of_boundary(S, G, ds.boundary_softness.values, ds.growth_rate_critical.values[k])
    decided = np.isin(regime[k], ("arrested", "spreading"))
    undecided = regime[k] == "undecided"
    answers = dict(zip(*np.unique(side[undecided], return_counts=True)))
    print(
        f"{geometry}: {dict(zip(classes.tolist(), counts.tolist()))}; against its g_c(s): "
        f"{int(np.sum(decided & (regime[k] == side)))} agree, "
        f"{int(np.sum(decided & (regime[k] != side)))} disagree; undecided answered "
        f"{ {str(a): int(n) for a, n in answers.items()} }"
    )
print("cells whose class differs (radial / planar; speeds 1e-5 L/T; last fronts L):")
for i, j in zip(*np.nonzero(regime[0] != regime[1])):
    print(
        f"  s = {S[i]:g}, g = {G[j]:g}: {regime[0, i, j]} / {regime[1, i, j]}; "
        f"{np.round(1e5 * ds.speed.values[:, i, j], 3).tolist()}; "
        f"{np.round(ds.front_final.values[:, i, j], 1).tolist()}"
    )
ratio = ds.speed_ratio.values
print(
    f"speed ratio (both spreading): median {np.nanmedian(ratio):.3f}, range "
    f"{np.nanmin(ratio):.3f} ... {np.nanmax(ratio):.3f}"
)
for j, g in enumerate(G):
    if np.isfinite(ratio[:, j]).any():
        print(f"  g = {g:g}: {np.round(ratio[:, j], 3).tolist()}")
size = ds.size_ratio.values
print(f"size ratio (neither spreading): range {np.nanmin(size):.3f} ... {np.nanmax(size):.3f}")
gc = ds.growth_rate_critical.values
print("g_c radial / planar over s:")
for s, a, b, st in zip(ds.boundary_softness.values, gc[0], gc[1], ds.boundary_status.values[0]):
    print(f"  s = {s:.3g}: {a:.5g} / {b:.5g} = {a / b:.4f} ({st})")
