"""The explicit Fig. 4 cases: what is stored, the verdict (osmofilm.verdict) for an
undecided case, the run cache, and the domain readings."""

import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm.study.figures import fig4_cases
from osmofilm.study.scenarios import SCENARIOS


@pytest.fixture(scope="module")
def short_run():
    """One short run (too short to classify) that stands in for every case."""
    config = osmofilm.RunConfig(
        domain=osmofilm.Domain(300), output=osmofilm.OutputSettings(count=8)
    )
    return osmofilm.simulate(
        osmofilm.Parameters(softness=1e3, growth_rate=6e-6), 1e3, config=config
    )


def test_every_case_is_stored_with_the_papers_class(short_run):
    calls = []

    def runner(params, t_end, config):
        calls.append((params.growth_rate, params.softness, config.domain.length))
        return short_run

    ds = fig4_cases.build(
        False,
        runner=runner,
        progress=False,
        steady=lambda p, guess: xr.Dataset(attrs={"status": "failed"}),
    )
    # Full: every case on both readings of the domain.
    assert ds.sizes["domain"] == 2 and ds.sizes["case"] == len(fig4_cases.CASES)
    assert sorted({c[2] for c in calls}) == [1000.0, 2000.0]
    assert sorted(ds.domain.values.tolist()) == ["centred-2000", "half-2000"]
    assert (0.0, 0.0) not in [(g, s) for g, s, _ in calls]
    assert str(ds.paper_regime.sel(case="c").values) == "spreading"
    assert str(ds.paper_regime.sel(case="e").values) == "arrested"
    # The stand-in is too short to decide: nothing agrees, nothing is made up.
    assert set(ds.regime.values.ravel()) == {"undecided"}
    assert int(ds.agrees.sum()) == 0
    assert ds.h.dims == ("domain", "case", "snapshot", "x")
    # Profiles at t = 0 and the last time; the later snapshot times are past the run.
    t = ds.snapshot_time.isel(domain=0, case=0).values
    assert t[0] == 0.0 and t[1] == pytest.approx(1e3) and np.isnan(t[2:]).all()
    np.testing.assert_allclose(
        ds.h.isel(domain=0, case=0, snapshot=1).sel(x=100.0).values,
        np.interp(100.0, short_run.x.values, short_run.h.values[-1]),
    )
    assert ds.attrs["numerics"].startswith("t_end 1e+09")


class _Steady:
    def __init__(self, front_shift, stable=1):
        self.front_shift, self.stable = front_shift, stable

    def __call__(self, params, guess, **kwargs):
        front = float(osmofilm.observables(guess).front_position[-1])
        return xr.Dataset(
            attrs={
                "status": "steady",
                "steady_stable": self.stable,
                "steady_centre": front + self.front_shift,
            }
        )


@pytest.mark.parametrize(
    "steady, expected",
    [(_Steady(0.2), "arrested"), (_Steady(5.0), "undecided"), (_Steady(0.2, 0), "undecided")],
)
def test_an_undecided_case_is_arrested_only_if_a_stable_steady_front_matches(
    short_run, steady, expected, monkeypatch
):
    monkeypatch.setattr(fig4_cases, "STEADY_CHECK_AFTER", 0.0)  # the stand-in run is short

    def no_front(params, guess, **kwargs):
        raise ValueError("no travelling front (stand-in)")

    ds = fig4_cases.build(
        True,
        runner=lambda p, t, config: short_run,
        progress=False,
        steady=steady,
        front=no_front,
    )
    assert set(ds.regime.values.ravel()) == {expected}
    assert set(ds.regime_stepped.values.ravel()) == {"undecided"}
    source = "steady solver" if expected == "arrested" else "time stepping"
    assert set(ds.regime_source.values.ravel()) == {source}
    assert np.isfinite(ds.steady_front.values).all()


def test_a_short_undecided_run_is_not_sent_to_the_steady_solver(short_run):
    def steady(params, guess, **kwargs):
        raise AssertionError("asked about a run shorter than STEADY_CHECK_AFTER")

    ds = fig4_cases.build(
        True, runner=lambda p, t, config: short_run, progress=False, steady=steady
    )
    assert set(ds.regime.values.ravel()) == {"undecided"}
    assert np.isnan(ds.steady_front.values).all()


def test_a_finished_case_is_read_back_from_the_cache(tmp_path, short_run):
    calls = []

    def runner(params, t_end, config):
        calls.append(params)
        return short_run

    config = osmofilm.RunConfig(domain=osmofilm.Domain(300))
    first = fig4_cases.run_case(6e-6, 1e3, 1e3, config, cache=tmp_path, run=runner)
    again = fig4_cases.run_case(6e-6, 1e3, 1e3, config, cache=tmp_path, run=runner)
    assert len(calls) == 1 and len(list(tmp_path.glob("case-*.nc"))) == 1
    np.testing.assert_allclose(again.h.values, first.h.values)
    assert "osmotic_flux" in again  # derived fields are restored
    other = fig4_cases.run_case(6e-6, 1e4, 1e3, config, cache=tmp_path, run=runner)
    assert len(calls) == 2 and other is short_run


def test_the_scenario_is_registered_and_a_bad_domain_fails():
    assert SCENARIOS["fig4-cases"].figure == "Fig. 4a-f, 4i"
    with pytest.raises(ValueError, match="did you mean 'centred-2000'"):
        fig4_cases.case_config(True, "centred")


def test_fig4_draws_its_profile_panels_from_the_explicit_cases():
    plt = pytest.importorskip("matplotlib.pyplot")
    from osmofilm.study.figures import fig4
    from osmofilm.study.sweeps.synthetic import synthetic_cases, synthetic_sweep

    asked = []

    def cases(quick, store, workers, progress, **kwargs):
        asked.append(kwargs)
        return synthetic_cases(quick, **kwargs)

    ds = fig4.build(True, "store", domain="centred-2000", run_sweep=synthetic_sweep, cases=cases)
    assert asked == [{"domain": "centred-2000", "domains": ["centred-2000"]}]
    assert ds.case_h.dims == ("case", "case_x") and ds.sizes["case"] == 8
    assert str(ds.case_paper_regime.sel(case="d").values) == "arrested"
    fig = fig4.draw(ds)
    try:
        titles = [ax.get_title() for ax in fig.axes]
        assert titles[0].startswith("(a) s = 0.01, g = 6e-06")
        assert "paper: spreading (DIFFERS)" in titles[0]  # the stand-in is undecided
        assert any(t.startswith("(i) osmotic flux") for t in titles)
    finally:
        plt.close(fig)
