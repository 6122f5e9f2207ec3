"""Passive drops on each mesh strategy: why 'auto' regrids them (issue 21, item 3).

    python benchmarks/studies/passive_mesh.py > benchmarks/studies/results/passive_mesh.txt

s = 1e2 planar ([0, 2000]) and radial ([0, 1000]), 0 -> 1e6, numba residual: the
regridding and the moving mesh at the default layout and at 0.2's (fine 0.25, max 4),
best of three wall times in one process, steps, nodes, last front.
``--quick``: to 1e5, one run each.
"""

import time

from _harness import quick_flag

import osmofilm

quick = quick_flag()
T_END = 1e5 if quick else 1e6

LAYOUT_0_2 = dict(fine_spacing=0.25, max_spacing=4.0, growth=1.05, behind_spacing=16.0)
MESHES = {
    "regrid, default layout": osmofilm.MeshSettings("regrid"),
    "moving, default layout": osmofilm.MeshSettings("moving"),
    "regrid, 0.2 layout": osmofilm.MeshSettings("regrid", **LAYOUT_0_2),
    "moving, 0.2 layout": osmofilm.MeshSettings("moving", **LAYOUT_0_2),
}
params = osmofilm.Parameters(softness=1e2)
print(
    f"# taken {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}, osmofilm {osmofilm.__version__}"
)
for geometry, length in (("planar", 2000.0), ("radial", 1000.0)):
    domain = osmofilm.Domain(length, geometry)
    for mesh in MESHES.values():  # compile (or load) every kernel first
        osmofilm.simulate(params, 10.0, domain=domain, mesh=mesh)
    for name, mesh in MESHES.items():
        walls = []
        for _ in range(1 if quick else 3):
            t0 = time.perf_counter()
            ds = osmofilm.simulate(params, T_END, domain=domain, mesh=mesh)
            walls.append(time.perf_counter() - t0)
        front = float(osmofilm.observables(ds).front_position[-1])
        print(
            f"{geometry} {name}: {min(walls):.3f} s, {ds.attrs['stats_steps']} steps, "
            f"{int(ds.attrs['solver_neq']) // 5} nodes, front {front:.4f}"
        )
