"""The numba residual against the numpy one, and the choice between them."""

import numpy as np
import pytest

from helpers import H
from osmofilm import Parameters, SolverSettings, parabolic_drop, refined_grid, simulate
from osmofilm.solve import kernels


@pytest.mark.parametrize(
    "growth_rate, track_exchange, geometry",
    [
        (0.0, False, "planar"),
        (5.3e-6, False, "planar"),
        (5.3e-6, True, "planar"),
        (5.3e-6, True, "radial"),
    ],
)
def test_compiled_residual_equals_the_numpy_residual(
    growth_rate, track_exchange, geometry, perturbed_problem
):
    pytest.importorskip("numba")
    grid = refined_grid(
        150.0, centres=[50.0], fine_spacing=0.5, band=5.0, max_spacing=4.0
    ).with_geometry(geometry)
    dae, y, yp = perturbed_problem(
        Parameters(softness=1e2, growth_rate=growth_rate), 3, track_exchange, grid=grid
    )
    y[H] = 1e-3  # h at node 0 below the evaluation floor of h: the floors must agree too
    expected, compiled = np.empty(dae.size), np.full(dae.size, np.nan)
    dae.residual(0.0, y, yp, expected)
    kernels.compiled_residual(dae)(0.0, y, yp, compiled)
    np.testing.assert_allclose(compiled, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max())


def test_backends_give_the_same_run():
    pytest.importorskip("numba")
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    grid = refined_grid(300.0, centres=[50.0], fine_spacing=0.5)
    runs = {
        r: simulate(
            params,
            1e5,
            initial=parabolic_drop(grid, params),
            times=[1e4, 1e5],
            mesh="regrid",  # one output grid for both (the moving mesh's depends on its path)
            solver=SolverSettings(residual=r),
        )
        for r in ("numpy", "numba")
    }
    assert runs["numba"].attrs["solver_residual_backend"] == "numba"
    assert runs["numpy"].attrs["solver_residual_backend"] == "numpy"
    h_numpy, h_numba = (runs[r].h.values[-1] for r in ("numpy", "numba"))
    # Equal residuals; the step sequences may differ at round-off, so the runs agree
    # to the integration tolerance.
    assert np.abs(h_numba - h_numpy).max() < 1e-4 * h_numpy.max()


def test_backend_choice_and_errors(monkeypatch):
    with pytest.raises(ValueError, match="residual must be one of"):
        SolverSettings(residual="fortran")
    with pytest.raises(ValueError, match="residual must be one of"):
        simulate(Parameters(), 10.0, solver=SolverSettings(residual="cython"))
    monkeypatch.setattr(kernels, "numba_available", lambda: False)
    assert kernels.resolve_backend("auto") == "numpy"
    assert kernels.resolve_backend("numpy") == "numpy"
    with pytest.raises(ValueError, match=r"osmofilm\[fast\]"):
        SolverSettings(residual="numba")
    monkeypatch.setattr(kernels, "numba_available", lambda: True)
    assert kernels.resolve_backend("auto") == "numba"


def test_kernel_compiles_without_a_writable_cache(monkeypatch, perturbed_problem):
    numba = pytest.importorskip("numba")
    real_njit = numba.njit

    def njit(*args, cache=False, **kwargs):
        if cache:
            raise RuntimeError("cannot cache function 'residual_kernel': no locator available")
        return real_njit(*args, **kwargs)

    monkeypatch.setattr(numba, "njit", njit)
    monkeypatch.setattr(kernels, "_kernels", {})
    dae, y, yp = perturbed_problem(
        Parameters(), 1, grid=refined_grid(100.0, centres=[30.0], fine_spacing=0.5)
    )
    expected, compiled = np.empty(dae.size), np.empty(dae.size)
    dae.residual(0.0, y, yp, expected)
    kernels.compiled_residual(dae)(0.0, y, yp, compiled)
    np.testing.assert_allclose(compiled, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max())
