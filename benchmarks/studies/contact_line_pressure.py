"""Pi - Pi_s at the contact line of the exact steady states: arrested against spreading
films (issue 24 item 4(d); the paper's "Delta Pi ~ 0 at the contact line at arrest").

States, all at g = 1.3e-6 with the default domains: the arrested states
(osmofilm.arrested_state) at s = 9000, 3e4 and 1e5, and the travelling (spreading)
fronts (osmofilm.travelling_front) at s = 300 and 10.

For each: Delta Pi = j_o / Qo and its entropic and interfacial parts on the nodes
(osmofilm.model.physics.osmotic_pressure_parts(pressure, phi, params)), and their
values, linearly interpolated, at the contact line under each definition:

- front    the front position osmofilm reports (observables(ds).front_position: the
           inflection point of h, vertex of the parabola through -h_x on three faces);
- ridge    the wetting ridge: maximum of xi within 2 h_max of the front, refined by the
           parabola through the three nodes around the maximal one;
- steep    the face of steepest descent -h_x (grid level, no refinement);
- h_xx=0   the zero of the discrete h_xx nearest the front (linear interpolation);
- foot     the outermost x where h - 1 = 0.01 (h_max - 1) (the film's foot on the
           adsorption layer; not a definition osmofilm uses, for comparison).

Film scale: the inflow peak max Delta Pi over the film behind the front (x <= r), with
its position; also max |Delta Pi| there (the centre's outflow where larger) and Delta Pi
at the centre x = 0 (for a travelling front, x = 0 is the far end of the truncated
plateau).  Then a profile at offsets from the front, and the front and Delta Pi at the
front and ridge on meshes with every spacing (and growth - 1) halved.

    python benchmarks/studies/contact_line_pressure.py > benchmarks/studies/results/contact_line_pressure_<stamp>.txt

``--quick``: one arrested state (s = 9000) and one front (s = 300), no refined meshes.
"""

import sys
import time

import numpy as np
from _harness import quick_flag

import osmofilm
from osmofilm.model import physics
from osmofilm.model.parameters import parameters_of
from osmofilm.solve.mesh import BandMapping

G = 1.3e-6
ARRESTED = [9000.0, 3e4, 1e5]
SPREADING = [300.0, 10.0]
QUICK = quick_flag()
if QUICK:
    ARRESTED, SPREADING = ARRESTED[:1], SPREADING[:1]
OFFSETS = [-40.0, -20.0, -10.0, -5.0, -2.0, -1.0, 0.0, 1.0, 2.0, 5.0, 10.0, 20.0]


def parabola_vertex(x, y, k):
    """Vertex of the parabola through (x, y) at k-1, k, k+1; x[k] if not a maximum between."""
    if not 0 < k < x.size - 1:
        return float(x[k])
    x0, x1, x2 = x[k - 1 : k + 2]
    y0, y1, y2 = y[k - 1 : k + 2]
    denom = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / denom
    b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / denom
    if a < 0 and x0 <= -b / (2 * a) <= x2:
        return float(-b / (2 * a))
    return float(x[k])


def positions(x, h, xi, r):
    """The contact-line positions under each definition (module docstring)."""
    top = h.max()
    reach = 2.0 * top
    near = np.flatnonzero(np.abs(x - r) <= reach)
    k = int(near[np.argmax(xi[near])])
    xf = 0.5 * (x[1:] + x[:-1])
    slope = -np.diff(h) / np.diff(x)
    faces = np.flatnonzero(np.abs(xf - r) <= reach)
    steep = float(xf[faces[np.argmax(slope[faces])]])
    # h_xx on the interior nodes (non-uniform three-point formula).
    dl, dr = x[1:-1] - x[:-2], x[2:] - x[1:-1]
    hxx = 2 * (dr * h[:-2] - (dl + dr) * h[1:-1] + dl * h[2:]) / (dl * dr * (dl + dr))
    xn = x[1:-1]
    change = np.flatnonzero(np.sign(hxx[:-1]) != np.sign(hxx[1:]))
    change = change[np.abs(xn[change] - r) <= reach]
    j = int(change[np.argmin(np.abs(xn[change] - r))])
    inflection = float(xn[j] - hxx[j] * (xn[j + 1] - xn[j]) / (hxx[j + 1] - hxx[j]))
    level = 1.0 + 0.01 * (top - 1.0)
    i = int(np.flatnonzero(h >= level)[-1])
    foot = float(x[i] + (level - h[i]) * (x[i + 1] - x[i]) / (h[i + 1] - h[i]))
    return {
        "front": r,
        "ridge": parabola_vertex(x, xi, k),
        "steep": steep,
        "h_xx=0": inflection,
        "foot": foot,
    }


def contact_values(ds):
    """(r, positions, node arrays) of a steady state (one time)."""
    params = parameters_of(ds)
    x = ds["x"].values
    h, xi, phi = (ds[k].values[0] for k in ("h", "xi", "phi"))
    entropic, interface = physics.osmotic_pressure_parts(ds["pressure"].values[0], phi, params)
    r = float(osmofilm.observables(ds)["front_position"][0])
    return r, positions(x, h, xi, r), x, entropic + interface


def refined_line(ds):
    """One line: the front and DPi at the front and ridge on the mesh with halved spacings."""
    r, where, x, dpi = contact_values(ds)
    peak = dpi[x <= r].max()
    values = {k: np.interp(where[k], x, dpi) for k in ("front", "ridge")}
    print(
        f"   halved spacings: nodes {x.size}, r {r:.4f}, ridge at r{where['ridge'] - r:+.3f}; "
        f"DPi(front) {values['front']:+.4e} ({values['front'] / peak:+.4f} of the peak "
        f"{peak:.4e}), DPi(ridge) {values['ridge']:+.4e} ({values['ridge'] / peak:+.4f})"
    )
    sys.stdout.flush()


def report(label, ds, extra):
    params = parameters_of(ds)
    x = ds["x"].values
    h, xi, phi = (ds[k].values[0] for k in ("h", "xi", "phi"))
    p, jo = ds["pressure"].values[0], ds["osmotic_flux"].values[0]
    entropic, interface = physics.osmotic_pressure_parts(p, phi, params)
    dpi = entropic + interface
    check = float(np.max(np.abs(dpi - jo / params.osmotic_mobility)))
    obs = osmofilm.observables(ds)
    r = float(obs["front_position"][0])
    film = x <= r
    m = int(np.flatnonzero(film)[np.argmax(dpi[film])])
    n = int(np.flatnonzero(film)[np.argmax(np.abs(dpi[film]))])
    scale = dpi[m]
    spacing = float(np.interp(r, 0.5 * (x[1:] + x[:-1]), np.diff(x)))
    print(f"\n== {label}: s = {params.softness:g}, g = {params.growth_rate:g}; {extra}")
    print(
        f"   nodes {x.size}, spacing at the front {spacing:.4g} L, h_max {h.max():.4g}, "
        f"max|DPi - j_o/Qo| {check:.1e}"
    )
    print(
        f"   observables: front_position {r:.4f}, ridge_position {float(obs['ridge_position'][0]):.4f}, "
        f"ridge_height {float(obs['ridge_height'][0]):.4g}, DPi(front) "
        f"{float(obs['osmotic_pressure_difference'][0]):.4e}"
    )
    print(
        f"   film scale: max DPi behind the front (x <= r) = {dpi[m]:+.4e} at r{x[m] - r:+.2f}; "
        f"max|DPi| there {dpi[n]:+.4e} at r{x[n] - r:+.2f}; DPi(x=0) = {dpi[0]:+.4e} "
        f"[entropic {entropic[0]:+.4e}, interface {interface[0]:+.4e}]"
    )
    print(
        f"   max|entropic| {np.abs(entropic).max():.4e}, max|interface| {np.abs(interface).max():.4e}"
        f" (whole domain); max j_o {jo.max():+.4e} at r{x[np.argmax(jo)] - r:+.2f}, "
        f"min j_o {jo.min():+.4e} at r{x[np.argmin(jo)] - r:+.2f}"
    )
    print(
        f"   {'definition':<8} {'x':>10} {'x-r':>8} {'h':>8} {'DPi':>12} {'DPi/film':>9} "
        f"{'entropic':>12} {'interface':>12} {'j_o':>12}"
    )
    for name, xc in positions(x, h, xi, r).items():
        v = [np.interp(xc, x, f) for f in (dpi, entropic, interface, jo)]
        print(
            f"   {name:<8} {xc:10.4f} {xc - r:+8.3f} {np.interp(xc, x, h):8.4f} "
            f"{v[0]:+12.4e} {v[0] / scale:+9.4f} "
            f"{v[1]:+12.4e} {v[2]:+12.4e} {v[3]:+12.4e}"
        )
    print(
        f"   profile  {'x-r':>6} {'h':>9} {'xi':>9} {'phi':>8} {'DPi':>12} {'entropic':>12} "
        f"{'interface':>12}"
    )
    for d in OFFSETS:
        xc = r + d
        v = [np.interp(xc, x, f) for f in (h, xi, phi, dpi, entropic, interface)]
        print(
            f"            {d:+6.0f} {v[0]:9.4f} {v[1]:+9.4f} {v[2]:8.5f} {v[3]:+12.4e} "
            f"{v[4]:+12.4e} {v[5]:+12.4e}"
        )
    sys.stdout.flush()


print(
    f"# command: nice python benchmarks/studies/contact_line_pressure.py; taken "
    f"{time.strftime('%Y-%m-%dT%H:%MZ', time.gmtime())}; osmofilm {osmofilm.__version__}"
)
print(
    "# DPi = Pi - Pi_s = j_o/Qo in gamma_h h_a/L^2 (j_o in h_a/T); r = front_position; "
    "DPi/film = DPi / max DPi over x <= r (the inflow peak behind the front)"
)
for s in ARRESTED:
    params = osmofilm.Parameters(softness=s, growth_rate=G)
    t0 = time.perf_counter()
    ds = osmofilm.arrested_state(params)
    a = ds.attrs
    report(
        "arrested",
        ds,
        f"residual {a['steady_residual']:.1e}, stable {a['steady_stable']}, "
        f"{time.perf_counter() - t0:.1f} s",
    )
    if QUICK:
        continue
    # The same from arrested_state's default guess on the band mapping with every
    # spacing and growth - 1 halved.
    run = osmofilm.simulate(params, 1e8, times=[1e6, 1e8], mesh="moving")
    mapping = BandMapping(
        length=a["grid_length"],
        fine_spacing=a["grid_fine_spacing"] / 2,
        band=a["grid_band"],
        max_spacing=a["grid_max_spacing"] / 2,
        growth=1 + (a["grid_growth"] - 1) / 2,
        behind_spacing=a["grid_behind_spacing"] / 2,
        far_field=a["grid_far_field"],
    )
    refined_line(osmofilm.arrested_state(params, guess=run, mapping=mapping, method="pinned"))
for s in SPREADING:
    params = osmofilm.Parameters(softness=s, growth_rate=G)
    t0 = time.perf_counter()
    front = osmofilm.travelling_front(params)
    report(
        "spreading",
        front.dataset,
        f"speed {front.speed:.4e} L/T, residual {front.residual:.1e}, "
        f"{time.perf_counter() - t0:.1f} s",
    )
    if QUICK:
        continue
    refined_line(
        osmofilm.travelling_front(
            params, fine_spacing=0.03125, max_spacing=1.0, growth=1.0125
        ).dataset
    )
