"""Every committed data file renders to a PNG whose panels are labelled (quick: no simulation)."""

from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import xarray as xr  # noqa: E402

from osmofilm.io.results import load  # noqa: E402
from osmofilm.study.figures.fig3 import spreading_onset  # noqa: E402
from osmofilm.study.plot import plot_dataset, plot_file  # noqa: E402

DATA = Path(__file__).resolve().parents[2] / "data"
FILES = sorted(DATA.glob("*.nc")) + sorted(DATA.glob("convergence/*.nc"))

#: Smallest number of data panels (axes with an x label) of each scenario's figure.
PANELS = {
    "fig2": 3,
    "fig3": 10,
    "fig4": 9,
    "fig4-boundary": 1,
    "fig4-regions": 3,
    "figS3": 2,
    "fig5": 4,
    "fig6": 5,
}


def _data_axes(fig):
    """Axes that show data: not colour bars, not twin axes, not insets."""
    axes = []
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            continue
        if ax.get_xlabel() == "" and ax.get_ylabel() != "":  # twin y axis
            continue
        axes.append(ax)
    return axes


def _render_case(path):
    """Each scenario's quick file in the default suite; its full file (the same drawing
    code on more data) and the convergence study's files in the slow one."""
    marks = [] if path.stem.endswith("-quick") else [pytest.mark.slow]
    return pytest.param(path, marks=marks, id=str(path.relative_to(DATA)))


@pytest.mark.parametrize("path", [_render_case(p) for p in FILES])
def test_committed_file_renders_with_labelled_panels(path, tmp_path):
    ds = load(path)
    fig = plot_dataset(ds)
    try:
        scenario = ds.attrs.get("scenario")
        panels = [ax for ax in _data_axes(fig) if ax.get_xlabel()]
        assert len(panels) >= PANELS.get(scenario, 3)
        for ax in panels:
            assert ax.get_xlabel().strip(), f"panel {ax.get_title()!r} has no x label"
            assert ax.get_ylabel().strip(), f"panel {ax.get_title()!r} has no y label"
            assert ax.get_title().strip() or scenario is None
            assert ax.has_data()
        out = tmp_path / "figure.png"
        fig.savefig(out, dpi=40)
        assert out.stat().st_size > 1000
        _assert_no_text_overlaps(fig)
    finally:
        plt.close(fig)


def _assert_no_text_overlaps(fig):
    """The scenario's stamp covers no axis label or tick label, and no two panels' titles
    meet (issue #34: fig4-boundary's did both)."""
    renderer = fig.canvas.get_renderer()
    fig.draw_without_rendering()
    panels = _data_axes(fig)
    titles = [(ax, ax.title.get_window_extent(renderer)) for ax in panels if ax.get_title().strip()]
    for i, (a, box_a) in enumerate(titles):
        for b, box_b in titles[i + 1 :]:
            assert not box_a.overlaps(box_b), f"titles {a.get_title()!r} and {b.get_title()!r}"
    _assert_axis_texts_apart(fig, renderer)
    if not fig.texts:
        return
    footer = fig.texts[-1].get_window_extent(renderer)
    for ax in (ax for ax in panels if ax.axison):  # not a table's hidden axes
        labels = [ax.xaxis.label, *ax.get_xticklabels()]
        for label in labels:
            if label.get_visible() and label.get_text().strip():
                box = label.get_window_extent(renderer)
                assert not footer.overlaps(box), f"the stamp covers {label.get_text()!r}"


def _assert_axis_texts_apart(fig, renderer):
    """No two tick labels of one x axis meet (issue #34: the minor tick labels of fig6's
    panel e ran together), and no two y labels of any axes, colour bars and second
    scales included, meet."""
    every = [*fig.axes, *(child for ax in fig.axes for child in ax.child_axes)]
    for ax in every:
        if not ax.axison:
            continue
        ticks = [
            t.get_window_extent(renderer)
            for t in ax.get_xticklabels(which="both")
            if t.get_visible() and t.get_text().strip()
        ]
        ticks.sort(key=lambda box: box.x0)
        for left, right in zip(ticks, ticks[1:]):
            assert left.x1 <= right.x0 + 0.5, f"x tick labels meet in {ax.get_title()!r}"
    labels = [
        (ax.yaxis.label.get_text(), ax.yaxis.label.get_window_extent(renderer))
        for ax in every
        if ax.axison and ax.yaxis.label.get_visible() and ax.get_ylabel().strip()
    ]
    for i, (a, box_a) in enumerate(labels):
        for b, box_b in labels[i + 1 :]:
            assert not box_a.overlaps(box_b), f"y labels {a!r} and {b!r} meet"


@pytest.mark.parametrize("name", ["fig3-quick.nc"])
def test_plot_file_writes_png_beside_or_to_output(name, tmp_path):
    out = plot_file(DATA / name, tmp_path / "sub" / "f.png")
    assert out == tmp_path / "sub" / "f.png" and out.stat().st_size > 1000
    plt.close("all")


def test_fig3_spreading_row_is_linear_with_onset_line():
    ds = load(DATA / "fig3-quick.nc")
    fig = plot_dataset(ds)
    try:
        rows = [ax for ax in _data_axes(fig) if ax.get_xlabel()]
        linear = [ax for ax in rows if ax.get_xscale() == "linear" and "t /" in ax.get_xlabel()]
        log = [ax for ax in rows if ax.get_xscale() == "log" and "t /" in ax.get_xlabel()]
        # log: the arrest row's three, and both rows' short-time panels (Fig. S2)
        assert len(linear) == 3 and len(log) == 5
        # Separate axes for r and for the heights.
        ylabels = [ax.get_ylabel() for ax in rows]
        assert sum("front position" in y for y in ylabels) == 2
        # The onset of steady spreading is drawn (a vertical line) on the linear axes.
        assert all(
            any(
                np.ptp(line.get_xdata()) == 0 and len(line.get_xdata()) == 2
                for line in ax.get_lines()
            )
            for ax in linear
        )
        # Biomass profiles are drawn.
        assert sum("Ψ" in y for y in ylabels) >= 2
    finally:
        plt.close(fig)


def test_fig4_marks_undecided_points_and_has_error_bars():
    ds = load(DATA / "fig4-quick.nc")
    # The committed diagram has none (osmofilm.verdict decides every cell): mark one.
    regime = ds.regime.values.astype(str)
    assert "undecided" not in regime
    regime[0, 0] = "undecided"
    ds = ds.assign(regime=(ds.regime.dims, regime))
    fig = plot_dataset(ds)
    try:
        axes = _data_axes(fig)
        diagram = next(ax for ax in axes if ax.get_title().startswith("(g)"))
        labels = [t.get_text() for t in diagram.get_legend().get_texts()]
        assert "undecided" in labels
        assert "decided by the steady solver" in labels  # the cells osmofilm.verdict decided
        speeds = next(ax for ax in axes if ax.get_title().startswith("(h)"))
        assert speeds.containers, "v(s) has no error bars"
    finally:
        plt.close(fig)


def test_spreading_onset():
    t = np.linspace(0, 10, 101)
    r = np.where(t < 4, t**2 / 8, 2 + (t - 4))  # speed 1 from t = 4 on
    onset = spreading_onset(t, r, 1.0)
    assert 3.5 <= onset <= 4.5
    assert np.isnan(spreading_onset(t, r, float("nan")))
    assert np.isnan(spreading_onset(t, r, 5.0))


def test_sweep_plot_shows_regimes_and_error_bars():
    s = np.array([1e-2, 1.0, 1e2, 1e4])
    ds = xr.Dataset(
        {
            "speed": ("softness", [3e-5, 3e-5, 2e-5, 1e-7]),
            "speed_error": ("softness", [1e-7, 1e-7, 2e-7, 5e-8]),
            "regime": ("softness", np.array(["spreading", "spreading", "undecided", "arrested"])),
        },
        coords={"softness": s},
        attrs={"swept": "softness"},
    )
    fig = plot_dataset(ds)
    try:
        ax = fig.axes[0]
        assert ax.containers and ax.get_xlabel() and ax.get_ylabel()
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert {"spreading", "undecided", "arrested"} <= set(labels)
    finally:
        plt.close(fig)


def test_single_run_figure(tmp_path):
    import osmofilm

    ds = osmofilm.simulate(
        osmofilm.Parameters(growth_rate=5.3e-6),
        t_end=2e3,
        mesh=osmofilm.MeshSettings(fine_spacing=0.5),
    )
    fig = plot_dataset(ds)
    try:
        panels = _data_axes(fig)
        assert len(panels) == 6
        assert all(ax.get_xlabel() and ax.get_ylabel() for ax in panels)
    finally:
        plt.close(fig)
    # A saved run keeps fewer fields (no j_o by default): the figure still renders.
    path = osmofilm.save(
        ds.drop_vars([v for v in ("osmotic_flux", "growth", "chemical_potential") if v in ds]),
        tmp_path / "run.nc",
    )
    out = plot_file(path, tmp_path / "run.png")
    assert out.stat().st_size > 1000
    plt.close("all")


def test_fig4_boundary_legend_matches_the_points_and_its_counts_say_what_they_count():
    from matplotlib.legend import Legend

    fig = plot_dataset(load(DATA / "fig4-boundary-quick.nc"))
    try:
        ax = fig.axes[0]
        legends = [c for c in ax.get_children() if isinstance(c, Legend)]
        regimes = next(lg for lg in legends if "spreading" in [t.get_text() for t in lg.texts])
        entry = regimes.get_lines()[[t.get_text() for t in regimes.texts].index("spreading")]
        points = [
            line for line in ax.get_lines() if line.get_marker() == "o" and len(line.get_xdata())
        ]
        assert points and all(
            matplotlib.colors.same_color(p.get_markerfacecolor(), entry.get_markerfacecolor())
            for p in points
        )
        title = ax.get_title()
        assert "undecided answered" not in title
        assert "cells on g_c's side" in title and "undecided, classed by g_c" in title
    finally:
        plt.close(fig)


def test_run_figure_flux_range_is_that_of_the_growing_film_not_the_first_spike():
    import osmofilm
    from osmofilm.model.parameters import parameters_of
    from osmofilm.model.physics import osmotic_flux

    ds = osmofilm.simulate(
        osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6), 3e6, domain=osmofilm.Domain(600)
    )
    j_o = osmotic_flux(ds.pressure.values, ds.phi.values, parameters_of(ds))
    fig = plot_dataset(ds)
    try:
        ax = fig.axes[2]
        assert ax.get_title() == "osmotic flux into the film"
        low, high = ax.get_ylim()
        # the t = 0 spike (the initial drop's relaxation) is over 50 times the range ...
        assert j_o[0].max() > 50 * high
        # ... and the curves of the later half are inside it, filling it
        lines = [line.get_ydata() for line in ax.get_lines() if len(line.get_ydata()) > 2]
        x = ax.get_lines()[1].get_xdata()
        shown = x <= ax.get_xlim()[1]
        last = np.asarray(lines[-1])[shown]
        assert low <= last.min() and last.max() <= high
        assert last.max() > 0.5 * high
        assert any("earlier curves clipped" in t.get_text() for t in ax.texts)
    finally:
        plt.close(fig)


def test_flux_range_is_left_alone_when_no_early_curve_stands_out():
    from osmofilm.study.figures.run import _flux_range

    fig, ax = plt.subplots()
    try:
        flux = np.array([[0.0, 1.0, -0.5], [0.0, 1.2, -0.4], [0.0, 0.9, -0.6]])
        for f in flux:
            ax.plot([0.0, 1.0, 2.0], f)
        before = ax.get_ylim()
        _flux_range(ax, flux, np.array([0.0, 50.0, 100.0]), np.ones(3, bool), 1.0, "T")
        assert ax.get_ylim() == before and not ax.texts
    finally:
        plt.close(fig)
