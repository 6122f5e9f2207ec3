"""The phase diagram of a fig4 dataset as a markdown table (REPRODUCTION.md, section 3).

    python benchmarks/studies/phase_table.py data/fig4-full.nc [OLD.nc]
    python benchmarks/studies/phase_table.py --quick      (data/fig4-quick.nc)

Prints speeds in 1e-5 L/T where the film spreads (with a speed), A = arrested,
U = undecided, S = spreading without a fitted speed; the class counts; and, given
an older dataset of the same axes, the cells whose class changed and the spread of
the speed changes where both spread.
"""

import sys

import numpy as np
import xarray as xr
from _harness import ROOT, quick_flag


def cell(regime: str, speed: float) -> str:
    if regime == "spreading":
        return f"{speed / 1e-5:.3g}" if np.isfinite(speed) else "S"
    return {"arrested": "A", "undecided": "U"}.get(regime, "?")


def main(path: str, old: str | None = None) -> None:
    ds = xr.open_dataset(path)
    s, g = ds.softness.values, ds.growth_rate.values
    regime, speed = ds.regime.values.astype(str), ds.speed.values  # (softness, growth_rate)
    print(
        "| g \\ s | "
        + " | ".join(f"{v:.0e}".replace("e+0", "e").replace("e-0", "e-") for v in s)
        + " |"
    )
    print("|---|" + "---|" * s.size)
    for j, gj in enumerate(g):
        print(
            f"| {gj:.2g} | "
            + " | ".join(cell(regime[i, j], speed[i, j]) for i in range(s.size))
            + " |"
        )
    names, counts = np.unique(regime, return_counts=True)
    print("\nclasses:", ", ".join(f"{n} {c}" for n, c in zip(names, counts)))
    undecided = [(float(s[i]), float(g[j])) for i, j in zip(*np.nonzero(regime == "undecided"))]
    print("undecided (s, g):", undecided)
    if old:
        before = xr.open_dataset(old)
        r0, v0 = before.regime.values.astype(str), before.speed.values
        changed = [
            f"s = {s[i]:.0e}, g = {g[j]:.2g}: {r0[i, j]} -> {regime[i, j]}"
            for i, j in zip(*np.nonzero(r0 != regime))
        ]
        print(f"class changed in {len(changed)} cells:", "; ".join(changed))
        both = (regime == "spreading") & (r0 == "spreading") & np.isfinite(speed) & np.isfinite(v0)
        d = 100 * (speed[both] / v0[both] - 1)
        print(
            f"speed change where both spread ({both.sum()} cells): median {np.median(d):+.2f} %,"
            f" range {d.min():+.2f} ... {d.max():+.2f} %"
        )


if __name__ == "__main__":
    if quick_flag() and len(sys.argv) < 2:
        sys.argv.append(str(ROOT / "data/fig4-quick.nc"))
    main(*sys.argv[1:3])
