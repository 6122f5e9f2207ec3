"""Grid convergence of the spreading case, refining the WHOLE grid mapping.

Case: s = 1e4, g = 5.3e-6, from the h0max = 20 drop to t = 4e7, residual 'numba'.
Level k (1 = coarse, 2 = the default grid, 3 = fine) halves every length of the
mapping together, band half-width fixed at 30:

    level  fine_spacing  max_spacing  behind_spacing  growth - 1
      1        0.5           8             32            0.1
      2        0.25          4             16            0.05
      3        0.125         2              8            0.025

for mesh = 'moving' and mesh = 'regrid' (behind_spacing is used by the moving mesh
only).  The output times contain exactly 1e7, 2e7 and 4e7 and the observables are
taken AT those times (never at a nearest sample).

Usage (from the repository root):

    python benchmarks/convergence/run_case.py all [MESH]      # every run, then analyse
    python benchmarks/convergence/run_case.py run MESH LEVEL [--tight]   # one level
    python benchmarks/convergence/run_case.py split MESH PART  # one part of the mapping only
    python benchmarks/convergence/run_case.py custom MESH FINE MAX BEHIND GROWTH-1 [KEY]
    python benchmarks/convergence/run_case.py analyse          # orders, table (markdown)

``run`` adds (or replaces) one entry of data/convergence/spread_levels.json;
``--tight`` uses rtol 1e-7, atol 1e-9 instead of 1e-6, 1e-8 (time-error check; run
for the moving mesh at levels 2 and 3).
Level 4 (0.0625, 1, 4, 0.0125) is run as well, to check the asymptotic range; the
``split`` runs (see SPLIT) change only the fine band or only the far field of level 2.
``all`` runs each simulation in its own process, one at a time, under ``nice -n 10``,
moving-mesh levels first, on a clean export of HEAD's src/; ``analyse`` adds the observed orders, Richardson
extrapolations and the level-2 errors to the JSON and prints the markdown table.

Besides the observables of ``osmofilm.observables(ds)`` (taken on the output grid
onto which the profiles are interpolated), every run records diagnostics measured
on the computational grid itself at the three times (``native``): the same front
measure, the nodal maxima, and sub-grid (parabola-vertex) maxima of h and xi.
They are captured by wrapping the driver's ``_Run.record`` in this process; the
integration is not touched.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = Path(os.environ.get("OSMOFILM_OUT", ROOT / "data" / "convergence")) / "spread_levels.json"
T_CHECK = (1e7, 2e7, 4e7)
T_END = 4e7
BAND = 30.0
LEVELS = {  # level: (fine_spacing, max_spacing, behind_spacing, growth - 1)
    1: (0.5, 8.0, 32.0, 0.1),
    2: (0.25, 4.0, 16.0, 0.05),
    3: (0.125, 2.0, 8.0, 0.025),
    4: (0.0625, 1.0, 4.0, 0.0125),  # a check of the asymptotic range (not asked for)
}
TOLERANCES = {False: (1e-6, 1e-8), True: (1e-7, 1e-9)}
QUANTITIES = ["speed"] + [f"front_{t:.0e}" for t in T_CHECK] + ["h_max_4e+07", "ridge_4e+07"]


def _key(mesh: str, level: int, tight: bool) -> str:
    return f"{mesh}_L{level}" + ("_tight" if tight else "")


def _vertex_max(x: np.ndarray, f: np.ndarray) -> float:
    """Maximum of the parabola through the largest nodal value and its neighbours."""
    k = int(np.argmax(f))
    if not 0 < k < f.size - 1:
        return float(f[k])
    (x0, x1, x2), (f0, f1, f2) = x[k - 1 : k + 2], f[k - 1 : k + 2]
    d01, d12 = (f1 - f0) / (x1 - x0), (f2 - f1) / (x2 - x1)
    a = (d12 - d01) / (x2 - x0)
    if a >= 0:
        return float(f1)
    b = d01 - a * (x0 + x1)  # f = a x^2 + b x + c through the three points
    xv = -b / (2 * a)
    return float(f1 + a * (xv - x1) ** 2 + (2 * a * x1 + b) * (xv - x1))


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout.strip()


def _source() -> dict:
    """Which code a run used: the clean export made by ``all`` (OSMOFILM_EXPORT_COMMIT),
    or the working tree (commit, plus whether src/ had uncommitted changes)."""
    import osmofilm

    exported = os.environ.get("OSMOFILM_EXPORT_COMMIT")
    if exported:
        return {
            "git_commit": exported,
            "source": "clean export of the commit (git archive)",
            "path": str(Path(osmofilm.__file__).parent),
        }
    try:
        commit = _git("rev-parse", "--short", "HEAD")
        dirty = bool(_git("status", "--porcelain", "--", "src"))
    except Exception:  # noqa: BLE001
        commit, dirty = "unknown", True
    return {
        "git_commit": commit + ("-dirty" if dirty else ""),
        "source": "working tree" + (" with uncommitted changes in src/" if dirty else ""),
        "path": str(Path(osmofilm.__file__).parent),
    }


def _load() -> dict:
    if OUT.exists():
        return json.loads(OUT.read_text())
    return {"case": {}, "runs": {}}


def _strict(obj):
    """NaN/inf as null, so that the file is strict JSON (readers other than Python's)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _strict(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_strict(v) for v in obj]
    return obj


def _store(data: dict) -> None:
    OUT.parent.mkdir(parents=True, exist_ok=True)
    tmp = OUT.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(_strict(data), indent=1, allow_nan=False) + "\n")
    tmp.replace(OUT)


def run(mesh: str, level: int, tight: bool = False) -> dict:
    """One level of the study (level 2 with ``tight``: the time-error check)."""
    return run_spec(
        mesh,
        *LEVELS[level],
        *TOLERANCES[tight],
        key=_key(mesh, level, tight),
        group="runs",
        level=level,
        tight=tight,
    )


def run_spec(
    mesh: str,
    fine: float,
    top: float,
    behind: float,
    slope: float,
    rtol: float = 1e-6,
    atol: float = 1e-8,
    key: str | None = None,
    group: str = "diagnostic_runs",
    level: int | None = None,
    tight: bool = False,
) -> dict:
    """One simulation of the case on the mapping (fine, max, behind spacing, growth - 1)."""
    import osmofilm
    import osmofilm.run.driver as integ
    from osmofilm.run.front import front_position
    from osmofilm.study.analysis import spreading_speed

    policy = osmofilm.solve.regrid.RegridPolicy(
        fine_spacing=fine, band=BAND, max_spacing=top, growth=1.0 + slope, behind_spacing=behind
    )
    times = np.union1d(osmofilm.default_times(T_END), list(T_CHECK))
    assert all(np.any(times == t) for t in T_CHECK)

    native: dict[str, dict] = {}
    track = {"max_offset": 0.0, "max_spacing_at_front": 0.0}

    def capture(ts, x, h, xi, centre):  # diagnostics on the computational grid
        front = front_position(x, h)
        if ts >= 1e6 and math.isfinite(front):
            xf, dx = 0.5 * (x[1:] + x[:-1]), np.diff(x)
            track["max_offset"] = max(track["max_offset"], abs(front - centre))
            track["max_spacing_at_front"] = max(
                track["max_spacing_at_front"], float(np.interp(front, xf, dx))
            )
        if any(ts == tc for tc in T_CHECK):
            level = 1.0 + 0.5 * (h.max() - 1.0)
            k = int(np.flatnonzero(h >= level)[-1])
            half = float(x[k] + (level - h[k]) * (x[k + 1] - x[k]) / (h[k + 1] - h[k]))
            native[f"{ts:.0e}"] = {
                "front": front,
                "front_half_height": half,
                "offset_from_band_centre": float(front - centre),
                "h_max": float(h.max()),
                "h_max_vertex": _vertex_max(x, h),
                "ridge": float(xi.max() - xi[-1]),
                "ridge_vertex": _vertex_max(x, xi) - float(xi[-1]),
                "nodes": int(x.size),
                "min_spacing": float(np.diff(x).min()),
            }

    # Wrap the driver's recording of output samples (the driver was split into modules
    # after e3b9254: History.record there, _Run.record before); integration untouched.
    try:
        from osmofilm.run.history import History as owner

        original = owner.record

        def record(self, t, grid, fields, centre):
            original(self, t, grid, fields, centre)
            capture(
                float(t),
                grid.nodes,
                fields["h"],
                fields["xi"],
                math.nan if centre is None else float(centre),
            )
    except ImportError:
        owner = integ._Run
        original = owner.record

        def record(self, t, y=None):
            original(self, t, y)
            ts, grid, fields = self.samples[-1]
            capture(ts, grid.nodes, fields["h"], fields["xi"], float(self.centre))

    owner.record = record
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    taken = _dt.datetime.now().astimezone().isoformat(timespec="seconds")
    t0 = time.perf_counter()
    try:
        ds = osmofilm.simulate(
            params,
            T_END,
            times=times,
            mesh=osmofilm.MeshSettings(mesh, **policy.as_dict()),
            solver=osmofilm.SolverSettings(
                rtol=rtol, atol=atol, atol_potentials=1e4 * atol, residual="numba"
            ),
        )
    finally:
        owner.record = original
    wall = time.perf_counter() - t0
    obs = osmofilm.observables(ds)
    fit = spreading_speed(obs)
    at = {}
    for tc in T_CHECK:
        k = int(np.flatnonzero(obs["time"].values == tc)[0])  # exact time, asserted above
        at[f"{tc:.0e}"] = {
            "front": float(obs.front_position[k]),
            "h_max": float(obs.h_max[k]),
            "ridge": float(obs.ridge_height[k]),
        }
    a = ds.attrs
    # The solver's settings are the run's configuration block (osmofilm 0.3); 0.2 wrote
    # them as solver_* attributes.
    solver = json.loads(a["config_solver"])
    entry = {
        "mesh": mesh,
        "level": level,
        "tight": tight,
        "taken": taken,
        "osmofilm_version": osmofilm.__version__,
        **_source(),
        "settings": {
            "fine_spacing": fine,
            "band": BAND,
            "max_spacing": top,
            "behind_spacing": behind,
            "growth": 1.0 + slope,
            "rtol": rtol,
            "atol": atol,
            "atol_potentials": float(solver["atol_potentials"]),
            "residual": "numba",
            "residual_backend": str(a["solver_residual_backend"]),
            "jacobian": str(solver["jacobian"]),
        },
        "status": str(a["status"]),
        "t_last": float(ds.time[-1]),
        "steps": int(a["stats_steps"]),
        "residual_evaluations": int(a["stats_residual_evaluations"]),
        "jacobian_evaluations": int(a["stats_jacobian_evaluations"]),
        "regrids": int(a["stats_regrids"]),
        "band_replans": int(a.get("run_band_replans", 0)),
        "computational_nodes": int(a["solver_neq"]) // 5,
        "output_nodes": int(ds.x.size),
        "wall_s": wall,
        "solver_wall_s": float(a["stats_wall_time_s"]),
        "speed": {
            "value": fit.speed,
            "error": fit.error,
            "steady": fit.steady,
            "window": [fit.window_start, fit.window_end],
            "samples": fit.samples,
        },
        "at": at,
        "native": native,
        "band_tracking_after_1e6": track,
    }
    data = _load()
    data["case"] = {
        "description": "s = 1e4, g = 5.3e-6, h0max = 20 drop, t_end = 4e7; whole mapping "
        "refined (fine, max, behind spacing and growth - 1 halved together, "
        "band 30); observables at exactly t = 1e7, 2e7, 4e7",
        "parameters": {"softness": 1e4, "growth_rate": 5.3e-6},
        "t_end": T_END,
        "levels": {
            str(k): dict(
                zip(("fine_spacing", "max_spacing", "behind_spacing", "growth_minus_1"), v)
            )
            for k, v in LEVELS.items()
        },
        "times": [float(t) for t in times],
        "command": "python benchmarks/convergence/run_case.py all",
    }
    data.setdefault(group, {})[key or f"{mesh}_{fine:g}_{top:g}_{behind:g}_{slope:g}"] = entry
    _store(data)
    print(
        json.dumps(
            {
                k: entry[k]
                for k in (
                    "mesh",
                    "level",
                    "tight",
                    "status",
                    "steps",
                    "wall_s",
                    "computational_nodes",
                )
            }
        ),
        flush=True,
    )
    return entry


def _values(entry: dict, source: str = "at") -> dict:
    if source == "at":
        q = {"speed": entry["speed"]["value"]}
        for t in T_CHECK:
            q[f"front_{t:.0e}"] = entry["at"][f"{t:.0e}"]["front"]
        q["h_max_4e+07"] = entry["at"]["4e+07"]["h_max"]
        q["ridge_4e+07"] = entry["at"]["4e+07"]["ridge"]
        return q
    n = entry["native"]
    q = {f"front_{t:.0e}": n[f"{t:.0e}"]["front"] for t in T_CHECK}
    for t in T_CHECK:
        if "front_half_height" in n[f"{t:.0e}"]:
            q[f"front_half_height_{t:.0e}"] = n[f"{t:.0e}"]["front_half_height"]
    q["h_max_4e+07"] = n["4e+07"]["h_max"]
    q["h_max_vertex_4e+07"] = n["4e+07"]["h_max_vertex"]
    q["ridge_4e+07"] = n["4e+07"]["ridge"]
    q["ridge_vertex_4e+07"] = n["4e+07"]["ridge_vertex"]
    return q


def richardson(q1: float, q2: float, q3: float, q_default: float | None = None) -> dict:
    """Observed order and extrapolation from three levels (coarse to fine, ratio 2);
    errors are those of ``q_default`` (default: q2) relative to the extrapolation."""
    q1, q2, q3 = (math.nan if q is None else q for q in (q1, q2, q3))
    q_default = q2 if q_default is None else q_default
    d12, d23 = q1 - q2, q2 - q3
    ratio = d12 / d23 if d23 != 0 else math.nan
    p = math.log2(ratio) if ratio > 0 else math.nan
    out = {"q1": q1, "q2": q2, "q3": q3, "d12": d12, "d23": d23, "ratio": ratio, "p": p}
    if math.isfinite(p) and p > 0:
        out["q_inf"] = q3 + (q3 - q2) / (2**p - 1)
        out["err_default"] = (q_default - out["q_inf"]) / out["q_inf"]
    else:
        out["q_inf"] = out["err_default"] = math.nan
    out["q_inf_p2"] = q3 + (q3 - q2) / 3.0
    out["err_default_p2"] = (q_default - out["q_inf_p2"]) / out["q_inf_p2"]
    return out


#: Diagnostic runs that refine (or coarsen) one part of the level-2 mapping only.
SPLIT = {  # key suffix: (fine, max, behind, growth - 1), what it changes
    "fine0.5": ((0.5, 4.0, 16.0, 0.05), "fine spacing 0.5, far field of level 2"),
    "far1": ((0.25, 8.0, 32.0, 0.1), "fine spacing 0.25, far field of level 1"),
    "fine0.125": ((0.125, 4.0, 16.0, 0.05), "fine spacing 0.125, far field of level 2"),
    "far3": ((0.25, 2.0, 8.0, 0.025), "fine spacing 0.25, far field of level 3"),
    "candidate": (
        (0.125, 8.0, 32.0, 0.1),
        "fine spacing 0.125, far field of level 1 (a candidate default)",
    ),
}


def _ok(entry) -> bool:
    return entry is not None and entry["status"] == "completed"


def analyse() -> str:
    data = _load()
    runs, diag = data["runs"], data.get("diagnostic_runs", {})
    res = {"levels_1_2_3": {}, "levels_2_3_4": {}, "split": {}}
    for source in ("at", "native"):
        for mesh in ("moving", "regrid"):
            entries = {k: runs.get(_key(mesh, k, False)) for k in (1, 2, 3, 4)}
            vals = {k: _values(e, source) for k, e in entries.items() if _ok(e)}
            tight = runs.get(_key(mesh, 2, True))
            tv = _values(tight, source) if _ok(tight) else {}
            tight3 = runs.get(_key(mesh, 3, True))
            tv3 = _values(tight3, source) if _ok(tight3) and 3 in vals else {}
            for name, lv in (("levels_1_2_3", (1, 2, 3)), ("levels_2_3_4", (2, 3, 4))):
                if not all(k in vals for k in lv):
                    continue
                names = [n for n in vals[lv[0]] if all(n in vals[k] for k in lv)]
                table = {}
                for q in names:
                    row = richardson(*(vals[k][q] for k in lv), q_default=vals[2][q])
                    row["levels"] = list(lv)
                    if q in tv:
                        row["q_default_tight"] = tv[q]
                        row["time_error_default"] = (vals[2][q] - tv[q]) / tv[q]
                    if q in tv3:
                        row["time_error_level3"] = (vals[3][q] - tv3[q]) / tv3[q]
                    table[q] = row
                res[name].setdefault(source, {})[mesh] = table
            if source == "at" and 2 in vals:
                split = {}
                for suffix, (spec, what) in SPLIT.items():
                    e = diag.get(f"{mesh}_{suffix}")
                    if _ok(e):
                        v = _values(e, source)
                        best = res["levels_2_3_4"].get(source, {}).get(mesh, {})
                        split[suffix] = {
                            "mapping": spec,
                            "what": what,
                            "nodes": e["computational_nodes"],
                            "steps": e["steps"],
                            "wall_s": e["wall_s"],
                            "change_vs_level2": {q: (v[q] - vals[2][q]) / vals[2][q] for q in v},
                            "error_vs_q_inf_2_3_4": {
                                q: (v[q] - best[q]["q_inf_p2"]) / best[q]["q_inf_p2"]
                                for q in v
                                if q in best
                            },
                        }
                res["split"][mesh] = split
    data["analysis"] = {
        **res,
        "note": "p = log2((q1-q2)/(q2-q3)) from three successive levels (coarse to fine); "
        "q_inf = q3 + (q3-q2)/(2^p-1); err_default = (q_level2 - q_inf)/q_inf (level 2 "
        "is the default grid); *_p2: the same with p = 2; time_error_default = "
        "(q_level2 - q_level2_tight)/q_level2_tight (rtol 1e-7, atol 1e-9). Source "
        "'at': osmofilm.observables(ds) at the exact times (output grid); 'native': the "
        "same measures on the computational grid (plus parabola-vertex maxima and a "
        "half-height front). 'split': relative change of each observable when only the "
        "fine band or only the far field of level 2 is changed (moving: also "
        "behind_spacing).",
    }
    _store(data)
    lines = []
    for source, title in (
        ("at", "osmofilm.observables at the exact times"),
        ("native", "diagnostics on the computational grid"),
    ):
        for mesh in ("moving", "regrid"):
            t123 = res["levels_1_2_3"].get(source, {}).get(mesh)
            t234 = res["levels_2_3_4"].get(source, {}).get(mesh, {})
            if not t123:
                continue
            lines.append(f"\n**{mesh}**, {title}\n")
            lines.append(
                "| quantity | L1 | L2 (default) | L3 | L4 | p(1,2,3) | q_inf(1,2,3) | "
                "err L2 | err L2 (p=2) | p(2,3,4) | q_inf(2,3,4) | err L2 | "
                "time err L2 | time err L3 |"
            )
            lines.append("|---|" + "---|" * 13)
            for q, r in t123.items():
                f = (lambda v: f"{v:.6e}") if q == "speed" else (lambda v: f"{v:.6g}")
                r4 = t234.get(q, {})
                l4 = f(r4["q3"]) if r4 else ""
                lines.append(
                    f"| {q} | {f(r['q1'])} | {f(r['q2'])} | {f(r['q3'])} | {l4} | {r['p']:.2f} | "
                    f"{f(r['q_inf'])} | {100 * r['err_default']:+.3f} % | "
                    f"{100 * r['err_default_p2']:+.3f} % | "
                    + (
                        f"{r4['p']:.2f} | {f(r4['q_inf'])} | {100 * r4['err_default']:+.3f} % | "
                        if r4
                        else " | | | "
                    )
                    + f"{100 * r.get('time_error_default', math.nan):+.4f} % | "
                    + f"{100 * r.get('time_error_level3', math.nan):+.4f} % |"
                )
    for mesh, split in res["split"].items():
        if not split:
            continue
        qs = list(next(iter(split.values()))["change_vs_level2"])
        lines.append(
            f"\n**{mesh}**: one part of the level-2 mapping changed; change against "
            "level 2, and [error against q_inf(2,3,4) with p = 2]\n"
        )
        lines.append("| run | nodes | " + " | ".join(qs) + " |")
        lines.append("|---|---|" + "---|" * len(qs))
        for suffix, row in split.items():
            err = row["error_vs_q_inf_2_3_4"]
            lines.append(
                f"| {row['what']} | {row['nodes']} | "
                + " | ".join(
                    f"{100 * row['change_vs_level2'][q]:+.3f} % [{100 * err.get(q, math.nan):+.3f} %]"
                    for q in qs
                )
                + " |"
            )
    lines.append("\n| run | nodes | steps | regrids | band re-plans | wall s | taken | code |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for key, e in {**runs, **diag}.items():
        lines.append(
            f"| {key} | {e['computational_nodes']} | {e['steps']} | {e['regrids']} | "
            f"{e['band_replans']} | {e['wall_s']:.1f} | {e['taken']} | "
            f"{e['git_commit']} |"
        )
    text = "\n".join(lines)
    print(text)
    return text


def run_all(only: str | None = None) -> None:
    """Every run, one at a time under nice -n 10, on a clean export of HEAD's src/ (other
    people's uncommitted edits never enter), then the analysis."""
    import tempfile

    commit = _git("rev-parse", "--short", "HEAD")
    export = Path(tempfile.mkdtemp(prefix=f"osmofilm-{commit}-"))
    archive = subprocess.run(
        ["git", "archive", "HEAD", "src"], cwd=ROOT, check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(export)], input=archive, check=True)
    env = dict(os.environ, PYTHONPATH=str(export / "src"), OSMOFILM_EXPORT_COMMIT=commit)
    order = [
        ("moving", 1, False),
        ("moving", 2, False),
        ("moving", 3, False),
        ("moving", 2, True),
        ("moving", 4, False),
        ("moving", 3, True),
        ("regrid", 1, False),
        ("regrid", 2, False),
        ("regrid", 3, False),
        ("regrid", 4, False),
    ]
    for mesh, level, tight in order:
        if only and mesh != only:
            continue
        cmd = ["nice", "-n", "10", sys.executable, __file__, "run", mesh, str(level)]
        subprocess.run(cmd + (["--tight"] if tight else []), check=True, env=env)
    for mesh in ("moving", "regrid"):
        for suffix in SPLIT:
            if only and mesh != only:
                continue
            subprocess.run(
                ["nice", "-n", "10", sys.executable, __file__, "split", mesh, suffix],
                check=True,
                env=env,
            )
    analyse()


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["run"]:
        run(args[1], int(args[2]), tight="--tight" in args)
    elif args[:1] == ["split"]:  # split MESH SUFFIX: one run of SPLIT
        run_spec(args[1], *SPLIT[args[2]][0], key=f"{args[1]}_{args[2]}")
    elif args[:1] == ["custom"]:  # custom MESH FINE MAX BEHIND GROWTH-1 [KEY]
        run_spec(args[1], *map(float, args[2:6]), key=args[6] if len(args) > 6 else None)
    elif args[:1] == ["analyse"]:
        analyse()
    elif args[:1] == ["all"]:  # all [moving|regrid]
        run_all(args[1] if len(args) > 1 else None)
    else:
        sys.exit(__doc__)
