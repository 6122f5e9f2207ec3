"""model= reaches every solver: a variant's steady states, fronts, branches and sweeps are
the variant's (recorded in their attrs and continued with it), a file of 0.2 is the
paper's, and an unknown name is refused naming the models."""

import numpy as np
import pytest

import osmofilm
from osmofilm import Parameters
from osmofilm.model.initial import drop_radius
from osmofilm.solve.dae import FilmDAE

PASSIVE = Parameters(softness=10.0, growth_rate=0.0)


@pytest.fixture(scope="module")
def passive_23():
    grid = osmofilm.refined_grid(
        120.0,
        centres=[drop_radius(10.0, "wetting-23")],
        fine_spacing=0.5,
        band=10.0,
        max_spacing=2.0,
    )
    run = osmofilm.simulate(
        PASSIVE,
        1e4,
        initial=osmofilm.parabolic_drop(grid, PASSIVE, h0max=10.0, model="wetting-23"),
        times=[1e4],
        mesh="fixed",
        model="wetting-23",
    )
    return run, osmofilm.arrested_state(PASSIVE, guess=run)


def _steady_residual(ds, model):
    grid = osmofilm.Grid(ds.x.values, geometry="planar")
    dae = FilmDAE(PASSIVE, grid, model=model)
    y, _ = dae.consistent_initial(
        osmofilm.State(ds.h.values[0], ds.psi.values[0], ds.xi.values[0], grid=grid)
    )
    res = np.empty(dae.size)
    dae.residual(0.0, y, np.zeros(dae.size), res)
    n, row = dae.nvar, dae.layout.row["h"]
    return float(np.abs(res[row::n]).max())


def test_a_steady_state_of_the_variant_is_the_variant_s(passive_23):
    run, steady = passive_23
    assert run.attrs["model"] == steady.attrs["model"] == "wetting-23"
    assert steady.attrs["steady_stability"] == "stable"
    # it solves the variant's steady equations, not the paper's
    mine, paper = _steady_residual(steady, "wetting-23"), _steady_residual(steady, "paper")
    assert mine < 1e-9 < paper


def test_a_guess_of_one_model_and_model_of_another_are_refused(passive_23):
    run, _ = passive_23
    with pytest.raises(ValueError, match="model='paper', but the guess is a run of model"):
        osmofilm.arrested_state(PASSIVE, guess=run, model="paper")
    with pytest.raises(ValueError, match="model must be one of"):
        osmofilm.arrested_state(PASSIVE, model="wetting")


def test_a_sweep_of_the_variant_keys_and_records_it():
    paper = osmofilm.SweepSettings()
    variant = osmofilm.SweepSettings(model="wetting-23")
    assert "model" not in paper.as_dict()  # the paper's keys are those of earlier versions
    assert osmofilm.SweepSettings.from_dict(variant.as_dict()) == variant
    assert variant.attrs()["sweep_model"] == "wetting-23"
    with pytest.raises(ValueError, match="model must be one of"):
        osmofilm.SweepSettings(model="wetting-32")


def test_the_command_line_takes_the_model():
    from osmofilm.cli import build_parser

    args = build_parser().parse_args(["run", "--model", "wetting-23"])
    assert args.model == "wetting-23"
    assert build_parser().parse_args(["run"]).model == "paper"
    assert build_parser().parse_args(["sweep", "--model", "wetting-23"]).model == "wetting-23"


@pytest.mark.slow
def test_fronts_and_branches_of_the_variant_are_the_variant_s():
    """A travelling front of wetting-23 (rigid substrate) records its model, its branch in g
    continues with it, and it differs from the paper's front at the same parameters."""
    params = Parameters(softness=1e-2, growth_rate=6e-6)
    front = osmofilm.travelling_front(params, model="wetting-23")
    assert front.dataset.attrs["model"] == "wetting-23"
    paper = osmofilm.travelling_front(params)
    assert abs(front.speed / paper.speed - 1) > 1e-3
    branch = osmofilm.continuation(front, "growth_rate", 6.3e-6, max_steps=4)
    assert branch.attrs["model"] == "wetting-23"
