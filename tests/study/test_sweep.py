"""Parameter sweeps (osmofilm.study.sweeps): store layout, isolated failures, timeouts,
killed workers and sweeps resumed without redoing points, locks, dask."""

import os
import signal
import subprocess
import sys
import textwrap
import time
import types
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm import Parameters, default_times, load
from osmofilm.io.results import WriteWarning
from osmofilm.study.sweeps import SweepSettings, point_name, sweep

QUICK = SweepSettings(
    t_end=2e5,
    config=osmofilm.RunConfig(
        domain=osmofilm.Domain(300.0),
        mesh=osmofilm.MeshSettings(fine_spacing=0.5),
        output=osmofilm.OutputSettings(count=10),
        stop=osmofilm.StopRules(when_arrested=True),
    ),
)


def _fake_point(params_dict, settings_dict, path):
    """A stand-in for a simulation: instant, records that it ran, fails for s = 13."""
    from osmofilm import Parameters
    from osmofilm.io.results import save
    from osmofilm.study.sweeps import SweepSettings
    from osmofilm.study.sweeps.point import failure_record

    marks = Path(path).parent / "ran.log"
    with open(marks, "a") as fh:
        fh.write(f"{params_dict['softness']}\n")
    if params_dict["softness"] == 13.0:
        raise RuntimeError("forced failure")
    if params_dict["softness"] == 17.0:
        time.sleep(30)
    flag = Path(path).parent / "killed-once"
    if params_dict["softness"] == 19.0 and not flag.exists():
        flag.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    ds = failure_record(
        Parameters(**params_dict), SweepSettings.from_dict(settings_dict), "completed", ""
    )
    ds.attrs["regime"] = "spreading"
    ds.attrs["speed"] = params_dict["softness"] * 1e-6
    save(ds, path)


def _ran(store):
    log = Path(store) / "ran.log"
    return sorted(float(v) for v in log.read_text().split()) if log.exists() else []


def test_real_sweep_layout(tmp_path):
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        softness=[1.0, 1e4],
        growth_rate=[5.3e-6],
    )
    assert ds.speed.dims == ("softness", "growth_rate")
    assert ds.front_position.dims == ("softness", "growth_rate", "sample_time")
    assert ds.final_h.dims == ("softness", "growth_rate", "profile_x")
    assert set(ds.status.values.ravel()) == {"completed"}
    assert np.all(np.isfinite(ds.front_position.isel(sample_time=-1).values))
    # The value at the end of each run is kept, also for runs that stop early.
    np.testing.assert_array_equal(
        ds.final_front_position.values, ds.front_position.isel(sample_time=-1).values
    )
    # The more rigid substrate spreads further.
    r = ds.front_position.isel(sample_time=-1, growth_rate=0).values
    assert r[0] > r[1]
    back = load(tmp_path / "sweep.nc")
    assert back.attrs["swept"] == "softness growth_rate"
    # CF-valid units in the combined file and in every point file.
    import netCDF4

    from helpers import OLD_UNITS

    cf_units = pytest.importorskip("cf_units")
    for path in [tmp_path / "sweep.nc", *tmp_path.glob("point-*.nc")]:
        with netCDF4.Dataset(path) as nc:
            for name, var in nc.variables.items():
                if "units" in var.ncattrs():
                    units = var.getncattr("units")
                    assert units not in OLD_UNITS, (path.name, name, units)
                    cf_units.Unit(units)
    point = load(next(tmp_path.glob("point-*.nc")))
    assert point.attrs["version_osmofilm"] and point.attrs["residual_backend"]
    assert back.growth_rate.attrs["scale"].startswith("1/T")


def test_failing_point_is_isolated_and_resume_skips_finished(tmp_path):
    axes = {"softness": [11.0, 12.0, 13.0, 14.0]}
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        **axes,
    )
    assert list(ds.status.values) == ["completed", "completed", "crashed", "completed"]
    assert "exited with code" in str(ds.error.values[2])
    assert ds.speed.values[3] == pytest.approx(14e-6)
    assert _ran(tmp_path) == [11.0, 12.0, 13.0, 14.0]
    # Again: nothing reruns (the failure is recorded, not retried) ...
    sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        **axes,
    )
    assert _ran(tmp_path) == [11.0, 12.0, 13.0, 14.0]
    # ... unless asked to retry failures; a new axis value runs only the new point.
    sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        retry_failed=True,
        softness=[11.0, 12.0, 13.0, 14.0, 15.0],
    )
    assert _ran(tmp_path) == [11.0, 12.0, 13.0, 13.0, 14.0, 15.0]


def test_point_over_time_limit_is_recorded_and_rerun(tmp_path):
    kwargs = dict(store=tmp_path, settings=QUICK, progress=False, _point_runner=_fake_point)
    ds = sweep(Parameters(), time_limit=0.5, softness=[11.0, 17.0], **kwargs)
    assert list(ds.status.values) == ["completed", "timeout"]
    assert "time limit of 0.5 s" in str(ds.error.values[1])
    # A passing cause: a plain rerun runs it again (here with a longer limit).
    ds = sweep(Parameters(), time_limit=0.75, softness=[11.0, 17.0], **kwargs)
    assert _ran(tmp_path) == [11.0, 17.0, 17.0] and "0.75 s" in str(ds.error.values[1])


def test_killed_worker_is_recorded_and_rerun_on_restart(tmp_path):
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[11.0, 19.0],
    )
    assert list(ds.status.values) == ["completed", "killed"]
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[11.0, 19.0],
    )
    assert list(ds.status.values) == ["completed", "completed"]
    assert _ran(tmp_path) == [11.0, 19.0, 19.0]


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc to find the workers")
def test_killed_sweep_resumes_without_redoing_points(tmp_path):
    script = tmp_path / "run_sweep.py"
    script.write_text(
        textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from test_sweep import _fake_point, QUICK
        import test_sweep
        from osmofilm import Parameters
        from osmofilm.study.sweeps import sweep

        def slow_point(p, s, path):
            time.sleep(0.5 if p["softness"] < 3 else 60)
            _fake_point(p, s, path)

        sweep(Parameters(), store={str(tmp_path)!r}, settings=QUICK, workers=2, progress=False,
              _point_runner=slow_point, softness=[1.0, 2.0, 3.0, 4.0])
    """)
    )
    proc = subprocess.Popen([sys.executable, str(script)], start_new_session=True)
    done = [tmp_path / point_name(Parameters(softness=s), QUICK) for s in (1.0, 2.0)]
    deadline = time.monotonic() + 60
    while not all(p.exists() for p in done) and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)  # points 3 and 4 are now running
    workers = _children(proc.pid)
    assert len(workers) == 2
    os.kill(proc.pid, signal.SIGKILL)  # the parent alone, as an out-of-memory killer would
    proc.wait()
    # Its workers end with it: nothing computes behind the lock it freed.
    deadline = time.monotonic() + 10
    while any(_running(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(_running(pid) for pid in workers)
    assert _ran(tmp_path) == [1.0, 2.0]
    assert not any(
        (tmp_path / point_name(Parameters(softness=s), QUICK)).exists() for s in (3.0, 4.0)
    )
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[1.0, 2.0, 3.0, 4.0],
    )
    assert _ran(tmp_path) == [1.0, 2.0, 3.0, 4.0]  # only the unfinished two ran again
    assert list(ds.status.values) == ["completed"] * 4


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (from /proc)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def _running(pid: int) -> bool:
    """Whether ``pid`` exists and is no zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _full_store(monkeypatch, store, only_workers):
    """Writes into ``store`` fail as on a full disk (what netCDF raises for it), while the
    file ``store/full`` exists; ``only_workers``: in the workers only (their point
    files), the sweep's own records still fit."""
    real = xr.Dataset.to_netcdf
    parent = os.getpid()

    def to_netcdf(self, path=None, *args, **kwargs):
        inside = path is not None and Path(path).parent == Path(store)
        if (
            inside
            and (Path(store) / "full").exists()
            and not (only_workers and os.getpid() == parent)
        ):
            raise RuntimeError("NetCDF: HDF error")
        return real(self, path, *args, **kwargs)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", to_netcdf)  # forked workers inherit it


@pytest.mark.parametrize("only_workers", [True, False], ids=["point-files", "whole-store"])
def test_a_full_store_records_the_cause_and_a_rerun_redoes_the_points(
    tmp_path, monkeypatch, only_workers
):
    monkeypatch.chdir(tmp_path)
    store = tmp_path / "store"
    store.mkdir()
    (store / "full").touch()
    _full_store(monkeypatch, store, only_workers)
    kwargs = dict(store=store, settings=QUICK, progress=False, _point_runner=_fake_point)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        ds = sweep(Parameters(), softness=[11.0, 12.0], **kwargs)
    said = " | ".join(str(w.message) for w in seen if w.category is WriteWarning)
    assert list(ds.status.values) == ["write_failed"] * 2
    assert all("NetCDF: HDF error" in str(e) for e in ds.error.values)
    if only_workers:  # their records are in the store, nothing else to say
        assert ds.encoding["source"] == str(store / "sweep.nc") and said == ""
    else:  # nothing fits in the store: the combined result went to a rescue copy
        rescued = tmp_path / "osmofilm-rescued-sweep.nc"
        assert ds.encoding["source"] == str(rescued)
        assert str(rescued) in said and "2 point record(s) could not be written" in said
        assert load(rescued).status.values.tolist() == ["write_failed"] * 2
    (store / "full").unlink()  # space freed: a plain rerun runs both again
    ds = sweep(Parameters(), softness=[11.0, 12.0], **kwargs)
    assert list(ds.status.values) == ["completed"] * 2
    assert _ran(store) == [11.0, 11.0, 12.0, 12.0]
    assert not [p.name for p in store.iterdir() if p.name.endswith(".tmp")]


def test_a_dask_point_whose_worker_died_is_rerun_and_an_error_is_not(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    import osmofilm.study.sweeps.driver as driver

    def cluster(client, target, jobs, ended):
        worker = types.SimpleNamespace(address="tcp://10.0.0.7:40000")
        for key, (params, _) in jobs:
            if params.softness == 11.0:
                ended(key, None, distributed.KilledWorker("run_point-1", worker, 3))
            else:
                ended(key, None, RuntimeError("a bug"))

    monkeypatch.setattr(driver, "run_on_cluster", cluster)
    kwargs = dict(store=tmp_path, settings=QUICK, progress=False)
    ds = sweep(Parameters(), client="tcp://nowhere:8786", softness=[11.0, 12.0], **kwargs)
    assert list(ds.status.values) == ["worker_died", "crashed"]
    assert "KilledWorker" in str(ds.error.values[0]) and "a bug" in str(ds.error.values[1])
    ds = sweep(Parameters(), _point_runner=_fake_point, softness=[11.0, 12.0], **kwargs)
    assert _ran(tmp_path) == [11.0]  # the dead worker's point only
    assert list(ds.status.values) == ["completed", "crashed"]


def test_a_crashed_worker_records_its_exception(tmp_path):
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[13.0],
    )
    assert list(ds.status.values) == ["crashed"]
    assert "RuntimeError: forced failure" in str(ds.error.values[0])


@pytest.mark.parametrize(
    "axes, match",
    [
        ({"sofness": [1.0]}, "did you mean 'softness'"),
        ({"softness": []}, "non-empty"),
        ({"softness": [1.0, np.nan]}, "finite"),
        ({"phi_eq": [0.5, 1.2]}, "phi_eq"),
        ({}, "at least one axis"),
    ],
)
def test_bad_sweeps_are_rejected_before_running(tmp_path, axes, match):
    with pytest.raises(ValueError, match=match):
        sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False, **axes)
    assert not (tmp_path / "ran.log").exists()


def test_sweep_on_a_dask_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        ds = sweep(
            Parameters(),
            store=tmp_path,
            settings=QUICK,
            progress=False,
            client=client,
            softness=[1.0, 1e4],
            growth_rate=[5.3e-6],
        )
    assert list(ds.status.values.ravel()) == ["completed", "completed"]
    assert len(list(tmp_path.glob("point-*.nc"))) == 2
    # The same store resumes locally: nothing is run again.
    again = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[1.0, 1e4],
        growth_rate=[5.3e-6],
    )
    assert _ran(tmp_path) == []
    np.testing.assert_array_equal(again.speed.values, ds.speed.values)


# -- the store: keys, versions, lock ---------------------------------------------------
def test_point_key_covers_everything_that_changes_results(monkeypatch):
    import osmofilm
    from osmofilm import SolverSettings
    from osmofilm.study.sweeps import point_key

    p = Parameters()
    base = point_name(p, QUICK)
    changes = [
        dict(solver=SolverSettings(residual="numpy")),
        dict(solver=SolverSettings(jacobian="sparse")),
        dict(mesh=osmofilm.MeshSettings(fine_spacing=0.5, band=20.0)),
        dict(mesh=osmofilm.MeshSettings("moving")),
        dict(domain=osmofilm.Domain(400.0)),
        dict(initial=osmofilm.InitialDrop(25.0)),
        dict(stop=osmofilm.StopRules(when_arrested=False)),
        dict(output=osmofilm.OutputSettings(count=9)),
    ]
    variants = [SweepSettings(QUICK.t_end, QUICK.config.replace(**c)) for c in changes]
    variants.append(SweepSettings(2 * QUICK.t_end, QUICK.config))
    names = {point_name(p, s) for s in variants}
    assert base not in names and len(names) == len(variants)
    assert point_name(p.replace(tension_ratio=0.2), QUICK) != base
    key = point_key(p, QUICK)
    assert key["settings"]["residual_backend"] in ("numpy", "numba")
    assert key["settings"]["config"]["mesh"]["fine_spacing"] == QUICK.config.mesh.fine_spacing
    # The backend 'auto' resolves to is part of the key: a store never mixes numba and
    # numpy points.
    from osmofilm.solve import kernels

    monkeypatch.setattr(kernels, "numba_available", lambda: False)
    assert point_key(p, QUICK)["settings"]["residual_backend"] == "numpy"
    numpy_name = point_name(p, QUICK)
    monkeypatch.setattr(osmofilm.version, "__version__", "999.0")
    assert point_name(p, QUICK) != numpy_name


def test_settings_carry_solver_and_regrid_to_simulate(monkeypatch):
    import osmofilm.run.driver
    from osmofilm import SolverSettings
    from osmofilm.solve.regrid import RegridPolicy
    from osmofilm.study.sweeps import run_point

    seen = {}
    real = osmofilm.run.driver.simulate

    def spy(*args, **kwargs):
        seen.update(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(osmofilm.study.sweeps.point, "simulate", spy)
    solver = SolverSettings(rtol=1e-5, atol=1e-8, residual="numpy", jacobian="sparse")
    policy = RegridPolicy(fine_spacing=0.5, band=12.0)
    settings = SweepSettings(
        t_end=1e3,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(300.0),
            mesh=osmofilm.MeshSettings(**policy.as_dict()),
            solver=solver,
            output=osmofilm.OutputSettings(count=4),
            stop=osmofilm.StopRules(when_arrested=True),
        ),
    )
    out = run_point(Parameters(softness=1e4, growth_rate=5.3e-6), settings)
    assert out.attrs["status"] == "completed", out.attrs["error"]
    assert seen["config"] == settings.run_config()
    assert seen["config"].solver == solver and seen["config"].mesh.layout() == policy
    assert out.attrs["residual_backend"] == "numpy"
    stored = osmofilm.RunConfig.from_attrs(out.attrs)
    assert stored.solver.jacobian == "sparse" and stored.mesh.band == 12.0
    # Versions of what ran are recorded in the point.
    import numpy

    assert out.attrs["version_numpy"] == numpy.__version__
    assert out.attrs["version_osmofilm"] and out.attrs["version_scikit_sundae"]
    assert "version_numba" not in out.attrs  # numba did not run this point
    # Settings survive the trip to a worker (as_dict -> from_dict).
    assert SweepSettings.from_dict(settings.as_dict()) == settings


def test_a_store_in_use_is_locked(tmp_path):
    from filelock import FileLock

    with FileLock(str(tmp_path / ".lock")):
        with pytest.raises(ValueError, match="in use by another sweep"):
            sweep(
                Parameters(),
                store=tmp_path,
                settings=QUICK,
                progress=False,
                _point_runner=_fake_point,
                softness=[11.0],
            )
    assert _ran(tmp_path) == []
    sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[11.0],
    )  # released: runs
    assert _ran(tmp_path) == [11.0]


# -- progress ------------------------------------------------------------------------
def test_progress_shows_done_running_failed_and_eta():
    import io

    from osmofilm.study.sweeps.progress import Progress

    log = io.StringIO()
    bar = Progress(total=6, workers=2, stream=log)
    bar.show(0, 2, 0, pending=4, running_elapsed=[1.0, 1.0])
    assert "0/6 done, 2 running, 0 failed, ETA ?" in log.getvalue()
    bar.finished(10.0)
    bar.finished(20.0)
    # mean 15 s: 3 pending points and one running for 5 s, over 2 workers.
    assert bar.eta(3, [5.0]) == pytest.approx((3 * 15 + 10) / 2)
    bar.show(2, 1, 1, pending=3, running_elapsed=[5.0])
    assert "2/6 done, 1 running, 1 failed, ETA 00:27" in log.getvalue()

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    term = Terminal()
    bar = Progress(total=3, workers=1, stream=term)
    bar.finished(65.0)
    bar.show(1, 1, 0, pending=1, running_elapsed=[5.0])
    bar.show(3, 0, 0)
    text = term.getvalue()
    assert "1/3 done, 1 running, 0 failed, ETA 02:05" in text and "3/3 done" in text


def test_sweep_reports_progress_lines(tmp_path, capsys, monkeypatch):
    sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=True,
        _point_runner=_fake_point,
        softness=[11.0, 12.0],
    )
    err = capsys.readouterr().err
    assert "sweep: 2/2 done, 0 running, 0 failed" in err and "ETA" in err


def _interrupted_point(params_dict, settings_dict, path):
    """A worker whose simulation is interrupted (as by SimulationInterrupted)."""
    import sys

    module = sys.modules["osmofilm.study.sweeps.point"]

    def interrupted(params, settings):
        raise KeyboardInterrupt

    module.run_point = interrupted
    module.worker(params_dict, settings_dict, path)


def test_an_interrupted_worker_is_rerun_on_restart(tmp_path):
    ds = sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_interrupted_point,
        softness=[11.0],
    )
    assert list(ds.status.values) == ["interrupted"]
    sweep(
        Parameters(),
        store=tmp_path,
        settings=QUICK,
        progress=False,
        _point_runner=_fake_point,
        softness=[11.0],
    )
    assert _ran(tmp_path) == [11.0]


# -- early stops and combining ---------------------------------------------------------
def test_a_point_that_stops_early_is_recorded_at_its_stop(tmp_path):
    # A domain just wider than the drop plus the stop distance: the front reaches
    # the end between two output times, long before t_end.
    settings = SweepSettings(
        t_end=4e6,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(120.0),
            mesh=osmofilm.MeshSettings(fine_spacing=0.5),
            output=osmofilm.OutputSettings(count=10),
            stop=osmofilm.StopRules(when_arrested=True),
        ),
    )
    ds = sweep(
        Parameters(growth_rate=5.3e-6),
        store=tmp_path,
        settings=settings,
        progress=False,
        softness=[1.0, 1e4],
    )
    assert list(ds.status.values) == ["front_reached_end"] * 2
    assert list(ds.regime.values) == ["spreading"] * 2
    t = ds.sample_time.values
    for k, s in enumerate([1.0, 1e4]):
        t_final = float(ds.t_final[k])
        assert 0 < t_final < settings.t_end
        r = ds.front_position.values[k]
        # Samples after the stop are missing, those before it are kept ...
        assert np.all(np.isnan(r[t > t_final])) and np.all(np.isfinite(r[t <= t_final]))
        # ... and the stop itself, between output times, only in final_*.
        point = load(tmp_path / point_name(Parameters(softness=s, growth_rate=5.3e-6), settings))
        assert float(point.sample_time[-1]) == t_final and t_final not in t
        assert float(ds.final_front_position[k]) == float(point.front_position[-1])
        assert float(ds.final_front_position[k]) > np.nanmax(r)
        # (the stop rule reads the front on the computational grid, this one is on
        # the output grid: equal to the interpolation error)
        assert float(ds.final_front_position[k]) >= settings.length - 50.0 - 1e-2
    # Stopped points are finished points: a restart runs nothing.
    sweep(
        Parameters(growth_rate=5.3e-6),
        store=tmp_path,
        settings=settings,
        progress=False,
        _point_runner=_fake_point,
        softness=[1.0, 1e4],
    )
    assert _ran(tmp_path) == []


def test_combine_fills_points_without_data_and_keeps_the_others_attrs():
    from osmofilm.study.sweeps.combine import combine
    from osmofilm.study.sweeps.point import failure_record

    settings = SweepSettings(
        t_end=1e3,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(10.0),
            output=osmofilm.OutputSettings(count=4),
            stop=osmofilm.StopRules(when_arrested=True),
        ),
    )
    t = default_times(1e3, 4)
    ran = xr.Dataset(
        {
            "front_position": ("sample_time", 50.0 + t[:3], {"units": "L", "long_name": "r"}),
            "final_h": ("profile_x", np.ones(11), {"units": "h_a"}),
        },
        coords={"sample_time": t[:3], "profile_x": np.linspace(0, 10, 11)},
        attrs={"regime": "arrested", "status": "arrested", "speed": 0.0, "t_final": t[2]},
    )
    failed = failure_record(Parameters(), settings, "crashed", "boom")
    sw = combine(
        {"softness": np.array([3.0, 1.0]), "phi_eq": np.array([0.5])},
        [failed, ran],
        settings,
        Parameters(),
    )
    assert sw.front_position.dims == ("softness", "phi_eq", "sample_time")
    assert sw.softness.values.tolist() == [3.0, 1.0]  # the order given, not sorted
    expected = np.where(np.arange(t.size) < 3, 50.0 + t, np.nan)
    np.testing.assert_array_equal(sw.front_position.values[1, 0], expected)
    assert np.all(np.isnan(sw.front_position.values[0])) and np.all(np.isnan(sw.final_h[0]))
    assert sw.front_position.attrs["units"] == "L" and sw.final_h.attrs["units"] == "h_a"
    assert sw.final_front_position.attrs["long_name"] == "r at the end of the run"
    assert sw.status.values[:, 0].tolist() == ["crashed", "arrested"]
    assert sw.error.values[0, 0] == "boom" and sw.speed.values[1, 0] == 0.0
