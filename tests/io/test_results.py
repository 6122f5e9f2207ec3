"""Result files (osmofilm.io.results): the Dataset layout, exact netCDF round trips, CF-
valid units, to_si, clear errors on foreign or truncated files."""

import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm import Parameters, load, save
from osmofilm.io.results import parameters_of


def test_dataset_layout(short_active_run):
    ds = short_active_run
    assert set(ds.dims) == {"time", "x", "regrid", "requested_time", "checkpoint_node"}
    for name in (
        "h",
        "psi",
        "xi",
        "phi",
        "pressure",
        "chemical_potential",
        "osmotic_flux",
        "growth",
    ):
        assert ds[name].dims == ("time", "x")
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    for name in ("h", "psi", "xi"):
        assert ds[name].attrs["units"] == "1"
        assert ds[name].attrs["scale"].startswith("h_a")
    for name in ("free_energy", "grand_potential", "volume", "biomass"):
        assert ds[name].dims == ("time",)
    for coord in ("time", "x"):
        assert ds[coord].attrs["units"] and ds[coord].attrs["long_name"]
    assert ds.attrs["Conventions"].startswith("CF-")
    assert ds.attrs["osmofilm_version"]
    for key in (
        "stats_steps",
        "stats_residual_evaluations",
        "stats_jacobian_evaluations",
        "stats_wall_time_s",
        "config_domain",
        "config_mesh",
        "config_solver",
        "config_stop",
        "config_output",
        "config_initial",
        "solver_residual_backend",
        "solver_neq",
        "grid_fine_spacing",
    ):
        assert key in ds.attrs
    assert ds.attrs["stats_steps"] > 0
    assert parameters_of(ds) == Parameters(softness=1e4, growth_rate=5.3e-6)
    assert ds.time.values[0] == 0.0 and ds.time.values[-1] == pytest.approx(1e4)


def test_netcdf_round_trip_is_exact(short_active_run, tmp_path):
    from osmofilm.io.results import _for_file

    path = save(short_active_run, tmp_path / "run.nc", fields="all")
    back = load(path)
    expected = _for_file(short_active_run, "all")
    # 'history' carries the wall-clock second of writing: compare it by form only.
    assert back.attrs.pop("history").endswith(expected.attrs.pop("history").split(" ", 1)[1])
    xr.testing.assert_identical(back, expected)
    for name in short_active_run.data_vars:
        assert np.array_equal(back[name].values, short_active_run[name].values)
    # Any netCDF reader opens it: read it with netCDF4 directly.
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        # A dimensionless time is no CF time coordinate: the file calls it 't'.
        assert nc.variables["h"].dimensions == ("t", "x")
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


# -- CF-valid units ---------------------------------------------------------------------
from helpers import OLD_UNITS  # noqa: E402


def _all_units(path):
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        return {
            name: var.getncattr("units")
            for name, var in nc.variables.items()
            if "units" in var.ncattrs()
        }


def test_no_units_string_is_a_model_scale(short_active_run, tmp_path):
    path = save(short_active_run, tmp_path / "run.nc", fields="all")
    units = _all_units(path)
    assert {"h", "x", "t", "pressure", "tracked_front", "checkpoint_h"} <= set(units)
    bad = {name: u for name, u in units.items() if u in OLD_UNITS}
    assert not bad
    back = load(path)
    assert back["pressure"].attrs["scale"].startswith("gamma_h h_a / L^2")
    assert back["checkpoint_h"].attrs["scale"].startswith("h_a")
    # The time coordinate is dimensionless, not a calendar time.
    assert "standard_name" not in back["time"].attrs and "since" not in back["time"].attrs["units"]


def test_a_result_in_memory_has_the_units_its_file_will_have(short_active_run):
    """The run record and the checkpoint state are labelled as the fields are, before
    save converts anything (so to_si and a reader of the in-memory result agree)."""
    ds = short_active_run
    for name in ("tracked_front", "regrid_old_centre", "checkpoint_x", "x"):
        assert ds[name].attrs["units"] == "1", name
        assert ds[name].attrs["scale"].startswith("L = "), name
    for name in ("regrid_time", "requested_time", "time"):
        assert ds[name].attrs["units"] == "1", name
        assert ds[name].attrs["scale"].startswith("T = "), name
    assert ds["checkpoint_h"].attrs["scale"] == ds["h"].attrs["scale"]
    assert not {n for n in ds.variables if ds[n].attrs.get("units") in OLD_UNITS}


def test_every_units_string_parses_with_udunits(short_active_run, tmp_path):
    cf_units = pytest.importorskip("cf_units")
    from osmofilm.io.results import to_si

    path = save(short_active_run, tmp_path / "run.nc", fields="all")
    si = save(to_si(load(path)), tmp_path / "si.nc")
    references = {}
    for file in (path, si):
        for name, units in _all_units(file).items():
            unit = cf_units.Unit(units)  # raises ValueError for strings UDUNITS cannot read
            if unit.is_time_reference():
                references.setdefault(file, []).append(name)
    # No calendar time anywhere: the SI time is elapsed seconds, like the durations.
    assert references == {}
    assert _all_units(si)["t"] == "s"
    assert _all_units(si)["regrid_time"] == "s"
    assert cf_units.Unit(load(si)["pressure"].attrs["units"]) == cf_units.Unit("Pa")


def test_no_fill_value_on_coordinates_and_no_int64(short_active_run, tmp_path):
    import netCDF4

    path = save(short_active_run, tmp_path / "run.nc")
    with netCDF4.Dataset(path) as nc:
        for name, var in nc.variables.items():
            assert var.dtype != np.int64, name
            if name in nc.dimensions or name == "checkpoint_x":
                assert "_FillValue" not in var.ncattrs(), name
        for key in nc.ncattrs():
            assert np.asarray(nc.getncattr(key)).dtype != np.int64, key


def test_to_si_converts_with_the_scales(short_active_run):
    from osmofilm import Scales
    from osmofilm.io.results import to_si

    sc = Scales()
    si = to_si(short_active_run, sc)
    ds = short_active_run
    np.testing.assert_allclose(si.x.values, ds.x.values * sc.length)
    np.testing.assert_allclose(si.time.values, ds.time.values * sc.time)
    np.testing.assert_allclose(si.h.values, ds.h.values * sc.height)
    np.testing.assert_allclose(si.pressure.values, ds.pressure.values * sc.pressure)
    np.testing.assert_allclose(si.osmotic_flux.values, ds.osmotic_flux.values * sc.height / sc.time)
    np.testing.assert_allclose(si.volume.values, ds.volume.values * sc.height * sc.length)
    assert (
        si.x.attrs["units"],
        si.time.attrs["units"],
        si.h.attrs["units"],
        si.pressure.attrs["units"],
        si.osmotic_flux.attrs["units"],
    ) == ("m", "s", "m", "Pa", "m s-1")
    assert "standard_name" not in si.time.attrs and si.time.dtype == float
    np.testing.assert_array_equal(si.phi.values, ds.phi.values)  # dimensionless: unchanged
    assert si.phi.attrs["units"] == "1"
    assert si.attrs["osmofilm_units"] == "SI"
    assert not [n for n in si.variables if str(n).startswith("checkpoint_")]
    # Observables (in-memory model units) convert too: speeds in m/s.
    from osmofilm import observables

    obs_si = to_si(observables(ds), sc)
    np.testing.assert_allclose(
        obs_si.front_position.values, observables(ds).front_position.values * sc.length
    )
    with pytest.raises(ValueError, match="already in SI"):
        to_si(si)


def test_default_file_stores_prognostic_fields_and_what_it_is_given(short_active_run, tmp_path):
    from osmofilm import observables, spreading_speed
    from osmofilm.io.results import DERIVED_FIELDS

    small = load(save(short_active_run, tmp_path / "small.nc"))
    full = load(save(short_active_run, tmp_path / "full.nc", fields="all"))
    for name in ("h", "psi", "xi", "phi", "pressure", "exchange", "checkpoint_h"):
        assert name in small
    for name in DERIVED_FIELDS:
        assert name not in small and name in full
    assert small.attrs["omitted_fields"] == " ".join(DERIVED_FIELDS)
    assert set(small.attrs["stored_fields"].split()) == {
        "h",
        "psi",
        "xi",
        "phi",
        "pressure",
        "exchange",
    }
    # save computes no observables (io sits below study); given, they are stored as they are.
    assert "front_position" not in small
    obs = observables(short_active_run)
    given = short_active_run.assign({n: obs[n] for n in obs.data_vars if n not in short_active_run})
    stored = load(save(given, tmp_path / "given.nc"))
    for name in (
        "front_position",
        "contact_angle",
        "ridge_height",
        "h_max",
        "osmotic_pressure_difference",
    ):
        np.testing.assert_array_equal(stored[name].values, obs[name].values)
        assert stored[name].attrs["units"] == "1" and stored[name].attrs["scale"]
    # load computes nothing by itself; derived=True adds the left-out fields exactly.
    again = load(tmp_path / "small.nc", derived=True)
    for name in ("osmotic_flux", "growth"):
        np.testing.assert_allclose(
            again[name].values, short_active_run[name].values, rtol=1e-12, atol=0
        )
    # mu_Psi is the DAE's algebraic unknown: its identity holds to atol_potentials.
    np.testing.assert_allclose(
        again["chemical_potential"].values,
        short_active_run["chemical_potential"].values,
        rtol=0,
        atol=osmofilm.RunConfig.from_dataset(short_active_run).solver.atol_potentials,
    )
    assert (tmp_path / "small.nc").stat().st_size < (tmp_path / "full.nc").stat().st_size
    assert _same(spreading_speed(small), spreading_speed(obs))
    assert _same(spreading_speed(stored), spreading_speed(obs))
    with pytest.raises(ValueError, match="h, psi and xi"):
        save(short_active_run, tmp_path / "x.nc", fields=["h", "psi"])
    with pytest.raises(ValueError, match="no profile named"):
        save(short_active_run, tmp_path / "x.nc", fields=["h", "psi", "xi", "velocity"])
    only = load(save(short_active_run, tmp_path / "o.nc", fields=["h", "psi", "xi", "pressure"]))
    assert "phi" not in only and "growth" not in only


def test_spreading_speed_and_classify_take_a_simulation_result(short_active_run):
    from osmofilm import classify, observables, spreading_speed

    obs = observables(short_active_run)
    assert _same(spreading_speed(short_active_run), spreading_speed(obs))
    assert classify(short_active_run) == classify(obs)


def _same(a, b) -> bool:
    import dataclasses

    return all(
        x == y or (x != x and y != y)
        for x, y in zip(dataclasses.astuple(a), dataclasses.astuple(b))
    )


def test_an_interrupt_during_save_comes_after_the_file_is_whole(
    short_active_run, tmp_path, monkeypatch
):
    """Ctrl-C inside to_netcdf could leave xarray's file lock held (a hang at close)."""
    import os
    import signal
    import time

    real = xr.Dataset.to_netcdf

    def interrupted_write(self, *args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # the Python-level handler runs here, mid-write
        return real(self, *args, **kwargs)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", interrupted_write)
    # Python's own Ctrl-C handler, whatever this process inherited (SIGINT is ignored
    # in processes started in the background of a non-interactive shell).
    inherited = signal.signal(signal.SIGINT, signal.default_int_handler)
    path = tmp_path / "run.nc"
    try:
        with pytest.raises(KeyboardInterrupt):
            save(short_active_run, path)
    finally:
        restored = signal.getsignal(signal.SIGINT)
        signal.signal(signal.SIGINT, inherited)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", real)
    assert load(path)["h"].shape == short_active_run["h"].shape  # written whole
    assert restored is signal.default_int_handler
    assert not list(tmp_path.glob(".run.nc.*.tmp"))


def test_integrals_of_a_radial_run_are_labelled_as_over_a_disc():
    import osmofilm
    from osmofilm.io.results import to_si

    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    planar = osmofilm.simulate(params, t_end=100.0, domain=osmofilm.Domain(300.0))
    radial = osmofilm.simulate(
        params,
        t_end=100.0,
        initial=osmofilm.parabolic_drop(
            osmofilm.refined_grid(length=300.0).with_geometry("radial"), params
        ),
    )
    assert to_si(planar).volume.attrs["units"] == "m2"
    assert to_si(planar).free_energy.attrs["units"] == "J m-1"
    si = to_si(radial)
    assert si.volume.attrs["units"] == "m3" and si.biomass.attrs["units"] == "m3"
    assert si.free_energy.attrs["units"] == "J" and "dA" in radial.volume.attrs["long_name"]
    sc = osmofilm.Scales()
    assert float(si.volume[0]) == pytest.approx(float(radial.volume[0]) * sc.height * sc.length**2)


def test_files_of_earlier_versions_still_load(short_active_run, tmp_path):
    """Before the file's time dimension was 't' it was 'time'; the committed scenario
    files carry old-style units strings ('L', 'T')."""
    from pathlib import Path

    from osmofilm.io.results import to_si

    path = save(short_active_run, tmp_path / "run.nc")
    old = xr.open_dataset(path, decode_times=False).load().rename(t="time")
    old.to_netcdf(tmp_path / "old.nc")
    back = load(tmp_path / "old.nc")
    assert back.h.dims == ("time", "x")
    np.testing.assert_array_equal(back.time.values, short_active_run.time.values)
    # A scenario file written before the CF units (units 'T', no 'scale') converts too.
    raw = xr.open_dataset(Path(__file__).resolve().parents[2] / "data" / "fig3-quick.nc").load()
    raw["time_arrest"].attrs = {"units": "T"}
    raw.to_netcdf(tmp_path / "fig3-old.nc")
    old_style = load(tmp_path / "fig3-old.nc")
    assert old_style["time_arrest"].attrs["units"] == "T"
    assert to_si(old_style)["time_arrest"].attrs["units"] == "s"


def test_a_file_converts_to_si_with_xarray_and_numpy_alone(short_active_run, tmp_path):
    """A dimensionless file stands alone: each scaled variable carries the number that
    makes it SI (si_factor, si_units), the file the scales' SI values and the units of
    its parameters; value * si_factor is what to_si gives.  Its SI copy's time reads as
    floats in plain xarray (elapsed seconds, not dates)."""
    import xarray as xr

    from osmofilm.io.results import to_si

    path = save(short_active_run, tmp_path / "run.nc", fields="all")
    expected = to_si(load(path))
    with xr.open_dataset(path) as plain:
        converted = 0
        for name, var in plain.variables.items():
            if "si_factor" not in var.attrs or str(name).startswith("checkpoint_"):
                continue  # (an SI copy has no checkpoint state)
            mine = var.values * var.attrs["si_factor"]
            theirs = expected["time" if name == "t" else name]
            np.testing.assert_allclose(mine, theirs.values, rtol=1e-14, err_msg=str(name))
            assert var.attrs["si_units"] == theirs.attrs["units"], name
            converted += 1
        assert converted >= 10 and "si_factor" in plain["h"].attrs
        assert plain.attrs["si_scale_length_m"] == pytest.approx(1.8708286933869708e-06)
        units = dict(item.split(": ") for item in plain.attrs["parameter_units"].split("; "))
        assert units["growth_rate"] == "1/T" and units["relaxation_time"] == "T"
    si = save(expected, tmp_path / "si.nc")
    with xr.open_dataset(si) as plain:
        assert plain["t"].dtype == np.float64 and plain["t"].attrs["units"] == "s"
        np.testing.assert_allclose(plain["t"].values, expected.time.values)
        assert "si_factor" not in plain["h"].attrs and "si_scales_note" not in plain.attrs
    assert load(si)["time"].attrs["units"] == "s"  # load names it time again


def test_a_run_file_keeps_its_bookkeeping_in_one_attribute(short_active_run, tmp_path):
    """The checkpoint state's, the grids' and the run record's attributes (what only
    osmofilm reads) are one JSON attribute in the file, out of the way; load spreads
    them out again, so a file resumes as before."""
    import json

    import xarray as xr

    from osmofilm.io.results import BOOKKEEPING

    path = save(short_active_run, tmp_path / "run.nc")
    with xr.open_dataset(path) as plain:
        top = set(plain.attrs)
        inner = json.loads(plain.attrs[BOOKKEEPING])
    assert not [k for k in top if k.startswith(("checkpoint_", "grid_", "run_"))]
    assert {"checkpoint_time", "grid_kind", "run_centres"} <= set(inner)
    assert len(top) < 50 and {"param_softness", "model", "status", "stats_steps"} <= top
    back = load(path)
    for key in ("checkpoint_time", "grid_kind", "run_centres"):
        np.testing.assert_array_equal(back.attrs[key], short_active_run.attrs[key])
