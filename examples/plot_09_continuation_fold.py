"""
A branch of arrested states and its fold
========================================

How large does an arrested film get as the growth rate rises, and where does
arrest stop being possible?  :func:`osmofilm.continuation` follows a steady
state in one parameter by pseudo-arclength continuation: it steps along the
curve of solutions rather than along the parameter, so it goes round a *fold*,
where the branch of stable caps turns back and meets a branch of unstable
ones.  Above the fold's growth rate no small arrested cap exists, and a drop
that starts small spreads: the fold is the arrest boundary g_c of the phase
diagram (see :func:`osmofilm.phase_boundary`, which runs this search at each
softness).  This example continues the arrested cap of the paper's Fig. 3
(s = 1e4, g = 1.3e-6) in g through its fold.
"""

# %%
# The start: an arrested state
# ----------------------------
# :func:`osmofilm.arrested_state` from its default guess, a run to t = 1e8.
# ``QUICK`` (set by the test suite) starts from a run to 1.5e7 on a domain of
# 700 L with a coarse band (0.5 L) and takes fewer continuation steps; its
# caps and fold are then off by some 10 %.
import os

import matplotlib.pyplot as plt
import numpy as np

import osmofilm

QUICK = os.environ.get("OSMOFILM_EXAMPLES_QUICK") == "1"
params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
if QUICK:
    guess = osmofilm.simulate(
        params,
        1.5e7,
        domain=osmofilm.Domain(700.0),
        mesh=osmofilm.MeshSettings(fine_spacing=0.5),
        times=[7.5e6, 1.5e7],
    )
    start = osmofilm.arrested_state(params, guess=guess)
else:
    start = osmofilm.arrested_state(params)
print(
    f"start: g = {params.growth_rate:g}, front r = {start.attrs['steady_centre']:.2f} L, "
    f"stability: {start.attrs['steady_stability']} (leading growth rate "
    f"{start.attrs['steady_leading_growth_rate']:.3g} / T judged against "
    f"{start.attrs['steady_stability_scale']:.2g} / T)"
)

# %%
# Continue in the growth rate
# ---------------------------
# Towards g = 2e-6, on a log scale of g.  The branch passes the fold and turns
# back to lower g; ``max_steps`` ends it once its caps have grown to about
# 900 L (past a second, much weaker fold, beyond which the caps are so wide
# that the domain end [0, 2000] starts to matter).  At every point the leading
# growth rate of perturbations is computed and judged against the scale that
# the time horizon and the discretisation resolve (``stability_scale``): below
# -scale 'stable', above +scale 'unstable', in between 'marginal' (on the
# coarse band of the quick mode the two discretisations of the linearisation
# disagree by about 3e-7 / T, so there every point is 'marginal').
branch = osmofilm.continuation(start, "growth_rate", 2e-6, max_steps=8 if QUICK else 16)
print(
    f"{branch.sizes['point']} points in {branch.attrs['elapsed']:.1f} s, "
    f"status {branch.attrs['status']!r}"
)
print(f"{'g':>12} {'front r':>9} {'h_max':>7} {'growth rate':>12} {'verdict':>9} {'fold':>4}")
for i in range(branch.sizes["point"]):
    p = branch.isel(point=i)
    print(
        f"{float(p.growth_rate):12.6g} {float(p.front):9.2f} {float(p.h_max):7.2f} "
        f"{float(p.leading_growth_rate):12.3g} {str(p.stability.values):>9} {int(p.fold):4d}"
    )

# %%
# The branch
# ----------
# Left: the front of the arrested cap against g, solid where it is stable,
# dashed where unstable and dotted where the sign is not resolved; the folds
# (red stars) are where the branch turns.  Right:
# the leading growth rate along the branch against the front: it changes sign
# at each fold.  Between the two folds' growth rates a small stable cap and a
# wide one coexist.
g, r = branch.growth_rate.values, branch.front.values
verdict = branch.stability.values.astype(str)
STYLE = {"stable": ("C0", "-"), "unstable": ("C3", "--"), "marginal": ("0.5", ":")}
folds = np.flatnonzero(branch.fold.values == 1)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
for i in range(g.size - 1):
    # a segment takes the verdict of its less certain end
    ends = {verdict[i], verdict[i + 1]}
    kind = "marginal" if "marginal" in ends or len(ends) > 1 else verdict[i]
    color, ls = STYLE.get(kind, STYLE["marginal"])
    ax1.plot(g[i : i + 2] * 1e6, r[i : i + 2], color=color, ls=ls)
for kind, (color, ls) in STYLE.items():
    ax1.plot([], [], color=color, ls=ls, label=f"{kind} caps")
ax1.plot(g[0] * 1e6, r[0], "ko", label="start (arrested_state)")
ax1.plot(g[folds] * 1e6, r[folds], "r*", ms=14, label="fold")
for k in folds:
    ax1.annotate(f"g = {g[k]:.4g}", (g[k] * 1e6, r[k]), textcoords="offset points", xytext=(8, -4))
ax1.set(
    xlabel="growth rate g / (1e-6 / T)",
    ylabel="front position of the cap r / L",
    title=f"arrested caps at s = {params.softness:g}",
)
ax1.legend(fontsize=8)
rate = branch.leading_growth_rate.values
ax2.plot(r, rate * 1e9, "o-", ms=4)
ax2.plot(r[folds], rate[folds] * 1e9, "r*", ms=14, label="fold")
ax2.axhline(0.0, color="k", lw=0.8)
ax2.set(
    xlabel="front position of the cap r / L",
    ylabel="leading growth rate / (1e-9 / T)",
    title="stability along the branch",
)
ax2.legend(fontsize=8)
plt.show()

# %%
# Conclusion
# ----------
if folds.size:
    k = folds[0]
    print(
        f"The arrested caps at s = {params.softness:g} end at a fold at g_c = {g[k]:.5g} / T "
        f"(front {r[k]:.1f} L, h_max {float(branch.h_max[k]):.1f}), "
        f"{(g[k] / params.growth_rate - 1) * 100:.1f} % above the start's g: "
        f"below g_c a small drop arrests, above it it spreads (the paper's 5.3e-6 spreads)."
    )
    print(
        f"Beyond the fold the branch returns to lower g (to {g[k:].min():.5g} / T), with caps "
        f"{r[-1] - r[k]:.0f} L wider at its end."
    )
    if folds.size > 1:
        k2 = folds[1]
        print(
            f"The unstable caps turn again at a second fold, g = {g[k2]:.5g} / T (front "
            f"{r[k2]:.0f} L), into wide caps that are stable again (leading growth rate "
            f"{rate[-1]:.2g} / T at the end): as they widen they approach the g at which the "
            f"front of a semi-infinite film stops."
        )
else:
    print(f"No fold within {branch.sizes['point']} points: g reached {g.max():.5g} / T.")
