"""Steps, re-plans and fronts of one moving-mesh run with BandController attributes overridden;
per-bin steps per e-fold of time and the front - centre offset (diagnosis of the band plan).

CTRL='{"pace": 0.04}' [BINS=30] python benchmarks/studies/band_plan_diag.py GROWTH_RATE T_END [SETTINGS]   (s = 1e4)
"""

import json
import os
import sys

import numpy as np

import osmofilm
from osmofilm.solve import mesh as M

log = []
orig = M.BandController.update


def upd(self, motion, t, front):
    r = orig(self, motion, t, front)
    c, v = motion.position(t)
    log.append((t, front, c, v, r, motion.decay))
    return r


M.BandController.update = upd

over = json.loads(os.environ.get("CTRL", "{}"))
oinit = M.BandController.__init__


def init(self, *a, **k):
    oinit(self, *a, **k)
    for kk, vv in over.items():
        setattr(self, kk, vv)


M.BandController.__init__ = init
steps = []
p = osmofilm.Parameters(softness=1e4, growth_rate=float(sys.argv[1]))
settings = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
ds = osmofilm.simulate(
    p,
    float(sys.argv[2]),
    mesh=osmofilm.MeshSettings("moving", **settings),
    solver=osmofilm.SolverSettings(residual="numba"),
    trackers=[osmofilm.run.trackers.ProgressTracker(lambda t, te, s: steps.append((t, s)))],
)
print(
    "steps",
    ds.attrs["stats_steps"],
    "replans",
    ds.attrs.get("run_band_replans"),
    {k: v for k, v in ds.attrs.items() if k.startswith("stats_")},
)
_fr = osmofilm.observables(ds).front_position
print(
    "fronts",
    [
        round(float(np.interp(T, _fr[_fr.dims[0]].values, _fr.values)), 4)
        for T in (1e7, 2e7, 4e7, 1e8, 4e8, 1e9)
        if T <= float(sys.argv[2])
    ],
)
st = np.array(steps)
for t, f, c, v, r, d in log:
    if r:
        k = st[st[:, 0] <= t][-1, 1] if (st[:, 0] <= t).any() else 0
        print(f"t={t:.3e} step={k:.0f} front={f:.3f} off={f - c:+.3f} v={v:.3e} decay={d:.2f}")

if os.environ.get("STEPS"):
    for (t0, s0), (t1, s1) in zip(steps[:-1], steps[1:]):
        if t0 > 1e6 and s1 - s0 == 1:
            pass
    tt = np.array([a for a, b in steps])
    ss = np.array([b for a, b in steps])
    print(len(steps), ss[:5], ss[-5:])
    for T in np.geomspace(1e6, float(sys.argv[2]), 40):
        i = np.searchsorted(tt, T)
        if 0 < i < len(tt):
            print(
                f"{T:.3e} step {ss[i]} h/t {(tt[i] - tt[i - 1]) / (ss[i] - ss[i - 1]) / tt[i]:.4f}"
            )
if os.environ.get("BINS"):
    L = np.array([(t, f - c, v) for t, f, c, v, r, d in log])
    edges = np.geomspace(1e5, float(sys.argv[2]), int(os.environ["BINS"]))
    for a, b in zip(edges[:-1], edges[1:]):
        m = (L[:, 0] >= a) & (L[:, 0] < b)
        if m.any():
            print(
                f"{a:.2e} steps/efold {10 * m.sum() / np.log(b / a):6.0f} off {L[m, 1].min():+.2f}..{L[m, 1].max():+.2f} v {L[m, 2].mean():.2e}"
            )
