import numpy as np
import pytest

from osmofilm import Grid, refined_grid, uniform_grid


def test_refined_grid_is_fine_at_centres_and_graded():
    g = refined_grid(2000.0, centres=[50.0], fine_spacing=0.25, band=15.0, max_spacing=4.0,
                     growth=1.05)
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


@pytest.mark.parametrize("nodes, match", [
    ([0.0, 1.0, 1.0, 2.0], "strictly increasing"),
    ([0.0, 2.0, 1.0, 3.0], "strictly increasing"),
    ([0.0, 1.0], "at least 3"),
    ([0.0, np.nan, 2.0], "finite"),
])
def test_bad_nodes_are_rejected(nodes, match):
    with pytest.raises(ValueError, match=match):
        Grid(np.array(nodes))


@pytest.mark.parametrize("kwargs, name", [
    ({"fine_spacing": 0.0}, "fine_spacing"), ({"length": -1.0}, "length"),
    ({"growth": 1.0}, "growth"), ({"growth": 2.0}, "growth"), ({"band": -1.0}, "band"),
    ({"max_spacing": 0.1}, "max_spacing"), ({"centres": []}, "centres"),
])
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
    g = refined_grid(length, centres=[30.0], fine_spacing=1.0 * scale, band=5.0,
                     max_spacing=4.0 * scale, growth=1 + 0.1 * scale)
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
