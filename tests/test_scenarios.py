import numpy as np
import pytest

from osmofilm.study.scenarios import SCENARIOS, _trend, fit_power_law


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
