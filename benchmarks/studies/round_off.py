"""The round-off and sensitivity numbers quoted in the tests' comments and the notes.

    python benchmarks/studies/round_off.py [REV] [--quick]

1. Budgets: int Psi (g = 0) and int h - int e on the passive rigid drop of
   tests/conftest.py, and int h - int e across the regrids of tests/solve/test_regrid.py.
2. The Jacobian check of tests/solve/test_dae.py: the row-relative error of the intact
   analytic Jacobian and with each single generated derivative of the paper's model
   (osmofilm.model.pointwise) deleted.
3. With REV (e.g. cf3491a): the numpy and numba residuals of this tree against those
   of REV on the perturbed states of tests/conftest.py (number of differing entries).

``--quick``: the budget runs to 1e5 (the Jacobian check and the residuals as they are).
"""

import json
import subprocess
import sys

import numpy as np
from _harness import ROOT, quick_flag, source_of

quick = quick_flag()
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "tests" / "solve"))

import osmofilm  # noqa: E402
from osmofilm import Parameters, parabolic_drop, refined_grid, simulate  # noqa: E402
from osmofilm.model.initial import drop_radius  # noqa: E402
from osmofilm.solve.regrid import RegridPolicy

# 1. budgets
params = Parameters(softness=1e-2, growth_rate=0.0)
grid = refined_grid(300.0, centres=[drop_radius(30.0)], fine_spacing=0.25, band=15, max_spacing=2.0)
ds = simulate(
    params,
    1e5 if quick else 1e7,
    initial=parabolic_drop(grid, params, h0max=30.0),
    config=osmofilm.RunConfig(output=osmofilm.OutputSettings(track_exchange=True)),
)
b, v = ds.biomass.values, ds.volume.values
print(
    f"passive rigid drop: int Psi {np.abs(b / b[0] - 1).max():.2g} relative, "
    f"int h - int e {np.abs(v - v[0] - ds.exchanged_volume.values).max() / v[0]:.2g} V0"
)
active = Parameters(softness=1.0, growth_rate=1e-5)
pol = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0)
g = pol.grid_for(250.0, drop_radius(20.0))
t_active = 2e5 if quick else 1.6e6
m = simulate(
    active,
    t_active,
    initial=parabolic_drop(g, active),
    times=np.linspace(0, t_active, 9)[1:],
    config=osmofilm.RunConfig(output=osmofilm.OutputSettings(track_exchange=True)),
    mesh=osmofilm.MeshSettings(**pol.as_dict()),
)
v = m.volume.values
print(
    f"regridded active run ({m.attrs['stats_regrids']} regrids): int h - int e "
    f"{np.abs(v - v[0] - m.exchanged_volume.values).max() / v.max():.2g} of max V"
)

# 2. the Jacobian check
import test_dae as T  # noqa: E402

from conftest import _perturbed_problem  # noqa: E402

dae, y, yp = T._strong_problem(_perturbed_problem, "planar")
numeric = T._fd_jacobian(dae, y, yp, 3.7)
print(f"Jacobian, intact: {T.jacobian_error(dae.jacobian_matrix(y, 3.7).toarray(), numeric):.2g}")
for function, index, key in T.DERIVATIVES:
    original = getattr(dae.terms, function)

    def without(*args, original=original, index=index):
        return tuple(0.0 * w if k == index else w for k, w in enumerate(original(*args)))

    setattr(dae.terms, function, without)
    error = T.jacobian_error(dae.jacobian_matrix(y, 3.7).toarray(), numeric)
    setattr(dae.terms, function, original)
    print(f"  without d {key[0]} / d {key[1]}: {error:.2g}")

# 3. residuals against an earlier commit
if len(sys.argv) > 1:
    rev = sys.argv[1]
    code = r"""
import sys, json, numpy as np
sys.path.insert(0, sys.argv[1]); sys.path.insert(1, sys.argv[2])
import osmofilm
from conftest import _perturbed_problem
from osmofilm import Parameters
from osmofilm.solve import kernels
out = []
for g, tr in [(0.0, False), (5.3e-6, False), (5.3e-6, True)]:
    dae, y, yp = _perturbed_problem(Parameters(softness=1e2, growth_rate=g), 3, tr)
    a = np.empty(dae.size); dae.residual(0.0, y, yp, a)
    b = np.empty(dae.size); kernels.compiled_residual(dae)(0.0, y, yp, b)
    out.append([a.tolist(), b.tolist()])
print(json.dumps(out))
"""
    with source_of(rev) as old:
        results = {}
        for label, src in ((rev, old), ("tree", str(ROOT / "src"))):
            run = subprocess.run(
                [sys.executable, "-c", code, src, str(ROOT / "tests")],
                check=True,
                capture_output=True,
                text=True,
            )
            results[label] = json.loads(run.stdout.strip().splitlines()[-1])
    for k, case in enumerate(["g = 0", "g = 5.3e-6", "g = 5.3e-6 with e"]):
        old, new = (np.array(results[x][k]) for x in (rev, "tree"))
        print(
            f"residual vs {rev}, {case}: numpy {int((old[0] != new[0]).sum())} entries differ, "
            f"numba {int((old[1] != new[1]).sum())} (of {old.shape[1]})"
        )
