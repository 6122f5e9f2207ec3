"""osmofilm's speed, measured against a hand-written scipy baseline in the same process.

Run:  .venv/bin/python -m pytest benchmarks -n 0 --benchmark-only -s
Smoke test (short runs, no timing):  OSMOFILM_BENCH_QUICK=1 .venv/bin/python -m pytest
benchmarks -n 0 --benchmark-disable
(``-n 0``: in one process; the test suite's ``-n auto`` would disable pytest-benchmark.)

pytest-benchmark times the work itself: each test's timed item (its table row, its
``--benchmark-json`` entry, what ``--benchmark-compare`` compares) is the osmofilm run
or evaluation it names, one round for the long runs (``benchmark.pedantic``).
Wall-clock numbers on a shared machine are noisy; every speed claim is a ratio of
two measurements taken in this one process (the baselines are timed beside the
timed item and kept, with the ratios, in ``benchmark.extra_info``), printed at the
end of each test with ``-s``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg.lapack as lapack

import osmofilm
from osmofilm.model.initial import drop_radius, parabolic_drop
from osmofilm.run.trackers import ProgressTracker
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.kernels import compiled_residual, numba_available
from osmofilm.solve.regrid import RegridPolicy
from osmofilm.study.sweeps import SweepSettings, sweep

sys.path.insert(0, str(Path(__file__).parent))
from baseline import scipy_run  # noqa: E402
from timing import recording  # noqa: E402

QUICK = os.environ.get("OSMOFILM_BENCH_QUICK") == "1"
HEADLINE = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
ARREST = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
T_HEADLINE = 2e6 if QUICK else 4e7
T_ARREST = 2e6 if QUICK else 4e8
RESULTS = Path(__file__).parent / "results"


def _report(name, info):
    info = {
        "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "osmofilm_version": osmofilm.__version__,
        **info,
    }
    if not QUICK:  # the smoke test must not overwrite the measured results
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / f"{name}.json").write_text(json.dumps(info, indent=1, default=float))
    print(
        f"\n{name}: "
        + ", ".join(
            f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}" for k, v in info.items()
        )
    )


def _solver_grid():
    """The grid the solver really uses: the moving band around the contact line."""
    return RegridPolicy().grid_for(2000.0, drop_radius(20.0))


def _state_vector(dae):
    y, yp = dae.consistent_initial(parabolic_drop(dae.grid, dae.params))
    return y, yp


BACKENDS = ["numpy"] + (["numba"] if numba_available() else [])


@pytest.mark.parametrize("backend", BACKENDS)
def test_residual_evaluation(benchmark, backend):
    dae = FilmDAE(HEADLINE, _solver_grid())
    y, yp = _state_vector(dae)
    res = np.empty(dae.size)
    residual = dae.residual if backend == "numpy" else compiled_residual(dae)
    residual(0.0, y, yp, res)  # compile (or load the cached machine code) first
    benchmark(residual, 0.0, y, yp, res)
    benchmark.extra_info.update(nodes=dae.grid.size, neq=dae.size, backend=backend)


def test_analytic_jacobian_evaluation(benchmark):
    dae = FilmDAE(HEADLINE, _solver_grid())
    y, yp = _state_vector(dae)
    dae.sparsity()
    jj = np.empty(dae.sparsity().nnz)
    res = np.empty(dae.size)
    benchmark(dae.jacobian_sparse, 0.0, y, yp, res, 1.0, jj)
    benchmark.extra_info.update(nnz=int(jj.size), neq=dae.size)


def _floor_seconds(neq: int, kl: int, ku: int, repeats: int = 50) -> float:
    """One banded LU factorisation plus one solve (LAPACK dgbtrf/dgbtrs)."""
    rng = np.random.default_rng(0)
    ab = np.zeros((2 * kl + ku + 1, neq))
    ab[kl:, :] = rng.random((kl + ku + 1, neq))
    ab[kl + ku, :] += kl + ku + 2.0  # diagonally dominant
    b = rng.random(neq)
    best = np.inf
    for _ in range(repeats):
        work = ab.copy()
        t0 = time.perf_counter()
        lu, piv, info = lapack.dgbtrf(work, kl, ku)
        lapack.dgbtrs(lu, kl, ku, b, piv)
        best = min(best, time.perf_counter() - t0)
    return best


def test_banded_lu_floor(benchmark):
    """One LAPACK band LU factorisation and solve at the solver's NEQ and bandwidth."""
    dae = FilmDAE(HEADLINE, _solver_grid())
    kl, ku = dae.lband, dae.uband
    rng = np.random.default_rng(0)
    ab = np.zeros((2 * kl + ku + 1, dae.size))
    ab[kl:, :] = rng.random((kl + ku + 1, dae.size))
    ab[kl + ku, :] += kl + ku + 2.0
    b = rng.random(dae.size)

    def factor_and_solve(work):
        lu, piv, _ = lapack.dgbtrf(work, kl, ku)
        return lapack.dgbtrs(lu, kl, ku, b, piv)

    benchmark.pedantic(factor_and_solve, setup=lambda: ((ab.copy(),), {}), rounds=200)
    benchmark.extra_info.update(neq=dae.size, lband=kl, uband=ku)


def test_ida_cost_per_step_with_a_trivial_residual(benchmark):
    """IDA's own cost per step at the solver's NEQ and band: a linear DAE whose
    residual costs ~5 us.  No residual, however fast, makes a step cheaper than this."""
    from sksundae.ida import IDA

    dae = FilmDAE(HEADLINE, _solver_grid())
    rates = np.geomspace(1e-3, 1e3, dae.size)
    steps = 500 if QUICK else 3000

    def residual(t, y, yp, res):
        np.add(yp, rates * (y - np.cos(1e-2 * t)), out=res)

    def setup():  # not timed: the solver and its first step
        solver = IDA(
            residual,
            linsolver="band",
            lband=dae.lband,
            uband=dae.uband,
            rtol=1e-6,
            atol=1e-8,
            max_num_steps=100000,
            first_step=1e-4,
        )
        solver.init_step(0.0, np.ones(dae.size), np.zeros(dae.size))
        return (solver,), {}

    def run(solver):  # the timed item: the steps
        t0 = time.perf_counter()
        for _ in range(steps):
            result = solver.step(1e9, method="onestep")
        return (time.perf_counter() - t0) / steps, result.nfev / steps

    per_step, residuals_per_step = benchmark.pedantic(run, setup=setup, rounds=1, iterations=1)
    info = {
        "neq": dae.size,
        "lband": dae.lband,
        "uband": dae.uband,
        "ida_ms_per_step": 1e3 * per_step,
        "residuals_per_step": residuals_per_step,
    }
    benchmark.extra_info.update(info)
    _report("ida_overhead", info)


def _progress_recorder(log):
    start = time.perf_counter()

    def progress(t, t_end, steps):
        log.append((t, time.perf_counter() - start, steps))

    return progress


def test_headline_run_against_scipy_baseline(benchmark):
    """s = 1e4, g = 5.3e-6 from the h0max = 20 drop; same grid policy, tolerances, state."""
    log = []
    backend = BACKENDS[-1]  # what residual='auto' picks here

    def run():
        return osmofilm.simulate(
            HEADLINE,
            T_HEADLINE,
            solver=osmofilm.SolverSettings(residual=backend),
            trackers=[osmofilm.run.trackers.ProgressTracker(_progress_recorder(log))],
        )

    t0 = time.perf_counter()
    ds = benchmark.pedantic(run, rounds=1, iterations=1)
    wall = time.perf_counter() - t0
    front = float(osmofilm.observables(ds.isel(time=[-1])).front_position[0])
    base = scipy_run(HEADLINE, T_HEADLINE)
    others = {}
    for other in BACKENDS[:-1]:  # the numpy residual, for the record
        t1 = time.perf_counter()
        ds_other = osmofilm.simulate(
            HEADLINE, T_HEADLINE, solver=osmofilm.SolverSettings(residual=other)
        )
        others[other] = (
            time.perf_counter() - t1,
            int(ds_other.attrs["stats_steps"]),
            float(osmofilm.observables(ds_other.isel(time=[-1])).front_position[0]),
        )
    floor = _floor_seconds(
        int(ds.attrs["solver_neq"]), int(ds.attrs["solver_lband"]), int(ds.attrs["solver_uband"])
    )
    steps = int(ds.attrs["stats_steps"])
    info = {
        "t_end": T_HEADLINE,
        "osmofilm_residual": backend,
        "osmofilm_wall_s": wall,
        "osmofilm_steps": steps,
        "osmofilm_regrids": int(ds.attrs["stats_regrids"]),
        "osmofilm_front": front,
        "scipy_wall_s": base["wall_s"],
        "scipy_steps": base["steps"],
        "scipy_lu": base["nlu"],
        "scipy_front": base["front"],
        "speedup_vs_scipy": base["wall_s"] / wall,
        "front_rel_diff": abs(base["front"] / front - 1.0),
        "cost_per_step_ms": 1e3 * wall / steps,
        "banded_lu_floor_ms": 1e3 * floor,
        "cost_per_step_over_floor": wall / steps / floor,
        "wall_vs_t": [(t, w) for t, w, _ in log[:: max(1, len(log) // 12)]],
    }
    for other, (other_wall, other_steps, other_front) in others.items():
        info.update(
            {
                f"{other}_residual_wall_s": other_wall,
                f"{other}_residual_steps": other_steps,
                f"{other}_residual_front": other_front,
                f"{other}_residual_speedup_vs_scipy": base["wall_s"] / other_wall,
            }
        )
    benchmark.extra_info.update(info)
    _report("headline", info)
    # Speed is never bought with accuracy: both reach the same front.
    assert info["front_rel_diff"] < 5e-3


def test_arrest_run(benchmark):
    ds = benchmark.pedantic(
        lambda: osmofilm.simulate(ARREST, T_ARREST, times=[1e6, T_ARREST]), rounds=1, iterations=1
    )
    info = {
        "t_end": T_ARREST,
        "steps": int(ds.attrs["stats_steps"]),
        "regrids": int(ds.attrs["stats_regrids"]),
        "wall_s": float(ds.attrs["stats_wall_time_s"]),
        "front": float(osmofilm.observables(ds).front_position[-1]),
    }
    benchmark.extra_info.update(info)
    _report("arrest", info)


def test_passive_run(benchmark):
    params = osmofilm.Parameters(softness=1e2, growth_rate=0.0)
    t_end = 1e6 if QUICK else 1e8
    ds = benchmark.pedantic(
        lambda: osmofilm.simulate(params, t_end, times=[t_end / 100, t_end]), rounds=1, iterations=1
    )
    info = {
        "t_end": t_end,
        "steps": int(ds.attrs["stats_steps"]),
        "wall_s": float(ds.attrs["stats_wall_time_s"]),
    }
    benchmark.extra_info.update(info)
    _report("passive", info)


def test_small_sweep(benchmark, tmp_path):
    settings = SweepSettings(
        t_end=1e6 if QUICK else 1e7,
        config=osmofilm.RunConfig(
            mesh=osmofilm.MeshSettings(fine_spacing=0.5),
            output=osmofilm.OutputSettings(count=20),
            stop=osmofilm.StopRules(when_arrested=True),
        ),
    )
    counter = iter(range(100))

    def run():
        return sweep(
            osmofilm.Parameters(growth_rate=5.3e-6),
            store=tmp_path / f"s{next(counter)}",
            settings=settings,
            workers=2,
            progress=False,
            softness=[1.0, 1e2, 1e4, 1e6],
        )

    t0 = time.perf_counter()
    ds = benchmark.pedantic(run, rounds=1, iterations=1)
    wall = time.perf_counter() - t0
    info = {
        "points": 4,
        "workers": 2,
        "t_end": settings.t_end,
        "wall_s": wall,
        "point_wall_s_sum": float(ds.wall_time_s.sum()),
        "parallel_efficiency": float(ds.wall_time_s.sum()) / wall / 2,
    }
    benchmark.extra_info.update(info)
    _report("sweep", info)
    assert set(ds.status.values.ravel()) <= {"completed", "front_reached_end", "arrested"}


def test_cost_per_step_scales_linearly_with_neq(benchmark):
    """Cost per step on ever longer domains (same band, so more coarse nodes); the
    timed item is the four runs together."""
    rows = []

    def run():
        for length in (1000.0, 2000.0, 4000.0, 8000.0):
            pol = RegridPolicy(max_spacing=1.0)
            g = pol.grid_for(length, drop_radius(20.0))
            t_end = 2e5 if QUICK else 1e6
            t0 = time.perf_counter()
            ds = osmofilm.simulate(
                HEADLINE,
                t_end,
                initial=parabolic_drop(g, HEADLINE),
                times=[t_end],
                mesh=osmofilm.MeshSettings(**pol.as_dict()),
            )
            wall = time.perf_counter() - t0
            rows.append((int(ds.attrs["solver_neq"]), wall / int(ds.attrs["stats_steps"])))
        return rows

    benchmark.pedantic(run, rounds=1, iterations=1)
    neq, per_step = np.array(rows).T
    slope = float(np.polyfit(np.log(neq), np.log(per_step), 1)[0])
    info = {
        "neq": neq.tolist(),
        "cost_per_step_ms": (1e3 * per_step).tolist(),
        "log_log_slope": slope,
    }
    benchmark.extra_info.update(info)
    _report("scaling", info)


@pytest.mark.parametrize("backend", BACKENDS)
def test_peak_memory_of_headline_run(benchmark, backend):
    # VmHWM of the child, not getrusage's ru_maxrss: Linux carries ru_maxrss over
    # fork and execve, so a child of this (large) pytest process would report the
    # parent's peak.
    code = (
        f"import osmofilm; "
        f"osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6), {T_HEADLINE}, "
        f"solver=osmofilm.SolverSettings(residual={backend!r})); "
        f"print([l for l in open('/proc/self/status') if l.startswith('VmHWM')][0])"
    )
    out = benchmark.pedantic(
        subprocess.run,
        args=([sys.executable, "-c", code],),
        kwargs=dict(capture_output=True, text=True, check=True),
        rounds=1,
        iterations=1,
    )
    rss_mb = int(out.stdout.split()[-2]) / 1024  # "VmHWM:  123456 kB"
    benchmark.extra_info.update(peak_rss_mb=rss_mb, backend=backend)
    _report(f"memory_{backend}", {"peak_rss_mb": rss_mb, "t_end": T_HEADLINE, "residual": backend})


def _front_at(ds, t):
    obs = osmofilm.observables(ds.sel(time=[t], method="nearest"))
    return float(obs.front_position[0]), float(obs.h_max[0]), float(obs.ridge_height[0])


def test_moving_mesh_against_regridding(benchmark):
    """The headline run 0 -> 4e7 and the arrest run with mesh='moving' against
    mesh='regrid', same grid layout, tolerances and residual, in this one process."""
    backend = BACKENDS[-1]
    check_times = [1e7, 2e7, 4e7] if not QUICK else [T_HEADLINE]
    times = np.union1d(osmofilm.default_times(T_HEADLINE), check_times)
    runs, walls = {}, {}
    for mesh in ("regrid", "moving"):
        t0 = time.perf_counter()
        if mesh == "moving":
            runs[mesh] = benchmark.pedantic(
                lambda: osmofilm.simulate(
                    HEADLINE,
                    T_HEADLINE,
                    times=times,
                    mesh="moving",
                    solver=osmofilm.SolverSettings(residual=backend),
                ),
                rounds=1,
                iterations=1,
            )
        else:
            runs[mesh] = osmofilm.simulate(
                HEADLINE,
                T_HEADLINE,
                times=times,
                mesh="regrid",
                solver=osmofilm.SolverSettings(residual=backend),
            )
        walls[mesh] = time.perf_counter() - t0
    info = {"t_end": T_HEADLINE, "residual": backend}
    for mesh, ds in runs.items():
        info[f"{mesh}_steps"] = int(ds.attrs["stats_steps"])
        info[f"{mesh}_wall_s"] = walls[mesh]
    info["step_ratio"] = info["regrid_steps"] / info["moving_steps"]
    info["wall_ratio"] = walls["regrid"] / walls["moving"]
    for t in check_times:
        regrid, moving = _front_at(runs["regrid"], t), _front_at(runs["moving"], t)
        for k, name in enumerate(("front", "h_max", "ridge")):
            info[f"{name}_rel_diff_{t:g}"] = moving[k] / regrid[k] - 1.0
    # Arrest (s = 1e4, g = 1.3e-6): moving mesh to 1e9; regridding to 4e8 only (its
    # benchmark above), both compared at 4e8.
    t_arrest = 2e6 if QUICK else 4e8
    t0 = time.perf_counter()
    arrest_moving = osmofilm.simulate(
        ARREST,
        2.5 * t_arrest,
        times=[1e6, t_arrest, 2.5 * t_arrest],
        mesh="moving",
        solver=osmofilm.SolverSettings(residual=backend),
    )
    info["arrest_moving_wall_s_to_%g" % (2.5 * t_arrest)] = time.perf_counter() - t0
    info["arrest_moving_steps"] = int(arrest_moving.attrs["stats_steps"])
    t0 = time.perf_counter()
    arrest_regrid = osmofilm.simulate(
        ARREST, t_arrest, times=[1e6, t_arrest], solver=osmofilm.SolverSettings(residual=backend)
    )
    info["arrest_regrid_wall_s_to_%g" % t_arrest] = time.perf_counter() - t0
    info["arrest_regrid_steps"] = int(arrest_regrid.attrs["stats_steps"])
    info["arrest_front_rel_diff_%g" % t_arrest] = (
        _front_at(arrest_moving, t_arrest)[0] / _front_at(arrest_regrid, t_arrest)[0] - 1.0
    )
    benchmark.extra_info.update(info)
    _report("moving_mesh", info)
    assert abs(info[f"front_rel_diff_{check_times[-1]:g}"]) < 1e-2


def test_moving_mesh_geometry_cost(benchmark):
    """The cells and node velocities of the moving mesh at a new time (800 nodes)."""
    from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh

    mesh = MovingMesh(BandMapping(behind_spacing=16.0), BandMotion(0.0, 400.0, 1e-5, 1e-5, 1.0))
    times = iter(np.linspace(1.0, 2.0, 10**7))
    benchmark(lambda: mesh.at(next(times)))
    if benchmark.stats is None:  # --benchmark-disable (the smoke test): ran once, no timing
        return
    info = {"nodes": mesh.cells + 1, "us_per_new_time": 1e6 * benchmark.stats.stats.min}
    benchmark.extra_info.update(info)
    _report("mesh_geometry", info)


def test_radial_run_against_planar(benchmark):
    """The headline case (s = 1e4, g = 5.3e-6, 0 -> 4e7) as a round colony against the
    planar film, both on the moving mesh with the same layout, tolerances and residual,
    in this one process: cost per step, steps, and the fronts (not expected equal: a
    round colony is slower, benchmarks/studies/results/radial_spreading.jsonl)."""
    backend = BACKENDS[-1]
    runs, walls = {}, {}
    for geometry in ("planar", "radial"):  # compile (or load) both kernels before timing
        osmofilm.simulate(HEADLINE, 10.0, domain=osmofilm.Domain(2000.0, geometry), mesh="moving")
    for geometry in ("planar", "radial"):

        def run(geometry=geometry):
            return osmofilm.simulate(
                HEADLINE,
                T_HEADLINE,
                times=[T_HEADLINE / 4, T_HEADLINE],
                domain=osmofilm.Domain(2000.0, geometry),
                mesh="moving",
                solver=osmofilm.SolverSettings(residual=backend),
            )

        t0 = time.perf_counter()
        runs[geometry] = (
            benchmark.pedantic(run, rounds=1, iterations=1) if geometry == "radial" else run()
        )
        walls[geometry] = time.perf_counter() - t0
    info = {"t_end": T_HEADLINE, "residual": backend}
    for geometry, ds in runs.items():
        steps = int(ds.attrs["stats_steps"])
        info.update(
            {
                f"{geometry}_steps": steps,
                f"{geometry}_wall_s": walls[geometry],
                f"{geometry}_ms_per_step": 1e3 * walls[geometry] / steps,
                f"{geometry}_residuals_per_step": int(ds.attrs["stats_residual_evaluations"])
                / steps,
                f"{geometry}_neq": int(ds.attrs["solver_neq"]),
                f"{geometry}_front": float(
                    osmofilm.observables(ds.isel(time=[-1])).front_position[0]
                ),
            }
        )
    info["step_ratio_radial_over_planar"] = info["radial_steps"] / info["planar_steps"]
    info["cost_per_step_ratio_radial_over_planar"] = (
        info["radial_ms_per_step"] / info["planar_ms_per_step"]
    )
    info["wall_ratio_radial_over_planar"] = walls["radial"] / walls["planar"]
    benchmark.extra_info.update(info)
    _report("radial_vs_planar", info)
    assert runs["radial"].attrs["grid_geometry"] == "radial"
    assert runs["radial"].attrs["status"] == "completed"


#: Regridding at the band layout of osmofilm 0.2 (the default until the moving mesh).
REGRID_0_2 = osmofilm.MeshSettings(
    "regrid", fine_spacing=0.25, max_spacing=4.0, growth=1.05, behind_spacing=16.0
)
#: The tolerances of osmofilm 0.2 (one atol of 1e-8, on xi too).
ATOL_0_2 = {"atol": 1e-8, "atol_substrate": 1e-8}
#: Converged fronts of the headline case (L) at 1e7, 2e7, 4e7: Richardson from the whole
#: mapping refined three times (benchmarks/convergence/default_spacing.py analyse).
CONVERGED_FRONTS = {1e7: 299.100, 2e7: 493.496, 4e7: 881.013}
#: Converged arrested front of s = 1e4, g = 1.3e-6 (L; benchmarks/studies/arrest_by_layout.py).
CONVERGED_ARREST = 380.733


def test_default_mesh_against_regridding_at_0_2_spacing(benchmark):
    """The headline run 0 -> 4e7 with the defaults (the moving mesh for this active
    film, fine spacing 0.125, atol 1e-6) against 0.2's defaults (regridding at fine
    spacing 0.25, atol 1e-8) and against regridding at the new layout and tolerances
    (the cost per step at the same band), one residual, in this one process: wall
    time, steps by phase, cost per step and node, and each one's front error against
    the converged fronts."""
    backend = BACKENDS[-1]
    check = [1e7, 2e7, 4e7] if not QUICK else [T_HEADLINE]
    times = np.union1d(osmofilm.default_times(T_HEADLINE), check)
    phases = [1e6, 1e7, 4e7] if not QUICK else [1e6, T_HEADLINE]
    osmofilm.simulate(HEADLINE, 10.0, solver=osmofilm.SolverSettings(residual=backend))  # warm
    info = {"t_end": T_HEADLINE, "residual": backend}
    cases = (
        ("regrid_0_2", REGRID_0_2, ATOL_0_2),
        ("default", osmofilm.MeshSettings(), {}),
        ("regrid_same_layout", osmofilm.MeshSettings("regrid"), {}),
    )
    for name, mesh, tolerances in cases:
        log = []

        def run(mesh=mesh, log=log, tolerances=tolerances):
            log.clear()
            return osmofilm.simulate(
                HEADLINE,
                T_HEADLINE,
                times=np.union1d(times, phases),
                mesh=mesh,
                solver=osmofilm.SolverSettings(residual=backend, **tolerances),
                trackers=[ProgressTracker(lambda t, te, s: log.append((t, s)))],
            )

        t0 = time.perf_counter()
        if name == "default":
            ds = benchmark.pedantic(run, rounds=1, iterations=1)
        else:
            ds = run()
        wall = time.perf_counter() - t0
        steps = int(ds.attrs["stats_steps"])
        nodes = int(ds.attrs["solver_neq"]) // 5
        info[f"{name}_strategy"] = osmofilm.RunConfig.from_dataset(ds).mesh.strategy
        info[f"{name}_wall_s"] = wall
        info[f"{name}_steps"] = steps
        info[f"{name}_nodes"] = nodes
        info[f"{name}_ms_per_step"] = 1e3 * wall / steps
        info[f"{name}_us_per_step_and_node"] = 1e6 * wall / steps / nodes
        before = 0
        for t_phase in phases:
            at = max(s for t, s in log if t <= t_phase * (1 + 1e-9))
            info[f"{name}_steps_to_{t_phase:g}"] = at - before
            before = at
        for t in check:
            if t in CONVERGED_FRONTS:
                info[f"{name}_front_error_{t:g}"] = _front_at(ds, t)[0] / CONVERGED_FRONTS[t] - 1
    info["wall_ratio"] = info["regrid_0_2_wall_s"] / info["default_wall_s"]
    info["step_ratio"] = info["regrid_0_2_steps"] / info["default_steps"]
    info["cost_per_step_ratio"] = info["default_ms_per_step"] / info["regrid_0_2_ms_per_step"]
    for unit in ("ms_per_step", "us_per_step_and_node"):
        info[f"{unit}_ratio_same_layout"] = (
            info[f"default_{unit}"] / info[f"regrid_same_layout_{unit}"]
        )
    benchmark.extra_info.update(info)
    _report("default_mesh", info)
    assert info["default_strategy"] == "moving" and info["regrid_0_2_strategy"] == "regrid"


def test_default_mesh_on_passive_drops(benchmark):
    """Passive drops (s = 1e2, 0 -> 1e6, planar and radial) with the defaults ('auto'
    regrids them at 0.2's layout for passive drops, atol 1e-6) against 0.2's defaults
    (the same layout, atol 1e-8): the switch of the default must not make them slower.
    The timed item is the default planar drop (three rounds); the others are the best
    of three beside it."""
    backend = BACKENDS[-1]
    t_end = 1e5 if QUICK else 1e6
    params = osmofilm.Parameters(softness=1e2)
    info = {"t_end": t_end, "residual": backend}
    for geometry, length in (("planar", 2000.0), ("radial", 1000.0)):
        domain = osmofilm.Domain(length, geometry)
        osmofilm.simulate(
            params, 10.0, domain=domain, solver=osmofilm.SolverSettings(residual=backend)
        )
        cases = (("regrid_0_2", REGRID_0_2, ATOL_0_2), ("default", osmofilm.MeshSettings(), {}))
        for name, mesh, tolerances in cases:

            def run(mesh=mesh, domain=domain, tolerances=tolerances):
                return osmofilm.simulate(
                    params,
                    t_end,
                    domain=domain,
                    mesh=mesh,
                    solver=osmofilm.SolverSettings(residual=backend, **tolerances),
                )

            key = f"{geometry}_{name}"
            walls = []
            if key == "planar_default":  # the timed item, three rounds
                ds = benchmark.pedantic(recording(run, walls), rounds=3, iterations=1)
            else:
                for _ in range(3):  # the best of three: these runs take a fraction of a second
                    ds = recording(run, walls)()
            info[f"{key}_strategy"] = osmofilm.RunConfig.from_dataset(ds).mesh.strategy
            info[f"{key}_wall_s"] = min(walls)
            info[f"{key}_steps"] = int(ds.attrs["stats_steps"])
            info[f"{key}_nodes"] = int(ds.attrs["solver_neq"]) // 5
            obs = osmofilm.observables(ds)
            info[f"{key}_front"] = float(obs.front_position[-1])
            info[f"{key}_fine_spacing"] = osmofilm.RunConfig.from_dataset(ds).mesh.fine_spacing
        info[f"{geometry}_wall_ratio_default_over_0_2"] = (
            info[f"{geometry}_default_wall_s"] / info[f"{geometry}_regrid_0_2_wall_s"]
        )
    benchmark.extra_info.update(info)
    _report("default_mesh_passive", info)
    assert info["planar_default_strategy"] == "regrid"


def test_default_mesh_on_the_arrest_run(benchmark):
    """The arrest run (s = 1e4, g = 1.3e-6, 0 -> 1e9) with the defaults against 0.2's
    defaults (regridding at fine spacing 0.25, atol 1e-8), in this one process: steps
    (issue 21's target: at most 3 000), wall time and the last front against the
    converged arrested front."""
    backend = BACKENDS[-1]
    t_end = 2e6 if QUICK else 1e9
    info = {"t_end": t_end, "residual": backend, "converged_front": CONVERGED_ARREST}
    cases = (("regrid_0_2", REGRID_0_2, ATOL_0_2), ("default", osmofilm.MeshSettings(), {}))
    for name, mesh, tolerances in cases:

        def run(mesh=mesh, tolerances=tolerances):
            return osmofilm.simulate(
                ARREST,
                t_end,
                mesh=mesh,
                solver=osmofilm.SolverSettings(residual=backend, **tolerances),
            )

        t0 = time.perf_counter()
        ds = benchmark.pedantic(run, rounds=1, iterations=1) if name == "default" else run()
        info[f"{name}_wall_s"] = time.perf_counter() - t0
        info[f"{name}_steps"] = int(ds.attrs["stats_steps"])
        info[f"{name}_strategy"] = osmofilm.RunConfig.from_dataset(ds).mesh.strategy
        front = float(osmofilm.observables(ds).front_position[-1])
        info[f"{name}_front"] = front
        info[f"{name}_front_error"] = front / CONVERGED_ARREST - 1
    info["wall_ratio"] = info["regrid_0_2_wall_s"] / info["default_wall_s"]
    info["step_ratio"] = info["regrid_0_2_steps"] / info["default_steps"]
    benchmark.extra_info.update(info)
    _report("default_mesh_arrest", info)
    assert info["default_strategy"] == "moving"
