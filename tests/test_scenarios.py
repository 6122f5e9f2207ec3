import numpy as np
import pytest

from osmofilm.scenarios import SCENARIOS, _trend, fit_power_law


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
    assert _trend(x, -(x - 5) ** 2) == "non-monotonic"


def test_last_finite_takes_the_last_sample_of_each_run():
    import xarray as xr

    from osmofilm.scenarios import last_finite

    da = xr.DataArray([[1.0, 2.0, np.nan], [4.0, np.nan, np.nan], [np.nan] * 3],
                      dims=("softness", "sample_time"), coords={"softness": [1.0, 2.0, 3.0]})
    out = last_finite(da)
    assert out.dims == ("softness",)
    np.testing.assert_array_equal(out.values[:2], [2.0, 4.0])
    assert np.isnan(out.values[2])
