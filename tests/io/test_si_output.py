"""SI units where a user reads results: `osmofilm info` and `osmofilm plot --si`."""

import matplotlib
import pytest

matplotlib.use("Agg")

import osmofilm  # noqa: E402
from osmofilm.cli import main  # noqa: E402
from osmofilm.study.plot import plot_dataset  # noqa: E402


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("si") / "run.nc"
    assert main(["run", "--t-end", "1e3", "--length", "300", "--quiet", "-o", str(path)]) == 0
    return path


def test_info_gives_the_last_state_in_si_units(run_file, capsys):
    capsys.readouterr()
    assert main(["info", str(run_file)]) == 0
    out = capsys.readouterr().out
    si = [line for line in out.splitlines() if line.startswith("in SI")]
    assert len(si) == 1
    ds = osmofilm.load(run_file)
    scales = osmofilm.Scales()
    t_s = float(ds.time[-1]) * scales.time
    assert f"t = {t_s:.4g} s" in si[0]
    front_mm = float(osmofilm.observables(ds).front_position[-1]) * scales.length * 1e3
    assert f"front r = {front_mm:.4g} mm" in si[0]
    assert "planar geometry" in out and "configuration: domain [0, 300]" in out


def test_plot_si_labels_and_scales_the_axes(run_file, tmp_path):
    ds = osmofilm.load(run_file)
    model, si = plot_dataset(ds), plot_dataset(ds, si=True)
    assert model.axes[0].get_xlabel() == "x / L" and si.axes[0].get_xlabel() == "x / µm"
    assert si.axes[3].get_xlabel() == "t / s"
    # The same curve, scaled by L in um.
    x_model = model.axes[0].lines[0].get_xdata()
    x_si = si.axes[0].lines[0].get_xdata()
    assert x_si[-1] == pytest.approx(x_model[-1] * osmofilm.Scales().length * 1e6)
    matplotlib.pyplot.close("all")
    out = tmp_path / "si.png"
    assert main(["plot", str(run_file), "--si", "-o", str(out)]) == 0 and out.stat().st_size > 0


def test_si_axes_are_refused_for_a_sweep_figure():
    from osmofilm.study.sweeps.synthetic import synthetic_sweep

    with pytest.raises(ValueError, match="not for sweeps or scenarios"):
        plot_dataset(synthetic_sweep(softness=[1e2, 1e4]), si=True)
