import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from osmofilm import Parameters, load
from osmofilm.sweep import SweepSettings, point_name, sweep

QUICK = SweepSettings(t_end=2e5, length=300.0, fine_spacing=0.5, outputs=10)


def _fake_point(params_dict, settings_dict, path):
    """A stand-in for a simulation: instant, records that it ran, fails for s = 13."""
    from osmofilm import Parameters
    from osmofilm.sweep import SweepSettings, _failure_record
    from osmofilm.results import save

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
    ds = _failure_record(Parameters(**params_dict), SweepSettings(**settings_dict), "completed", "")
    ds.attrs["regime"] = "spreading"
    ds.attrs["speed"] = params_dict["softness"] * 1e-6
    save(ds, path)


def _ran(store):
    log = Path(store) / "ran.log"
    return sorted(float(v) for v in log.read_text().split()) if log.exists() else []


def test_real_sweep_layout(tmp_path):
    ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False,
               softness=[1.0, 1e4], growth_rate=[5.3e-6])
    assert ds.speed.dims == ("softness", "growth_rate")
    assert ds.front_position.dims == ("softness", "growth_rate", "sample_time")
    assert ds.final_h.dims == ("softness", "growth_rate", "profile_x")
    assert set(ds.status.values.ravel()) == {"completed"}
    assert np.all(np.isfinite(ds.front_position.isel(sample_time=-1).values))
    # The value at the end of each run is kept, also for runs that stop early.
    np.testing.assert_array_equal(ds.final_front_position.values,
                                  ds.front_position.isel(sample_time=-1).values)
    # The more rigid substrate spreads further.
    r = ds.front_position.isel(sample_time=-1, growth_rate=0).values
    assert r[0] > r[1]
    back = load(tmp_path / "sweep.nc")
    assert back.attrs["swept"] == "softness growth_rate"


def test_failing_point_is_isolated_and_resume_skips_finished(tmp_path):
    axes = {"softness": [11.0, 12.0, 13.0, 14.0]}
    ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False,
               _point_runner=_fake_point, **axes)
    assert list(ds.status.values) == ["completed", "completed", "crashed", "completed"]
    assert "exited with code" in str(ds.error.values[2])
    assert ds.speed.values[3] == pytest.approx(14e-6)
    assert _ran(tmp_path) == [11.0, 12.0, 13.0, 14.0]
    # Again: nothing reruns (the failure is recorded, not retried) ...
    sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False, _point_runner=_fake_point,
          **axes)
    assert _ran(tmp_path) == [11.0, 12.0, 13.0, 14.0]
    # ... unless asked to retry failures; a new axis value runs only the new point.
    sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False, _point_runner=_fake_point,
          retry_failed=True, softness=[11.0, 12.0, 13.0, 14.0, 15.0])
    assert _ran(tmp_path) == [11.0, 12.0, 13.0, 13.0, 14.0, 15.0]


def test_point_over_time_limit_is_recorded(tmp_path):
    ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False, time_limit=2.0,
               _point_runner=_fake_point, softness=[11.0, 17.0])
    assert list(ds.status.values) == ["completed", "timeout"]


def test_killed_worker_is_recorded_and_rerun_on_restart(tmp_path):
    ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False,
               _point_runner=_fake_point, softness=[11.0, 19.0])
    assert list(ds.status.values) == ["completed", "killed"]
    ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False,
               _point_runner=_fake_point, softness=[11.0, 19.0])
    assert list(ds.status.values) == ["completed", "completed"]
    assert _ran(tmp_path) == [11.0, 19.0, 19.0]


def test_killed_sweep_resumes_without_redoing_points(tmp_path):
    script = tmp_path / "run_sweep.py"
    script.write_text(textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from test_sweep import _fake_point, QUICK
        import test_sweep
        from osmofilm import Parameters
        from osmofilm.sweep import sweep

        def slow_point(p, s, path):
            time.sleep(0.5 if p["softness"] < 3 else 60)
            _fake_point(p, s, path)

        sweep(Parameters(), store={str(tmp_path)!r}, settings=QUICK, workers=2, progress=False,
              _point_runner=slow_point, softness=[1.0, 2.0, 3.0, 4.0])
    """))
    proc = subprocess.Popen([sys.executable, str(script)], start_new_session=True)
    done = [tmp_path / point_name(Parameters(softness=s), QUICK) for s in (1.0, 2.0)]
    deadline = time.monotonic() + 60
    while not all(p.exists() for p in done) and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)                        # points 3 and 4 are now running
    os.killpg(proc.pid, signal.SIGKILL)   # the parent and its workers
    proc.wait()
    assert _ran(tmp_path) == [1.0, 2.0]
    assert not any((tmp_path / point_name(Parameters(softness=s), QUICK)).exists()
                   for s in (3.0, 4.0))
    ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False,
               _point_runner=_fake_point, softness=[1.0, 2.0, 3.0, 4.0])
    assert _ran(tmp_path) == [1.0, 2.0, 3.0, 4.0]   # only the unfinished two ran again
    assert list(ds.status.values) == ["completed"] * 4


@pytest.mark.parametrize("axes, match", [
    ({"sofness": [1.0]}, "did you mean 'softness'"),
    ({"softness": []}, "non-empty"),
    ({"softness": [1.0, np.nan]}, "finite"),
    ({"phi_eq": [0.5, 1.2]}, "phi_eq"),
    ({}, "at least one axis"),
])
def test_bad_sweeps_are_rejected_before_running(tmp_path, axes, match):
    with pytest.raises(ValueError, match=match):
        sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False, **axes)
    assert not (tmp_path / "ran.log").exists()


def test_sweep_on_a_dask_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        ds = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False, client=client,
                   softness=[1.0, 1e4], growth_rate=[5.3e-6])
    assert list(ds.status.values.ravel()) == ["completed", "completed"]
    assert len(list(tmp_path.glob("point-*.nc"))) == 2
    # The same store resumes locally: nothing is run again.
    again = sweep(Parameters(), store=tmp_path, settings=QUICK, progress=False,
                  _point_runner=_fake_point, softness=[1.0, 1e4], growth_rate=[5.3e-6])
    assert _ran(tmp_path) == []
    np.testing.assert_array_equal(again.speed.values, ds.speed.values)
