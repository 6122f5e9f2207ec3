"""The model written once against the hand-written code of 0.2, in one process.

    python benchmarks/studies/model_rework.py [REV] [ROUNDS] [--boundary] [--quick]

REV (default fcedf19, the last commit with the hand-written residual, numba kernel and
Jacobian) is extracted by ``git archive`` and imported as the package ``osmofilm_legacy``
beside the working tree's ``osmofilm``, so both run in this one process:

1. The residual per field, numpy and numba, at random states away from the floors
   (h in 1.5 ... 11.6, phi in 0.2 ... 0.8), on planar and radial grids, fixed and
   moving, with and without the exchange, g = 0 and g = 5.3e-6: the largest difference
   of each field's rows relative to that field's largest value, against the target
   rtol 1e-12 + atol 1e-13 max|r|.
2. The analytic Jacobian where 0.2 has one (fixed planar and radial grids).
3. The headline run (s = 1e4, g = 5.3e-6 to 4e7), the arrest run (g = 1.3e-6 to 1e9) and
   a passive drop (h0max = 100, s = 1e4 to 1e7): steps and fronts, old and new (numba,
   the default); targets 1 % in steps and 1e-6 relative in the fronts.  Beside them the
   same runs of 0.2 with its numpy residual, which differs from its numba one by
   round-off only: how far round-off alone moves these numbers.
4. Speed, old and new interleaved over ROUNDS (default 5) rounds: the numba kernel per
   call on the headline run's grid (median of 2000 calls) and the headline run's wall
   and CPU time (and CPU time per step, the runs' step counts differing by round-off);
   targets 1.1x and 1.05x.

5. With ``--boundary``: ``phase_boundary`` at the 19 softnesses 1e-2 ... 1e7 of
   benchmarks/test_steady_solvers.py on 2 workers, old then new (about 80 s each), and
   the largest relative change of g_c; target: no slower.

``--quick``: one seed, the runs to 1e5, 2 rounds, 3 softnesses, nothing written.  Otherwise one JSON
line per item is appended to results/model_rework.jsonl, stamped with the time taken.
"""

from __future__ import annotations

import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _harness import ROOT, commit, quick_flag, taken_at

quick = quick_flag()
BOUNDARY = "--boundary" in sys.argv
if BOUNDARY:
    sys.argv.remove("--boundary")
REV = sys.argv[1] if len(sys.argv) > 1 else "fcedf19"
ROUNDS = int(sys.argv[2]) if len(sys.argv) > 2 else (2 if quick else 5)
RESULTS = ROOT / "benchmarks" / "studies" / "results" / "model_rework.jsonl"
NAMES = ("h", "psi", "xi", "pressure", "chemical_potential", "exchange")

tmp = Path(tempfile.mkdtemp(prefix="osmofilm-legacy-"))
archive = subprocess.run(
    ["git", "-C", str(ROOT), "archive", REV, "src/osmofilm"], check=True, capture_output=True
).stdout
subprocess.run(["tar", "-x", "-C", str(tmp)], input=archive, check=True)
shutil.move(str(tmp / "src" / "osmofilm"), str(tmp / "osmofilm_legacy"))
sys.path.insert(0, str(tmp))

import osmofilm_legacy as old  # noqa: E402
from osmofilm_legacy.solve import kernels as old_kernels  # noqa: E402
from osmofilm_legacy.solve import layout as old_layout  # noqa: E402
from osmofilm_legacy.solve import mesh as old_mesh  # noqa: E402
from osmofilm_legacy.solve.dae import FilmDAE as OldDAE  # noqa: E402

import osmofilm as new  # noqa: E402
from osmofilm.solve import kernels as new_kernels  # noqa: E402
from osmofilm.solve import mesh as new_mesh  # noqa: E402
from osmofilm.solve.dae import FilmDAE as NewDAE  # noqa: E402

OLD_POS = dict(zip(NAMES, [getattr(old_layout, k) for k in ("H", "PSI", "XI", "P", "M", "E")]))
OLD_ROW = dict(
    zip(NAMES, [getattr(old_layout, f"EQ_{k}") for k in ("H", "PSI", "XI", "P", "M", "E")])
)
records = []


def record(item: dict) -> None:
    item.update(taken_at=taken_at(), commit=commit(), against=REV, quick=quick)
    print(json.dumps(item))
    records.append(item)


def pair(geometry, moving, track, g):
    """(old DAE, new DAE) of one case on the same nodes."""
    out = []
    for mod, DAE, M in ((old, OldDAE, old_mesh), (new, NewDAE, new_mesh)):
        params = mod.Parameters(softness=1e4, growth_rate=g)
        mesh = None
        if moving:
            mesh = M.MovingMesh(
                M.BandMapping(length=300.0, fine_spacing=0.5, band=10.0),
                M.BandMotion(centre=60.0, speed=0.01, target=0.01),
                geometry=geometry,
            )
            grid = mesh.grid(0.0)
        else:
            grid = mod.refined_grid(length=300.0).with_geometry(geometry)
        out.append(DAE(params, grid, track_exchange=track, mesh=mesh))
    return out


def random_state(dae_old, dae_new, seed):
    rng = np.random.default_rng(seed)
    x = dae_new.grid.nodes
    N = x.size
    fields = {
        "h": 1.5 + 10 * np.exp(-((x / 60) ** 2)) + 0.1 * rng.random(N),
        "xi": 0.3 * rng.standard_normal(N),
        "pressure": rng.standard_normal(N),
        "chemical_potential": rng.standard_normal(N),
        "exchange": rng.standard_normal(N),
    }
    fields["psi"] = (0.2 + 0.6 * rng.random(N)) * fields["h"]
    yp_fields = {k: rng.standard_normal(N) for k in NAMES}
    y_old, yp_old = np.zeros(dae_old.size), np.zeros(dae_old.size)
    y_new, yp_new = np.zeros(dae_new.size), np.zeros(dae_new.size)
    for name in dae_new.layout.names:
        y_old[OLD_POS[name] :: dae_old.nvar] = fields[name]
        yp_old[OLD_POS[name] :: dae_old.nvar] = yp_fields[name]
        y_new[dae_new.layout.index[name] :: dae_new.nvar] = fields[name]
        yp_new[dae_new.layout.index[name] :: dae_new.nvar] = yp_fields[name]
    return y_old, yp_old, y_new, yp_new


def per_field(dae_old, dae_new, r_old, r_new):
    out = {}
    for name in dae_new.layout.names:
        a = r_old[OLD_ROW[name] :: dae_old.nvar]
        b = r_new[dae_new.layout.row[name] :: dae_new.nvar]
        scale = np.abs(a).max()
        out[name] = float(np.abs(a - b).max() / scale) if scale > 0 else float(np.abs(b).max())
    return out


# -- 1 and 2: residuals and Jacobians ----------------------------------------------------
worst = {"numpy": 0.0, "numba": 0.0, "jacobian": 0.0}
seeds = [1] if quick else [1, 2, 3]
for geometry in ("planar", "radial"):
    for moving in (False, True):
        for track in (False, True):
            for g in (0.0, 5.3e-6):
                dae_old, dae_new = pair(geometry, moving, track, g)
                case = f"{geometry} {'moving' if moving else 'fixed'}{' e' if track else ''} g={g}"
                for seed in seeds:
                    y_o, yp_o, y_n, yp_n = random_state(dae_old, dae_new, seed)
                    t = 3.0 if moving else 0.0
                    for backend in ("numpy", "numba"):
                        r_o, r_n = np.empty(dae_old.size), np.empty(dae_new.size)
                        if backend == "numpy":
                            dae_old.residual(t, y_o, yp_o, r_o)
                            dae_new.residual(t, y_n, yp_n, r_n)
                        else:
                            old_kernels.compiled_residual(dae_old)(t, y_o, yp_o, r_o)
                            new_kernels.compiled_residual(dae_new)(t, y_n, yp_n, r_n)
                        errors = per_field(dae_old, dae_new, r_o, r_n)
                        worst[backend] = max(worst[backend], max(errors.values()))
                        record(
                            {
                                "item": "residual",
                                "case": case,
                                "seed": seed,
                                "backend": backend,
                                "relative_per_field": errors,
                            }
                        )
                    if not moving:
                        j_o = dae_old.jacobian_matrix(y_o, 2.0).toarray()
                        j_n = dae_new.jacobian_matrix(y_n, 2.0).toarray()
                        N, n_o, n_n = dae_new.grid.size, dae_old.nvar, dae_new.nvar
                        names = dae_new.layout.names
                        rows_o = [i * n_o + OLD_ROW[k] for i in range(N) for k in names]
                        rows_n = [i * n_n + dae_new.layout.row[k] for i in range(N) for k in names]
                        cols_o = [i * n_o + OLD_POS[k] for i in range(N) for k in names]
                        cols_n = [
                            i * n_n + dae_new.layout.index[k] for i in range(N) for k in names
                        ]
                        a, b = j_o[np.ix_(rows_o, cols_o)], j_n[np.ix_(rows_n, cols_n)]
                        error = float(np.abs(a - b).max() / np.abs(a).max())
                        worst["jacobian"] = max(worst["jacobian"], error)
                        record({"item": "jacobian", "case": case, "seed": seed, "relative": error})
record(
    {
        "item": "residual and Jacobian, worst",
        **worst,
        "target": "1e-12 relative + 1e-13 of the field's largest value",
    }
)


# -- 3: the three runs ----------------------------------------------------------------------
def runs(mod, residual="auto"):
    """(label, steps, front, fronts, wall) of the headline, arrest and passive runs with
    package mod and the residual backend ``residual``."""
    out = []
    cases = [
        ("headline", dict(softness=1e4, growth_rate=5.3e-6), 1e5 if quick else 4e7, {}),
        ("arrest", dict(softness=1e4, growth_rate=1.3e-6), 1e5 if quick else 1e9, {}),
        (
            "passive drop",
            dict(softness=1e4, growth_rate=0.0),
            1e5 if quick else 1e7,
            {"h0max": 100.0},
        ),
    ]
    for label, p, t_end, drop in cases:
        params = mod.Parameters(**p)
        kwargs = {"solver": mod.SolverSettings(residual=residual)}
        if drop:
            grid = mod.refined_grid(2000.0, centres=[mod.model.initial.drop_radius(100.0)])
            kwargs["initial"] = mod.parabolic_drop(grid, params, **drop)
        start = time.perf_counter()
        ds = mod.simulate(params, t_end, **kwargs)
        wall = time.perf_counter() - start
        front = mod.observables(ds).front_position.values
        out.append((label, int(ds.attrs["stats_steps"]), front[-1], front, wall))
    return out


old_runs, new_runs, numpy_runs = runs(old), runs(new), runs(old, "numpy")
for (label, s_o, f_o, _, w_o), (_, s_n, f_n, _, w_n), (_, s_p, f_p, _, _) in zip(
    old_runs, new_runs, numpy_runs
):
    record(
        {
            "item": "run",
            "run": label,
            "steps_old": s_o,
            "steps_new": s_n,
            "steps_change": (s_n - s_o) / s_o,
            "front_old": float(f_o),
            "front_new": float(f_n),
            "front_change": float((f_n - f_o) / f_o),
            "wall_old_s": w_o,
            "wall_new_s": w_n,
            "steps_old_numpy": s_p,
            "front_old_numpy": float(f_p),
            "round_off_steps_change": (s_p - s_o) / s_o,
            "round_off_front_change": float((f_p - f_o) / f_o),
            "target": "steps within 1 %, front within 1e-6",
        }
    )


# -- 4: speed, interleaved ------------------------------------------------------------------
def kernel_time(mod, DAE, kernels):
    params = mod.Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = mod.refined_grid(2000.0, centres=[mod.model.initial.drop_radius(20.0)])
    dae = DAE(params, grid)
    y, yp = dae.consistent_initial(mod.parabolic_drop(grid, params))
    f = kernels.compiled_residual(dae)
    res = np.empty(dae.size)
    f(0.0, y, yp, res)
    times = []
    for _ in range(2000):
        start = time.perf_counter()
        f(0.0, y, yp, res)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def headline_time(mod):
    """(wall s, CPU s, steps) of the headline run (CPU time: less moved by other load)."""
    params = mod.Parameters(softness=1e4, growth_rate=5.3e-6)
    start, cpu = time.perf_counter(), time.process_time()
    ds = mod.simulate(params, 1e5 if quick else 4e7)
    return time.perf_counter() - start, time.process_time() - cpu, int(ds.attrs["stats_steps"])


kernel = {"old": [], "new": []}
headline = {"old": [], "new": []}
for _ in range(ROUNDS):
    for label, mod, DAE, K in (
        ("old", old, OldDAE, old_kernels),
        ("new", new, NewDAE, new_kernels),
    ):
        kernel[label].append(kernel_time(mod, DAE, K))
        headline[label].append(headline_time(mod))
record(
    {
        "item": "speed",
        "rounds": ROUNDS,
        "kernel_us_old": [1e6 * t for t in kernel["old"]],
        "kernel_us_new": [1e6 * t for t in kernel["new"]],
        "kernel_ratio_median": statistics.median(kernel["new"]) / statistics.median(kernel["old"]),
        "headline_s_old": [w for w, _, _ in headline["old"]],
        "headline_s_new": [w for w, _, _ in headline["new"]],
        "headline_cpu_s_old": [c for _, c, _ in headline["old"]],
        "headline_cpu_s_new": [c for _, c, _ in headline["new"]],
        "headline_steps_old": headline["old"][0][2],
        "headline_steps_new": headline["new"][0][2],
        "headline_ratio_median": statistics.median(w for w, _, _ in headline["new"])
        / statistics.median(w for w, _, _ in headline["old"]),
        "headline_cpu_ratio_median": statistics.median(c for _, c, _ in headline["new"])
        / statistics.median(c for _, c, _ in headline["old"]),
        "headline_cpu_per_step_ratio": (
            statistics.median(c / n for _, c, n in headline["new"])
            / statistics.median(c / n for _, c, n in headline["old"])
        ),
        "target": "kernel within 1.1x, headline within 1.05x",
    }
)

# -- 5: the phase boundaries (with --boundary): 19 softnesses on 2 workers, old then new -------
if BOUNDARY:
    softness = np.logspace(-2, 7, 3 if quick else 19)
    seconds, values = {}, {}
    for label, mod in (("old", old), ("new", new)):
        start = time.perf_counter()
        boundary = mod.phase_boundary(softness, workers=2)
        seconds[label] = time.perf_counter() - start
        values[label] = boundary.growth_rate_critical.values
    record(
        {
            "item": "phase boundary",
            "softness": softness.tolist(),
            "seconds_old": seconds["old"],
            "seconds_new": seconds["new"],
            "ratio": seconds["new"] / seconds["old"],
            "growth_rate_critical_largest_relative_change": float(
                np.nanmax(np.abs(values["new"] / values["old"] - 1))
            ),
            "target": "no slower",
        }
    )

if not quick:
    with RESULTS.open("a") as out:
        for item in records:
            out.write(json.dumps(item) + "\n")
shutil.rmtree(tmp, ignore_errors=True)
