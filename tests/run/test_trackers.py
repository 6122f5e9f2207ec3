"""The driver's pieces: trackers, the checkpoint format, settings that never override."""

import numpy as np
import pytest

import osmofilm
from osmofilm import (
    Checkpoint,
    MeshSettings,
    Parameters,
    parabolic_drop,
    simulate,
    uniform_grid,
)
from osmofilm.io.checkpoint import read_state
from osmofilm.model.initial import drop_radius
from osmofilm.run.driver import resume
from osmofilm.run.trackers import Tracker
from osmofilm.solve.regrid import RegridPolicy

POLICY = RegridPolicy(fine_spacing=0.5, band=10.0, max_spacing=4.0, growth=1.05)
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
        initial=parabolic_drop(g, ACTIVE),
        mesh=MeshSettings(mesh, **POLICY.as_dict()),
        trackers=[stop],
    )
    assert ds.attrs["status"] == "step_limit"
    assert 200 <= ds.attrs["stats_steps"] < 260
    assert stop.calls["start"] == 1 and stop.calls["finish"] == "step_limit"
    assert stop.calls["check"] >= 15 and stop.calls["output"] >= 1


def test_the_configuration_has_one_route_for_each_setting():
    # simulate() takes no shorthands: a setting reaches a run only through its block
    # (params, t_end, initial, times, config, the four blocks, trackers and the model).
    import inspect

    assert len(inspect.signature(simulate).parameters) <= 11
    shorthand = {"rtol": 1e-7}  # the 0.2 spelling
    with pytest.raises(TypeError, match="rtol"):
        simulate(Parameters(), 10.0, **shorthand)
    with pytest.raises(TypeError):
        MeshSettings(**POLICY.as_dict(), fine_spacing=0.25)  # one value per field
    with pytest.raises(ValueError, match="Tracker"):
        simulate(Parameters(), 10.0, trackers=[object()])
    # A block given beside a configuration replaces the configuration's block.
    config = osmofilm.RunConfig(mesh=MeshSettings("moving"), domain=osmofilm.Domain(300.0))
    ds = simulate(Parameters(), 10.0, config=config, mesh=MeshSettings("regrid", band=20.0))
    back = osmofilm.RunConfig.from_dataset(ds)
    # (the file holds the layout as run: a passive drop's, where none was given)
    expected = MeshSettings("regrid", band=20.0, fine_spacing=0.25, max_spacing=4.0)
    assert back.mesh == expected and back.domain.length == 300.0


def test_a_grid_that_cannot_carry_the_drop_is_rejected():
    grid = uniform_grid(200.0, 201.0)
    with pytest.raises(ValueError, match="node"):
        simulate(Parameters(), 10.0, initial=parabolic_drop(grid), mesh="fixed")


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
        initial=parabolic_drop(g, ACTIVE),
        mesh=MeshSettings(mesh, **POLICY.as_dict()),
        config=osmofilm.RunConfig(output=osmofilm.OutputSettings(track_exchange=True)),
    )
    whole = simulate(ACTIVE, times[-1], times=times, **kwargs)
    path = tmp_path / "ck.nc"
    first = simulate(
        ACTIVE, times[-1], times=times, trackers=[Checkpoint(path), StopAfterOutputs(2)], **kwargs
    )
    assert first.attrs["status"] == "paused"
    config, state = osmofilm.RunConfig.from_dataset(first), read_state(first)
    assert config.mesh == osmofilm.MeshSettings(mesh, **POLICY.as_dict())
    assert config.output.track_exchange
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
