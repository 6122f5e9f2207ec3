"""The driver's pieces: trackers, the checkpoint format, settings that never override."""

import numpy as np
import pytest

from osmofilm import (
    Parameters,
    RegridPolicy,
    SolverSettings,
    parabolic_drop,
    simulate,
    uniform_grid,
)
from osmofilm.io.checkpoint import config_from_dataset, read_state
from osmofilm.model.initial import drop_radius
from osmofilm.run.driver import resume
from osmofilm.run.trackers import Tracker

POLICY = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0)
ACTIVE = Parameters(softness=1.0, growth_rate=1e-5)


class StopAtStep(Tracker):
    """Ends a run once it has taken ``limit`` steps; counts its calls."""

    def __init__(self, limit):
        self.limit, self.calls = limit, {"start": 0, "check": 0, "output": 0, "finish": None}

    def start(self, run):
        self.calls["start"] += 1

    def check(self, run, front):
        self.calls["check"] += 1
        if run.counts()[0] >= self.limit:
            return "step_limit", f"{self.limit} steps"
        return None

    def output(self, run, t):
        self.calls["output"] += 1

    def finish(self, run, status):
        self.calls["finish"] = status


@pytest.mark.parametrize("mesh", ["regrid", "moving"])
def test_a_new_stop_rule_is_a_tracker_not_an_edit_of_the_driver(mesh):
    g = POLICY.grid_for(250.0, drop_radius(20.0))
    stop = StopAtStep(200)
    ds = simulate(
        ACTIVE,
        1e6,
        grid=g,
        initial=parabolic_drop(g, ACTIVE),
        regrid=POLICY,
        mesh=mesh,
        trackers=[stop],
    )
    assert ds.attrs["status"] == "step_limit"
    assert 200 <= ds.attrs["stats_steps"] < 260
    assert stop.calls["start"] == 1 and stop.calls["finish"] == "step_limit"
    assert stop.calls["check"] >= 15 and stop.calls["output"] >= 1


def test_settings_and_shorthands_never_override_each_other():
    with pytest.raises(ValueError, match="not both"):
        simulate(Parameters(), 10.0, settings=SolverSettings(), rtol=1e-7)
    with pytest.raises(ValueError, match="contradicts"):
        simulate(Parameters(), 10.0, regrid=POLICY, fine_spacing=0.25)
    with pytest.raises(ValueError, match="Tracker"):
        simulate(Parameters(), 10.0, trackers=[object()])


def test_a_grid_that_cannot_carry_the_drop_is_rejected():
    grid = uniform_grid(200.0, 201.0)
    with pytest.raises(ValueError, match="node"):
        simulate(Parameters(), 10.0, grid=grid, initial=parabolic_drop(grid), regrid=False)


class StopAfterOutputs(Tracker):
    def __init__(self, count):
        self.count = count

    def output(self, run, t):
        self.count -= 1
        return ("paused", "") if self.count == 0 else None


@pytest.mark.parametrize("mesh", ["regrid", "moving"])
def test_checkpoint_format_round_trips_and_a_moving_run_resumes(tmp_path, mesh):
    g = POLICY.grid_for(250.0, drop_radius(20.0))
    times = np.linspace(0, 8e5, 5)[1:]
    kwargs = dict(
        grid=g, initial=parabolic_drop(g, ACTIVE), regrid=POLICY, mesh=mesh, track_exchange=True
    )
    whole = simulate(ACTIVE, times[-1], times=times, **kwargs)
    path = tmp_path / "ck.nc"
    first = simulate(
        ACTIVE, times[-1], times=times, checkpoint=path, trackers=[StopAfterOutputs(2)], **kwargs
    )
    assert first.attrs["status"] == "paused"
    config, state = config_from_dataset(first), read_state(first)
    assert config.mesh == mesh and config.policy == POLICY and config.track_exchange
    assert state.time == pytest.approx(times[1])
    assert (state.motion is not None) == (mesh == "moving")
    np.testing.assert_array_equal(state.fields["h"], first["checkpoint_h"].values)
    resumed = resume(path)
    assert resumed.attrs["status"] == "completed"
    assert resumed.sizes["time"] == whole.sizes["time"]
    r_whole = whole.tracked_front.values[-1]
    assert resumed.tracked_front.values[-1] == pytest.approx(r_whole, rel=2e-4)
    v = resumed.volume.values
    np.testing.assert_allclose(v - v[0], resumed.exchanged_volume.values, atol=1e-13 * v.max())
