"""Where a step goes: IDA's Jacobian evaluations and residual calls per step of the
headline run (s = 1e4, g = 5.3e-6) on the moving mesh and with regridding, both at the
default layout and tolerances (issue 21, item 1: the cost per step).

    python benchmarks/studies/moving_step_profile.py [T_END] [--quick]   (default 3e6; quick 1e5)

Prints per mesh: steps, residual evaluations counted by IDA, Jacobian evaluations,
the calls of the residual kernel (those of the banded difference quotient included,
from cProfile), the seconds inside IDA's step (SUNDIALS' own work) and in the kernel.
"""

import cProfile
import pstats
import sys

from _harness import quick_flag

import osmofilm as o

quick = quick_flag()
t_end = float(sys.argv[1]) if len(sys.argv) > 1 else 1e5 if quick else 3e6
params = o.Parameters(softness=1e4, growth_rate=5.3e-6)
solver = o.SolverSettings(residual="numba")
o.simulate(params, 10.0, solver=solver)  # compile
for mesh in ("moving", "regrid"):
    profile = cProfile.Profile()
    profile.enable()
    ds = o.simulate(params, t_end, mesh=o.MeshSettings(mesh), solver=solver)
    profile.disable()
    stats = pstats.Stats(profile).stats
    kernel = [v for k, v in stats.items() if k[2] == "residual_kernel"][0]
    ida = [v for k, v in stats.items() if k[2] == "step" and "sksundae" in k[0]][0]
    steps = int(ds.attrs["stats_steps"])
    jac = int(ds.attrs["stats_jacobian_evaluations"])
    print(
        f"{mesh}: to {t_end:g}, steps {steps}, residuals (IDA) "
        f"{ds.attrs['stats_residual_evaluations']}, Jacobians {jac} ({jac / steps:.3f} per step), "
        f"kernel calls {kernel[1]} ({kernel[1] / steps:.2f} per step, {1e6 * kernel[2] / kernel[1]:.0f} us each), "
        f"inside IDA's step {ida[2]:.2f} s ({1e3 * ida[2] / steps:.3f} ms per step, kernel excluded: "
        f"{1e3 * (ida[3] - kernel[3]) / steps:.3f})",
        flush=True,
    )
