"""Grids (osmofilm.model.grid): refinement at the centres, validation, exact conservation
of the divergence and second-order operators, planar and radial."""

import numpy as np
import pytest

from osmofilm import Grid, refined_grid, uniform_grid


def test_refined_grid_is_fine_at_centres_and_graded():
    g = refined_grid(
        2000.0, centres=[50.0], fine_spacing=0.25, band=15.0, max_spacing=4.0, growth=1.05
    )
    assert g.nodes[0] == 0.0 and g.nodes[-1] == 2000.0
    band = (g.nodes[:-1] > 36) & (g.nodes[1:] < 64)
    assert g.spacing[band].max() <= 0.25 * 1.01
    assert g.max_ratio <= 1.05 + 0.01
    assert g.spacing.max() <= 4.0 * 1.01
    assert g.size < 1000


def test_multiple_centres_are_all_refined():
    g = refined_grid(1000.0, centres=[100.0, 700.0], fine_spacing=0.5, band=5.0)
    for c in (100.0, 700.0):
        near = np.abs(0.5 * (g.nodes[1:] + g.nodes[:-1]) - c) < 4.0
        assert g.spacing[near].max() <= 0.5 * 1.01


@pytest.mark.parametrize(
    "nodes, match",
    [
        ([0.0, 1.0, 1.0, 2.0], "strictly increasing"),
        ([0.0, 2.0, 1.0, 3.0], "strictly increasing"),
        ([0.0, 1.0], "at least 3"),
        ([0.0, np.nan, 2.0], "finite"),
    ],
)
def test_bad_nodes_are_rejected(nodes, match):
    with pytest.raises(ValueError, match=match):
        Grid(np.array(nodes))


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"fine_spacing": 0.0}, "fine_spacing"),
        ({"length": -1.0}, "length"),
        ({"growth": 1.0}, "growth"),
        ({"growth": 2.0}, "growth"),
        ({"band": -1.0}, "band"),
        ({"max_spacing": 0.1}, "max_spacing"),
        ({"centres": []}, "centres"),
    ],
)
def test_bad_grid_settings_name_themselves(kwargs, name):
    with pytest.raises(ValueError, match=name):
        refined_grid(**kwargs)


def test_divergence_conserves_exactly():
    g = refined_grid(500.0, centres=[80.0], fine_spacing=0.3)
    flux = np.random.default_rng(1).standard_normal(g.size - 1)
    total = g.integrate(g.divergence(flux))
    assert abs(total) <= 1e-13 * np.abs(flux).sum()


def _operator_error(scale):
    """Max error of d/dx(M du/dx) for an even manufactured solution on a refined grid."""
    length = 100.0
    g = refined_grid(
        length,
        centres=[30.0],
        fine_spacing=1.0 * scale,
        band=5.0,
        max_spacing=4.0 * scale,
        growth=1 + 0.1 * scale,
    )
    x = g.nodes
    k = 3 * np.pi / length
    u = np.cos(k * x)
    mob = 2.0 + np.cos(2 * k * x)
    exact = (-2 * k * np.sin(2 * k * x)) * (-k * np.sin(k * x)) + mob * (-k * k * np.cos(k * x))
    numeric = g.divergence(g.face_average(mob) * g.face_gradient(u))
    lap_err = np.abs(g.laplacian(u) + k * k * u).max()
    return np.abs(numeric - exact).max(), lap_err


def test_operators_converge_at_second_order_on_the_nonuniform_grid():
    errors = [_operator_error(s) for s in (1.0, 0.5, 0.25)]
    for which in (0, 1):
        e = [err[which] for err in errors]
        orders = np.log2(np.array(e[:-1]) / np.array(e[1:]))
        assert np.all(orders > 1.8), (e, orders)


def test_uniform_grid():
    g = uniform_grid(10.0, 0.5)
    assert g.size == 21 and np.allclose(g.spacing, 0.5)
    assert g.integrate(np.ones(g.size)) == pytest.approx(10.0)


# -- radial geometry -------------------------------------------------------------------
def _radial(fine, centre=30.0, length=100.0):
    return refined_grid(
        length,
        centres=[centre],
        fine_spacing=fine,
        band=5.0,
        max_spacing=8 * fine,
        growth=1.0 + 0.2 * fine,
    ).with_geometry("radial")


def test_radial_volumes_are_annuli_and_integrals_are_area_weighted():
    g = _radial(0.5)
    assert g.volumes.sum() == pytest.approx(np.pi * 100.0**2, rel=1e-14)
    # int 2 pi r h dr of h = 1 - (r/100)^2 is pi 100^2 / 2, second order in the spacing.
    assert g.integrate(1.0 - (g.nodes / 100.0) ** 2) == pytest.approx(np.pi * 1e4 / 2, rel=1e-3)


def test_radial_laplacian_is_exact_for_r_squared_except_at_the_outer_wall():
    """(1/r)(r u')' = 4 for u = r^2: the finite volumes give exactly 4 at every node,
    the one at r = 0 included (its cell is a disc: no inner face); the outer node
    sees the no-flux wall instead of the slope 2R."""
    g = _radial(0.5)
    lap = g.laplacian(g.nodes**2)
    np.testing.assert_allclose(lap[:-1], 4.0, rtol=1e-11)
    assert lap[-1] < 0


def test_radial_laplacian_converges_at_second_order_on_graded_grids():
    """u = cos(pi r / R): zero slope at r = 0 and r = R, (1/r)(r u')' known; the
    error (max over the nodes, r = 0 included) falls 4x per halving of the whole
    mapping.  The outer node's half cell at the no-flux wall has a first-order
    truncation error (measured: halves per halving), as at the ends of planar grids,
    and is checked separately."""

    def error(fine):
        g = _radial(fine)
        r, k = g.nodes, np.pi / 100.0
        with np.errstate(invalid="ignore", divide="ignore"):
            exact = np.where(r > 0, -(k**2) * np.cos(k * r) - k * np.sin(k * r) / r, -2 * k**2)
        e = np.abs(g.laplacian(np.cos(k * r)) - exact)
        return e[:-1].max(), e[-1]

    interior, wall = np.array([error(f) for f in (1.0, 0.5, 0.25)]).T
    assert np.all(np.log2(interior[:-1] / interior[1:]) > 1.8), interior
    assert np.all(np.log2(wall[:-1] / wall[1:]) > 0.9), wall


def test_a_radial_grid_must_start_at_the_centre():
    with pytest.raises(ValueError, match="r = 0"):
        Grid(np.array([1.0, 2.0, 3.0]), geometry="radial")
    with pytest.raises(ValueError, match="geometry"):
        Grid(np.array([0.0, 1.0, 2.0]), geometry="spherical")
