import numpy as np
import pytest
import xarray as xr

from osmofilm import Parameters, load, save
from osmofilm.results import parameters_of


def test_dataset_layout(short_active_run):
    ds = short_active_run
    assert set(ds.dims) == {"time", "x", "regrid", "requested_time", "checkpoint_node"}
    for name in ("h", "psi", "xi", "phi", "pressure", "chemical_potential", "osmotic_flux",
                 "growth"):
        assert ds[name].dims == ("time", "x")
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    for name in ("free_energy", "grand_potential", "volume", "biomass"):
        assert ds[name].dims == ("time",)
    for coord in ("time", "x"):
        assert ds[coord].attrs["units"] and ds[coord].attrs["long_name"]
    assert ds.attrs["Conventions"].startswith("CF-")
    assert ds.attrs["osmofilm_version"]
    for key in ("stats_steps", "stats_residual_evaluations", "stats_jacobian_evaluations",
                "stats_wall_time_s", "solver_rtol", "solver_atol", "solver_neq",
                "grid_fine_spacing"):
        assert key in ds.attrs
    assert ds.attrs["stats_steps"] > 0
    assert parameters_of(ds) == Parameters(softness=1e4, growth_rate=5.3e-6)
    assert ds.time.values[0] == 0.0 and ds.time.values[-1] == pytest.approx(1e4)


def test_netcdf_round_trip_is_exact(short_active_run, tmp_path):
    path = save(short_active_run, tmp_path / "run.nc")
    back = load(path)
    xr.testing.assert_identical(back, short_active_run)
    for name in short_active_run.data_vars:
        assert np.array_equal(back[name].values, short_active_run[name].values)
    # Any netCDF reader opens it: read it with netCDF4 directly.
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        assert nc.variables["h"].dimensions == ("time", "x")
        assert nc.getncattr("param_softness") == 1e4


def test_load_rejects_files_that_are_not_osmofilm_output(tmp_path):
    junk = tmp_path / "junk.nc"
    junk.write_bytes(b"this is not netCDF at all")
    with pytest.raises(ValueError, match="not a readable netCDF file"):
        load(junk)
    other = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", np.arange(3.0))}).to_netcdf(other)
    with pytest.raises(ValueError, match="not osmofilm output"):
        load(other)
    with pytest.raises(FileNotFoundError):
        load(tmp_path / "missing.nc")


def test_truncated_file_gives_clear_error(short_active_run, tmp_path):
    path = save(short_active_run, tmp_path / "run.nc")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="truncated or corrupted"):
        load(path)
