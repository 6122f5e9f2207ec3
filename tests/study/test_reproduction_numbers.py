"""The numbers REPRODUCTION.md quotes are the committed files' numbers.

Each check computes a quoted number (or a whole table row) from its dataset in
``data/`` and asserts that REPRODUCTION.md prints exactly that text, so a
regenerated file whose numbers moved fails here until the text is updated.
"""

from pathlib import Path

import numpy as np
import pytest

import osmofilm

ROOT = Path(__file__).resolve().parents[2]
TEXT = (ROOT / "REPRODUCTION.md").read_text().replace("−", "-")


def _open(name):
    path = ROOT / "data" / name
    if not path.exists():
        pytest.fail(f"{name} is quoted in REPRODUCTION.md but not committed")
    # osmofilm.load: it restores the text coordinates (fig4-cases' cases and domains,
    # fig6's paths) that a file keeps as `<name>_labels` variables for the CF checker.
    return osmofilm.load(path)


def sci(value: float, digits: int = 4) -> str:
    """'4.290e-5': the text's way of writing small numbers."""
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def short(value: float) -> str:
    """'1.3e-6', '5e-7': growth rates as the text writes them."""
    mantissa, exponent = f"{value:.2g}".split("e")
    return f"{mantissa}e{int(exponent)}"


def quoted(text: str):
    assert text in TEXT, f"REPRODUCTION.md does not quote {text!r} (the file says so)"


def test_fig2_exponents_transitions_and_volumes():
    ds = _open("fig2-full.nc")
    a = ds.attrs
    quoted(f"| exponent, rigid (s <= 1) | 1 | {a['exponent_rigid']:.3f}")
    quoted(f"| exponent, soft (10 <= s <= 1e4) | 1/2 | {a['exponent_soft']:.3f}")
    quoted(f"| exponent, very soft (s >= 1e5) | -1 | {a['exponent_very_soft']:.3f}")
    quoted(f"(crossing of the fits) | s ≈ 1 … 10 | {a['transition_rigid_soft']:.1f}")
    v = ds.volume.sel(softness=[1e-2, 1e7], method="nearest").values
    quoted(f"{v[0]:,.1f} (s = 1e-2) … {v[1]:,.1f} (s = 1e7)".replace(",", " "))


def _fig4_row(ds, g):
    cells = []
    for s in ds.softness.values:
        cell = ds.sel(softness=s, growth_rate=g)
        regime = str(cell.regime.values)
        cells.append(
            f"{1e5 * float(cell.speed):#.3g}" if regime == "spreading" else regime[0].upper()
        )
    return f"| {short(g)} | " + " | ".join(cells) + " |"


def test_fig4_speed_table_rows():
    ds = _open("fig4-full.nc")
    for g in ds.growth_rate.values:
        quoted(_fig4_row(ds, g))
    regimes = ds.regime.values.astype(str)
    counts = {r: int(np.sum(regimes == r)) for r in ("arrested", "spreading", "undecided")}
    quoted(
        f"{counts['arrested']} cells arrest, {counts['spreading']} spread, "
        f"{counts['undecided']} are undecided"
    )


#: The explicit cases' rows: panel and the case's (g, s) as the text writes them.
CASE_LABELS = {
    "a": ("(a)", "6e-6", "1e-2"),
    "b": ("(b)", "6e-6", "1e3"),
    "c": ("(c)", "6e-6", "1e7"),
    "d": ("(d)", "2e-7", "1e-2"),
    "e": ("(e)", "2e-7", "1e3"),
    "f": ("(f)", "2e-7", "1e7"),
    "i-300": ("(i)", "1.3e-6", "300"),
    "i-9000": ("(i)", "1.3e-6", "9000"),
}


def test_fig4_explicit_cases():
    ds = _open("fig4-cases-full.nc").sel(domain="half-2000")
    assert sorted(ds.case.values.tolist()) == sorted(CASE_LABELS)
    for case, (panel, g, s) in CASE_LABELS.items():
        c = ds.sel(case=case)
        assert float(c.growth_rate) == float(g) and float(c.softness) == float(s)
        regime = str(c.regime.values)
        assert regime == str(c.paper_regime.values)  # what the text says: all eight agree
        text = f"| {panel} | {g} | {s} | {c.paper_regime.values} | {regime}"
        if regime == "spreading":
            text += f", v = {sci(float(c.speed))}"
        quoted(text)
        quoted(f"{float(c.front_final):.1f} at {float(c.t_final):.3g}".replace("e+0", "e"))
    quoted(f"the stable arrested drop at {float(ds.steady_front.sel(case='i-9000')):.2f}")


def test_fig6_speed_table_rows():
    ds = _open("fig6-full.nc")
    scale = ds.attrs["velocity_scale_um_per_min"]
    for p in ds.phi_eq.values:
        cells = []
        for s in ds.softness.values:
            cell = ds.sel(phi_eq=p, softness=s)
            regime = str(cell.regime.values)
            cells.append(f"{scale * float(cell.speed):.2f}" if regime == "spreading" else regime)
        quoted(f"| {p:g} | " + " | ".join(cells) + " |")


def test_fig6_placement_table():
    ds = _open("fig6-full.nc")
    names = {
        "fixed_phi_eq": "G' varied, phi_eq = 0.5 (PAA + Bis)",
        "linear": "G' ∝ phi_eq (PAA concentration)",
        "power_3": "G' ∝ phi_eq^3 (agar)",
    }
    trend = ds.placement_trend
    path_dim, ref_dim = trend.dims
    for path in ds[path_dim].values:
        paper = str(ds.paper_trend.sel({path_dim: path}).values)
        cells = []
        for ref in ds[ref_dim].values:
            t = str(trend.sel({path_dim: path, ref_dim: ref}).values)
            cells.append(f"**{t}**" if t == paper else t)
        quoted(f"| {names[str(path)]} | " + " | ".join(cells) + f" | {paper} |")


def test_fig3_runs():
    ds = _open("fig3-full.nc")
    a = ds.attrs
    t, r = ds.time_arrest.values, ds.front_position_arrest.values
    fronts = [float(r[np.argmin(np.abs(t - s))]) for s in (1e6, 1.1e7, 1e8, 2.1e8)]
    quoted(
        f"front {fronts[0]:.1f} at 1e6, {fronts[1]:.1f} at 1.1e7, {fronts[2]:.1f} at 1e8, "
        f"{fronts[3]:.1f} at 2.1e8, {a['front_final_arrest']:.2f} at 4.44e8"
    )
    quoted(f"moved {100 * a['front_creep_change_arrest']:.1f} % over [t/3, t]")
    quoted(
        f"cap, h_max = {a['h_max_final_arrest']:.2f}, "
        f"ridge {float(ds.ridge_height_arrest.values[-1]):.2f}, "
        f"θ_h = {float(ds.contact_angle_arrest.values[-1]):.2f}"
    )
    quoted(f"{sci(a['speed_spread'])} over [4.5e7, 9e7]")
    quoted(f"| {a['front_final_spread']:.1f} ({a['steps_spread']:,} steps".replace(",", " "))
    quoted(f"The arrest run took {a['steps_arrest']:,} steps".replace(",", " "))


def test_fig5_fronts():
    ds = _open("fig5-full.nc")
    front = ds.front_position.sel(softness=[9e3, 3e4, 1e5], method="nearest").values
    assert set(ds.regime.sel(softness=[9e3, 3e4, 1e5], method="nearest").values) == {"arrested"}
    quoted(f"s = 9e3 arrests at r = {front[0]:.1f}")
    quoted(f"s = 3e4 and 1e5 at r = {front[1]:.1f} and {front[2]:.1f}")
    at9000 = float(ds.at_front.sel(softness=9e3, method="nearest"))
    quoted(f"ΔPi at the front {at9000:.1e}".replace("e-04", "e-4"))


def test_fig4_regions_cusps_gap_and_domain_check():
    ds = _open("fig4-regions-full.nc")
    a = ds.attrs
    quoted(f"{int(a['in_bistable_band'])} cells of the diagram lie in it")
    brackets = np.asarray(a["cusps"], float).reshape(-1, 2)
    quoted(f"between s = {sci(brackets[0, 0], 3)} and {sci(brackets[0, 1], 3)}")
    quoted(f"between {sci(brackets[1, 0], 3)} and {sci(brackets[1, 1], 3)}")
    quoted(f"between {sci(brackets[2, 0], 3)} and {sci(brackets[2, 1], 3)}")
    s = ds.region_softness.values
    gap = ds.band.values.astype(str) == "creeping gap"
    g_a, g_f = ds.growth_rate_arrest_max.values, ds.growth_rate_front_stops.values
    rel = ((g_f - g_a) / g_f)[gap]
    quoted(f"From s = {sci(s[gap].min(), 3)} to {sci(s[gap].max(), 3)}")
    quoted(f"g_front by {sci(rel.min(), 2)} to {sci(rel.max(), 2)} of it")
    assert np.array_equal(ds.growth_rate_critical.values, g_a)  # "g_c equals g_arrest_max"
    on_branch = ds.film_seed_on_branch.values
    quoted(f"second seed: at all {s.size} softnesses it arrests on the drop's branch")
    assert np.all(on_branch == 1) and set(np.unique(ds.fold_branch.values)) <= {0, -1}
    c = ds.sel(check_softness=[31622.7766, 5e4, 1e5])
    front = c.check_front_arrest_max.values
    gap_c = (c.check_growth_rate_front_stops - c.check_growth_rate_arrest_max).values / (
        c.check_growth_rate_front_stops.values
    )
    quoted(f"from {front[0, 0]:.0f} to {front[0, 1]:.0f} L and the gap below g_front from")
    quoted(f"{sci(gap_c[0, 0], 2)} to {sci(gap_c[0, 1], 2)}; at s = 5e4 from")
    quoted(f"{front[1, 0]:.0f} to {front[1, 1]:.0f} L and from {sci(gap_c[1, 0], 2)} to")
    quoted(f"{sci(gap_c[1, 1], 2)}.")
    quoted(f"g_c is the first fold, {sci(float(c.check_growth_rate_critical.values[2, 1]), 5)}.")
    assert (
        int(c.check_stable_sheets.values[2, 0]) == 2
        and int(c.check_stable_sheets.values[2, 1]) == 1
    )
    b = _open("fig4-boundary-full.nc")
    quoted(f"All {int(b.attrs['agree'])} cells of\nthe diagram lie on their side of it")
    assert int(b.attrs["disagree"]) == 0
