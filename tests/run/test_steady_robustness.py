"""Runs and steady solvers started from states a careful user builds by hand.

A compressed arrested cap on the moving mesh, a state on a grid coarser at its front
than the default fine spacing (time stepped with regridding, or handed to
``arrested_state``), and the phase boundary from its default start at a rigid
substrate: each either works or fails at once with an error saying what to change.
"""

import numpy as np
import pytest

import osmofilm
from osmofilm.run.trackers import Tracker

ARRESTED = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)


@pytest.fixture(scope="module")
def arrested_cap():
    """The arrested cap of s = 1e4, g = 1.3e-6 (front ~380.8 L) on its pinned grid."""
    return osmofilm.arrested_state(ARRESTED, t_guess=1e7)


def compressed(cap, factor=1.3):
    """The cap's fields f(x) replaced by f(factor x) on the same grid: the film
    squeezed towards the axis, its front at ~380.8 / factor."""
    x = cap.x.values
    fields = {
        name: np.interp(x * factor, x, cap[name].isel(time=0).values) for name in ("h", "psi", "xi")
    }
    return osmofilm.State(**fields, grid=osmofilm.Grid(x))


def test_a_compressed_arrested_cap_runs_on_the_moving_mesh(arrested_cap):
    """The band follows the first fast retreat of the squeezed cap and turns back to
    its front (it used to keep replanning a ramp that never started, ran out of the
    domain behind the cap and failed with a bare ValueError at t ~ 680)."""
    state = compressed(arrested_cap)
    start = osmofilm.observables(
        osmofilm.simulate(ARRESTED, 1.0, initial=state, mesh="fixed", times=[1.0])
    ).front_position
    ds = osmofilm.simulate(ARRESTED, 2e3, initial=state, mesh="moving")
    assert ds.attrs["status"] == "completed"
    front = osmofilm.observables(ds).front_position.values
    assert 280 < float(start[0]) < 300 and np.all(np.abs(front - float(start[0])) < 10)
    # The band is where the front is, not at the axis.
    assert abs(float(ds.tracked_front[-1]) - front[-1]) < 1.0
    assert ds.attrs["run_band_replans"] > 0


class SendBandBack(Tracker):
    """Drives the band centre backwards at 10 L/T: out of the domain after ~5 T."""

    def check(self, run, front):
        motion = run.mesh.geometry.motion
        if motion.target != -10.0:
            motion.replan(run.t, target=-10.0, ramp=1.0)


def test_a_band_that_leaves_the_domain_fails_as_a_simulation_error():
    """Not a bare ValueError from inside IDA: a SimulationError, its one-line message
    naming the band's centre and the way out, with the run so far."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    with pytest.raises(osmofilm.SimulationError) as caught:
        osmofilm.simulate(
            params, 1e3, domain=osmofilm.Domain(300), mesh="moving", trackers=[SendBandBack()]
        )
    exc = caught.value
    message = str(exc)
    assert exc.status == "mesh_failure" and "\n" not in message
    assert "band centre reached c = " in message and "mesh='regrid'" in message
    assert exc.dataset.attrs["status"] == "mesh_failure" and exc.position < 0


def test_a_state_without_a_film_starts_on_the_moving_mesh():
    """No contact line: the band is parked inside the domain (its centre used to be
    put at x = 0, where a stretching far field cannot be laid out)."""
    grid = osmofilm.uniform_grid(300.0, 0.5)
    ones = np.ones(grid.size)
    state = osmofilm.State(ones, 0.5 * ones, 0.0 * ones, grid=grid)
    ds = osmofilm.simulate(ARRESTED, 10.0, initial=state, mesh="moving")
    assert ds.attrs["status"] == "completed"
    assert float(ds.h.max()) == pytest.approx(1.0, abs=1e-6)


def coarse_drop(params, spacing=4.0):
    """The default drop sampled on a uniform grid of ``spacing`` over [0, 2000]."""
    return osmofilm.parabolic_drop(osmofilm.uniform_grid(2000.0, spacing), params)


def test_regridding_refines_a_coarse_initial_grid_around_the_front_first():
    """A drop on 4 L cells is moved onto the refined grid around its front at t = 0
    and run as if it had been given there (it used to stay on the coarse cells, its
    front pinned within one of them, as the front never left the band)."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    coarse = coarse_drop(params)
    ds = osmofilm.simulate(params, 1e5, initial=coarse, mesh="regrid")
    assert ds.attrs["stats_regrids"] >= 1 and float(ds.regrid_time[0]) == 0.0
    assert np.isnan(float(ds.regrid_old_centre[0]))  # the uniform grid has no band
    front, spacing = osmofilm.run.front.front_spacing(ds.checkpoint_x.values, ds.checkpoint_h)
    assert spacing <= 0.125 * (1 + 1e-9)
    # The same run from the state moved onto that grid by hand.
    layout = osmofilm.MeshSettings("regrid").layout()
    start = float(ds.regrid_new_centre[0])
    grid = layout.grid_for(2000.0, start)
    moved = osmofilm.solve.regrid.transfer(coarse.grid, grid, coarse)
    by_hand = osmofilm.simulate(
        params, 1e5, initial=osmofilm.State(moved.h, moved.psi, moved.xi, grid=grid), mesh="regrid"
    )
    fronts = [osmofilm.observables(r).front_position.values for r in (ds, by_hand)]
    assert np.abs(fronts[0] - fronts[1]).max() < 1e-6
    assert np.ptp(fronts[0]) > 4.0  # the front moves across more than one coarse cell


def test_regridding_keeps_a_grid_that_resolves_the_front():
    """0.5 L at the front (the coarsest kept) is run on as given."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    drop = coarse_drop(params, spacing=0.5)
    ds = osmofilm.simulate(params, 10.0, initial=drop, mesh="regrid")
    assert ds.attrs["stats_regrids"] == 0 and ds.sizes["x"] == drop.grid.size


def test_regridding_keeps_its_own_grid_at_a_nominal_fine_spacing_of_the_limit():
    """The package's grid at fine spacing 0.5 has cells of 0.5003 L where whole cells
    fill its band: it is not 'coarser than 0.5' and is run on as laid out (no regrid at
    t = 0, the front where it was)."""
    params = osmofilm.Parameters(softness=1e4, growth_rate=0.0)
    ds = osmofilm.simulate(
        params,
        10.0,
        domain=osmofilm.Domain(600.0),
        mesh=osmofilm.MeshSettings("regrid", fine_spacing=0.5),
    )
    _, spacing = osmofilm.run.front.front_spacing(ds.x.values, ds.h.values[0])
    assert 0.5 < spacing < 0.51
    assert ds.attrs["stats_regrids"] == 0


@pytest.mark.parametrize("method", ["auto", "fixed", "pinned"])
def test_arrested_state_refuses_a_guess_pinned_on_coarse_cells(method):
    """A drop time-stepped on 4 L cells keeps its front where it started (x ~ 40, the
    arrested front is at ~380.8): Newton on that grid used to accept it as a stable
    arrested state after 0 iterations.  Now one line names both spacings."""
    coarse = coarse_drop(ARRESTED)
    guess = osmofilm.simulate(ARRESTED, 1e8, initial=coarse, mesh="fixed", times=[1e8])
    with pytest.raises(ValueError) as caught:
        osmofilm.arrested_state(ARRESTED, guess=guess, method=method)
    message = str(caught.value)
    assert "\n" not in message
    assert "spacing 4 L at its front" in message and "the 0.5 L a steady solve needs" in message
    assert "mesh='regrid'" in message


def test_arrested_state_from_a_coarse_drop_regridded_finds_the_arrested_cap(arrested_cap):
    """The way out the message names: the same drop run with regridding (refined at the
    start) gives a guess that arrested_state turns into the arrested cap."""
    guess = osmofilm.simulate(
        ARRESTED, 1e7, initial=coarse_drop(ARRESTED), mesh="regrid", times=[1e7]
    )
    steady = osmofilm.arrested_state(ARRESTED, guess=guess)
    assert steady.attrs["steady_method"] == "pinned"
    assert steady.attrs["steady_stability"] == "stable"
    front = float(osmofilm.observables(steady).front_position[0])
    assert front == pytest.approx(
        float(osmofilm.observables(arrested_cap).front_position[0]), abs=0.1
    )


def test_the_phase_boundary_lowers_a_seed_g_above_the_boundary():
    """At s = 1e-2 a seed's g of 1e-6 lies above the boundary (g_c = 5.1e-7): the
    film spreads and there is no seed there.  The seed's g is lowered 3x until it
    arrests, and the fold is the one found from the default start (2.5e-7 since
    the boundaries' rework; 5.101969404824046e-07 from 3e-7 before it, on the seed's
    grid of a guess run to 1e8)."""
    ds = osmofilm.phase_boundary([1e-2], growth_rate_start=1e-6, front=False, film_seed=False)
    assert str(ds.status.values[0]) == "ok"
    assert float(ds.growth_rate_start[0]) == pytest.approx(1e-6 / 3.0)
    assert float(ds.growth_rate_critical[0]) == pytest.approx(5.101969404824046e-07, rel=1e-5)
