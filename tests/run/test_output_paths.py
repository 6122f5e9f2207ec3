"""A long run never loses its work to its output path: bad paths fail before the run,
and a final write that still fails leaves the result in a named fallback file."""

import os

import pytest

import osmofilm
import osmofilm.cli
from osmofilm.cli import main
from osmofilm.io.results import WriteError, check_writable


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


# -- a full disk, as the netCDF library reports it -------------------------------------
FULL_DISK = {
    "hdf-error": lambda: RuntimeError("NetCDF: HDF error"),
    "enospc": lambda: OSError(28, "No space left on device"),
}


def _fill_disk(monkeypatch, folder, error):
    """Writes into ``folder`` fail as on a full disk: the netCDF write starts, leaves a
    partial file and raises what the library raises."""
    import xarray as xr

    real = xr.Dataset.to_netcdf

    def to_netcdf(self, path=None, *args, **kwargs):
        if path is not None and os.path.dirname(os.path.abspath(path)) == str(folder):
            with open(path, "wb") as handle:
                handle.write(b"\x89HDF\r\n")  # a truncated start
            raise error()
        return real(self, path, *args, **kwargs)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", to_netcdf)


@pytest.mark.parametrize("error", list(FULL_DISK.values()), ids=list(FULL_DISK))
def test_a_full_disk_keeps_the_result_in_a_rescue_copy(monkeypatch, capsys, tmp_path, error):
    full = tmp_path / "full"
    full.mkdir()
    monkeypatch.chdir(tmp_path)
    _fill_disk(monkeypatch, full, error)
    code = main(
        [
            "run", "--t-end", "100", "--length", "300", "--outputs", "4", "--quiet",
            "-o", str(full / "run.nc"), "--checkpoint", str(full / "ck.nc"),
            "--checkpoint-every", "0",
        ]
    )  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err
    rescued = tmp_path / "osmofilm-rescued-run.nc"
    reason = str(error())
    assert f"could not write {full / 'run.nc'}" in err and reason in err and str(rescued) in err
    # the checkpoint: the run went on past its failing writes, its last state rescued
    assert "checkpoint not written" in err and "the run goes on" in err
    assert str(tmp_path / "osmofilm-rescued-ck.nc") in err
    back = osmofilm.load(rescued)
    assert back.attrs["status"] == "completed" and float(back.time[-1]) == 100.0
    assert osmofilm.load(tmp_path / "osmofilm-rescued-ck.nc").attrs["checkpoint_time"] == 100.0
    # no partial or hidden file left (the empty lock file of the checkpoint stays)
    assert sorted(p.name for p in full.iterdir()) == [".ck.nc.lock"]


def test_a_resume_on_a_full_disk_says_where_its_result_went(monkeypatch, capsys, tmp_path):
    full = tmp_path / "full"
    full.mkdir()
    ck = full / "ck.nc"
    argv = ["--length", "300", "--fine-spacing", "0.5", "--outputs", "4", "--quiet"]
    assert main(["run", "--t-end", "50", "-o", str(tmp_path / "a.nc"), "--checkpoint", str(ck)]
                + argv) == 0  # fmt: skip
    monkeypatch.chdir(tmp_path)
    _fill_disk(monkeypatch, full, FULL_DISK["hdf-error"])
    capsys.readouterr()
    assert main(["resume", str(ck), "--t-end", "100", "--quiet"]) == 2
    captured = capsys.readouterr()
    rescued = tmp_path / "osmofilm-rescued-ck.nc"
    assert "NetCDF: HDF error" in captured.err and f"osmofilm resume {rescued}" in captured.err
    assert f"wrote {rescued}" in captured.out
    assert osmofilm.load(rescued).attrs["checkpoint_time"] == 100.0
    assert osmofilm.load(ck).attrs["checkpoint_time"] == 50.0  # the old one, intact


def test_a_save_that_fails_leaves_no_file_and_says_why(monkeypatch, tmp_path):
    _fill_disk(monkeypatch, tmp_path, FULL_DISK["hdf-error"])
    ds = osmofilm.load(osmofilm.save(_tiny(), tmp_path.parent / f"{tmp_path.name}-ok.nc"))
    with pytest.raises(WriteError, match="NetCDF: HDF error") as caught:
        osmofilm.save(ds, tmp_path / "x.nc")
    assert isinstance(caught.value, OSError) and list(tmp_path.iterdir()) == []


def _tiny():
    import xarray as xr

    return xr.Dataset({"a": ("n", [1.0, 2.0])}, attrs={"osmofilm_version": osmofilm.__version__})


def test_leftovers_of_killed_writers_are_removed(tmp_path):
    import subprocess
    import sys

    from osmofilm.io.results import _host

    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    dead = tmp_path / f".run.nc.{_host()}-{gone}.abcd1234.tmp"
    live = tmp_path / f".run.nc.{_host()}-1.abcd1235.tmp"  # pid 1 runs: a write in progress
    other = tmp_path / f".other.nc.{_host()}-{gone}.abcd1236.tmp"
    for path in (dead, live, other):
        path.write_bytes(b"\x89HDF")
    osmofilm.save(_tiny(), tmp_path / "run.nc")
    assert not dead.exists() and live.exists() and other.exists()
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".nc")) == ["run.nc"]
