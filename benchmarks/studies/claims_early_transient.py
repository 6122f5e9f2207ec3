"""Issue 24, claim 4(c): the early transient of Fig. S2 at s = 1e4 (g = 1.3e-6 and
5.3e-6): theta_h first falls, then the edge r recedes while the drop swells and
theta_h rises.  Prints the extrema of theta_h, r, h_max and V over 0 <= t <= 1e7 and
draws them (results/claims_early_transient.png).

    python benchmarks/studies/claims_early_transient.py [> results/claims_early_transient_<time>.txt]

``--quick``: 40 output times, the figure not written.
"""

import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from _harness import quick_flag  # noqa: E402

import osmofilm  # noqa: E402

quick = quick_flag()
OUT = Path(__file__).parent / "results" / "claims_early_transient.png"
times = np.concatenate([[0.0], np.geomspace(1.0, 1e7, 40 if quick else 160)])
print(f"# {time.strftime('%Y-%m-%dT%H:%MZ', time.gmtime())}, osmofilm {osmofilm.__version__}")
fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
for g, colour in ((1.3e-6, "C0"), (5.3e-6, "C3")):
    ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=g), 1e7, times=times)
    obs = osmofilm.observables(ds)
    t = ds.time.values
    theta, r = obs.contact_angle.values, obs.front_position.values
    h_max, volume = obs.h_max.values, obs.volume.values
    late = t >= 10.0  # the first instants relax the initial parabola
    i_low = int(np.nanargmin(np.where(late, theta, np.nan)))
    i_rmax = int(np.nanargmax(np.where(t <= t[i_low] * 10, r, np.nan)))
    after = t > t[i_rmax]
    i_rmin = int(np.nanargmin(np.where(after & (t < 1e6), r, np.nan)))
    i_high = int(np.nanargmax(np.where(t > t[i_low], theta, np.nan)))
    print(
        f"g = {g:g}: theta_h {theta[1]:.3f} (t = {t[1]:g}) falls to {theta[i_low]:.3f} at "
        f"t = {t[i_low]:.3g}, rises to {theta[i_high]:.3f} at t = {t[i_high]:.3g}; r {r[0]:.2f} "
        f"-> max {r[i_rmax]:.2f} (t = {t[i_rmax]:.3g}) -> min {r[i_rmin]:.2f} (t = "
        f"{t[i_rmin]:.3g}) -> {r[-1]:.2f} (1e7); h_max {h_max[0]:.2f} -> {h_max[i_rmin]:.2f} "
        f"(at the r minimum); V {volume[0]:.4g} -> {volume[i_rmin]:.4g} (at the r minimum)",
        flush=True,
    )
    for ax, y, label in zip(
        axes, (theta, r, h_max), ("theta_h / (h_a/L)", "front r / L", "h_max / h_a")
    ):
        ax.plot(t[1:], y[1:], color=colour, label=f"g = {g:g}")
        ax.set(xscale="log", xlabel="t / T", ylabel=label)
for ax in axes:
    ax.legend()
fig.suptitle(
    "Early transient at s = 1e4 (Fig. S2): the default mesh and tolerances, "
    f"osmofilm {osmofilm.__version__}",
    fontsize=10,
)
if not quick:
    fig.savefig(OUT, dpi=100)
    print(f"wrote {OUT.relative_to(Path(__file__).parents[2])}")
