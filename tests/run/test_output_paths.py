"""A long run never loses its work to its output path: bad paths fail before the run,
and a final write that still fails leaves the result in a named fallback file."""

import pytest

import osmofilm
import osmofilm.cli
from osmofilm.cli import main
from osmofilm.io.results import check_writable


def _no_simulation(*args, **kwargs):
    raise AssertionError("computed before checking the output path")


@pytest.mark.parametrize(
    "argv",
    [
        ["run", "-o", "/proc/x.nc"],
        ["run", "--checkpoint", "/proc/c.nc"],
        ["sweep", "--softness", "1e2,1e4", "--store", "/proc/sweep"],
        ["scenario", "fig2", "--out", "/proc/figures"],
    ],
    ids=["run-output", "run-checkpoint", "sweep-store", "scenario-out"],
)
def test_an_unwritable_path_fails_before_any_computation(argv, monkeypatch, capsys, tmp_path):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(osmofilm.cli, "simulate", _no_simulation)
    monkeypatch.setattr(osmofilm.cli, "sweep", _no_simulation)
    monkeypatch.setattr(osmofilm.cli, "run_scenario", _no_simulation)
    assert main(argv + ["--quiet"]) == 2
    err = capsys.readouterr().err
    assert "cannot write /proc/" in err and "Traceback" not in err


def test_a_folder_is_not_an_output_file(tmp_path):
    with pytest.raises(ValueError, match="it is a folder"):
        check_writable(tmp_path)


def test_a_failing_final_write_leaves_the_result_in_a_fallback_file(monkeypatch, capsys, tmp_path):
    monkeypatch.chdir(tmp_path)
    target = tmp_path / "out" / "run.nc"
    real_save = osmofilm.io.results.save

    def save_fails_for_target(ds, path, fields="default"):
        if str(path) == str(target):
            raise OSError(28, "No space left on device")
        return real_save(ds, path, fields=fields)

    monkeypatch.setattr(osmofilm.io.results, "save", save_fails_for_target)
    code = main(
        ["run", "--t-end", "100", "--length", "300", "--outputs", "4", "--quiet", "-o", str(target)]
    )
    assert code == 2
    err = capsys.readouterr().err
    rescued = tmp_path / "osmofilm-rescued-run.nc"
    assert "No space left on device" in err and str(rescued) in err
    back = osmofilm.load(rescued)
    assert back.attrs["status"] == "completed" and float(back.time[-1]) == 100.0
    assert "front_position" in back  # what `osmofilm run` keeps beside the fields
