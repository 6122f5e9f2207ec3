"""The run driver (osmofilm.run.driver): inputs rejected before computing, band against
sparse Jacobians, partial output of a failing run, progress, step counts."""

import numpy as np
import pytest

import osmofilm
from osmofilm import (
    Domain,
    Parameters,
    ProgressBar,
    SimulationError,
    SolverSettings,
    parabolic_drop,
    refined_grid,
    simulate,
)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"t_end": 0.0}, "t_end"),
        ({"t_end": -5.0}, "t_end"),
        ({"t_end": float("nan")}, "t_end"),
        ({"t_end": 10.0, "times": [1.0, 0.5, 2.0]}, "strictly increasing"),
        ({"t_end": 10.0, "times": [-1.0, 2.0]}, ">= 0"),
        ({"t_end": 10.0, "times": [1.0, 20.0]}, "exceed t_end"),
        ({"t_end": 10.0, "solver": "tight"}, "solver must be an osmofilm SolverSettings"),
        ({"t_end": 10.0, "mesh": "magic"}, "strategy must be one of"),
        ({"t_end": 10.0, "mesh": 0.5}, "mesh must be an osmofilm MeshSettings"),
        ({"t_end": 10.0, "domain": 300.0}, "domain must be an osmofilm Domain"),
        ({"t_end": 10.0, "config": {"mesh": "moving"}}, "config must be an osmofilm RunConfig"),
        ({"t_end": 10.0, "initial": "drop"}, "initial must be an osmofilm State"),
        ({"t_end": 10.0, "trackers": ["progress"]}, "trackers must be a list"),
        (
            {"t_end": 10.0, "mesh": "moving", "solver": SolverSettings(jacobian="sparse")},
            "needs SolverSettings",
        ),
    ],
)
def test_bad_driver_input_is_rejected_before_computing(kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate(Parameters(), **kwargs)


def test_initial_state_must_match_its_grid_and_the_domain():
    grid = refined_grid(200.0, centres=[50.0], fine_spacing=0.5)
    other = refined_grid(300.0, centres=[50.0], fine_spacing=0.5)
    drop = parabolic_drop(other)
    with pytest.raises(ValueError, match="nodes"):
        osmofilm.State(drop.h, drop.psi, drop.xi, grid=grid)
    with pytest.raises(ValueError, match="has no grid"):
        simulate(Parameters(), 10.0, initial=osmofilm.State(drop.h, drop.psi, drop.xi))
    with pytest.raises(ValueError, match="contradicts the initial state"):
        simulate(Parameters(), 10.0, initial=drop, domain=Domain(200.0))
    # The grid's own domain is accepted, and recorded as the run's.
    ds = simulate(Parameters(), 10.0, initial=drop, domain=Domain(300.0), mesh="fixed")
    assert osmofilm.RunConfig.from_dataset(ds).domain == Domain(300.0)
    assert osmofilm.RunConfig.from_dataset(ds).initial is None


def test_band_and_sparse_jacobians_agree():
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(300.0, centres=[50.0], fine_spacing=0.5)
    runs = [
        simulate(
            params,
            1e4,
            initial=parabolic_drop(grid, params),
            times=[1e3, 1e4],
            mesh="regrid",  # the analytic Jacobian is written for fixed grids
            solver=SolverSettings(jacobian=j),
        )
        for j in ("band", "sparse")
    ]
    h_band, h_sparse = (r.h.values[-1] for r in runs)
    assert np.abs(h_band - h_sparse).max() < 1e-4 * h_band.max()


def test_a_failing_run_keeps_its_partial_output():
    # A step limit far too small for a stiff run makes IDA stall.
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(300.0, centres=[50.0], fine_spacing=0.5)
    settings = SolverSettings(stall_steps=50, stall_fraction=0.5)
    with pytest.raises(SimulationError) as err:
        simulate(
            params,
            1e4,
            initial=parabolic_drop(grid, params),
            times=np.geomspace(1e-3, 1e4, 20),
            solver=settings,
        )
    exc = err.value
    assert exc.status == "stalled"
    assert exc.dataset is not None
    assert exc.dataset.attrs["status"] == "stalled"
    assert exc.dataset.sizes["time"] >= 2
    assert 0 < float(exc.dataset.time[-1]) < 1e4


def test_positivity_check_names_the_first_bad_node():
    from helpers import PSI, H
    from osmofilm.solve.dae import FilmDAE
    from osmofilm.solve.stepper import positivity_violation as _positivity_violation

    grid = refined_grid(100.0, centres=[30.0], fine_spacing=0.5)
    dae = FilmDAE(Parameters(), grid)
    y, _ = dae.consistent_initial(parabolic_drop(grid, dae.params))
    n = dae.nvar
    assert _positivity_violation(dae, y) is None
    h = y[H::n]
    # (field, node, unknown, new value as a function of the local h)
    for field, node, index, value in [
        ("h", 7, H, lambda h: -1e-3),
        ("h", 3, H, lambda h: np.nan),
        ("phi", 11, PSI, lambda h: 1.5 * h),
        ("phi", 5, PSI, lambda h: 0.0),
        ("phi", 9, PSI, lambda h: np.nan),
    ]:
        bad = y.copy()
        for k in (node, node + 20):  # only the first one is reported
            bad[k * n + index] = value(h[k])
        assert _positivity_violation(dae, bad) == (field, node)


def test_progress_bar_shows_and_a_bad_progress_callback_is_rejected(capsys):
    from osmofilm import simulate

    ds = simulate(Parameters(), 1e3, trackers=[ProgressBar()])
    assert ds.attrs["status"] == "completed"
    assert "osmofilm" in capsys.readouterr().err
    with pytest.raises(ValueError, match="progress callback must be callable"):
        osmofilm.run.trackers.ProgressTracker("yes")


def test_steps_count_only_steps_that_advance_time(monkeypatch):
    # After an interpolated output IDA's one-step mode first hands back the step it
    # had already taken; stats_steps must not count those returns.
    from osmofilm.solve.stepper import IDAStepper

    returns, advances = [], []
    original = IDAStepper.step

    def spy(self, t_out):
        before = self.t
        original(self, t_out)
        returns.append(1)
        advances.append(self.t > before)

    monkeypatch.setattr(IDAStepper, "step", spy)
    ds = simulate(
        Parameters(softness=1e4, growth_rate=5.3e-6),
        t_end=1e3,
        times=np.linspace(0.0, 1e3, 60),
        domain=Domain(300),
        mesh="fixed",
    )
    assert sum(advances) < len(returns), "no repeated return: the test checks nothing"
    assert ds.attrs["stats_steps"] == sum(advances)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"stall_steps": 0}, "stall_steps"),
        ({"stall_steps": 2.5}, "stall_steps"),
        ({"stall_fraction": 0.0}, "stall_fraction"),
        ({"stall_fraction": -1e-8}, "stall_fraction"),
        ({"stall_fraction": float("inf")}, "stall_fraction"),
        ({"stall_fraction": True}, "stall_fraction"),
        ({"max_step": -1.0}, "max_step"),
        ({"atol": 0.0}, "atol"),
    ],
)
def test_bad_solver_settings_are_rejected_naming_the_setting(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SolverSettings(**kwargs)
