"""arrested_states: every arrested cap at one (s, g), found along the branch in g.

At s = 1e4 the branch of caps is S-shaped (a fold at g = 1.41596e-6): at g = 1.40e-6
a small stable cap and a wider unstable one, each a solution of the steady
equations on its own nodes (checked afresh on a fixed grid), the stable one the
cap arrested_state finds; below g* (1.3e-6) the stable cap alone, above the fold
(1.5e-6) none; a state saves, loads and seeds a continuation.  The slow tests
check the verdicts by a second route, time stepping from the caps, and the
alternating verdicts of the three-fold branch at s = 1e5.  Bad input is refused
with one-line messages.
"""

import numpy as np
import pytest

import osmofilm
from helpers import PSI, XI, H, M, P
from osmofilm import Grid, Parameters, State
from osmofilm.model.parameters import parameters_of
from osmofilm.run.continuation import start_of
from osmofilm.solve.dae import FilmDAE
from osmofilm.solve.pinned import row_scales

S = 1e4


@pytest.fixture(scope="module")
def caps():
    """The arrested states at s = 1e4, g = 1.40e-6 (the default seed's guess run
    and the branch, ~5 s)."""
    return osmofilm.arrested_states(Parameters(softness=S, growth_rate=1.40e-6))


def _front(ds) -> float:
    return float(osmofilm.observables(ds).front_position[0])


def _steady_residual(ds) -> float:
    """max |F(y, 0)| / scale of the stored fields on a fresh fixed-grid DAE on the
    state's nodes: independent of the pinned solver and its band centre."""
    dae = FilmDAE(parameters_of(ds), Grid(ds.x.values, settings={"kind": "check"}))
    y = np.empty(dae.size)
    names = {H: "h", PSI: "psi", XI: "xi", P: "pressure", M: "chemical_potential"}
    for var, name in names.items():
        y[var :: dae.nvar] = ds[name].values[0]
    res = np.empty(dae.size)
    dae.residual(0.0, y, np.zeros(dae.size), res)
    return float(np.max(np.abs(res) / row_scales(dae, y)))


def test_a_stable_and_an_unstable_cap_coexist_below_the_fold(caps):
    assert len(caps) >= 2
    fronts = [_front(ds) for ds in caps]
    assert fronts == sorted(fronts)
    assert [ds.attrs["steady_front"] for ds in caps] == pytest.approx(fronts, rel=1e-12)
    for index, ds in enumerate(caps):
        assert ds.attrs["kind"] == "arrested_state" and ds.attrs["steady_method"] == "pinned"
        assert ds.attrs["param_growth_rate"] == 1.40e-6 and ds.attrs["param_softness"] == S
        assert ds.attrs["steady_branch_index"] == index
        assert ds.attrs["steady_branch_count"] == len(caps)
        assert ds.attrs["steady_residual"] < 1e-3
        assert _steady_residual(ds) < 1e-3
    small, wide = caps[0], caps[1]
    assert small.attrs["steady_stability"] == "stable" and small.attrs["steady_stable"] == 1
    assert wide.attrs["steady_stability"] == "unstable"
    assert wide.attrs["steady_leading_growth_rate"] > 0 > small.attrs["steady_leading_growth_rate"]
    # the small cap on the seed's sheet, the wide one past the fold
    assert small.attrs["steady_branch_folds"] == 0 and wide.attrs["steady_branch_folds"] == 1
    assert fronts[0] == pytest.approx(447.06, abs=0.1) and fronts[1] == pytest.approx(629.7, abs=1)


def test_the_stable_cap_is_the_one_arrested_state_finds(caps):
    single = osmofilm.arrested_state(Parameters(softness=S, growth_rate=1.40e-6))
    assert _front(caps[0]) == pytest.approx(_front(single), rel=1e-4)
    assert set(single.data_vars) == set(caps[0].data_vars)
    assert {k for k in single.attrs if k.startswith("steady_")} <= set(caps[0].attrs)


def test_a_state_saves_loads_and_starts_a_continuation(caps, tmp_path):
    osmofilm.save(caps[1], tmp_path / "cap.nc")
    back = osmofilm.load(tmp_path / "cap.nc")
    assert back.attrs["steady_stability"] == "unstable"
    assert back.attrs["steady_branch_direction"] == "up"
    assert back.attrs["steady_branch_growth_rate_range"] == pytest.approx([1.4e-6 / 3, 4.2e-6])
    kind, params, _, z = start_of(back)  # Newton from it: a solution of its parameters
    assert kind == "arrested_state" and params.growth_rate == 1.40e-6
    assert float(z[-1]) == pytest.approx(back.attrs["steady_centre"], abs=1e-6)


# slow suite: keeps the default suite under 3 minutes from a clean clone with a cold
# cache of generated code (tests/MOVED.md)
@pytest.mark.slow
def test_below_g_star_only_the_stable_cap_and_above_the_fold_none(caps):
    # From the caps at 1.40e-6 as seeds (no guess run): the same branch.
    below = osmofilm.arrested_states(
        Parameters(softness=S, growth_rate=1.3e-6), seeds=caps, default_seed=False
    )
    assert len(below) == 1 and below[0].attrs["steady_stability"] == "stable"
    assert _front(below[0]) == pytest.approx(380.8, abs=0.5)  # test_continuation's cap
    above = osmofilm.arrested_states(
        Parameters(softness=S, growth_rate=1.5e-6), seeds=caps[:1], default_seed=False
    )
    assert not [ds for ds in above if ds.attrs["steady_stability"] == "stable"]
    assert not [ds for ds in above if _front(ds) < 1000.0]


def test_bad_input_is_refused(caps):
    with pytest.raises(ValueError, match="Parameters"):
        osmofilm.arrested_states("s = 1e4")
    with pytest.raises(ValueError, match="needs g > 0"):
        osmofilm.arrested_states(Parameters(softness=S, growth_rate=0.0))
    params = Parameters(softness=S, growth_rate=1.4e-6)
    with pytest.raises(ValueError, match="growth_rate_min <= g"):
        osmofilm.arrested_states(params, growth_rate_min=2e-6)
    with pytest.raises(ValueError, match="end_margin"):
        osmofilm.arrested_states(params, end_margin=-1.0)
    with pytest.raises(ValueError, match="no seed"):
        osmofilm.arrested_states(params, default_seed=False)
    with pytest.raises(ValueError, match="result of arrested_state"):
        osmofilm.arrested_states(params, seeds=["a drop"])
    with pytest.raises(ValueError, match="differ from params in softness"):
        osmofilm.arrested_states(params.replace(softness=2e4), seeds=caps[:1])


def _perturbed(ds, factor: float) -> State:
    """The cap with its film height above the precursor scaled by ``factor`` (phi kept)."""
    h, psi, xi = (ds[k].values[0] for k in ("h", "psi", "xi"))
    scaled = 1.0 + factor * (h - 1.0)
    grid = Grid(ds.x.values, settings={"kind": "given"})
    return State(scaled, psi / h * scaled, xi, grid=grid)


@pytest.mark.slow  # three runs to 2e10 on the regrid mesh (~50 s on one core)
def test_time_stepping_leaves_the_unstable_cap_and_keeps_the_stable_one(caps):
    """The second route to the verdicts: the unstable cap's mode grows at 9.4e-10 / T,
    so a 1 % perturbation takes ~5e9 T to show; the stable cap stays.  On the regrid
    mesh: on the moving mesh the shrinking cap overshoots the stable one (to 429 L at
    1.1e10), turns and spreads (1276 L at 2e10), which no steady state explains."""
    params = Parameters(softness=S, growth_rate=1.40e-6)
    small, wide = _front(caps[0]), _front(caps[1])
    times = np.geomspace(1e9, 2e10, 25)

    def fronts(ds, factor):
        run = osmofilm.simulate(
            params, 2e10, initial=_perturbed(ds, factor), times=times, mesh="regrid"
        )
        return osmofilm.observables(run).front_position.values

    shrunk, swollen = fronts(caps[1], 0.99), fronts(caps[1], 1.01)
    # monotone down to the stable cap (447.2 L on the regrid mesh against 447.06 L steady)
    assert np.all(np.diff(shrunk) < 1e-2) and shrunk[-1] == pytest.approx(small, rel=1e-3)
    assert swollen[-1] > wide + 50.0
    kept = fronts(caps[0], 1.0)
    assert kept == pytest.approx(small, rel=1e-3)


@pytest.mark.slow  # its own guess run and branch at s = 1e5 (~6 s)
def test_two_stable_caps_coexist_on_a_stiffer_s_shaped_branch():
    """s = 1e5: folds at g = 4.28309e-6 (front 236 L), 4.24750e-6 (327 L) and 4.30576e-6
    (1037 L), so at 4.27e-6 the verdicts alternate along the branch: the small cap,
    an unstable one, a second stable cap and the unstable one near the domain end."""
    caps = osmofilm.arrested_states(Parameters(softness=1e5, growth_rate=4.27e-6))
    verdicts = [ds.attrs["steady_stability"] for ds in caps]
    assert verdicts == ["stable", "unstable", "stable", "unstable"]
    assert [ds.attrs["steady_branch_folds"] for ds in caps] == [0, 1, 2, 3]
    assert [_front(ds) for ds in caps] == pytest.approx([219.3, 264.9, 427.1, 1660.0], abs=1.0)
