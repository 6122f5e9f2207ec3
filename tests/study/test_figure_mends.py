"""The paper-vs-osmofilm notes on the figures of Fig. 2, 3 and S3, drawn from the
committed files (no simulation; the files predate the variables build now stores,
so this also checks the fall-backs)."""

from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from osmofilm.io.results import load  # noqa: E402
from osmofilm.study.figures import fig2, fig3, figS3  # noqa: E402

DATA = Path(__file__).resolve().parents[2] / "data"


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts)


def test_fig2_letters_the_paper_slope_the_far_field_and_the_whole_volume():
    fig = fig2.draw(load(DATA / "fig2-full.nc"))
    try:
        a, b, c = fig.axes[:3]
        assert [ax.get_title()[:3] for ax in (a, b, c)] == ["(a)", "(b)", "(c)"]
        assert "paper: s^-1" in [t.get_text() for t in b.get_legend().get_texts()]
        assert "far field lifted" in _texts(fig) and "∫ξ dx = 0" in _texts(fig)
        labels = [t.get_text() for t in c.get_legend().get_texts()]
        assert any(label.startswith("whole drop 2V") for label in labels)
        assert any("3.6e+04" in label for label in labels)
        # the whole drop's volume is twice the half domain's
        ds = load(DATA / "fig2-full.nc")
        np.testing.assert_allclose(c.get_lines()[0].get_ydata(), 2 * ds.volume.values)
    finally:
        plt.close(fig)


def test_fig3_names_the_arrest_run_by_its_class_and_marks_the_transients():
    ds = load(DATA / "fig3-full.nc")
    fig = fig3.draw(ds)
    try:
        titles = [ax.get_title() for ax in fig.axes]
        assert "extension r (measured regime: undecided)" in titles
        text = _texts(fig)
        assert "paper: arrested" in text and "still creeping" in text
        assert "from the domain end" in text  # the spreading run's ridge fall
        assert sum(t.startswith("short times (Fig. S2)") for t in titles) == 2
        assert "r recedes 49 → 30" in text
    finally:
        plt.close(fig)
    creep = fig3.front_creep(ds.time_arrest.values, ds.front_position_arrest.values)
    assert creep.change > 1e-3  # not stationary by the package's own test
    assert 0 < creep.limit - ds.front_position_arrest.values[-1] < 1.0
    when, distance = fig3.ridge_end_effect(
        ds.time_spread.values,
        ds.front_position_spread.values,
        ds.ridge_height_spread.values,
        float(ds.x_spread[-1]),
    )
    assert 6e7 < when < 8e7 and 300 < distance < 700


def test_figS3_marks_what_it_finds_at_the_transition():
    ds = load(DATA / "figS3-full.nc")
    found = figS3._minima(ds)
    s = ds.softness.values
    assert s[np.isfinite(found[:, 1])].tolist() == [1e4, 1e5, 1e6]
    fig = figS3.draw(ds)
    try:
        assert "osmofilm: ridge minimum" in _texts(fig)
    finally:
        plt.close(fig)
    # without any minimum the panel says so
    stored = ("transition_growth_rate", "ridge_minimum_growth_rate", "ridge_minimum_depth")
    flat = ds.drop_vars([n for n in stored if n in ds])  # found again from the ridges
    flat = flat.assign(ridge_height=flat.ridge_height * 0 + flat.growth_rate)
    fig = figS3.draw(flat)
    try:
        assert "no minimum found" in _texts(fig)
    finally:
        plt.close(fig)
