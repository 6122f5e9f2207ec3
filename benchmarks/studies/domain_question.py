"""Which results depend on the reading of the paper's "domain of size L = 2000"?

Runs, on both named readings of :mod:`osmofilm.study.domains` ('half-2000':
[0, 2000] with the mirror at the drop's centre; 'centred-2000': the drop on
[-1000, 1000]), the results that could depend on it:

1. Fig. 2 / S1 (full sweep, 19 softnesses): the very-soft exponent of the ridge
   height, the other exponents, and the drop volume (whole drop, 2x the half);
2. the Fig. 4 cells g >= 5.3e-6 at s >= 1e5 (9 cells; class, speed, last front);
3. the paper's explicit cases Fig. 4a-f and 4i (from the fig4-cases file, which
   runs both readings).

The half-2000 points are shared with the committed scenarios' store, so only the
centred runs are new.  Prints a report (and writes it with ``--out FILE``).

    python benchmarks/studies/domain_question.py [--store data/store/full]
        [--cases data/fig4-cases-full.nc] [--out benchmarks/studies/results/domain_question.md]

``--quick``: Fig. 2's quick sweep (10 softnesses), one Fig. 4 cell (s = 1e5, g = 5.3e-6)
with the quick diagram's settings (to 1e8), the quick cases file, a store in a temporary
folder unless ``--store`` is given.
"""

import argparse
import tempfile
import time

import numpy as np
import xarray as xr

from osmofilm.model.parameters import Parameters
from osmofilm.study.domains import DOMAINS, describe_domain, with_domain
from osmofilm.study.figures import fig2
from osmofilm.study.figures.fig4 import phase_settings
from osmofilm.study.sweeps import sweep

parser = argparse.ArgumentParser()
parser.add_argument("--store", default=None)
parser.add_argument("--cases", default=None)
parser.add_argument("--quick", action="store_true")
parser.add_argument("--out", default=None)
parser.add_argument("--workers", type=int, default=2)
args = parser.parse_args()
if args.store is None:
    args.store = tempfile.mkdtemp(prefix="domain-question-") if args.quick else "data/store/full"
if args.cases is None:
    args.cases = f"data/fig4-cases-{'quick' if args.quick else 'full'}.nc"

lines = []


def say(text=""):
    print(text, flush=True)
    lines.append(text)


started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
say(f"# The domain question ({started})")
say()
for name in DOMAINS:
    say(f"- **{name}**: {describe_domain(name)}")
say()

# 1. Fig. 2 on both readings.
say(
    f"## 1. Passive drops (Fig. 2, S1; {'quick sweep, 10' if args.quick else 'full sweep, 19'} "
    "softnesses, t = 1e7)"
)
say()
say("| reading | exponent rigid | soft | very soft | V whole drop at s = 1e-2 / 1e4 / 1e7 |")
say("|---|---|---|---|---|")
fig2_sets, fig2_times = {}, {}
for name in DOMAINS:
    t0 = time.perf_counter()

    def run_sweep(*a, _name=name, **kw):
        kw["settings"] = with_domain(kw["settings"], _name)
        return sweep(*a, **kw)

    ds = fig2.build(args.quick, args.store, args.workers, False, run_sweep=run_sweep)
    fig2_sets[name] = ds
    v = 2.0 * ds.volume
    vols = " / ".join(f"{float(v.sel(softness=s, method='nearest')):.4g}" for s in (1e-2, 1e4, 1e7))
    say(
        f"| {name} | {ds.attrs['exponent_rigid']:.3f} | {ds.attrs['exponent_soft']:.3f} | "
        f"{ds.attrs['exponent_very_soft']:.3f} | {vols} |"
    )
    fig2_times[name] = time.perf_counter() - t0
say()
say("sweep times: " + ", ".join(f"{n} {t:.0f} s" for n, t in fig2_times.items()))
a, b = (fig2_sets[n] for n in DOMAINS)
rel = (b.ridge_height / a.ridge_height - 1.0).values
say()
say("ridge height centred / half - 1 by softness:")
say()
say(
    ", ".join(
        f"s = {s:.3g}: {100 * r:+.2f} %" for s, r in zip(a.softness.values, rel) if np.isfinite(r)
    )
)
say()

# 2. The Fig. 4 cells that could feel the domain.
say("## 2. Fig. 4 cells g >= 5.3e-6, s >= 1e5 (full settings, to 1e9)")
say()
softness, growth = [1e5, 1e6, 1e7], [5.3e-6, 8e-6, 1.2e-5]
if args.quick:
    softness, growth = softness[:1], growth[:1]
cells = {}
for name in DOMAINS:
    cells[name] = sweep(
        Parameters(),
        store=args.store,
        settings=with_domain(phase_settings(args.quick), name),
        workers=args.workers,
        progress=False,
        softness=softness,
        growth_rate=growth,
    )
say("| s | g | class half / centred | speed half / centred (L/T) | ratio - 1 |")
say("|---|---|---|---|---|")
h, c = (cells[n] for n in DOMAINS)
for s in softness:
    for g in growth:
        rh = str(h.regime.sel(softness=s, growth_rate=g).values)
        rc = str(c.regime.sel(softness=s, growth_rate=g).values)
        vh = float(h.speed.sel(softness=s, growth_rate=g))
        vc = float(c.speed.sel(softness=s, growth_rate=g))
        ratio = f"{100 * (vc / vh - 1):+.3f} %" if rh == rc == "spreading" else "-"
        say(f"| {s:g} | {g:g} | {rh} / {rc} | {vh:.4g} / {vc:.4g} | {ratio} |")
say()

# 3. The explicit cases.
say("## 3. The paper's explicit cases (Fig. 4a-f, i; file " + args.cases + ")")
say()
ds = xr.open_dataset(args.cases)
names = list(ds.domain.values)
say(
    "| case | g | s | paper | " + " | ".join(f"{n}: class, speed, last front" for n in names) + " |"
)
say("|---|---|---|---|" + "---|" * len(names))
for case in ds.case.values:
    row = [
        str(case),
        f"{float(ds.growth_rate.sel(case=case)):g}",
        f"{float(ds.softness.sel(case=case)):g}",
        str(ds.paper_regime.sel(case=case).values),
    ]
    for d in range(len(names)):
        sel = ds.isel(domain=d).sel(case=case)
        row.append(
            f"{sel.regime.values} ({sel.regime_source.values}), {float(sel.speed):.4g}, "
            f"{float(sel.front_final):.1f}"
        )
    say("| " + " | ".join(row) + " |")
say()
say(f"finished {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
if args.out:
    with open(args.out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
