"""Which band spacing makes the moving mesh's fronts converge to 0.1 % (issue 21, item 3).

Case: the reference spreading run s = 1e4, g = 5.3e-6 from the h0max = 20 drop to
t = 9e7 (front about 1 850 L, inside the domain [0, 2000]); fronts at exactly
t = 1e7, 2e7, ..., 9e7.  The converged values come from the whole mapping refined
(levels 2, 3, 4 of ``run_case.py``: fine, max, behind spacing and growth - 1 halved
together) on today's moving mesh (stretching far field, power band plan); Richardson
with the observed order where levels 2-3-4 are monotone, with p = 2 otherwise.
Candidates change the band spacing and the far field; the regridding mode at today's
default is run too, for the error and wall-time comparison.

Usage (from the repository root; one simulation at a time, one core):

    python benchmarks/convergence/default_spacing.py run [KEY ...]   # all by default
    python benchmarks/convergence/default_spacing.py analyse         # markdown table

``run`` appends one JSON line per simulation to data/convergence/default_spacing.jsonl
(settings, fronts, speed, steps, wall time, the time it was taken, the commit);
``analyse`` reads the newest line of each key.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "data" / "convergence" / "default_spacing.jsonl"
T_END = 9e7
T_CHECK = tuple(k * 1e7 for k in range(1, 10))

#: key: (strategy, fine_spacing, max_spacing, behind_spacing, growth)
RUNS = {
    "moving_L2": ("moving", 0.25, 4.0, 16.0, 1.05),
    "moving_L3": ("moving", 0.125, 2.0, 8.0, 1.025),
    "moving_L4": ("moving", 0.0625, 1.0, 4.0, 1.0125),
    "moving_f0.125_far2": ("moving", 0.125, 4.0, 16.0, 1.05),
    "moving_f0.125_far1": ("moving", 0.125, 8.0, 32.0, 1.1),
    "moving_f0.15_far1": ("moving", 0.15, 8.0, 32.0, 1.1),
    "moving_f0.1_far1": ("moving", 0.1, 8.0, 32.0, 1.1),
    "moving_f0.125_far2_behind32": ("moving", 0.125, 4.0, 32.0, 1.05),
    "moving_f0.125_max8_b32_g1.05": ("moving", 0.125, 8.0, 32.0, 1.05),
    # the default of osmofilm 0.3 (MeshSettings(); 'auto' is 'moving' for this film)
    "moving_f0.125_max8_b16_g1.05": ("moving", 0.125, 8.0, 16.0, 1.05),
    "regrid_L2": ("regrid", 0.25, 4.0, 16.0, 1.05),
}
REFERENCE = ("moving_L2", "moving_L3", "moving_L4")


def _commit() -> str:
    def git(*a):
        return subprocess.run(
            ["git", *a], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()

    dirty = bool(git("status", "--porcelain", "--", "src"))
    return git("rev-parse", "--short", "HEAD") + ("-dirty" if dirty else "")


def run(key: str) -> dict:
    import osmofilm
    from osmofilm.study.analysis import spreading_speed

    strategy, fine, top, behind, growth = RUNS[key]
    times = np.union1d(osmofilm.default_times(T_END), T_CHECK)
    mesh = osmofilm.MeshSettings(
        strategy, fine_spacing=fine, max_spacing=top, behind_spacing=behind, growth=growth
    )
    taken = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    t0 = time.perf_counter()
    ds = osmofilm.simulate(
        osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
        T_END,
        times=times,
        mesh=mesh,
        solver=osmofilm.SolverSettings(residual="numba"),
    )
    wall = time.perf_counter() - t0
    obs = osmofilm.observables(ds)
    fronts = {}
    for tc in T_CHECK:
        k = np.flatnonzero(obs["time"].values == tc)
        fronts[f"{tc:.0e}"] = float(obs.front_position[k[0]]) if k.size else math.nan
    fit = spreading_speed(obs)
    entry = {
        "key": key,
        "taken": taken,
        "commit": _commit(),
        "osmofilm_version": osmofilm.__version__,
        "settings": dict(
            zip(("strategy", "fine_spacing", "max_spacing", "behind_spacing", "growth"), RUNS[key])
        ),
        "status": str(ds.attrs["status"]),
        "t_last": float(ds.time[-1]),
        "nodes": int(ds.attrs["solver_neq"]) // 5,
        "steps": int(ds.attrs["stats_steps"]),
        "wall_s": wall,
        "fronts": fronts,
        "speed": fit.speed,
        "h_max_9e7": float(obs.h_max[-1]),
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with OUT.open("a") as f:
        f.write(json.dumps(entry) + "\n")
    print(
        json.dumps({k: entry[k] for k in ("key", "status", "nodes", "steps", "wall_s")}), flush=True
    )
    return entry


def _latest() -> dict:
    rows = {}
    for line in OUT.read_text().splitlines():
        row = json.loads(line)
        rows[row["key"]] = row
    return rows


def reference(rows: dict) -> dict:
    """Converged front at each time: Richardson from levels 2, 3, 4."""
    ref = {}
    for t in rows[REFERENCE[0]]["fronts"]:
        q2, q3, q4 = (rows[k]["fronts"][t] for k in REFERENCE)
        d1, d2 = q2 - q3, q3 - q4
        p = math.log2(d1 / d2) if d1 * d2 > 0 else math.nan
        order = p if 1.5 < p < 2.5 else 2.0
        ref[t] = {"value": q4 + (q4 - q3) / (2**order - 1), "p": p}
    return ref


def analyse() -> str:
    rows = _latest()
    ref = reference(rows)
    times = list(ref)
    head = "| run | nodes | steps | wall s | " + " | ".join(f"t = {t}" for t in times) + " |"
    lines = [
        f"Converged fronts (Richardson of {', '.join(REFERENCE)}; observed order p):",
        "",
        "| t | " + " | ".join(times) + " |",
        "|---|" + "---|" * len(times),
        "| front | " + " | ".join(f"{ref[t]['value']:.3f}" for t in times) + " |",
        "| p | " + " | ".join(f"{ref[t]['p']:.2f}" for t in times) + " |",
        "",
        "Error of each run against them:",
        "",
        head,
        "|---|---|---|---|" + "---|" * len(times),
    ]
    for key, row in rows.items():
        errs = []
        for t in times:
            v = row["fronts"].get(t, math.nan)
            errs.append(f"{100 * (v / ref[t]['value'] - 1):+.3f} %" if math.isfinite(v) else "-")
        lines.append(
            f"| {key} | {row['nodes']} | {row['steps']} | {row['wall_s']:.1f} | "
            + " | ".join(errs)
            + " |"
        )
    taken = sorted(r["taken"] for r in rows.values())
    commits = sorted({r["commit"] for r in rows.values()})
    lines += ["", f"Taken {taken[0]} to {taken[-1]} (UTC), code {', '.join(commits)}."]
    return "\n".join(lines)


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] not in ("run", "analyse"):
        sys.exit(__doc__)
    if sys.argv[1] == "run":
        import osmofilm

        # Compile (or load) the kernels first: the first run's wall time must not hold it.
        osmofilm.simulate(osmofilm.Parameters(growth_rate=5.3e-6), 10.0, mesh="moving")
        osmofilm.simulate(osmofilm.Parameters(growth_rate=5.3e-6), 10.0, mesh="regrid")
        for key in sys.argv[2:] or RUNS:
            run(key)
    else:
        print(analyse())
