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
