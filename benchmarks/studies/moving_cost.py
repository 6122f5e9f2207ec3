"""Cost of a moving-mesh step against a regridding one (issue #21, item 1).

python benchmarks/studies/moving_cost.py [T_END] [ROUNDS] [--quick]     (defaults 2e7, 2)

In one process, alternating (the machine is noisy):
1. the compiled residual on a moving mesh against the same kernel on the fixed grid
   of the same nodes: us per call at one time (the frame cached, as in IDA's
   difference-quotient Jacobian) and at a new time each call (the frame rebuilt:
   one compiled frame_kernel call, or the numpy mapping with compiled=False);
2. the headline run (s = 1e4, g = 5.3e-6, numba residual) from 0 to T_END with
   mesh='moving' and mesh='regrid': ms per IDA step, and per step and node.
Prints the medians and the ratios moving / fixed and moving / regrid.
``--quick``: 100 kernel calls 3 times, one round of the runs to 1e5.
"""

import sys
import time

import numpy as np
from _harness import quick_flag

import osmofilm
from osmofilm.model.initial import parabolic_drop
from osmofilm.solve import kernels
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh

quick = quick_flag()
t_end = float(sys.argv[1]) if len(sys.argv) > 1 else 1e5 if quick else 2e7
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 1 if quick else 2
params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)


def kernel_times(calls=100 if quick else 1000, repeats=3 if quick else 25):
    out = {"fixed": [], "moving, one time": [], "moving, new times": [], "numpy map, new times": []}
    mapping = BandMapping(behind_spacing=16.0, far_field="stretch")
    motion = BandMotion(centre=300.0, speed=2e-5, target=2e-5)
    moving = {
        compiled: FilmDAE(
            params,
            MovingMesh(mapping, motion, compiled=compiled).grid(0.0),
            mesh=MovingMesh(mapping, motion, compiled=compiled),
        )
        for compiled in (True, False)
    }
    grid = moving[True].grid
    fixed = FilmDAE(params, grid)
    y, _ = fixed.consistent_initial(parabolic_drop(grid, params))
    yp = np.zeros_like(y)
    res = np.empty_like(y)
    f_fixed = kernels.compiled_residual(fixed)
    f_moving = kernels.compiled_residual(moving[True])
    f_numpy_map = kernels.compiled_residual(moving[False])
    for f in (f_fixed, f_moving, f_numpy_map):
        f(1.0, y, yp, res)
    clock = time.perf_counter
    for _ in range(repeats):
        start = clock()
        for _ in range(calls):
            f_fixed(1.0, y, yp, res)
        out["fixed"].append(clock() - start)
        start = clock()
        for _ in range(calls):
            f_moving(1.0, y, yp, res)
        out["moving, one time"].append(clock() - start)
        start = clock()
        for i in range(calls):
            f_moving(2.0 + i, y, yp, res)
        out["moving, new times"].append(clock() - start)
        start = clock()
        for i in range(calls // 10):
            f_numpy_map(2.0 + i, y, yp, res)
        out["numpy map, new times"].append(10 * (clock() - start))
    print(f"residual kernel, N = {grid.size} nodes, us per call (min and median of {repeats}):")
    low = {k: 1e6 * float(np.min(v)) / calls for k, v in out.items()}
    med = {k: 1e6 * float(np.median(v)) / calls for k, v in out.items()}
    for k in out:
        print(
            f"  {k:24s} min {low[k]:8.2f} (x{low[k] / low['fixed']:.2f} of fixed)   "
            f"median {med[k]:8.2f} (x{med[k] / med['fixed']:.2f})"
        )


def nodes_of(mesh):
    """Nodes of the headline run's mesh (regrid: around a front at 300)."""
    if mesh == "moving":
        mapping = BandMapping(behind_spacing=16.0, far_field="stretch")
        return MovingMesh(mapping, BandMotion(centre=48.8)).cells + 1
    return osmofilm.MeshSettings().layout().grid_for(2000.0, 300.0).size


def step_costs():
    runs = {"moving": [], "regrid": []}
    for mesh in runs:  # compile and warm up
        osmofilm.simulate(params, 1e3, mesh=mesh, solver=osmofilm.SolverSettings(residual="numba"))
    for _ in range(rounds):
        for mesh in ("moving", "regrid"):
            start = time.perf_counter()
            ds = osmofilm.simulate(
                params, t_end, mesh=mesh, solver=osmofilm.SolverSettings(residual="numba")
            )
            wall = time.perf_counter() - start
            steps = int(ds.attrs["stats_steps"])
            nodes = nodes_of(mesh)
            runs[mesh].append((wall, steps, nodes))
            print(
                f"  {mesh:7s} steps {steps:6d}  nodes {nodes}  wall {wall:7.2f} s  "
                f"{1e3 * wall / steps:.3f} ms/step  {1e6 * wall / steps / nodes:.3f} us/step/node"
            )
    per_step = {m: np.median([w / s for w, s, _ in v]) for m, v in runs.items()}
    per_node = {m: np.median([w / s / n for w, s, n in v]) for m, v in runs.items()}
    print(
        f"median ms/step: moving {1e3 * per_step['moving']:.3f}, regrid "
        f"{1e3 * per_step['regrid']:.3f}, ratio {per_step['moving'] / per_step['regrid']:.2f}; "
        f"per step and node: ratio {per_node['moving'] / per_node['regrid']:.2f}"
    )


kernel_times()
print(f"headline runs 0 -> {t_end:g}, alternating, {rounds} rounds:")
step_costs()
kernel_times()
