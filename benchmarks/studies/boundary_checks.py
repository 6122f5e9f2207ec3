"""Do time-stepped films go where the phase boundaries say?

The boundaries of osmofilm.phase_boundary (g_c of the default drop, g_arrest_max, g_front)
at four softnesses: below the lower cusp (1e4), between the cusps (5e4), in the window
above the upper one (1e5) and very soft (1e6).  At each, runs from two or more starts (the
default drop h0max = 20, a wide film h0max = 300, a larger drop h0max = 100) at growth
rates placed relative to the boundaries, time stepped by another route than the steady
solvers (osmofilm.simulate with mesh='regrid', to 1e10 or until the front nears the domain
end), each compared with the prediction:

- the default drop below g_c arrests, on the stable cap the steady solver finds at that g
  (osmofilm.arrested_states: the final front within 2 L of a stable state's);
- the default drop above max(g_c, g_front) spreads;
- in the bistable band (g_front < g < g_c, where it exists) the drop arrests and the wide
  film spreads;
- at s = 1e5, between the first fold and g_c, the drop arrests (on the wider stable sheet:
  g_c is not the first fold there);
- a wide film just below g_front recedes (it ends behind its start and does not advance).

    python benchmarks/studies/boundary_checks.py [--quick] [--t-end T] [--softness S] [--case TEXT]
    python benchmarks/studies/boundary_checks.py --judge [FILE]

One JSON line per run, appended to results/boundary_checks.jsonl (not in quick mode), the
boundaries first.  ``--judge`` reads the runs back (default that file) and prints each with
its verdict by :func:`judge` and the count that agree; the run lines keep the raw outcome,
so the rule can be read and rechecked without running again.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
from _harness import commit, quick_flag, taken_at

import osmofilm

QUICK = quick_flag()


def _option(name: str, default):
    """The value after ``name`` on the command line (removed from it), else ``default``."""
    if name in sys.argv:
        i = sys.argv.index(name)
        value = sys.argv[i + 1]
        del sys.argv[i : i + 2]
        return type(default)(value) if default is not None else value
    return default


OUT = Path(__file__).parent / "results" / "boundary_checks.jsonl"
#: --t-end: a run's end (T); --softness: one softness only; --case: the cases whose name
#: contains this text (a slow case rerun longer).
T_END = _option("--t-end", 1e6 if QUICK else 1e10)
ONLY_SOFTNESS = _option("--softness", None)
ONLY_CASE = _option("--case", None)
SOFTNESS = [1e4] if QUICK else [1e4, 5e4, 1e5, 1e6]
if ONLY_SOFTNESS is not None:
    SOFTNESS = [float(ONLY_SOFTNESS)]


def emit(record: dict) -> None:
    record = {"taken_at": taken_at(), "commit": commit(), **record}
    line = json.dumps(record)
    print(line, flush=True)
    if not QUICK:
        with OUT.open("a") as f:
            f.write(line + "\n")


def cases(b) -> list[tuple[str, float, float, str]]:
    """(name, g, h0max, prediction) at one softness from its boundaries."""
    g_c, g_f = float(b.growth_rate_critical), float(b.growth_rate_front_stops)
    folds = b.growth_rate_fold.values
    out = [
        ("drop below g_c", 0.99 * g_c, 20.0, "arrested"),
        ("drop above g_c and g_front", 1.01 * max(g_c, g_f), 20.0, "spreading"),
        ("film just below g_front", 0.99 * g_f, 300.0, "receding"),
    ]
    if g_f < g_c:
        mid = 0.5 * (g_f + g_c)
        out += [
            ("drop in the bistable band", mid, 20.0, "arrested"),
            ("film in the bistable band", mid, 300.0, "spreading"),
        ]
    first = float(folds[0])
    if first < 0.999 * g_c:  # g_c is a later fold: the drop passes the first sheet
        mid = 0.5 * (first + g_c)
        out += [
            ("drop between the first fold and g_c", mid, 20.0, "arrested"),
            ("larger drop between the first fold and g_c", mid, 100.0, "arrested"),
        ]
    return out[:2] if QUICK else out


def outcome(ds) -> dict:
    obs = osmofilm.observables(ds)
    fit = osmofilm.spreading_speed(obs)
    regime = osmofilm.classify(obs)
    front = obs.front_position.values
    t = obs.time.values
    late = t >= 0.5 * t[-1]
    slope = float(np.polyfit(t[late], front[late], 1)[0]) if late.sum() >= 3 else float("nan")
    return {
        "regime": regime,
        "status": str(ds.attrs.get("status")),
        "t_final": float(t[-1]),
        "front_initial": float(front[0]),
        "front_final": float(front[-1]),
        "late_speed": slope,
        "fit_speed": float(fit.speed),
    }


#: A run has arrested when its late front moves slower than this (L/T) ...
ARRESTED_SPEED = 1e-9
#: ... within this distance of a stable cap of the steady solver (L).
CAP_DISTANCE = 2.0
#: A run spreads when it reached the domain end, or advanced at least this far (L) and
#: still advances at the end.
ADVANCE = 200.0


def judge(record: dict) -> bool:
    """Whether a run went where its prediction says (the rule of the module docstring):
    'arrested': its late front stopped (|dr/dt| < ARRESTED_SPEED over the last half of the
    run) within CAP_DISTANCE of a stable cap of the steady solver at that g;
    'spreading': it reached the domain end, or advanced by ADVANCE and still advances
    (a slow front, near g_front, need not reach the end by 1e10); 'receding': it ended
    behind its start and does not advance at the end."""
    kind = record["predicted"]
    late, advanced = record["late_speed"], record["front_final"] - record["front_initial"]
    if kind == "arrested":
        return abs(late) < ARRESTED_SPEED and record.get("distance_to_stable_cap", np.inf) < (
            CAP_DISTANCE
        )
    if kind == "spreading":
        return record["status"] == "front_reached_end" or (advanced > ADVANCE and late > 0.0)
    return advanced < 0.0 and not late > ARRESTED_SPEED


def judge_file(path: Path) -> None:
    records = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    latest = {}
    for r in records:  # a case rerun (longer) supersedes its earlier line
        if r.get("kind") == "run":
            latest[(r["s"], r["case"])] = r
    runs = list(latest.values())
    for r in runs:
        print(
            f"s = {r['s']:g}, g = {r['g']:.6g}, h0max = {r['h0max']:g} ({r['case']}): "
            f"{r['predicted']} predicted; front {r['front_initial']:.1f} -> "
            f"{r['front_final']:.2f} L at t = {r['t_final']:.3g}, late dr/dt "
            f"{r['late_speed']:.3g} L/T, {r['status']}"
            + (
                f", {r['distance_to_stable_cap']:.3g} L from a stable cap"
                if "distance_to_stable_cap" in r
                else ""
            )
            + f": {'agrees' if judge(r) else 'DISAGREES'}"
        )
    print(f"{sum(judge(r) for r in runs)} of {len(runs)} runs agree")


def main() -> None:
    if "--judge" in sys.argv:
        rest = sys.argv[sys.argv.index("--judge") + 1 :]
        return judge_file(Path(rest[0]) if rest else OUT)
    started = time.perf_counter()
    boundaries = osmofilm.phase_boundary(SOFTNESS, front=True)
    for s in SOFTNESS:
        b = boundaries.sel(softness=s)
        emit(
            {
                "kind": "boundaries",
                "s": s,
                "growth_rate_critical": float(b.growth_rate_critical),
                "growth_rate_arrest_max": float(b.growth_rate_arrest_max),
                "growth_rate_front_stops": float(b.growth_rate_front_stops),
                "band": str(b.band.values),
                "folds": [float(v) for v in b.growth_rate_fold.values if np.isfinite(v)],
                "fold_fronts": [float(v) for v in b.front_fold.values if np.isfinite(v)],
                "elapsed_s": float(b.elapsed_softness),
            }
        )
    agree = total = 0
    for s in SOFTNESS:
        for name, g, h0, predicted in cases(boundaries.sel(softness=s)):
            if ONLY_CASE is not None and ONLY_CASE not in name:
                continue
            params = osmofilm.Parameters(softness=s, growth_rate=g)
            t0 = time.perf_counter()
            times = np.unique(
                np.concatenate([np.logspace(3, np.log10(T_END), 41), np.linspace(0, T_END, 41)[1:]])
            )
            try:
                ds = osmofilm.simulate(
                    params,
                    T_END,
                    initial=osmofilm.InitialDrop(h0max=h0),
                    mesh="regrid",
                    times=times,
                )
            except osmofilm.SimulationError as exc:
                ds = exc.dataset
            record = {"kind": "run", "s": s, "g": g, "case": name, "h0max": h0, "t_end": T_END}
            record.update(outcome(ds), predicted=predicted, wall_s=time.perf_counter() - t0)
            if predicted == "arrested" and record["regime"] != "spreading":
                # The steady solver's stable caps at this g: the run must end on one.
                states = osmofilm.arrested_states(params)
                stable = [
                    float(d.attrs["steady_front"])
                    for d in states
                    if d.attrs["steady_stability"] == "stable"
                ]
                record["steady_stable_fronts"] = stable
                near = min((abs(f - record["front_final"]) for f in stable), default=np.inf)
                record["distance_to_stable_cap"] = near
            record["agrees"] = bool(judge(record))
            agree += int(record["agrees"])
            total += 1
            emit(record)
    emit(
        {"kind": "summary", "agree": agree, "runs": total, "wall_s": time.perf_counter() - started}
    )


if __name__ == "__main__":
    sys.exit(main())
