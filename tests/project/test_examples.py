"""The gallery scripts in examples/ run, in their quick mode, and each shows one right number.

Each script runs in this process (:func:`runpy.run_path`, as ``__main__``) with
``OSMOFILM_EXAMPLES_QUICK=1`` (short runs) and the headless matplotlib backend,
in a temporary working directory, so that a script that wrote into its working
directory would not touch the repository (and the test says so).  The globals the
script leaves behind go to its entry of :data:`CHECKS`, which asserts one result a
reader of the example would look at (a front position, a speed, a class) against
an expectation of its own: a physical law, a second route to the same number or a
value known from elsewhere, never a number copied from the script's output.  A
new example must get an entry (:func:`test_every_example_has_a_check`).
"""

from __future__ import annotations

import math
import runpy
from pathlib import Path

import numpy as np
import pytest

import osmofilm
from osmofilm.model import physics

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("plot_*.py"))


def _last(da) -> float:
    return float(da[-1])


def check_wetting_ridge(g):
    """On the stiffest substrate (s = 0.01) the relaxed drop has the rigid-substrate
    equilibrium contact angle sqrt(3/5) (computed here, not taken from osmofilm)."""
    theta = _last(g["obs"][1e-2].contact_angle)
    assert theta == pytest.approx(math.sqrt(3 / 5), rel=0.02)


def check_arrest_and_spreading(g):
    """Both fronts advance at the end of the (short) runs, and the film that grows
    faster (g = 5.3e-6) spreads faster than the slower one (g = 1.3e-6)."""
    slow = osmofilm.spreading_speed(g["obs"]["arrests"]).speed
    fast = osmofilm.spreading_speed(g["obs"]["spreads"]).speed
    assert 0 < slow < fast


def check_phase_diagram(g):
    """The point s = 100, g = 1.2e-5, twenty times above the arrest boundary
    g_c(1e2) = 5.3e-7 of :func:`osmofilm.phase_boundary`, spreads; the second sweep
    call, served from the store, gives the same speeds as the first."""
    sw, again = g["sw"], g["again"]
    assert str(sw.regime.sel(softness=1e2, growth_rate=1.2e-5).values) == "spreading"
    np.testing.assert_array_equal(again.speed.values, sw.speed.values)


def check_results_in_si_units(g):
    """The final front in SI units is the model's one times L = sqrt(gamma_h d / (s G'))
    of the paper's calibration (gamma_h = 70 mN/m, d = 1 mm, s G' = 2e7 Pa)."""
    length = math.sqrt(70e-3 * 1e-3 / 2e7)
    front_si = g["si"].front_position
    assert front_si.attrs["units"] == "m"
    assert _last(front_si) == pytest.approx(_last(g["loaded"].front_position) * length, rel=1e-12)


def check_checkpoint_resume(g):
    """The resumed run has the uninterrupted run's output times and its front
    position at each of them to 1e-3 relative (the agreement of
    tests/run/test_checkpoint.py: the restart changes the time steps, not the physics)."""
    full, resumed = g["obs_full"], g["obs_res"]
    np.testing.assert_array_equal(resumed.time.values, full.time.values)
    np.testing.assert_allclose(resumed.front_position.values, full.front_position.values, rtol=1e-3)


def check_circular_colony(g):
    """Early (t ~ 3e4) the contact line of a drop 45 L wide relaxes the same way on a
    ridge and on a disc (the azimuthal curvature 1/r is small next to the curvature
    of the contact line): the fronts, which have moved by some 3 L, agree to 0.1 L.
    Late the colony, whose front must fill an area that grows with r, is behind the
    ridge."""
    planar, radial = g["obs"]["planar"], g["obs"]["radial"]
    np.testing.assert_array_equal(planar.time.values, radial.time.values)
    i = int(np.argmin(np.abs(planar.time.values - 3e4)))
    r_p, r_r = (float(o.front_position[i]) for o in (planar, radial))
    assert abs(float(planar.front_position[0]) - r_p) > 1.0
    assert abs(r_r - r_p) < 0.1
    assert _last(radial.front_position) < _last(planar.front_position)


def check_mesh_strategies(g):
    """The moving mesh and regridding solve the same equations: for the active and the
    passive film the final fronts, which have moved by several L, agree to 0.3 L.

    At the quick settings (fine spacing 0.5, t = 5e5) the active film's moving-mesh front
    moves by up to 0.27 L when only the round-off of the residual changes (the numpy and
    the compiled residual, or the code of 0.2 and that generated from the model since):
    38.55-38.82 L against 38.74 L regridded, so 0.1 L held by chance."""
    for film in ("active", "passive"):
        moving, regrid = g["runs"][film, "moving"][1], g["runs"][film, "regrid"][1]
        r_m = _last(moving.front_position)
        assert abs(float(moving.front_position[0]) - r_m) > 1.0
        assert abs(r_m - _last(regrid.front_position)) < 0.3, film


def check_steady_solvers(g):
    """The travelling front's speed (Newton's extra unknown) satisfies the volume
    balance of a front of constant shape, v (h_behind - h_ahead) = int j_o dzeta,
    from its osmotic flux; the arrested cap is stable (leading growth rate < 0)."""
    front = g["front"]
    tf = front.dataset.isel(time=0)
    h = tf.h.values
    uptake = np.trapezoid(tf.osmotic_flux.values, tf.x.values)
    assert uptake / (h[0] - h[-1]) == pytest.approx(front.speed, rel=1e-4)
    assert g["cap"].attrs["steady_leading_growth_rate"] < 0


def check_continuation_fold(g):
    """The branch of arrested caps at s = 1e4 turns back in g (a maximum of g along
    the branch, read from g itself, not from the fold flag) between the paper's
    arrested g = 1.3e-6 and spreading g = 5.3e-6 (Fig. 3)."""
    branch = g["branch"]
    growth = branch.growth_rate.values
    k = int(np.flatnonzero(branch.fold.values == 1)[0])
    assert growth[k - 1] < growth[k] > growth[k + 1]
    assert growth[k] == growth.max()
    assert 1.3e-6 < growth[k] < 5.3e-6


def check_radial_phase_boundary(g):
    """At s = 1e5 a circular colony needs a higher growth rate to spread than a
    straight ridge, and the planar g_c is within 5 % of the fine-grid 4.283e-6 of
    benchmarks/studies/continuation.py (the docstring of phase_boundary)."""
    planar = float(g["boundary"]["planar"].growth_rate_critical.sel(softness=1e5))
    radial = float(g["boundary"]["radial"].growth_rate_critical.sel(softness=1e5))
    assert radial > planar
    assert planar == pytest.approx(4.283e-6, rel=0.05)


def check_osmotic_contact_line(g):
    """A steady film has a steady volume, and h changes only through j_o: over the
    arrested film the net exchange int j_o dx is zero to 1 % of the uptake."""
    last = g["arrested"].isel(time=-1)
    j, x = last.osmotic_flux.values, last.x.values
    uptake = np.trapezoid(np.clip(j, 0, None), x)
    assert uptake > 0
    assert abs(np.trapezoid(j, x)) < 0.01 * uptake


def check_phi_eq_study(g):
    """At each end of the continuation in phi_eq (0.4 and 0.6) the speed satisfies the
    biomass balance of a front of constant shape, v (Psi_behind - Psi_ahead) =
    int j_g dzeta, with the growth j_g of the profile evaluated at that phi_eq."""
    for branch in g["branches"]:
        params = g["params"].replace(phi_eq=float(branch.phi_eq[-1]))
        h, psi = branch.end_h.values, branch.end_psi.values
        j_g = physics.growth_flux(h, psi, params)
        v = np.trapezoid(j_g, branch.x.values) / (psi[0] - psi[-1])
        assert v == pytest.approx(float(branch.speed[-1]), rel=1e-4), params.phi_eq


CHECKS = {
    "plot_01_wetting_ridge": check_wetting_ridge,
    "plot_02_arrest_and_spreading": check_arrest_and_spreading,
    "plot_03_phase_diagram": check_phase_diagram,
    "plot_04_results_in_si_units": check_results_in_si_units,
    "plot_05_checkpoint_resume": check_checkpoint_resume,
    "plot_06_circular_colony": check_circular_colony,
    "plot_07_mesh_strategies": check_mesh_strategies,
    "plot_08_steady_solvers": check_steady_solvers,
    "plot_09_continuation_fold": check_continuation_fold,
    "plot_10_radial_phase_boundary": check_radial_phase_boundary,
    "plot_11_osmotic_contact_line": check_osmotic_contact_line,
    "plot_12_phi_eq_study": check_phi_eq_study,
}


def test_the_gallery_has_examples():
    assert SCRIPTS, f"no plot_*.py scripts in {EXAMPLES}"
    assert (EXAMPLES / "GALLERY_HEADER.rst").is_file()


def test_every_example_has_a_check():
    assert sorted(CHECKS) == [p.stem for p in SCRIPTS]


@pytest.mark.filterwarnings("ignore:FigureCanvasAgg is non-interactive:UserWarning")
@pytest.mark.parametrize("script", SCRIPTS, ids=[p.stem for p in SCRIPTS])
def test_example(script, tmp_path, monkeypatch):
    check = CHECKS.get(script.stem)
    assert check is not None, f"{script.name} has no entry in CHECKS"
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.setenv("OSMOFILM_EXAMPLES_QUICK", "1")
    monkeypatch.chdir(tmp_path)
    try:
        result = runpy.run_path(str(script), run_name="__main__")
    finally:
        plt.close("all")
    assert not list(tmp_path.iterdir()), f"{script.name} wrote into its working directory"
    check(result)
