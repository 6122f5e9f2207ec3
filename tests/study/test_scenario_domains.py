"""Every scenario runs on a named domain choice, records it and names its file by it.

Cheap: the builders run on the synthetic sweep (and a 1e3-long stand-in for fig3's
runs); run_scenario on a stand-in build.
"""

import inspect
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm.study import scenarios
from osmofilm.study.domains import DEFAULT_DOMAIN, describe_domain
from osmofilm.study.figures import fig2, fig3, fig4, fig4_boundary, fig4_radial, fig4_regions, figS3
from osmofilm.study.sweeps.synthetic import (
    synthetic_boundary,
    synthetic_speed_curve,
    synthetic_sweep,
)

CENTRED = "centred-2000"


def _sweep_lengths(build, **stand_ins):
    """The domain lengths (and geometries) of the sweeps ``build`` runs on the centred
    choice, and its dataset."""
    seen = []

    def recording(base, **kwargs):
        seen.append(kwargs["settings"].config.domain)
        return synthetic_sweep(base, **kwargs)

    ds = build(True, "store", domain=CENTRED, run_sweep=recording, **stand_ins)
    return seen, ds


@pytest.mark.parametrize(
    "build, stand_ins",
    [
        (fig2.build, {}),
        (fig4.build, {"cases": None}),
        (figS3.build, {}),
        (fig4_boundary.build, {"boundary": synthetic_boundary, "curves": synthetic_speed_curve}),
        (fig4_radial.build, {"boundary": synthetic_boundary}),
        (fig4_regions.build, {"boundary": synthetic_boundary}),
    ],
    ids=["fig2", "fig4", "figS3", "fig4-boundary", "fig4-radial", "fig4-regions"],
)
def test_sweeps_run_on_the_chosen_domain_and_the_dataset_says_so(build, stand_ins):
    seen, ds = _sweep_lengths(build, **stand_ins)
    assert seen and {d.length for d in seen} == {1000.0}
    assert ds.attrs["domain"] == CENTRED
    assert ds.attrs["domain_description"] == describe_domain(CENTRED)


def test_fig4_radial_keeps_each_geometry_and_seeds_the_boundary_on_the_choice():
    domains = []

    def boundary(softness, domain):
        domains.append(domain)
        return synthetic_boundary(softness, domain=domain)

    seen, _ = _sweep_lengths(fig4_radial.build, boundary=boundary)
    expected = [osmofilm.Domain(1000.0, g) for g in fig4_radial.GEOMETRIES]
    assert seen == expected and domains == expected


def test_fig4_boundary_continues_caps_on_the_chosen_domain():
    domains = []

    def boundary(softness, domain):
        domains.append(domain)
        return synthetic_boundary(softness, domain=domain)

    fig4_boundary.build(
        True,
        "store",
        domain=CENTRED,
        run_sweep=synthetic_sweep,
        boundary=boundary,
        curves=synthetic_speed_curve,
    )
    assert domains == [osmofilm.Domain(1000.0)]


def test_figS3_takes_the_inner_three_quarters_of_the_chosen_domain():
    ds = figS3.build(True, "store", domain=CENTRED, run_sweep=synthetic_sweep)
    sw = fig4.phase_sweep(True, "store", domain=CENTRED, run_sweep=synthetic_sweep)
    r = sw.front_position.values
    inner = r < 0.75 * 1000.0
    assert np.array_equal(np.isfinite(ds.ridge_time.values), inner.any(axis=-1))


def test_fig3_runs_on_the_chosen_domain():
    lengths = []

    def short(params, t_end, times, config):
        lengths.append(config.domain.length)
        return osmofilm.simulate(params, 1e2, times=times[times <= 1e2], config=config)

    ds = fig3.build(True, domain=CENTRED, run=short)
    assert lengths == [1000.0, 1000.0]
    assert ds.attrs["domain"] == CENTRED
    assert float(ds.x_arrest[-1]) == 1000.0


def _stand_in_scenario(monkeypatch, calls):
    """fig2's scenario with its build on the synthetic sweep."""

    def build(quick, store, workers=2, progress=True, *, domain=DEFAULT_DOMAIN, run_sweep=None):
        calls.append(domain)
        return fig2.build(quick, store, workers, progress, domain=domain, run_sweep=synthetic_sweep)

    monkeypatch.setitem(
        scenarios.SCENARIOS, "fig2", replace(scenarios.SCENARIOS["fig2"], build=build)
    )


@pytest.mark.parametrize(
    "domain, name", [(DEFAULT_DOMAIN, "fig2-quick.nc"), (CENTRED, "fig2-quick-centred-2000.nc")]
)
def test_the_file_is_named_by_a_non_default_domain(monkeypatch, tmp_path, domain, name):
    calls = []
    _stand_in_scenario(monkeypatch, calls)
    ds, path = scenarios.run_scenario("fig2", out=tmp_path, progress=False, domain=domain)
    assert calls == [domain] and path == tmp_path / name
    assert osmofilm.load(path).attrs["domain"] == domain


def test_a_bad_domain_name_fails_before_anything_runs(monkeypatch, tmp_path):
    calls = []
    _stand_in_scenario(monkeypatch, calls)
    with pytest.raises(ValueError, match="did you mean 'centred-2000'"):
        scenarios.run_scenario("fig2", out=tmp_path, domain="centered")
    assert calls == [] and not any(tmp_path.iterdir())


def test_every_scenario_builds_on_a_domain_choice_and_says_what_it_runs():
    """The scenarios' one contract (no signature is looked up at run time): build takes
    the domain choice, and RUNNER names the runner it takes (run_scenario records it)."""
    import inspect

    for scenario in scenarios.SCENARIOS.values():
        parameters = inspect.signature(scenario.build).parameters
        assert "domain" in parameters, scenario.name
        assert scenario.runs in ("sweep", "run", None), scenario.name
        if scenario.runs is not None:
            assert {"sweep": "run_sweep", "run": "run"}[scenario.runs] in parameters


def test_the_cli_option_parses_and_reaches_run_scenario(monkeypatch, tmp_path, capsys):
    from osmofilm import cli

    parser = cli.build_parser()
    assert parser.parse_args(["scenario", "fig3"]).domain == DEFAULT_DOMAIN
    assert parser.parse_args(["scenario", "fig3", "--domain", CENTRED]).domain == CENTRED
    with pytest.raises(SystemExit):
        parser.parse_args(["scenario", "fig3", "--domain", "centered"])
    assert "invalid choice" in capsys.readouterr().err
    seen = {}

    def fake(name, **kwargs):
        seen.update(kwargs, name=name)
        return xr.Dataset(), tmp_path / "x.nc"

    monkeypatch.setattr(cli, "run_scenario", fake)
    argv = ["scenario", "fig3", "--domain", CENTRED, "--out", str(tmp_path), "--no-plot"]
    assert cli.main(argv) == 0
    assert seen["name"] == "fig3" and seen["domain"] == CENTRED


def test_a_scenario_computes_with_the_model_it_is_given():
    """model= reaches every sweep (its settings) and run (simulate's model=), with the
    figure module's Parameters turned into the variant's class."""
    from osmofilm.model.variants.surfactant import SurfactantParameters
    from osmofilm.study.sweeps import SweepSettings

    seen = []

    def sweep(params, **kwargs):
        seen.append((type(params), kwargs["settings"].model))

    def run(params, t_end, **kwargs):
        seen.append((type(params), kwargs.get("model")))
        return osmofilm.simulate(osmofilm.Parameters(), 1.0, domain=osmofilm.Domain(50.0))

    used = []
    settings = SweepSettings(t_end=10.0)
    scenarios._recording("sweep", used, sweep, "surfactant")["run_sweep"](
        osmofilm.Parameters(), settings=settings
    )
    scenarios._recording("run", used, run, "surfactant")["run"](osmofilm.Parameters(), 1.0)
    scenarios._recording("run", used, run)["run"](osmofilm.Parameters(), 1.0)
    assert seen == [
        (SurfactantParameters, "surfactant"),
        (SurfactantParameters, "surfactant"),
        (osmofilm.Parameters, None),
    ]


def test_a_model_names_the_file_and_reaches_the_steady_solvers(monkeypatch, tmp_path):
    calls = []
    _stand_in_scenario(monkeypatch, calls)
    ds, path = scenarios.run_scenario("fig2", out=tmp_path, progress=False, model="wetting-23")
    assert path == tmp_path / "fig2-quick-wetting-23.nc"
    assert osmofilm.load(path).attrs["model"] == "wetting-23"
    with pytest.raises(ValueError, match="model must be one of"):
        scenarios.run_scenario("fig2", out=tmp_path, model="wetting-32")
    # The steady scenarios' hooks call their solver with the model and its class.
    from osmofilm.model.variants.surfactant import SurfactantParameters

    seen = []

    def solver(softness, params=None, **kwargs):
        seen.append((softness, type(params), kwargs["model"]))

    hooked = scenarios._with_model(solver, "surfactant")
    hooked(1e4, osmofilm.Parameters(), workers=1)
    assert seen == [(1e4, SurfactantParameters, "surfactant")]
    for name in scenarios.STEADY_SCENARIOS:
        hooks = scenarios._steady_hooks(name, "surfactant")
        assert hooks and set(hooks) <= set(
            inspect.signature(scenarios.SCENARIOS[name].build).parameters
        ), name
    assert scenarios._steady_hooks("fig4-boundary", "paper") == {}


def test_the_steady_scenarios_are_those_whose_figures_run_steady_solvers():
    import inspect

    from osmofilm.study import figures

    steady = ("phase_boundary", "speed_curve", "verdict", "arrested_state", "travelling_front")
    for scenario in scenarios.SCENARIOS.values():
        module = inspect.getmodule(scenario.build)
        uses = any(word in inspect.getsource(module) for word in steady)
        assert uses == (scenario.name in scenarios.STEADY_SCENARIOS), scenario.name
    assert figures  # the package the modules come from
