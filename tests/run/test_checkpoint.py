"""Checkpoints: atomic, loadable after SIGKILL, and resume equals an uninterrupted run."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import osmofilm
from osmofilm import Parameters, load, observables, parabolic_drop
from osmofilm.model.initial import drop_radius
from osmofilm.run.driver import resume
from osmofilm.solve.regrid import RegridPolicy

PARAMS = Parameters(softness=1.0, growth_rate=1e-5)
POLICY = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0, growth=1.05)
TIMES = np.linspace(0, 1.2e6, 7)[1:]
#: 0.2's tolerances: the resumed and the uninterrupted run differ by the integration
#: error, here below the 1e-5 the volumes are compared to (the default atol, 1e-6,
#: gives 1.2e-5).
TIGHT = osmofilm.SolverSettings(atol=1e-8)


def _grid():
    return POLICY.grid_for(200.0, drop_radius(20.0))


@pytest.fixture(scope="module")
def uninterrupted():
    g = _grid()
    return osmofilm.simulate(
        PARAMS,
        TIMES[-1],
        initial=parabolic_drop(g, PARAMS),
        times=TIMES,
        config=osmofilm.RunConfig(output=osmofilm.OutputSettings(track_exchange=True)),
        mesh=osmofilm.MeshSettings("regrid", **POLICY.as_dict()),
        solver=TIGHT,
    )


def test_resume_equals_an_uninterrupted_run(uninterrupted, tmp_path):
    g = _grid()
    path = tmp_path / "ck.nc"
    first = osmofilm.simulate(
        PARAMS,
        TIMES[-1],
        initial=parabolic_drop(g, PARAMS),
        times=TIMES[:3],
        config=osmofilm.RunConfig(output=osmofilm.OutputSettings(track_exchange=True)),
        mesh=osmofilm.MeshSettings("regrid", **POLICY.as_dict()),
        solver=TIGHT,
        trackers=[osmofilm.Checkpoint(path, every=0)],
    )
    assert load(path).attrs["checkpoint_time"] == pytest.approx(TIMES[2])
    assert first.attrs["stats_regrids"] >= 1
    resumed = resume(path, t_end=TIMES[-1])
    assert resumed.attrs["status"] == "completed"
    at = resumed.sel(time=TIMES)
    r_res = observables(at).front_position.values
    r_full = observables(uninterrupted).front_position.values[1:]
    # With regridding the two runs regrid at different steps (IDA restarts with a
    # fresh step history), so they differ by the regridding error (~1e-4 here,
    # below the 3e-3 agreement with a uniformly fine grid), not just by rtol; the volume,
    # which the transfer conserves, by the exchange in between: 1.04e-5 with the residual
    # generated from the model, below 1e-5 with 0.2's hand-written one (round-off apart).
    np.testing.assert_allclose(r_res, r_full, rtol=1e-3)
    np.testing.assert_allclose(at.volume.values, uninterrupted.volume.values[1:], rtol=3e-5)
    # The budget still closes across the resume.
    v = resumed.volume.values
    np.testing.assert_allclose(v - v[0], resumed.exchanged_volume.values, atol=1e-13 * v.max())
    assert resumed.attrs["stats_steps"] > first.attrs["stats_steps"]


def test_resume_on_a_fixed_grid_agrees_to_the_tolerance(tmp_path):
    g = POLICY.grid_for(200.0, drop_radius(20.0))
    kwargs = dict(
        initial=parabolic_drop(g, PARAMS),
        mesh="fixed",
        solver=osmofilm.SolverSettings(rtol=1e-7, atol=1e-9, atol_potentials=1e-5),
    )
    times = np.linspace(0, 2e5, 5)[1:]
    full = osmofilm.simulate(PARAMS, times[-1], times=times, **kwargs)
    osmofilm.simulate(
        PARAMS,
        times[-1],
        times=times[:2],
        trackers=[osmofilm.Checkpoint(tmp_path / "c.nc")],
        **kwargs,
    )
    resumed = resume(tmp_path / "c.nc", t_end=times[-1]).sel(time=times[-1])
    final = full.sel(time=times[-1])
    assert np.abs(resumed.h.values - final.h.values).max() < 1e-4 * float(final.h.max())
    assert float(resumed.volume) == pytest.approx(float(final.volume), rel=1e-7)


def test_resume_rejects_files_without_state(tmp_path, uninterrupted):
    path = osmofilm.save(uninterrupted.drop_vars(["checkpoint_h"]), tmp_path / "x.nc")
    with pytest.raises(ValueError, match="no checkpoint state"):
        resume(path)


def test_checkpoint_survives_sigkill(tmp_path):
    path = tmp_path / "run.nc"
    script = tmp_path / "long_run.py"
    script.write_text(
        textwrap.dedent(f"""
        import numpy as np, osmofilm
        p = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
        mesh = osmofilm.MeshSettings(fine_spacing=0.5, band=10.0)
        osmofilm.simulate(p, 1e8, times=np.linspace(0, 1e8, 4001)[1:],
                          domain=osmofilm.Domain(300.0), mesh=mesh,
                          trackers=[osmofilm.Checkpoint({str(path)!r}, every=0)])
    """)
    )
    proc = subprocess.Popen([sys.executable, str(script)])
    deadline = time.monotonic() + 120
    writes = 0
    last = None
    # Kill it at an arbitrary moment after several checkpoints were written.
    while time.monotonic() < deadline and writes < 6:
        if path.exists():
            stamp = path.stat().st_mtime_ns
            if stamp != last:
                writes, last = writes + 1, stamp
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert writes >= 6
    ds = load(path)  # never a broken file
    assert ds.attrs["status"] == "running"
    t_ck = ds.attrs["checkpoint_time"]
    done = resume(path, t_end=t_ck + 2e5)
    assert float(done.time[-1]) == pytest.approx(t_ck + 2e5)
    assert done.attrs["status"] == "completed"


def test_a_numba_checkpoint_resumes_where_numba_is_missing(tmp_path, monkeypatch):
    from osmofilm.solve import kernels

    g = POLICY.grid_for(200.0, drop_radius(20.0))
    kwargs = dict(initial=parabolic_drop(g, PARAMS), mesh="fixed")
    times = np.linspace(0, 1e5, 3)[1:]
    path = tmp_path / "c.nc"
    osmofilm.simulate(
        PARAMS, times[-1], times=times[:1], trackers=[osmofilm.Checkpoint(path)], **kwargs
    )
    # Mark the checkpoint as written by a run that asked for numba explicitly.
    ds = load(path)
    ds.attrs["solver_residual"] = "numba"
    osmofilm.save(ds, path)
    monkeypatch.setattr(kernels, "numba_available", lambda: False)
    resumed = resume(path, t_end=times[-1])
    assert resumed.attrs["status"] == "completed"
    assert resumed.attrs["solver_residual_backend"] == "numpy"


# -- a resumed run: its samples and its agreement with an uninterrupted one -------------
class _CtrlC(osmofilm.Tracker):
    """Ctrl-C between two steps once the run has passed ``at`` (as a user would press it)."""

    def __init__(self, at):
        self.at = at

    def check(self, run, front):
        if run.t >= self.at:
            raise KeyboardInterrupt


@pytest.fixture(scope="module")
def main_job_film():
    """The main job's film on a short domain to t = 1e4 at the default tolerances."""
    params = Parameters(**osmofilm.defaults.MAIN_JOB)
    kwargs = dict(
        domain=osmofilm.Domain(300.0),
        config=osmofilm.RunConfig(output=osmofilm.OutputSettings(count=20)),
    )
    return params, kwargs, osmofilm.simulate(params, 1e4, **kwargs)


#: The largest relative differences of a resumed run from the uninterrupted one (front
#: position, volume, h relative to its maximum; on the uninterrupted run's output grid)
#: at the output times after the cut.  Measured: 1.7e-4, 2.3e-6, 2.5e-4 (cut at
#: t = 100, the checkpoint at 119.7) and 7.7e-6, 1.5e-7, 1.0e-6 (cut at 1e3, 1364); the
#: docs (resume's Notes, docs/quickstart.md, README.md) quote these bounds.
AGREEMENT = {"front": 3e-4, "volume": 5e-6, "h": 5e-4}


@pytest.mark.parametrize("cut", [100.0, 1e3])
def test_a_resumed_run_adds_no_sample_and_agrees_with_an_uninterrupted_one(
    main_job_film, cut, tmp_path
):
    params, kwargs, full = main_job_film
    path = tmp_path / "ck.nc"
    with pytest.raises(osmofilm.SimulationInterrupted) as caught:
        osmofilm.simulate(
            params, 1e4, trackers=[osmofilm.Checkpoint(path, every=1e9), _CtrlC(cut)], **kwargs
        )
    partial = caught.value.dataset
    # The interrupted result keeps the state reached, between two output times ...
    t_cut = float(partial.time[-1])
    assert t_cut > cut and t_cut not in full.time.values
    assert load(path).attrs["checkpoint_time"] == t_cut
    resumed = resume(path, checkpoint=None)
    # ... and the resumed run continues from it without making it one of its outputs.
    np.testing.assert_array_equal(resumed.time.values, full.time.values)
    np.testing.assert_array_equal(resumed.requested_time.values, full.requested_time.values)
    late = full.time.values > t_cut
    front_full = observables(full).front_position.values[late]
    front = observables(resumed).front_position.values[late]
    h = np.stack([np.interp(full.x.values, resumed.x.values, row) for row in resumed.h.values])
    differences = {
        "front": np.max(np.abs(front - front_full) / front_full),
        "volume": np.max(np.abs(resumed.volume.values - full.volume.values)[late])
        / float(full.volume.max()),
        "h": np.max(np.abs(h - full.h.values)[late]) / float(full.h.max()),
    }
    assert {k: v <= AGREEMENT[k] for k, v in differences.items()} == dict.fromkeys(
        AGREEMENT, True
    ), differences
    # not round-off: IDA restarts with a fresh step history
    assert differences["front"] > 1e-9


# -- files of other versions, incomplete files, a checkpoint in use ---------------------
@pytest.fixture(scope="module")
def small_checkpoint(tmp_path_factory):
    path = tmp_path_factory.mktemp("ck") / "ck.nc"
    g = POLICY.grid_for(200.0, drop_radius(20.0))
    osmofilm.simulate(
        PARAMS,
        1e3,
        initial=parabolic_drop(g, PARAMS),
        times=[10.0, 100.0],
        mesh="fixed",
        trackers=[osmofilm.Checkpoint(path)],
    )
    return path


def _variant(source, target, change):
    ds = load(source)
    change(ds)
    return osmofilm.save(ds, target)


def test_a_file_of_a_newer_version_resumes_with_a_warning(small_checkpoint, tmp_path):
    import json

    def newer(ds):
        ds.attrs["osmofilm_version"] = "9.0"
        mesh = json.loads(ds.attrs["config_mesh"])
        ds.attrs["config_mesh"] = json.dumps({**mesh, "spin": 3})
        ds.attrs["param_spin_rate"] = 2.0

    path = _variant(small_checkpoint, tmp_path / "new.nc", newer)
    with pytest.warns(osmofilm.io.results.FileVersionWarning) as seen:
        ds = resume(path, t_end=200.0, checkpoint=None)
    assert ds.attrs["status"] == "completed" and float(ds.time[-1]) == 200.0
    text = " | ".join(str(w.message) for w in seen)
    assert "'spin'" in text and "config_mesh" in text and "'spin_rate'" in text
    assert "written by osmofilm 9.0" in text


@pytest.mark.parametrize(
    "missing", ["config_mesh", "checkpoint_time", "run_centres"], ids=lambda m: m
)
def test_a_file_lacking_a_part_says_which(small_checkpoint, tmp_path, missing):
    path = _variant(small_checkpoint, tmp_path / "old.nc", lambda ds: ds.attrs.pop(missing))
    with pytest.raises(ValueError, match=f"'{missing}'") as caught:
        resume(path, t_end=200.0, checkpoint=None)
    assert "written by osmofilm" in str(caught.value)


def test_a_checkpoint_in_use_is_refused(small_checkpoint, tmp_path):
    import shutil

    from filelock import FileLock

    path = tmp_path / "ck.nc"
    shutil.copy(small_checkpoint, path)
    # As another process holds it (a lock of its own on the file, not this process's).
    with FileLock(str(tmp_path / ".ck.nc.lock")):
        with pytest.raises(ValueError, match="in use by another run"):
            resume(path, t_end=200.0)
        with pytest.raises(ValueError, match="in use by another run"):
            osmofilm.simulate(
                PARAMS, 10.0, domain=osmofilm.Domain(200.0), trackers=[osmofilm.Checkpoint(path)]
            )
    assert resume(path, t_end=200.0).attrs["status"] == "completed"  # released: runs
