"""The equilibrium angle of passive drops on a rigid substrate, the paper's model and the
variant wetting-23 (f_w = -1/h + 1/(2 h^2), theta_eq = 1), by drop size.

    python benchmarks/studies/wetting_23_angle.py [--quick]

s = 1e-2, g = 0, drops of apex 15, 30, 60 and 120 relaxed to t = 1e7 (a domain of three
radii, fine spacing 0.25 over the contact line); printed per model and size: the fitted
angle and the apex estimate sqrt(2 p_c (h_max - 1)) of osmofilm.observables, h_max, and the
relative change of the front over the last decade.  Without --quick the table is written
to results/wetting_23_angle.txt, stamped with the time taken.  ``--quick``: apex 15 and 30.
"""

from _harness import ROOT, commit, quick_flag, taken_at

import osmofilm
from osmofilm.model.initial import drop_radius
from osmofilm.model.physics import equilibrium_contact_angle

quick = quick_flag()
rigid = osmofilm.Parameters(softness=1e-2, growth_rate=0.0)
lines = [f"# taken {taken_at()} at {commit()}: s = 1e-2, g = 0, t = 1e7"]
lines.append("model       h0max  theta_eq  fitted  apex    h_max   front change 1e6->1e7")
for model in ("paper", "wetting-23"):
    for h0max in (15.0, 30.0) if quick else (15.0, 30.0, 60.0, 120.0):
        radius = drop_radius(h0max, model)
        grid = osmofilm.refined_grid(
            max(300.0, 3 * radius), centres=[radius], fine_spacing=0.25, band=15, max_spacing=2.0
        )
        initial = osmofilm.parabolic_drop(grid, rigid, h0max=h0max, model=model)
        ds = osmofilm.simulate(rigid, 1e7, initial=initial, model=model, times=[1e6, 1e7])
        obs = osmofilm.observables(ds)
        r = obs.front_position.values
        lines.append(
            f"{model:10s} {h0max:6.0f}  {equilibrium_contact_angle(model):.4f}    "
            f"{float(obs.contact_angle[-1]):.4f}  {float(obs.apex_contact_angle[-1]):.4f}  "
            f"{float(ds.h.values[-1].max()):6.1f}  {abs(r[-1] - r[-2]) / r[-1]:.1e}"
        )
text = "\n".join(lines)
print(text)
if not quick:
    (ROOT / "benchmarks" / "studies" / "results" / "wetting_23_angle.txt").write_text(text + "\n")
