"""How a biosurfactant changes spreading on a rigid substrate (the variant ``surfactant``,
osmofilm.model.variants.surfactant), and why.

    python benchmarks/studies/surfactant_spreading.py [--quick]

s = 1e-2 (rigid), g = 5.3e-6 (the headline growth), the default drop (h0max 20) to
t = 1e7 (``--quick``: 1e6), for five cases: the paper's model; the variant without
production (it must give the paper's fronts); the variant's defaults (production P = 1e-5,
Marangoni number M = 105, tension drop b = 0.3: both effects); the Marangoni flow alone
(b = 0); and the lower tension alone (a uniform saturated surface, Gamma_0 = 1, P = 0: no
gradients, no Marangoni flow).  Printed per case: the front at 1e5, 1e6, 3e6 and 1e7, the
apex angle at the end, max Gamma and the surfactant amount (with the budget: its change
against the time integral of the production, trapezoid over the outputs).  Then the
equilibrium angle of a passive drop (g = 0, h0max 30, t = 1e7) with and without a saturated
surface: theta^2 = -2 f_w(1) / (1 - b Gamma) predicts the ratio 1/sqrt(0.7) = 1.195.  Angles
are the fitted ones of osmofilm.observables (``contact_angle``): its apex estimate
sqrt(2 p_c (h_max - 1)) reads the pressure with the tension 1.
Without --quick the table is written to results/surfactant_spreading.txt, stamped with the
time taken.
"""

import time

import numpy as np
from _harness import ROOT, commit, quick_flag, taken_at

import osmofilm
from osmofilm.model.initial import drop_radius
from osmofilm.model.variants.surfactant import SurfactantParameters

quick = quick_flag()
t_end = 1e6 if quick else 1e7
base = dict(softness=1e-2, growth_rate=5.3e-6)
cases = {
    "paper": (osmofilm.Parameters(**base), "paper"),
    "no production": (SurfactantParameters(**base, production_rate=0.0), "surfactant"),
    "defaults (P, M, b)": (SurfactantParameters(**base), "surfactant"),
    "Marangoni only (b=0)": (SurfactantParameters(**base, tension_drop=0.0), "surfactant"),
    "tension only (G0=1)": (
        SurfactantParameters(**base, production_rate=0.0, initial_surfactant=1.0),
        "surfactant",
    ),
}
marks = [t for t in (1e5, 1e6, 3e6, 1e7) if t <= t_end]
lines = [f"# taken {taken_at()} at {commit()}: s = 1e-2, g = 5.3e-6, h0max = 20, to t = {t_end:g}"]
lines.append(
    f"{'case':22s} "
    + " ".join(f"front@{t:.0e}" for t in marks)
    + "  angle  Gmax   amount  budget   steps  wall"
)
for name, (params, model) in cases.items():
    start = time.perf_counter()
    ds = osmofilm.simulate(params, t_end, model=model)
    wall = time.perf_counter() - start
    t, front = ds.time.values, ds.tracked_front.values
    # The fitted angle (the apex estimate sqrt(2 p_c (h_max - 1)) of observables takes
    # the tension 1: with 1 - b Gamma it reads sqrt(1 - b Gamma) times the geometry's).
    apex = float(osmofilm.observables(ds).contact_angle[-1])
    row = f"{name:22s} " + " ".join(f"{np.interp(m, t, front):12.2f}" for m in marks)
    row += f"  {apex:.3f}"
    if "surfactant" in ds:
        from osmofilm.io.results import derive

        full = derive(ds)
        grid = osmofilm.Grid(ds.x.values)
        produced = np.trapezoid(grid.integrate(full.production.values), t)
        change = float(ds.surfactant_amount[-1] - ds.surfactant_amount[0])
        budget = abs(change - produced) / max(abs(produced), 1e-300) if produced else abs(change)
        row += (
            f"  {float(ds.surfactant[-1].max()):.3f}  {float(ds.surfactant_amount[-1]):7.2f}"
            f"  {budget:.1e}"
        )
    else:
        row += "      -        -        -"
    row += f"  {ds.attrs['stats_steps']:6d}  {wall:5.1f}s"
    lines.append(row)
    print(row, flush=True)

# The angle: passive drops on the rigid substrate, bare and saturated surface.
rigid = dict(softness=1e-2, growth_rate=0.0)
lines.append("passive drop h0max 30, t = 1e7: fitted angle bare / saturated (Gamma_0 = 1), ratio")
angles = []
for gamma0 in (0.0, 1.0):
    params = SurfactantParameters(**rigid, production_rate=0.0, initial_surfactant=gamma0)
    radius = drop_radius(30.0)
    grid = osmofilm.refined_grid(
        max(300.0, 3 * radius), centres=[radius], fine_spacing=0.25, band=15, max_spacing=2.0
    )
    initial = osmofilm.parabolic_drop(grid, params, h0max=30.0)
    times = [1e6, 1e7] if not quick else [1e5, 1e6]
    ds = osmofilm.simulate(params, times[-1], initial=initial, model="surfactant", times=times)
    angles.append(float(osmofilm.observables(ds).contact_angle[-1]))
lines.append(
    f"  {angles[0]:.4f} / {angles[1]:.4f} = {angles[1] / angles[0]:.4f} "
    f"(1/sqrt(1 - b) = {1 / np.sqrt(0.7):.4f})"
)
text = "\n".join(lines)
print(text)
if not quick:
    (ROOT / "benchmarks" / "studies" / "results" / "surfactant_spreading.txt").write_text(
        text + "\n"
    )
