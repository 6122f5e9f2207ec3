"""The quick (5 x 5) phase diagram with a chosen mesh, compared with a stored one.

    python benchmarks/studies/phase_diagram_mesh.py MESH STORE [REFERENCE.nc]
    python benchmarks/studies/phase_diagram_mesh.py --quick [MESH STORE]

Runs the points of ``osmofilm scenario fig4 --quick`` (figures.fig4.phase_axes(True) and
phase_settings(True); 10 x 8 points before the quick diagram shrank to 5 x 5) with
``mesh=MESH`` into STORE on 2 workers, prints the wall time, and, given a reference
(default data/fig4-quick.nc), the cells whose class differs and the speed differences.
``--quick``: the 2 x 2 corner of highest s and g (the fastest fronts) to 3e6, against the
same corner of the reference (the classes are not expected to agree at that t_end); MESH
'moving' and a temporary store unless given.
"""

import sys
import tempfile
import time

import numpy as np
import xarray as xr
from _harness import quick_flag

import osmofilm
from osmofilm import MeshSettings
from osmofilm.study.figures import fig4
from osmofilm.study.sweeps import SweepSettings, sweep

quick = quick_flag()
if quick and len(sys.argv) < 3:
    sys.argv[1:] = ["moving", tempfile.mkdtemp(prefix="phase-diagram-mesh-")]
mesh, store = sys.argv[1], sys.argv[2]
reference = sys.argv[3] if len(sys.argv) > 3 else "data/fig4-quick.nc"
softness, growth = fig4.phase_axes(True)
base = fig4.phase_settings(True)
corner = (slice(-2, None), slice(-2, None)) if quick else (slice(None), slice(None))
softness, growth = softness[corner[0]], growth[corner[1]]
settings = SweepSettings(
    3e6 if quick else base.t_end,
    base.config.replace(mesh=MeshSettings(mesh, **base.config.mesh.layout().as_dict())),
)
t0 = time.perf_counter()
sw = sweep(
    osmofilm.Parameters(),
    store=store,
    settings=settings,
    workers=2,
    progress=False,
    softness=softness,
    growth_rate=growth,
)
print(
    f"wall {time.perf_counter() - t0:.1f} s, osmofilm {osmofilm.__version__}, "
    f"taken {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}"
)
ref = xr.open_dataset(reference).isel(softness=corner[0], growth_rate=corner[1])
same = sw.regime.values == ref.regime.values
print(f"classes equal in {int(same.sum())} of {same.size} cells")
for i, j in zip(*np.nonzero(~same)):
    print(
        f"  s = {softness[i]:g}, g = {growth[j]:g}: reference {ref.regime.values[i, j]}, "
        f"{mesh} {sw.regime.values[i, j]}"
    )
both = (sw.regime.values == "spreading") & (ref.regime.values == "spreading")
rel = sw.speed.values[both] / ref.speed.values[both] - 1.0
if rel.size:
    print(
        f"speed, both spreading ({both.sum()} cells): median |diff| {np.median(np.abs(rel)):.2%}, "
        f"max |diff| {np.max(np.abs(rel)):.2%}"
    )
for i, j in zip(*np.nonzero(both)):
    d = sw.speed.values[i, j] / ref.speed.values[i, j] - 1.0
    if abs(d) > 0.005:
        print(f"  s = {softness[i]:g}, g = {growth[j]:g}: {d:+.2%}")
