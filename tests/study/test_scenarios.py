"""The paper's scenarios (osmofilm.study.scenarios, osmofilm.study.figures): each figure's
builder on synthetic or short runs, fits, trends, units."""

import numpy as np
import pytest
import xarray as xr

from osmofilm.study.figures.fig2 import fit_power_law
from osmofilm.study.figures.fig6 import _trend
from osmofilm.study.scenarios import SCENARIOS


def test_every_figure_has_a_scenario():
    figures = " ".join(s.figure for s in SCENARIOS.values())
    for fig in ("Fig. 2", "S1", "Fig. 3", "S2", "Fig. 4", "Fig. 5", "Fig. 6", "S3"):
        assert fig in figures


def test_power_law_fit_recovers_exponent():
    s = np.logspace(1, 4, 7)
    b, a = fit_power_law(s, 3.0 * s**0.5)
    assert b == pytest.approx(0.5) and a == pytest.approx(3.0)


def test_trend_words():
    x = np.linspace(1, 10, 10)
    assert _trend(x, x) == "rising"
    assert _trend(x, -x) == "falling"
    assert _trend(x, -((x - 5) ** 2)) == "non-monotonic"


# -- the builders on made-up sweeps ----------------------------------------------------
import osmofilm  # noqa: E402
from osmofilm.io.results import cf_units  # noqa: E402
from osmofilm.study import analysis  # noqa: E402
from osmofilm.study.domains import DEFAULT_DOMAIN, describe_domain  # noqa: E402
from osmofilm.study.figures import fig2, fig3, fig4, fig5, fig6, figS3  # noqa: E402
from osmofilm.study.sweeps import point_name  # noqa: E402
from osmofilm.study.sweeps.synthetic import synthetic_cases, synthetic_sweep  # noqa: E402


class Recorder:
    """synthetic_sweep in place of sweep, remembering how each builder called it."""

    def __init__(self, make=synthetic_sweep):
        self.calls, self.make = [], make

    def __call__(self, base, **kwargs):
        self.calls.append((base, kwargs))
        return self.make(base, **kwargs)

    def result(self, k=-1):
        base, kwargs = self.calls[k]
        return self.make(base, **kwargs)


def test_fig2_fits_the_ridge_of_each_passive_regime(tmp_path):
    rec = Recorder()
    ds = fig2.build(True, tmp_path, run_sweep=rec)
    base, kwargs = rec.calls[0]
    assert base.growth_rate == 0.0 and kwargs["settings"].config.initial.h0max == 100.0
    assert kwargs["store"] == tmp_path and kwargs["softness"].size == 10
    sw = rec.result()
    np.testing.assert_array_equal(ds.ridge_height, sw.final_ridge_height)
    np.testing.assert_array_equal(ds.volume_initial, sw.volume.isel(sample_time=0))
    s, ridge = sw.softness.values, sw.final_ridge_height.values
    for regime, (lo, hi) in fig2.PASSIVE_REGIMES.items():
        sel = (s >= lo) & (s <= hi)
        b, a = np.polyfit(np.log(s[sel]), np.log(ridge[sel]), 1)
        assert ds.attrs[f"exponent_{regime}"] == pytest.approx(b)
        assert ds.attrs[f"prefactor_{regime}"] == pytest.approx(np.exp(a))
    # The transition is where the neighbouring fits cross.
    t = ds.attrs["transition_rigid_soft"]
    rigid = ds.attrs["prefactor_rigid"] * t ** ds.attrs["exponent_rigid"]
    soft = ds.attrs["prefactor_soft"] * t ** ds.attrs["exponent_soft"]
    assert rigid == pytest.approx(soft)


def test_fig3_keeps_both_runs_and_their_growth_rates():
    seen = []

    def short(params, t_end, times, config):
        seen.append((params.growth_rate, params.softness, t_end))
        return osmofilm.simulate(
            params, 1e3, times=times[times <= 1e3], config=config, domain=osmofilm.Domain(300)
        )

    ds = fig3.build(True, run=short)
    assert seen == [(1.3e-6, 1e4, 1e8), (5.3e-6, 1e4, 3e7)]
    for name, g in fig3.RUNS.items():
        assert ds.attrs[f"growth_rate_{name}"] == g
        assert ds[f"front_position_{name}"].dims == (f"time_{name}",)
        # The snapshots are the stored times nearest to the paper's: the start, then
        # the last time of these short runs.
        snaps = ds[f"snapshot_{name}"].values
        last = float(ds[f"time_{name}"][-1])
        assert snaps[0] == 0.0 and snaps[1:].tolist() == [last] * (snaps.size - 1)
        assert ds[f"h_{name}"].shape == (snaps.size, ds.sizes[f"x_{name}"])
        assert ds[f"ridge_position_{name}"].dims == (f"time_{name}",)
        assert np.isnan(ds.attrs[f"ridge_drop_time_{name}"])  # not spreading
        assert ds.attrs[f"regime_{name}"] == "undecided"  # too short to judge
    assert ds.attrs["softness"] == fig3.SOFTNESS


def test_fig4_and_figS3_share_every_point(tmp_path):
    rec = Recorder()
    ds4 = fig4.build(True, tmp_path, run_sweep=rec, cases=None)
    dsS3 = figS3.build(True, tmp_path, run_sweep=rec)
    (b4, k4), (bS3, kS3) = rec.calls
    assert k4["settings"] == kS3["settings"]
    names = [
        {
            point_name(b.replace(softness=s, growth_rate=g), k["settings"])
            for s in k["softness"]
            for g in k["growth_rate"]
        }
        for b, k in rec.calls
    ]
    assert names[0] == names[1] and len(names[0]) == 25  # the quick 5 x 5
    sw = rec.result()
    np.testing.assert_array_equal(ds4.front_final, sw.final_front_position)
    np.testing.assert_array_equal(ds4.speed, sw.speed)
    assert {"arrested", "spreading"} <= set(ds4.regime.values.ravel())
    # figS3: the ridge at the last sample with the front in the inner 3/4 of the domain.
    length = k4["settings"].length
    r, t = sw.front_position.values, sw.sample_time.values
    for i, j in [(0, 0), (0, 4), (4, 4)]:
        inner = np.flatnonzero(r[i, j] < 0.75 * length)
        assert dsS3.ridge_time.values[i, j] == t[inner[-1]]
        assert dsS3.ridge_height.values[i, j] == sw.ridge_height.values[i, j, inner[-1]]
    fast = r[0, 4]  # rigid and fast: its front leaves the inner 3/4 before t_end
    assert fast[-1] > 0.75 * length and dsS3.ridge_time.values[0, 4] < t[-1]


def test_fig5_splits_the_pressure_difference_into_its_parts(tmp_path):
    rec = Recorder()
    ds = fig5.build(True, tmp_path, run_sweep=rec)
    base, kwargs = rec.calls[0]
    assert base.growth_rate == fig5.GROWTH_RATE == ds.attrs["growth_rate"]
    sw = rec.result()
    total = sw.final_osmotic_flux / base.osmotic_mobility
    np.testing.assert_allclose(ds.osmotic_pressure_difference, total)
    phi = sw.final_phi
    entropic = (np.log1p(-base.phi_eq) - np.log1p(-phi)) / base.wetting_parameter
    np.testing.assert_allclose(ds.osmotic_pressure_entropic, entropic)
    np.testing.assert_allclose(ds.osmotic_pressure_interface, total - entropic)
    assert ds.osmotic_pressure_interface.dims == ("softness", "profile_x")
    pressure = cf_units("gamma_h h_a / L^2")
    for v in ("osmotic_pressure_difference", "osmotic_pressure_entropic"):
        assert {k: ds[v].attrs[k] for k in ("units", "scale")} == pressure
    np.testing.assert_array_equal(ds.at_front, sw.final_osmotic_pressure_difference)
    # The paper aligns the profiles on the wetting ridge: the max of xi.
    x = ds.profile_x.values
    ridge = [analysis.ridge(x, xi)[1] for xi in sw.final_xi.values]
    np.testing.assert_array_equal(ds.ridge_position, ridge)
    np.testing.assert_array_equal(ds.xi, sw.final_xi)
    # The full runs go on until s = 9000 arrests (it creeps past t = 5e8).
    fig5.build(False, tmp_path, run_sweep=rec)
    assert rec.calls[-1][1]["settings"].t_end == fig5.FULL_T_END > 5e8


def test_fig5_gives_every_variable_its_units(tmp_path):
    """Model-scale variables: units "1" and their scale (cf_units); in the built
    dataset and in its file."""
    ds = fig5.build(True, tmp_path, run_sweep=synthetic_sweep)
    expected = {
        "osmotic_pressure_difference": cf_units("gamma_h h_a / L^2"),
        "osmotic_pressure_entropic": cf_units("gamma_h h_a / L^2"),
        "osmotic_pressure_interface": cf_units("gamma_h h_a / L^2"),
        "at_front": cf_units("gamma_h h_a / L^2"),
        "h": cf_units("h_a"),
        "xi": cf_units("h_a"),
        "front_position": cf_units("L"),
        "ridge_position": cf_units("L"),
        "profile_x": cf_units("L"),
        "softness": {"units": "1"},
    }
    stamped = ds.assign_attrs(scenario="fig5", osmofilm_version=osmofilm.__version__)
    back = osmofilm.load(osmofilm.save(stamped, tmp_path / "f.nc"))
    for data in (ds, back):
        for name, units in expected.items():
            assert {k: data[name].attrs.get(k) for k in units} == units, name
    assert set(ds.variables) - set(expected) == {"regime"}


@pytest.mark.parametrize("module", [fig5, fig6])
def test_fig5_fig6_take_a_named_domain(module, tmp_path):
    rec = Recorder()
    ds = module.build(True, tmp_path, run_sweep=rec, domain="centred-2000")
    assert rec.calls[0][1]["settings"].length == 1000.0
    assert ds.attrs["domain"] == "centred-2000"
    assert ds.attrs["domain_description"] == describe_domain("centred-2000")
    default = module.build(True, tmp_path, run_sweep=rec)
    assert rec.calls[-1][1]["settings"].length == 2000.0
    assert default.attrs["domain"] == DEFAULT_DOMAIN


def _stalled_above_half(base, **kwargs):
    """Every made-up film spreads at g = 5.3e-6: stall those with phi_eq > 0.5."""
    sw = synthetic_sweep(base, **kwargs)
    return sw.assign(regime=sw.regime.where(sw.phi_eq <= 0.5, "undecided"))


def test_fig6_maps_speeds_to_si_and_follows_the_paths(tmp_path):
    rec = Recorder(_stalled_above_half)
    ds = fig6.build(True, tmp_path, run_sweep=rec)
    base, kwargs = rec.calls[0]
    assert base.growth_rate == fig6.GROWTH_RATE and kwargs["settings"] == fig4.phase_settings(True)
    sw = rec.result()
    spreading = sw.regime.values == "spreading"
    assert spreading.any() and not spreading.all()
    assert np.all(np.isnan(ds.speed.values[~spreading]))
    scales = osmofilm.Scales()
    np.testing.assert_allclose(
        ds.speed_si.values[spreading], sw.speed.values[spreading] * scales.velocity * 6e7
    )
    assert np.all(ds.fixed_phi_eq_phi_eq.values == fig6.REFERENCE_PHI_EQ)
    # Each path passes through its reference modulus at phi_eq = 0.5.
    k = np.argmin(np.abs(ds.linear_phi_eq.values - 0.5))
    assert ds.linear_modulus.values[k] == pytest.approx(fig6.HYDROGEL_REF["linear"], rel=0.05)
    words = {"rising", "falling", "non-monotonic", "undetermined"}
    assert {v for k, v in ds.attrs.items() if k.startswith("trend_")} <= words
    # The placement table holds the scanned trends, with the paper's beside it.
    assert ds.placement_trend.dims == ("path", "reference_modulus")
    for name in fig6.HYDROGEL_PATHS:
        for g_ref in fig6.HYDROGEL_REF_SCAN:
            cell = ds.placement_trend.sel(path=name, reference_modulus=g_ref).item()
            assert cell == ds.attrs[f"trend_{name}_at_{g_ref:.0f}Pa"]
        assert ds.paper_trend.sel(path=name).item() == fig6.PAPER_TREND[name]
    # Nodes: the fixed-phi_eq path runs along a computed row, so its nodes are computed
    # points and their speeds the computed ones; the other paths meet every phi_eq row.
    kinds = ds.fixed_phi_eq_node_kind.values
    assert set(kinds) == {"grid point"}
    row = ds.speed_si.sel(phi_eq=0.5)
    at = [
        float(row.sel(softness=s).item())
        for s in scales.softness(ds.fixed_phi_eq_node_modulus.values)
    ]
    np.testing.assert_allclose(ds.fixed_phi_eq_node_speed.values, at, rtol=1e-6)
    assert (ds.linear_node_kind.values != "softness column").sum() == ds.sizes["phi_eq"]
    # Speeds in um/min: the factor drawn on the second scales.
    assert ds.attrs["velocity_scale_um_per_min"] == pytest.approx(scales.velocity * 6e7)


def test_fig6_full_has_11_softnesses_with_the_powers_of_ten(tmp_path):
    rec = Recorder()
    fig6.build(False, tmp_path, run_sweep=rec)
    s = rec.calls[0][1]["softness"]
    assert s.size == 11 and s.min() == 10.0 and s.max() == 1e6
    assert set(10.0 ** np.arange(1, 7)) <= set(s)


def test_fig6_marks_its_trends_on_the_panels(tmp_path):
    """'paper: ...; osmofilm: ...' on each path panel, osmofilm's read from the data."""
    plt = pytest.importorskip("matplotlib.pyplot")
    ds = fig6.build(True, tmp_path, run_sweep=_stalled_above_half)
    ds = ds.assign_attrs(trend_linear="falling", trend_power_3="non-monotonic")
    fig = fig6.draw(ds)
    try:
        titles = [
            ax.get_legend().get_title().get_text() for ax in fig.axes if ax.get_legend() is not None
        ]
        assert "paper: non-monotonic; osmofilm: falling (differs)" in titles
        assert "paper: falling; osmofilm: non-monotonic (differs)" in titles
    finally:
        plt.close(fig)


@pytest.mark.parametrize("name", ["fig2", "fig4", "fig4-regions", "figS3", "fig5", "fig6"])
def test_every_drawing_needs_only_its_file(name, tmp_path):
    """Through netCDF and back (every attribute the drawing reads survives), drawn."""
    plt = pytest.importorskip("matplotlib.pyplot")
    from osmofilm.study.scenarios import SCENARIOS

    scenario = SCENARIOS[name]
    from osmofilm.study.sweeps.synthetic import synthetic_boundary

    stand_ins = {
        "fig4": {"cases": synthetic_cases},
        "fig4-regions": {"boundary": synthetic_boundary},
    }
    stand_ins = stand_ins.get(name, {})
    ds = scenario.build(True, tmp_path / "store", 1, False, run_sweep=synthetic_sweep, **stand_ins)
    stamped = ds.assign_attrs(scenario=name, osmofilm_version=osmofilm.__version__)
    back = osmofilm.load(osmofilm.save(stamped, tmp_path / "f.nc"))
    for key in ("regime_range_very_soft", "profile_softness", "flux_softness", "growth_rate"):
        if key in ds.attrs:
            np.testing.assert_array_equal(back.attrs[key], ds.attrs[key])
    fig = scenario.draw(back)
    try:
        assert all(ax.has_data() for ax in fig.axes if ax.get_xlabel())
    finally:
        plt.close(fig)


def test_fig4_boundary_answers_every_cell_by_its_side_of_the_fold(tmp_path):
    """The synthetic sweep arrests below g = 1e-6 (sweeps.synthetic.ARREST_GROWTH; on
    soft substrates its slow fronts look arrested too, and its fastest ones stop at
    0.9 of the domain, which looks arrested): a stand-in boundary there confirms every
    decided cell of s <= 1e2, g < 1e-5, a wrong one contradicts cells, and the drawing
    needs only the file."""
    plt = pytest.importorskip("matplotlib.pyplot")
    from osmofilm.study.figures import fig4_boundary
    from osmofilm.study.sweeps.synthetic import ARREST_GROWTH

    def boundary_at(g_c):
        def boundary(softness, domain):
            assert domain == osmofilm.Domain(2000.0)  # the default domain choice
            return xr.Dataset(
                {
                    "growth_rate_critical": ("softness", np.full(len(softness), g_c)),
                    "status": ("softness", ["ok"] * len(softness)),
                },
                coords={"softness": softness},
            )

        return boundary

    from osmofilm.study.sweeps.synthetic import synthetic_speed_curve as curves  # v = 10 g

    ds = fig4_boundary.build(
        True,
        tmp_path,
        run_sweep=synthetic_sweep,
        boundary=boundary_at(ARREST_GROWTH),
        curves=curves,
    )
    regime, side = ds.regime.values.astype(str), ds.boundary_regime.values.astype(str)
    decided = np.isin(regime, ("arrested", "spreading"))
    decided &= (ds.softness.values <= 1e2)[:, None] & (ds.growth_rate.values < 1e-5)[None, :]
    assert decided.any() and np.all(regime[decided] == side[decided])
    assert ds.attrs["agree"] >= int(decided.sum())
    wrong = fig4_boundary.build(
        True, tmp_path, run_sweep=synthetic_sweep, boundary=boundary_at(3e-6), curves=curves
    )
    assert wrong.attrs["disagree"] > 0
    stamped = ds.assign_attrs(scenario="fig4-boundary", osmofilm_version=osmofilm.__version__)
    back = osmofilm.load(osmofilm.save(stamped, tmp_path / "b.nc"))  # as run_scenario writes
    np.testing.assert_allclose(back.front_speed.sel(curve_growth_rate=1.3e-6).values, 1.3e-5)
    fig = fig4_boundary.draw(back)
    try:
        assert fig.axes[0].has_data() and fig.axes[1].has_data()  # (b): the v(s) curves
    finally:
        plt.close(fig)


def test_a_scenario_file_says_which_numerics_made_it():
    """run_scenario notes the settings of every sweep (or run) its build makes, and the
    figure of the file carries them with the version."""
    plt = pytest.importorskip("matplotlib.pyplot")
    from osmofilm.study.plot import plot_dataset
    from osmofilm.study.scenarios import _recording, numerics_summary

    used = []

    def build(quick, store, workers=2, progress=True, *, run_sweep=synthetic_sweep):
        return run_sweep(
            osmofilm.Parameters(),
            store=store,
            settings=osmofilm.study.figures.fig4.phase_settings(quick),
            softness=[1.0],
            growth_rate=[1e-6],
        )

    build(True, "store", **_recording("sweep", used, synthetic_sweep))
    settings = osmofilm.study.figures.fig4.phase_settings(True)
    assert used == [numerics_summary(settings.t_end, settings.config)]
    assert used[0].startswith("t_end 1e+08, mesh auto") and "atol 1e-06" in used[0]
    ds = osmofilm.study.figures.fig4.build(True, "store", run_sweep=synthetic_sweep, cases=None)
    ds = ds.assign_attrs(
        scenario="fig4", resolution="quick", numerics=used[0], osmofilm_version="x.y"
    )
    fig = plot_dataset(ds)
    try:
        assert fig.texts[-1].get_text() == (
            f"fig4 (quick, domain half-2000): {used[0]}; osmofilm x.y"
        )
    finally:
        plt.close(fig)
