"""
The arrest boundary of a circular colony
========================================

Below a critical growth rate g_c(s) a drop of biofilm arrests as a cap; above
it the film spreads.  :func:`osmofilm.phase_boundary` computes g_c directly, as
the fold of the branch of arrested states continued in g (see the previous
example), at each softness s, without time stepping to a classification.
Given a radial domain (``Domain(..., 'radial')``) it solves the axisymmetric
equations: the boundary of a round colony instead of a straight ridge.  This
example computes both boundaries at a few softnesses and compares them.
"""

# %%
# Two boundaries
# --------------
# Each call finds a seed at each softness (the arrested state of the default drop
# at a low g, from a time-stepped guess), follows its branch up in g through
# every fold and takes the default drop's boundary g_c from the stable sheets
# (see :func:`osmofilm.phase_boundary`).  ``QUICK`` (set by the test suite)
# computes one softness from a seed on a shorter domain (500 L), whose g_c
# differs from the long domain's by about 1 % (tests/project/test_examples.py
# holds the planar one at s = 1e5 within 5 % of 4.283e-6).
import os

import matplotlib.pyplot as plt
import numpy as np

import osmofilm

QUICK = os.environ.get("OSMOFILM_EXAMPLES_QUICK") == "1"
SOFTNESS = [1e5] if QUICK else [1e2, 1e4, 1e6]


def seed_of(geometry):
    """QUICK: a cheap seed at s = 1e5, g = 1e-6, from a guess run to 1e7 (from 5e6, still
    far from its arrest, the steady solver may or may not find the cap: it did
    not on round-off changes of the residual); else None (phase_boundary's default)."""
    if not QUICK:
        return None
    params = osmofilm.Parameters(softness=1e5, growth_rate=1e-6)
    guess = osmofilm.simulate(
        params,
        1e7,
        domain=osmofilm.Domain(500.0, geometry),
        times=[5e6, 1e7],
    )
    return osmofilm.arrested_state(params, guess=guess)


boundary = {}
for geometry in ("planar", "radial"):
    seed = seed_of(geometry)
    # QUICK: the seed's domain is 500 L long, so its branch may run to 100 L from the end
    # (not 300); g_front (the planar front) and the wide-film seed are left out.
    quick = {"end_margin": 100.0, "front": False, "film_seed": False} if QUICK else {}
    boundary[geometry] = osmofilm.phase_boundary(
        SOFTNESS, seed=seed, domain=None if QUICK else osmofilm.Domain(2000.0, geometry), **quick
    )
    b = boundary[geometry]
    print(f"{geometry} ({b.attrs['geometry']}): {b.attrs['elapsed']:.1f} s")
    for s in b.softness.values:
        p = b.sel(softness=s)
        print(
            f"  s = {s:8g}: g_c = {float(p.growth_rate_critical):.5g} / T, cap at the fold "
            f"r = {float(p.front_critical):6.1f} L, h_max = {float(p.h_max_critical):5.1f} "
            f"({p.status.values}, {int(p.steps)} steps)"
        )

# %%
# The phase diagram
# -----------------
# Left: g_c(s) for both geometries; below the lines small drops arrest, above
# them they spread.  The two films of the paper's Fig. 3 (s = 1e4) are marked:
# g = 1.3e-6 arrests, 5.3e-6 spreads.  Right: the front of the largest arrested
# cap (at the fold): the radius of the colony, the half-width of the ridge.
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
for geometry, marker in (("planar", "o-"), ("radial", "s--")):
    b = boundary[geometry]
    label = "planar (straight ridge)" if geometry == "planar" else "radial (circular colony)"
    ax1.plot(b.softness, b.growth_rate_critical, marker, label=label)
    ax2.plot(b.softness, b.front_critical, marker, label=label)
ax1.plot([1e4], [1.3e-6], "kx", ms=10, label="Fig. 3: arrests")
ax1.plot([1e4], [5.3e-6], "k^", ms=8, label="Fig. 3: spreads")
ax1.set(
    xscale="log",
    yscale="log",
    xlabel="softness s",
    ylabel="critical growth rate g_c / (1/T)",
    title="arrest boundary: spreading above, arrest below",
)
ax1.legend(fontsize=8)
ax2.set(
    xscale="log",
    xlabel="softness s",
    ylabel="front of the cap at the fold / L",
    title="the largest arrested cap",
)
ax2.legend(fontsize=8)
plt.show()

# %%
# Conclusion
# ----------
ratio = boundary["radial"].growth_rate_critical / boundary["planar"].growth_rate_critical
wider = boundary["radial"].front_critical / boundary["planar"].front_critical
for s in ratio.softness.values:
    print(
        f"s = {s:g}: a circular colony needs {float(ratio.sel(softness=s)):.3f}x the growth "
        f"rate of a straight ridge to spread, and its largest arrested cap is "
        f"{float(wider.sel(softness=s)):.2f}x as wide"
    )
print(
    f"over the softnesses computed, g_c rises {float(ratio.min()):.3f}-{float(ratio.max()):.3f}x "
    "from planar to radial: round colonies arrest a little more easily"
    if bool(np.all(ratio > 1))
    else "the radial boundary is not above the planar one at every softness computed"
)
