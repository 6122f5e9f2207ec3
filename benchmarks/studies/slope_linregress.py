"""The front speed with scipy.stats.linregress against the hand-written lstsq slope it replaced.

    python benchmarks/studies/slope_linregress.py

For every committed series of front positions (data/convergence/*.nc and both runs
of data/fig3-*.nc): the speed and error of ``spreading_speed`` with the old slope
(numpy lstsq, stderr from its residual) and with linregress, relative to each
other, and the stderr of the whole late window of each against exact rational
arithmetic.  linregress takes the stderr from ``1 - r**2``, which loses digits on
nearly perfect lines (spreading fronts): up to 1.6e-6 relative here, far below the
half-window spread that ``error`` takes when it is larger.  Patches ``analysis._slope``.

``--quick``: the first two series.
"""

import glob
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import xarray as xr
from _harness import ROOT, quick_flag

from osmofilm.io.results import load
from osmofilm.study import analysis

quick = quick_flag()


def lstsq_slope(t, r):
    """The slope and stderr spreading_speed used before linregress."""
    A = np.vstack([t, np.ones_like(t)]).T
    coef, residual, *_ = np.linalg.lstsq(A, r, rcond=None)
    dof = max(t.size - 2, 1)
    sigma2 = float(residual[0]) / dof if residual.size else 0.0
    stderr = np.sqrt(sigma2 / max(np.sum((t - t.mean()) ** 2), 1e-300))
    return float(coef[0]), float(stderr)


def exact_slope(t, r):
    t = [Fraction(x) for x in t]
    r = [Fraction(x) for x in r]
    n = len(t)
    tm, rm = sum(t) / n, sum(r) / n
    sxx = sum((a - tm) ** 2 for a in t)
    b = sum((a - tm) * (y - rm) for a, y in zip(t, r)) / sxx
    a = rm - b * tm
    ss = sum((y - a - b * x) ** 2 for x, y in zip(t, r))
    return float(b), math.sqrt(float(ss / max(n - 2, 1) / sxx))


def series():
    for f in sorted(glob.glob(str(ROOT / "data/convergence/*.nc"))):
        yield Path(f).name, load(f)
    for f in ("fig3-quick.nc", "fig3-full.nc"):
        ds = load(ROOT / "data" / f)
        for n in ("arrest", "spread"):
            t, r = ds[f"time_{n}"].values, ds[f"front_position_{n}"].values
            yield f"{f}:{n}", xr.Dataset({"front_position": ("time", r)}, coords={"time": t})


linregress_slope = analysis._slope
print(
    f"{'series':26s} {'speed (linregress)':>22s} {'rel. change':>11s} {'error (linregress)':>19s}"
    f" {'rel. change':>11s} {'lstsq stderr/exact-1':>20s} {'linregress stderr/exact-1':>25s}"
)
worst = [0.0, 0.0]
for k, (name, obs) in enumerate(series()):
    if quick and k == 2:
        break
    analysis._slope = lstsq_slope
    old = analysis.spreading_speed(obs)
    analysis._slope = linregress_slope
    new = analysis.spreading_speed(obs)
    t, r = obs.time.values, obs.front_position.values
    ok = np.isfinite(r)
    t, r = t[ok], r[ok]
    late = t >= 0.5 * t[-1]
    exact = exact_slope(t[late], r[late])[1]
    dv = abs(new.speed - old.speed) / abs(old.speed)
    de = abs(new.error - old.error) / abs(old.error)
    worst = [max(worst[0], dv), max(worst[1], de)]
    print(
        f"{name:26s} {new.speed:22.15e} {dv:11.1e} {new.error:19.12e} {de:11.1e}"
        f" {lstsq_slope(t[late], r[late])[1] / exact - 1:20.1e}"
        f" {linregress_slope(t[late], r[late])[1] / exact - 1:25.1e}"
    )
    assert new.steady == old.steady and new.samples == old.samples
print(f"largest relative change: speed {worst[0]:.1e}, error {worst[1]:.1e}; steady unchanged")
