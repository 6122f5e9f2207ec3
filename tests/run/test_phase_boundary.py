"""phase_boundary: g_c of the default drop, g_arrest_max and g_front over softness, with
the folds and sheets of the branch of arrested caps; each boundary checked by a second
route (Newton from a time-stepped guess, the travelling front solved afresh)."""

import numpy as np
import pytest

import osmofilm
from osmofilm.run.boundaries import arrested_branch

# One worker computes the shared boundary at s = 1e4 (tests/conftest.py) for this file
# and the "phase boundary" kind of tests/io/test_to_si_every_kind.py.
pytestmark = pytest.mark.xdist_group("boundary-1e4")

S = 1e4


@pytest.fixture(scope="module")
def boundary(boundary_at_1e4):
    # the wide-film seed is checked in the slow suite (test_a_wide_film_lands_...);
    # computed once for this file and test_to_si_every_kind.py (tests/conftest.py)
    assert S == 1e4
    return boundary_at_1e4


def test_the_three_boundaries_at_s_1e4_and_the_bistable_band(boundary):
    b = boundary.sel(softness=S)
    g_c, g_a, g_f = (
        float(b[v])
        for v in ("growth_rate_critical", "growth_rate_arrest_max", "growth_rate_front_stops")
    )
    assert str(b.status.values) == "ok"
    # The S-shaped branch: a stable sheet up to the first fold, an unstable one back
    # to lower g, turns close to g_front.
    kinds = [str(k) for k in b.fold_type.values if str(k)]
    assert kinds[:3] == ["max", "min", "max"]
    stability = [str(v) for v in b.sheet_stability.values if str(v)]
    assert stability[:2] == ["stable", "unstable"]
    folds = b.growth_rate_fold.values[: len(kinds)]
    # The drop's boundary is the first fold, the largest g of a stable sheet.
    assert g_c == g_a == pytest.approx(folds[0], rel=1e-12)
    assert g_c == pytest.approx(1.41596e-6, rel=1e-4)  # arrested_states' fold
    # Below g_c and above g_front: stable caps and advancing fronts coexist.
    assert g_f < g_c and str(b.band.values) == "bistable"
    assert g_f == pytest.approx(1.3866e-6, rel=1e-4)
    # The second and third folds turn just below g_front (by 6e-4 and 9e-5 of it):
    # the wide caps approach the semi-infinite film's stop.
    assert folds[1] < folds[2] < g_f < g_c
    assert (g_f - folds[1]) / g_f < 1e-3


@pytest.mark.slow
def test_g_front_is_where_a_freshly_solved_front_changes_direction(boundary):
    """The travelling front solved by Newton at fixed g (its own guess run, no
    continuation) advances just above g_front and recedes just below it."""
    g_f = float(boundary.growth_rate_front_stops.sel(softness=S))
    params = osmofilm.Parameters(softness=S, growth_rate=1.1 * g_f)
    guess = osmofilm.simulate(params, 3e7, times=[1.5e7, 3e7])
    speed = {
        f: osmofilm.travelling_front(params.replace(growth_rate=f * g_f), guess, speed=1e-9).speed
        for f in (1.0 - 2e-3, 1.0 + 2e-3)
    }
    assert speed[1.0 - 2e-3] < 0.0 < speed[1.0 + 2e-3]
    # v is nearly linear in g across the root (dv/dg ~ 6e-3 L at s = 1e4).
    assert abs(speed[1.0 + 2e-3] + speed[1.0 - 2e-3]) < 0.05 * (
        speed[1.0 + 2e-3] - speed[1.0 - 2e-3]
    )


@pytest.mark.slow
def test_just_below_g_c_the_default_drop_arrests_as_a_stable_cap(boundary):
    """Time stepping of the default drop to 1e8 and Newton from it find the stable cap
    of the first sheet 0.5 % below g_c."""
    g_c = float(boundary.growth_rate_critical.sel(softness=S))
    state = osmofilm.arrested_state(osmofilm.Parameters(softness=S, growth_rate=0.995 * g_c))
    assert state.attrs["steady_stability"] == "stable"
    # The cap lies below the fold's (the first sheet grows with g).
    front = float(osmofilm.observables(state).front_position[0])
    assert front < float(boundary.front_critical.sel(softness=S))


@pytest.mark.slow
def test_arrested_branch_folds_alternate_and_end_at_the_domain_end():
    seed = osmofilm.arrested_state(
        osmofilm.Parameters(softness=S, growth_rate=1.2e-6), method="pinned", t_guess=3e7
    )
    branch = arrested_branch(seed, end_margin=300.0)
    assert branch.status == "ended" and "beyond 1700 L" in branch.message
    types = [branch.fold_type(i) for i in branch.folds]
    assert all(a != b for a, b in zip(types, types[1:]))  # a max, then a min, ...
    # Each sheet is monotone in g and joins the next at a fold.
    for sheet, nxt in zip(branch.sheets, branch.sheets[1:]):
        assert sheet.stop == nxt.start and branch.fold[sheet.stop]
        g = branch.growth_rate[sheet.start : sheet.stop + 1]
        assert np.all(np.diff(g) > 0) or np.all(np.diff(g) < 0)
    assert np.all(np.diff(branch.front) > 0)  # the caps grow along the branch


@pytest.mark.slow
def test_above_the_upper_cusp_g_c_follows_the_switch_of_fold():
    """Between s = 7.3e4 and 7.5e4 the largest fold of a stable sheet switches from the
    first fold to the third: g_c (the first fold alone before) dropped by 1 % there.
    Now it is continuous and smooth: its slope d ln g_c / d ln s stays near 0.3 (0.26 to
    0.31) across the switch, where a jump of 1 % would give -0.9, and the fold that
    carries it changes."""
    s = [7.0e4, 7.3e4, 7.5e4, 8.0e4, 1e5]
    ds = osmofilm.phase_boundary(s, workers=2)
    g_c = ds.growth_rate_critical.values
    slope = np.diff(np.log(g_c)) / np.diff(np.log(s))
    assert np.all(slope > 0.2) and np.all(slope < 0.4), slope
    which = [
        int(np.nanargmin(np.abs(ds.growth_rate_fold.values[i] - g_c[i]))) for i in range(len(s))
    ]
    assert which[0] == 0 and which[-1] == 2
    assert np.array_equal(ds.growth_rate_critical.values, ds.growth_rate_arrest_max.values)
    # At s = 1e5 no stable cap exists between g_arrest_max and g_front: the creeping gap.
    assert str(ds.band.sel(softness=1e5).values) == "creeping gap"


@pytest.mark.slow
def test_a_wide_film_lands_on_the_drops_branch():
    """The second seed: a film of h0max = 300 run to 1e8 at the drop seed's g arrests on
    the drop's branch (the same cap), so no second branch is followed, and the
    boundaries are those without it."""
    with_film = osmofilm.phase_boundary([S], front=False)
    without = osmofilm.phase_boundary([S], front=False, film_seed=False)
    assert int(with_film.film_seed_on_branch[0]) == 1
    assert set(with_film.fold_branch.values.ravel()) <= {0, -1}
    assert float(with_film.film_seed_front[0]) == pytest.approx(264.8, abs=0.5)
    assert int(without.film_seed_on_branch[0]) == -1
    np.testing.assert_array_equal(
        with_film.growth_rate_critical.values, without.growth_rate_critical.values
    )


@pytest.mark.slow
def test_workers_give_the_result_of_one_process():
    s = [1e2, 1e5]
    one = osmofilm.phase_boundary(s, front=False)
    two = osmofilm.phase_boundary(s, front=False, workers=2)
    assert two.attrs["workers"] == 2
    for name in ("growth_rate_critical", "growth_rate_fold", "front_fold"):
        np.testing.assert_array_equal(one[name].values, two[name].values)
    # The eigenvalue solver starts from a random vector: the rates agree to round-off.
    np.testing.assert_allclose(
        one.sheet_leading_growth_rate.values, two.sheet_leading_growth_rate.values, rtol=1e-6
    )


def test_bad_input_is_rejected_clearly():
    with pytest.raises(ValueError, match="workers must be an int >= 1"):
        osmofilm.phase_boundary([1e4], workers=0)
    with pytest.raises(ValueError, match="non-empty sequence of values > 0"):
        osmofilm.phase_boundary([1e4, -1.0])
