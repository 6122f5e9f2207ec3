"""Stability verdicts judged against a stated scale (osmofilm.run.steady.StabilityVerdict):
the leading growth rate of the arrested branch in g at s = 1e4 changes sign at its fold
and nowhere else, the fold itself is marginal, rates below the scale are marginal, and
the Newton solver's bordered pencil (whose rates near a fold are spurious) is not what
is reported."""

import math

import numpy as np
import pytest

import osmofilm
from osmofilm import Parameters
from osmofilm.run import steady
from osmofilm.run.continuation import start_of
from osmofilm.solve.pinned import growth_rates


@pytest.fixture(scope="module")
def cap():
    """The arrested cap at s = 1e4, g = 1.3e-6 (front 380.8 L), from a guess run to
    t = 1e7 (~1.5 s; the default guess to 1e8 gives the same cap, its leading rate
    within 1e-12 / T, in ~5 s)."""
    return osmofilm.arrested_state(Parameters(softness=1e4, growth_rate=1.3e-6), t_guess=1e7)


@pytest.fixture(scope="module")
def past_fold(cap):
    """The branch in g from the cap through its fold at g = 1.41596e-6 and two points
    beyond (~1.5 s)."""
    return osmofilm.continuation(cap, "growth_rate", 3e-6, max_steps=8)


def test_the_cap_carries_its_verdict_and_the_scale_it_was_judged_against(cap):
    a = cap.attrs
    assert a["steady_stability"] == "stable" and a["steady_stable"] == 1
    rate, scale = a["steady_leading_growth_rate"], a["steady_stability_scale"]
    assert rate == pytest.approx(-1.542e-8, rel=1e-3)
    # The scale is the largest of its three stated terms; here the horizon's.
    assert a["steady_stability_horizon"] == steady.STABILITY_HORIZON == 1e10
    terms = (1 / a["steady_stability_horizon"], a["steady_stability_discretisation"])
    assert scale == max(*terms, a["steady_stability_round_off"]) == 1e-10
    # The two discretisations (nodes following the front / fixed) agree to < 1e-10.
    assert a["steady_stability_discretisation"] == pytest.approx(
        abs(rate - a["steady_growth_rate_fixed_grid"])
    )
    assert 1e-11 < a["steady_stability_discretisation"] < 1e-10
    assert 0 < a["steady_stability_round_off"] < 1e-12


def test_the_leading_rate_changes_sign_at_the_fold_and_nowhere_else(past_fold):
    branch = past_fold
    assert branch.attrs["status"] == "max_steps"
    (k,) = np.flatnonzero(branch.fold.values)
    g, rate = branch.growth_rate.values, branch.leading_growth_rate.values
    assert np.all(np.diff(g[: k + 1]) > 0) and np.all(np.diff(g[k:]) < 0)
    assert k + 2 < g.size  # points on both sides
    # One sign change, between the fold and the point before it.
    changes = np.flatnonzero(np.diff(np.sign(rate)))
    assert changes.tolist() == [k - 1]
    # Resolved signs away from the fold, marginal at it; the neighbours of the fold may be
    # marginal too when the step lands within the scale of it (a point 2e-13 in g before
    # the fold has a rate of -1e-11 / T).
    verdicts = branch.stability.values.tolist()
    scale = branch.stability_scale.values
    resolved = np.abs(rate) > scale
    assert verdicts[k] == "marginal" and not resolved[k]
    assert np.all(resolved[: k - 1]) and np.all(resolved[k + 2 :])
    expected = np.where(~resolved, "marginal", np.where(rate < 0, "stable", "unstable"))
    assert verdicts == expected.tolist()
    assert set(verdicts[:k]) <= {"stable", "marginal"} and verdicts[0] == "stable"
    assert set(verdicts[k + 1 :]) <= {"unstable", "marginal"} and verdicts[-1] == "unstable"
    assert branch.stable.values.tolist() == [int(v == "stable") for v in verdicts]


def test_the_branch_stopped_at_its_fold_ends_marginal(cap):
    branch = osmofilm.continuation(cap, "growth_rate", 3e-6, stop_at_fold=True)
    assert branch.attrs["status"] == "fold" and branch.fold.values[-1] == 1
    assert branch.attrs["folds"] == pytest.approx(1.41596e-6, rel=1e-4)
    end = branch.isel(point=-1)
    assert str(end.stability.values) == "marginal" and int(end.stable) == 0
    assert abs(float(end.leading_growth_rate)) < float(end.stability_scale) == 1e-10
    # before it stable (the point next to the fold may fall within the scale of it)
    assert set(branch.stability.values[:-2]) == {"stable"}
    assert str(branch.stability.values[-2]) in ("stable", "marginal")


def test_a_rate_below_the_scale_is_marginal():
    assert steady.judge_stability(-2e-10).verdict == "stable"
    assert steady.judge_stability(-0.9e-10).verdict == "marginal"
    assert steady.judge_stability(+0.9e-10).verdict == "marginal"
    assert steady.judge_stability(+2e-10).verdict == "unstable"
    # Each term of the scale can decide.
    shorter = steady.judge_stability(-5e-10, horizon=1e9)
    assert (shorter.verdict, shorter.scale, shorter.stable) == ("marginal", 1e-9, 0)
    coarse = steady.judge_stability(-5e-10, discretisation=7e-10)
    assert (coarse.verdict, coarse.scale) == ("marginal", 7e-10)
    noisy = steady.judge_stability(3e-10, round_off=4e-10)
    assert (noisy.verdict, noisy.scale) == ("marginal", 4e-10)
    # A term that is not known does not count.
    assert steady.judge_stability(-5e-10, discretisation=math.nan).scale == 1e-10
    with pytest.raises(ValueError, match="horizon must be > 0"):
        steady.judge_stability(-1e-9, horizon=0.0)


def test_the_newton_pencil_is_not_reported_near_a_fold(past_fold):
    """The bordered pencil of the Newton solve (the front position massless) forbids the
    translation of the front: near the fold its leading rates are 1e-7 to 1e-6 / T, of
    either sign (+1.8e-6 just before it), while the physical rate is about 1e-9 / T."""
    branch = past_fold
    (k,) = np.flatnonzero(branch.fold.values)
    _, params, factory, z = start_of(branch)  # the last point, two beyond the fold
    problem = factory(params)
    physical = steady.pinned_stability(problem, z)
    assert physical.rate == pytest.approx(float(branch.leading_growth_rate[-1]), rel=1e-3)
    assert 1e-10 < physical.rate < 1e-8
    newton_pencil = growth_rates(problem.jacobian(z), problem.mass())[0].real
    assert abs(newton_pencil - physical.rate) > 100 * abs(physical.rate)
