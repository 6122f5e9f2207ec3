"""Continuation (osmofilm.solve.continuation, osmofilm.run.continuation): the stepper and
its fold location on algebraic problems, the arrested branch in g at s = 1e4 (stable
caps growing with g up to the fold, the arrest boundary), the front speed v(g), bad input."""

import numpy as np
import pytest
import scipy.sparse as sp

import osmofilm
from osmofilm import Parameters
from osmofilm.run import continuation as cont
from osmofilm.solve.continuation import ParameterFamily, pseudo_arclength


class Parabola:
    """z0^2 + lam = 0, z1 = 2 z0 (a fold at lam = 0), physical while lam < upper."""

    def __init__(self, upper=np.inf):
        self.upper = upper

    def residual(self, z, lam):
        return np.array([z[0] ** 2 + lam, z[1] - 2.0 * z[0]])

    def jacobian(self, z, lam):
        return sp.csc_matrix([[2.0 * z[0], 0.0], [-2.0, 1.0]])

    def norm(self, z, lam, res):
        return float(np.abs(res).max()) / 1e-10

    def physical(self, z, lam):
        return bool(lam < self.upper)


def test_the_stepper_locates_the_fold_of_an_algebraic_branch_and_passes_it():
    branch = pseudo_arclength(
        Parabola(), np.array([1.0, 2.0]), -1.0, 1.0, weights=np.ones(2), max_steps=40
    )
    assert branch.status == "max_steps"  # lambda = 1 lies beyond the fold: never reached
    (fold,) = branch.folds
    assert abs(fold.lam) < 1e-6 and abs(fold.z[0]) < 1e-3
    lam = np.array([p.lam for p in branch.points])
    z0 = np.array([p.z[0] for p in branch.points])
    i = branch.points.index(fold)
    assert np.all(np.diff(lam[: i + 1]) > 0) and np.all(np.diff(lam[i:]) < 0)
    assert np.all(z0[:i] > 0) and np.all(z0[i + 1 :] < 0)  # the other side of the fold
    arclength = np.array([p.arclength for p in branch.points])
    assert np.all(np.diff(arclength) > 0)
    # Stopping at the fold, and landing exactly on a target before it.
    at_fold = pseudo_arclength(
        Parabola(), np.array([1.0, 2.0]), -1.0, 1.0, weights=np.ones(2), stop_at_fold=True
    )
    assert at_fold.status == "fold" and at_fold.points[-1].fold
    reached = pseudo_arclength(Parabola(), np.array([1.0, 2.0]), -1.0, -0.25, weights=np.ones(2))
    assert reached.status == "reached" and reached.points[-1].lam == -0.25
    assert reached.points[-1].z[0] == pytest.approx(0.5, rel=1e-8)
    # Long steps, and still the points on a chosen grid of lambda.
    marked = pseudo_arclength(
        Parabola(),
        np.array([1.0, 2.0]),
        -1.0,
        -0.25,
        weights=np.ones(2),
        step=0.5,
        max_step=0.5,
        marks=[-0.9, -0.6, -0.4],
    )
    on = [p for p in marked.points if p.mark]
    assert [p.lam for p in on] == [-0.9, -0.6, -0.4]
    assert [p.z[0] for p in on] == pytest.approx(np.sqrt([0.9, 0.6, 0.4]), rel=1e-8)


def test_the_stepper_keeps_the_branch_when_it_fails():
    branch = pseudo_arclength(
        Parabola(upper=-0.5), np.array([1.0, 2.0]), -1.0, 0.0, weights=np.ones(2)
    )
    assert branch.status == "failed"
    assert "failed after lambda = " in branch.message and "unphysical" in branch.message
    assert len(branch.points) > 1 and all(p.lam < -0.5 for p in branch.points)
    with pytest.raises(ValueError, match="not a solution"):
        pseudo_arclength(Parabola(), np.array([1.1, 2.0]), -1.0, 0.0, weights=np.ones(2))


def test_a_parameter_family_continues_in_log_g():
    """z^2 = 1 - g / 2e-6 through the family's factory: the fold at g = 2e-6."""

    class Problem:
        def __init__(self, params):
            self.g = params.growth_rate

        def residual(self, z):
            return np.array([z[0] ** 2 - 1.0 + self.g / 2e-6])

        def jacobian(self, z):
            return sp.csc_matrix([[2.0 * z[0]]])

        def scaled_norm(self, z, res):
            return float(abs(res[0])) / 1e-10

        def physical(self, z):
            return True

    family = ParameterFamily(Problem, Parameters(growth_rate=1e-6), "growth_rate")
    z0 = np.array([np.sqrt(0.5)])
    branch = pseudo_arclength(
        family,
        z0,
        family.coordinate(1e-6),
        family.coordinate(1e-5),
        weights=np.ones(1),
        stop_at_fold=True,
    )
    assert branch.status == "fold"
    assert family.value(branch.folds[0].lam) == pytest.approx(2e-6, rel=1e-5)
    with pytest.raises(ValueError, match="did you mean 'growth_rate'"):
        ParameterFamily(Problem, Parameters(), "growth_rat")
    with pytest.raises(ValueError, match="scale='log' needs"):
        ParameterFamily(Problem, Parameters(growth_rate=0.0), "growth_rate")


@pytest.fixture(scope="module")
def arrested():
    """The arrested cap at s = 1e4, g = 1.3e-6 (front 380.8; its default guess run, ~10 s)."""
    return osmofilm.arrested_state(Parameters(softness=1e4, growth_rate=1.3e-6))


# slow suite: keeps the default suite under 3 minutes from a clean clone with a cold
# cache of generated code (tests/MOVED.md)
@pytest.mark.slow
def test_arrested_branch_in_g_grows_stably_to_the_fold(arrested):
    branch = osmofilm.continuation(arrested, "growth_rate", 1.4e-6)
    assert branch.attrs["status"] == "reached" and branch.attrs["branch_of"] == "arrested_state"
    g, front = branch.growth_rate.values, branch.front.values
    assert g[0] == pytest.approx(1.3e-6) and g[-1] == pytest.approx(1.4e-6, rel=1e-12)
    assert np.all(np.diff(g) > 0) and np.all(np.diff(front) > 0)
    assert front[0] == pytest.approx(380.8, abs=0.5) and np.all(branch.stable.values == 1)
    assert np.all(branch.fold.values == 0) and branch.attrs["param_softness"] == 1e4
    # On to the fold, from the end of that branch: the arrest boundary at s = 1e4
    # (time stepping arrests at 1.3e-6 and 1.4e-6, spreads at 1.43e-6 and 2e-6).
    folded = osmofilm.continuation(branch, "growth_rate", 3e-6, stop_at_fold=True)
    assert folded.attrs["status"] == "fold" and folded.fold.values[-1] == 1
    assert folded.attrs["folds"] == pytest.approx(1.41596e-6, rel=1e-4)
    assert float(folded.front[-1]) == pytest.approx(509.5, abs=2.0)
    assert abs(float(folded.leading_growth_rate[-1])) < 2e-10  # the zero eigenvalue


def test_a_failed_branch_says_where_and_keeps_the_points(arrested, monkeypatch):
    real = cont.pseudo_arclength

    def starved(*args, **kwargs):  # one Newton iteration per step: every step fails
        kwargs.update(max_newton=1, min_step=0.05)
        return real(*args, **kwargs)

    monkeypatch.setattr(cont, "pseudo_arclength", starved)
    with pytest.raises(osmofilm.ContinuationError, match="growth_rate = 1.3e-06") as info:
        osmofilm.continuation(arrested, "growth_rate", 2e-6, step=0.1)
    error = info.value
    assert error.branch.attrs["status"] == "failed" and error.branch.sizes["point"] == 1
    assert error.value == pytest.approx(1.3e-6) and error.residual < 1e-3


def test_bad_input_is_refused(arrested):
    with pytest.raises(ValueError, match="did you mean 'growth_rate'"):
        osmofilm.continuation(arrested, "growthrate", 2e-6)
    with pytest.raises(ValueError, match="result of arrested_state or travelling_front"):
        osmofilm.continuation(arrested.drop_attrs(), "growth_rate", 2e-6)
    with pytest.raises(ValueError, match="growth_rate"):
        osmofilm.continuation(arrested, "growth_rate", -1e-6)  # out of range
    wrong = arrested.copy()
    wrong.attrs = dict(arrested.attrs, param_growth_rate=8e-6)  # no arrested cap there
    with pytest.raises(ValueError, match="not a solution"):
        osmofilm.continuation(wrong, "growth_rate", 9e-6)


# slow suite: keeps the default suite under 3 minutes from a clean clone with a cold
# cache of generated code (tests/MOVED.md)
@pytest.mark.slow
def test_front_speed_rises_with_g():
    """The rigid substrate (s = 1e-2): a front from its default guess (~2 s), continued
    down in g: v(g) increasing, every front judged stable (every fifth point: an
    eigenvalue solve costs about a second on the front's grid)."""
    front = osmofilm.travelling_front(Parameters(softness=1e-2, growth_rate=6e-6))
    branch = osmofilm.continuation(front, "growth_rate", 4e-6, max_steps=20, stability_every=5)
    assert branch.attrs["status"] == "reached" and branch.attrs["branch_of"] == "travelling_front"
    g, v = branch.growth_rate.values, branch.speed.values
    assert v[0] == pytest.approx(front.speed) and np.all(np.diff(g) < 0)
    assert np.all(np.diff(v) < 0) and v[-1] > 0
    judged = branch.stable.values[branch.stable.values >= 0]
    assert judged.size >= 2 and np.all(judged == 1)


# -- folds continued in a second parameter ---------------------------------------------
class Cusp:
    """z^3 - a z + lam = 0 at fixed (a, lam): folds where 3 z^2 = a, i.e. on the curve
    lam = 2 (a / 3)^(3/2) (the fold branch z = +sqrt(a / 3))."""

    def __init__(self, a, lam):
        self.a, self.lam = a, lam

    def residual(self, z):
        return np.array([z[0] ** 3 - self.a * z[0] + self.lam])

    def jacobian(self, z):
        return sp.csc_matrix([[3.0 * z[0] ** 2 - self.a]])

    def scaled_norm(self, z, res):
        return float(abs(res[0])) / 1e-12

    def physical(self, z):
        return True


def test_the_fold_of_an_algebraic_family_is_followed_in_a_second_parameter():
    from osmofilm.solve.fold import FoldFamily

    a0 = 3.0  # fold at z = 1, lam = 2
    family = FoldFamily(Cusp, np.array([1.0]), a0, 2.0, a_tol=1e-9)
    Z0 = np.array([1.0, a0])
    assert np.allclose(family.residual(Z0, 2.0), 0.0, atol=1e-12)
    curve = pseudo_arclength(
        family,
        Z0,
        2.0,
        0.25,
        weights=np.ones(2),
        step=0.05,
        max_step=0.2,
        tol=1e-3,
        measure=lambda Z, lam: (family.refresh(), {})[1],
    )
    assert curve.status == "reached"
    for point in curve.points:
        z, a = point.z
        assert z == pytest.approx(np.sqrt(a / 3.0), rel=1e-6)
        assert point.lam == pytest.approx(2.0 * (a / 3.0) ** 1.5, rel=1e-6)
    assert curve.points[-1].z[1] == pytest.approx(3.0 * (0.125) ** (2.0 / 3.0), rel=1e-6)


# slow suite: keeps the default suite under 3 minutes from a clean clone with a cold
# cache of generated code (tests/MOVED.md)
@pytest.mark.slow
def test_the_arrest_boundary_followed_as_a_fold_curve_matches_single_fold_searches(arrested):
    # The fold of the s = 1e4 arrested branch in g, followed in s to 1.2e4 ...
    # (no stability verdicts along the branches: the fold is what is compared)
    folded = osmofilm.continuation(
        arrested, "growth_rate", 3e-6, stop_at_fold=True, stability_every=0
    )
    curve = osmofilm.fold_curve(folded, "softness", 1.2e4)
    assert curve.attrs["status"] == "reached" and curve.attrs["kind"] == "fold_curve"
    assert float(curve.softness[0]) == pytest.approx(1e4)
    assert float(curve.growth_rate[0]) == pytest.approx(1.41596e-6, rel=1e-4)
    assert np.all(np.diff(curve.growth_rate.values) > 0)  # g_c rises with s here
    # ... against the fold found afresh at s = 1.2e4 (the cap continued in s, then in g)
    moved = osmofilm.continuation(arrested, "softness", 1.2e4, stability_every=0)
    again = osmofilm.continuation(moved, "growth_rate", 3e-6, stop_at_fold=True, stability_every=0)
    assert float(curve.growth_rate[-1]) == pytest.approx(again.attrs["folds"], rel=1e-4)
    with pytest.raises(ValueError, match="ending at a fold"):
        osmofilm.fold_curve(moved, "softness", 1e5)
    with pytest.raises(ValueError, match="must differ"):
        osmofilm.fold_curve(folded, "growth_rate", 1e-5)
