"""One verdict per run (osmofilm.verdict): time stepping, then Newton and the
travelling front from the run's own last state; the class never contradicts them."""

import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm.study.analysis import STEADY_MATCH, classify, observables
from osmofilm.study.sweeps.combine import combine


@pytest.fixture(scope="module")
def arresting_run():
    """The default drop at s = 1e4, g = 1.3e-6 to 1e8: still creeping at 7.7e-7 L/T,
    22 L short of the arrested drop at 380.8 L (about 3 s)."""
    return osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6), 1e8)


@pytest.fixture(scope="module")
def spreading_run():
    """The default drop at s = 1e4, g = 5.3e-6 to 3e6: a steadily spreading front."""
    return osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6), 3e6)


@pytest.fixture(scope="module")
def short_run():
    """A run too short to classify, on a small domain (a stand-in state)."""
    return osmofilm.simulate(
        osmofilm.Parameters(softness=1e3, growth_rate=6e-6),
        1e3,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(300), output=osmofilm.OutputSettings(count=8)
        ),
    )


def test_a_creeping_run_is_arrested_by_the_steady_solver(arresting_run):
    assert classify(arresting_run) == "undecided"
    v = osmofilm.verdict(arresting_run)
    assert (v.regime, v.source, v.stepped) == ("arrested", "steady solver", "undecided")
    # The front still creeps towards the stable arrested drop ahead of it, and no
    # travelling front spreads at these parameters (its edge recedes).
    assert v.steady_stability == "stable" and v.steady_leading_growth_rate < 0
    assert v.speed > 0 and v.decelerating
    assert v.front == pytest.approx(float(observables(arresting_run).front_position[-1]))
    assert 10.0 < v.steady_front - v.front < 30.0
    assert v.steady_front == pytest.approx(380.8, abs=0.5)
    assert v.front_speed < 0 and v.steady_residual < 1e-3
    attrs = v.as_attrs()
    assert attrs["verdict_regime"] == "arrested" and attrs["verdict_decelerating"] == 1


def test_a_spreading_run_stays_spreading_from_time_stepping(spreading_run):
    v = osmofilm.verdict(spreading_run)
    assert (v.regime, v.source, v.stepped) == ("spreading", "time stepping", "spreading")
    assert v.front_speed > 0 and np.isnan(v.steady_front) and v.steady_error
    assert "travelling front spreads" in v.reason


def test_bad_input_gives_a_clear_error(short_run):
    with pytest.raises(ValueError, match="xarray.Dataset"):
        osmofilm.verdict(short_run.h)
    with pytest.raises(ValueError, match="checkpoint state"):
        osmofilm.verdict(observables(short_run))
    with pytest.raises(ValueError, match="Parameters"):
        osmofilm.verdict(short_run, params={"softness": 1e3})
    with pytest.raises(ValueError, match="match must be > 0"):
        osmofilm.verdict(short_run, match=0.0)
    with pytest.raises(ValueError, match="min_time"):
        osmofilm.verdict(short_run, min_time=-1.0)
    # Time stepping alone needs no state.
    assert osmofilm.verdict(observables(short_run), steady=False).source == "time stepping"


def _steady(shift, stability="stable"):
    """A stand-in of arrested_state: a steady front ``shift`` L from the run's."""

    def solve(params, guess, **kwargs):
        front = float(observables(guess).front_position[-1])
        return xr.Dataset(
            attrs={
                "status": "steady",
                "steady_front": front + shift,
                "steady_stability": stability,
                "steady_stable": int(stability == "stable"),
                "steady_leading_growth_rate": -1e-8 if stability == "stable" else 1e-8,
                "steady_residual": 1e-6,
            }
        )

    return solve


def _fails(params, guess, **kwargs):
    raise osmofilm.run.steady.SteadyStateError("no convergence")


class _Front:
    def __init__(self, speed):
        self.speed = speed

    def __call__(self, params, guess, **kwargs):
        return self


@pytest.mark.parametrize(
    "arrested, front, regime, source",
    [
        # at a stable (or marginal) state: arrested, whatever the front says
        (_steady(0.5 * STEADY_MATCH), _Front(1e-5), "arrested", "steady solver"),
        (_steady(-0.5, "marginal"), _Front(1e-5), "arrested", "steady solver"),
        # ahead of the moving front, no spreading front: it relaxes into the state
        (_steady(20.0), _Front(-5e-7), "arrested", "steady solver"),
        (_steady(20.0), _fails, "arrested", "steady solver"),
        # behind it, or unstable: the travelling front decides
        (_steady(-20.0), _Front(1e-5), "spreading", "steady solver"),
        (_steady(0.1, "unstable"), _Front(1e-5), "spreading", "steady solver"),
        # neither route decides
        (_fails, _fails, "undecided", "time stepping"),
        (_steady(-20.0), _Front(-5e-7), "undecided", "time stepping"),
    ],
)
def test_the_rules_on_stand_in_solvers(arresting_run, arrested, front, regime, source):
    # The run's front advances (v > 0) and time stepping leaves it undecided.
    v = osmofilm.verdict(arresting_run, arrested=arrested, front=front)
    assert v.stepped == "undecided" and v.speed > 0
    assert (v.regime, v.source) == (regime, source), v.reason


def test_spreading_is_undecided_where_no_travelling_front_spreads(spreading_run):
    v = osmofilm.verdict(spreading_run, arrested=_fails, front=_Front(-5e-7))
    assert (v.regime, v.source, v.stepped) == ("undecided", "steady solver", "spreading")


def test_a_stationary_front_at_an_unstable_state_is_undecided(short_run):
    # The stand-in's observables say 'arrested' (its last state held over 1e8).
    t = np.linspace(0.0, 1e8, 41)
    fake = short_run.isel(time=[-1] * t.size).assign_coords(time=t)
    fake.attrs = dict(short_run.attrs)
    assert classify(fake) == "arrested"
    v = osmofilm.verdict(fake, arrested=_steady(0.0, "unstable"), front=_fails)
    assert (v.regime, v.source) == ("undecided", "steady solver")
    v = osmofilm.verdict(fake, arrested=_fails, front=_fails)
    assert (v.regime, v.source) == ("arrested", "time stepping")


def test_a_front_at_the_domain_end_spreads_without_asking(short_run):
    run = short_run.copy()
    run.attrs["status"] = "front_reached_end"
    v = osmofilm.verdict(run, arrested=_fails, front=_fails)
    assert (v.regime, v.source) == ("spreading", "time stepping") and not v.steady_error


def test_a_sweep_keeps_the_verdict_and_its_evidence(arresting_run):
    settings = osmofilm.SweepSettings(t_end=1e3, verdict=True)
    assert osmofilm.SweepSettings.from_dict(settings.as_dict()) == settings
    # Without it the settings (the points' keys) are those of earlier versions.
    assert "verdict" not in osmofilm.SweepSettings(t_end=1e3).as_dict()
    v = osmofilm.verdict(arresting_run, arrested=_steady(20.0), front=_Front(-5e-7))
    point = xr.Dataset(attrs={"regime": v.regime, "regime_source": v.source, **v.as_attrs()})
    sw = combine({"softness": np.array([1e3])}, [point], settings, osmofilm.Parameters())
    assert sw.regime_source.values.tolist() == ["steady solver"]
    assert sw.verdict_steady_front.values[0] == pytest.approx(v.steady_front)
    assert sw.verdict_front_speed.attrs["units"] == "L/T"
    assert sw.verdict_stepped.values.tolist() == ["undecided"]


def test_the_creeping_run_to_1e9_is_at_its_arrested_state():
    """The fig4 cell s = 1e4, g = 1.3e-6 run as the full diagram runs it (to 1e9,
    about 4 s): the steady front matches the run's last front within 1 L."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
    run = osmofilm.simulate(params, 1e9, stop=osmofilm.StopRules(when_arrested=True))
    v = osmofilm.verdict(run)
    assert classify(run) == "undecided"  # the front still creeps at 7e-11 L/T
    assert (v.regime, v.source, v.steady_stability) == ("arrested", "steady solver", "stable")
    assert abs(v.steady_front - v.front) <= STEADY_MATCH
