import subprocess
import sys

from osmofilm import load
from osmofilm.cli import main


def test_run_writes_a_file_and_says_where(tmp_path, capsys):
    out = tmp_path / "run.nc"
    code = main(["run", "--t-end", "100", "--length", "300", "--fine-spacing", "0.5",
                 "--outputs", "5", "-o", str(out), "--quiet"])
    assert code == 0
    text = capsys.readouterr().out
    assert str(out.resolve()) in text and "completed" in text
    ds = load(out)
    assert float(ds.time[-1]) == 100.0
    assert main(["info", str(out)]) == 0
    assert "softness = 10000" in capsys.readouterr().out


def test_bad_parameter_value_is_an_error_naming_it(tmp_path, capsys):
    code = main(["run", "--phi_eq", "1.5", "-o", str(tmp_path / "x.nc")])
    assert code == 2
    assert "phi_eq" in capsys.readouterr().err


def test_misspelt_option_gets_a_suggestion():
    proc = subprocess.run([sys.executable, "-m", "osmofilm.cli", "run", "--softnes", "3"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "did you mean --softness" in proc.stderr


def test_axis_syntax():
    import numpy as np
    import pytest

    from osmofilm.cli import _axis

    assert np.allclose(_axis("softness", "log:2:4:3"), [1e2, 1e3, 1e4])
    assert np.allclose(_axis("phi_eq", "lin:0.3:0.5:3"), [0.3, 0.4, 0.5])
    assert np.allclose(_axis("softness", "1,10"), [1.0, 10.0])
    with pytest.raises(ValueError, match="--softness"):
        _axis("softness", "log:2:x:3")


def test_sweep_command_runs_and_resumes(tmp_path, capsys):
    store = tmp_path / "store"
    argv = ["sweep", "--softness", "1,1e4", "--growth_rate", "5.3e-6", "--t-end", "1e5",
            "--length", "300", "--store", str(store), "--quiet"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert str((store / "sweep.nc").resolve()) in out
    assert len(list(store.glob("point-*.nc"))) == 2
    assert main(argv) == 0  # resumes: nothing left to run
    assert main(["info", str(store / "sweep.nc")]) == 0
    assert "sweep over softness" in capsys.readouterr().out


def test_unknown_scenario_suggests(capsys):
    assert main(["scenario", "fig22"]) == 2
    assert "did you mean 'fig2'" in capsys.readouterr().err


def test_resume_command(tmp_path, capsys):
    ck = tmp_path / "ck.nc"
    assert main(["run", "--t-end", "50", "--length", "300", "--fine-spacing", "0.5",
                 "--outputs", "4", "-o", str(tmp_path / "a.nc"), "--checkpoint", str(ck),
                 "--quiet"]) == 0
    assert main(["resume", str(ck), "--t-end", "100", "--quiet"]) == 0
    assert "t = 100" in capsys.readouterr().out


def test_failed_run_writes_partial_result_and_exits_nonzero(tmp_path, capsys, monkeypatch):
    from osmofilm.integrate import SimulationError, _Run

    real = _Run._check_physical

    def failing(self, t, y):
        if t > 20.0:
            raise SimulationError(f"forced failure at t = {t}", status="positivity", time=t)
        real(self, t, y)

    monkeypatch.setattr(_Run, "_check_physical", failing)
    out = tmp_path / "fail.nc"
    code = main(["run", "--t-end", "100", "--length", "300", "--fine-spacing", "0.5",
                 "--outputs", "8", "-o", str(out), "--quiet"])
    assert code == 3
    assert "forced failure" in capsys.readouterr().err
    ds = load(out)
    assert ds.attrs["status"] == "positivity"
    assert 0 < float(ds.time[-1]) <= 100.0 and ds.sizes["time"] >= 2
