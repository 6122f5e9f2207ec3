import numpy as np
import pytest

import osmofilm
from helpers import PSI, XI, M, P
from osmofilm import OutputSettings, Parameters, RunConfig, parabolic_drop, refined_grid, simulate
from osmofilm.model.initial import drop_radius
from osmofilm.solve.dae import FilmDAE


@pytest.fixture(scope="session")
def passive_rigid_run():
    """A passive drop (h0max = 30) relaxing on a nearly rigid substrate to t = 1e7."""
    params = Parameters(softness=1e-2, growth_rate=0.0)
    grid = refined_grid(
        300.0, centres=[drop_radius(30.0)], fine_spacing=0.25, band=15, max_spacing=2.0
    )
    initial = parabolic_drop(grid, params, h0max=30.0)
    return simulate(
        params, 1e7, initial=initial, config=RunConfig(output=OutputSettings(track_exchange=True))
    )


@pytest.fixture(scope="session")
def boundary_at_1e4():
    """The phase boundary at s = 1e4 without the film seed (~5 s), shared by the tests of
    the xdist group 'boundary-1e4' (tests/run/test_phase_boundary.py and the "phase
    boundary" kind of tests/io/test_to_si_every_kind.py), which run in one worker."""
    return osmofilm.phase_boundary([1e4], film_seed=False)


@pytest.fixture(scope="session")
def short_active_run():
    """An active film on s = 1e4 for a short time on a small domain, on its given
    grid (regridding never acts this early, so the output grid is the computational
    one and the profiles are the run's own node values)."""
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(400.0, centres=[drop_radius(20.0)], fine_spacing=0.5, max_spacing=4.0)
    return simulate(
        params,
        1e4,
        initial=parabolic_drop(grid, params),
        times=np.geomspace(1.0, 1e4, 12),
        config=RunConfig(output=OutputSettings(track_exchange=True)),
        mesh="regrid",
    )


def _perturbed_problem(params, seed, track_exchange=False, grid=None, h0max=20.0, mesh=None):
    """(dae, y, yp): a drop state with every field perturbed, and a random yp, for
    comparing residuals and Jacobians away from any special structure (``mesh``: a
    moving mesh whose grid at t = 0 is ``grid``)."""
    grid = grid or refined_grid(150.0, centres=[50.0], fine_spacing=0.5, band=5.0, max_spacing=4.0)
    dae = FilmDAE(params, grid, track_exchange=track_exchange, mesh=mesh)
    rng = np.random.default_rng(seed)
    y, _ = dae.consistent_initial(parabolic_drop(grid, params, h0max=h0max))
    n, N = dae.nvar, grid.size
    y[XI::n] += 0.1 * rng.standard_normal(N)
    y[PSI::n] *= 1 + 0.2 * rng.random(N)
    y[P::n] += 0.01 * rng.standard_normal(N)
    y[M::n] += 0.1 * rng.standard_normal(N)
    return dae, y, rng.standard_normal(dae.size)


@pytest.fixture
def perturbed_problem():
    """Factory fixture: ``perturbed_problem(params, seed, track_exchange=False, grid=None,
    h0max=20.0, mesh=None)``."""
    return _perturbed_problem


@pytest.fixture(scope="session", autouse=True)
def _doctest_setup(doctest_namespace):
    """What every docstring example may assume (as numpy's assume ``np``):
    ``import numpy as np`` and ``import osmofilm``; the package docstring says so."""
    import numpy

    import osmofilm

    doctest_namespace.update(np=numpy, osmofilm=osmofilm)
