"""``to_si`` over every variable of every kind of result osmofilm writes.

Each variable's expected SI factor is computed here from the base values of
:class:`osmofilm.Scales` (L, T, h_a, gamma_h) and the variable's own units or
``scale`` attribute, independently of :data:`osmofilm.io.results.MODEL_SCALES`; the
test's table must name exactly the scales the package knows, so a scale added there
joins this test.  A new kind of result joins it by adding a builder to ``KINDS``.
A variable whose units are neither a model scale nor a valid SI / pure-number
string fails, as does a float variable without units.
"""

import glob
import os

import cf_units
import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm import Parameters
from osmofilm.io.results import LEGACY_UNIT_SPELLINGS, MODEL_SCALES
from osmofilm.study.figures import (
    fig2,
    fig3,
    fig4,
    fig4_boundary,
    fig4_cases,
    fig4_radial,
    fig5,
    fig6,
    figS3,
)
from osmofilm.study.sweeps.synthetic import (
    synthetic_boundary,
    synthetic_cases,
    synthetic_speed_curve,
    synthetic_sweep,
)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# key (units without spaces) -> (factor from the Scales base values, SI units)
EXPECTED = {
    "h_a": (lambda sc: sc.height, "m"),
    "L": (lambda sc: sc.length, "m"),
    "T": (lambda sc: sc.time, "s"),
    "1/T": (lambda sc: 1.0 / sc.time, "s-1"),
    "L/T": (lambda sc: sc.length / sc.time, "m s-1"),
    "h_a/T": (lambda sc: sc.height / sc.time, "m s-1"),
    "h_a/L": (lambda sc: sc.height / sc.length, "1"),
    "h_aL": (lambda sc: sc.height * sc.length, "m2"),
    "h_aL^2": (lambda sc: sc.height * sc.length**2, "m3"),
    "gamma_hh_a/L^2": (lambda sc: sc.surface_tension * sc.height / sc.length**2, "Pa"),
    "gamma_hh_a^2/L": (lambda sc: sc.surface_tension * sc.height**2 / sc.length, "J m-1"),
    "gamma_hh_a^2": (lambda sc: sc.surface_tension * sc.height**2, "J"),
    # the variant 'surfactant': energy per area, a diffusivity, and its amount, which
    # stays relative to the saturation amount Gamma_sat (no SI value in the scales)
    "gamma_hh_a^2/L^2": (lambda sc: sc.surface_tension * sc.height**2 / sc.length**2, "J m-2"),
    "L^2/T": (lambda sc: sc.length**2 / sc.time, "m2 s-1"),
    "Gamma_sat": (lambda sc: 1.0, "1"),
    "Gamma_sat/T": (lambda sc: 1.0 / sc.time, "s-1"),
    "Gamma_satL": (lambda sc: sc.length, "m"),
    "Gamma_satL^2": (lambda sc: sc.length**2, "m2"),
}
#: a variable whose name has one of these words (h, final_h, h_max, case_xi) is a height
HEIGHT_FIELDS = {"h", "xi", "psi"}
MODEL_SYMBOLS = {"L", "T", "h_a", "gamma_h", "A", "eta_0"}


def expected_key(attrs):
    """The scale a variable is measured in, read from its attributes: the ``scale``
    description up to its explanation, else the units, spaces removed."""
    if "scale" in attrs:
        text = str(attrs["scale"]).split(" (")[0].split(" =")[0]
        return text.replace(" ", "")
    key = str(attrs.get("units", "")).replace(" ", "")
    # osmofilm 0.2 wrote 1/T and L/T as "T-1" and "L T-1"; its committed files still do
    return {"T-1": "1/T", "LT-1": "L/T"}.get(key, key)


def test_the_table_here_names_every_scale_the_package_knows():
    assert set(EXPECTED) == set(MODEL_SCALES)
    # ... with its factor and SI units, also those no result variable carries (a
    # variant's parameters, e.g. the surface diffusivity in L^2/T, reach SI only in
    # osmofilm info and the file's si_factor)
    for scales in (osmofilm.Scales(), osmofilm.Scales.calibrated(surface_tension=40e-3)):
        for key, (factor, si_units) in EXPECTED.items():
            _, theirs, their_units = MODEL_SCALES[key]
            assert theirs(scales) == pytest.approx(factor(scales), rel=1e-14), key
            assert their_units == si_units, key


def check_to_si(ds, scales=None):
    """Assert that ``to_si(ds)`` scales each variable by its expected factor."""
    scales = scales or osmofilm.Scales()
    si = osmofilm.to_si(ds, scales)
    checked = 0
    for name, var in ds.variables.items():
        if str(name).startswith("checkpoint_") or var.dtype.kind not in "fc":
            continue
        assert "units" in var.attrs, f"float variable {name!r} has no units"
        key = expected_key(var.attrs)
        if HEIGHT_FIELDS.intersection(str(name).split("_")):
            assert key == "h_a", f"{name!r} is a height but is not in units of h_a"
        if key in EXPECTED:
            factor, units = EXPECTED[key]
            want = np.asarray(var.values, float) * factor(scales)
            checked += 1
        else:
            assert not MODEL_SYMBOLS.intersection(key.replace("/", " ").split()), (
                f"{name!r}: units {var.attrs['units']!r} look like a model scale"
            )
            cf_units.Unit(var.attrs["units"])  # a valid SI or pure-number string
            want, units = np.asarray(var.values, float), var.attrs["units"]
        got = si.variables[name]
        np.testing.assert_allclose(
            np.asarray(got.values, float), want, rtol=1e-12, equal_nan=True, err_msg=str(name)
        )
        # the SI time axis is written as a CF time ("s since ..."): its unit is the second
        got_units = str(got.attrs["units"]).split(" since ")[0]
        assert cf_units.Unit(got_units) == cf_units.Unit(units), name
    return checked


def _run():
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    return osmofilm.simulate(
        params,
        1e3,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(300.0),
            output=osmofilm.OutputSettings(count=4, track_exchange=True),
        ),
    )


def _surfactant_run(geometry="planar"):
    """A run of the variant 'surfactant' (its fourth field, potential, source, amount)."""
    from osmofilm.model.variants.surfactant import SurfactantParameters

    return osmofilm.simulate(
        SurfactantParameters(softness=1e4, growth_rate=5.3e-6, production_rate=1e-3),
        1e3,
        model="surfactant",
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(300.0, geometry), output=osmofilm.OutputSettings(count=4)
        ),
    )


def _radial_run():
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    return osmofilm.simulate(
        params,
        1e3,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(300.0, "radial"), output=osmofilm.OutputSettings(count=4)
        ),
    )


def _sweep(store):
    settings = osmofilm.SweepSettings(
        t_end=1e3,
        config=osmofilm.RunConfig(
            domain=osmofilm.Domain(300.0), output=osmofilm.OutputSettings(count=4)
        ),
    )
    return osmofilm.sweep(
        Parameters(growth_rate=5.3e-6),
        store=store,
        settings=settings,
        workers=1,
        progress=False,
        softness=[1e2, 1e4],
    )


def _short_run(params, t_end, times, config):
    """fig3's runs cut to t = 1e3 on a small domain (the real ones take minutes)."""
    return osmofilm.simulate(
        params, 1e3, times=times[times <= 1e3], config=config, domain=osmofilm.Domain(300)
    )


def _short_case(params, t_end, config):
    """fig4_cases' runs cut to t = 10 on a small domain."""
    return osmofilm.simulate(
        params,
        10.0,
        config=config.replace(domain=osmofilm.Domain(200), output=osmofilm.OutputSettings(count=4)),
    )


def _scenario(ds):
    """A scenario's dataset as ``run_scenario`` hands it to ``save``."""
    ds.attrs.update(osmofilm_version=osmofilm.__version__, Conventions="CF-1.8")
    return ds


@pytest.fixture(scope="module")
def arrested():
    return osmofilm.arrested_state(Parameters(softness=1e4, growth_rate=1.3e-6))


KINDS = {
    "run": lambda arrested, tmp: _run(),
    "radial run": lambda arrested, tmp: _radial_run(),
    "surfactant run": lambda arrested, tmp: _surfactant_run(),
    "radial surfactant run": lambda arrested, tmp: _surfactant_run("radial"),
    "observables": lambda arrested, tmp: osmofilm.observables(_run()),
    "sweep": lambda arrested, tmp: _sweep(tmp / "store"),
    "arrested state": lambda arrested, tmp: arrested,
    "travelling front": lambda arrested, tmp: (
        osmofilm.travelling_front(Parameters(softness=1e-2, growth_rate=6e-6)).dataset
    ),
    "continuation": lambda arrested, tmp: osmofilm.continuation(arrested, "growth_rate", 1.4e-6),
    "fold curve": lambda arrested, tmp: osmofilm.fold_curve(
        osmofilm.continuation(arrested, "growth_rate", 3e-6, stop_at_fold=True, stability_every=0),
        "softness",
        1.2e4,
    ),
    "speed curve": lambda arrested, tmp: osmofilm.speed_curve(8e-6, [1.0, 1e2]),
    # "phase boundary": the shared fixture boundary_at_1e4 (below), without the film seed
    # (its one variable, a front in L, is scaled like front_fold)
    # the scenario files' builders, on made-up sweeps (their real runs take minutes)
    "figure 2 (synthetic sweep)": lambda arrested, tmp: _scenario(
        fig2.build(True, tmp / "store", run_sweep=synthetic_sweep)
    ),
    "figure 4 (synthetic sweep)": lambda arrested, tmp: _scenario(
        fig4.build(True, tmp / "store", run_sweep=synthetic_sweep, cases=synthetic_cases)
    ),
    "figure 4 boundary (synthetic)": lambda arrested, tmp: _scenario(
        fig4_boundary.build(
            True,
            tmp / "store",
            run_sweep=synthetic_sweep,
            boundary=synthetic_boundary,
            curves=synthetic_speed_curve,
        )
    ),
    "figure 4 radial (synthetic)": lambda arrested, tmp: _scenario(
        fig4_radial.build(
            True, tmp / "store", run_sweep=synthetic_sweep, boundary=synthetic_boundary
        )
    ),
    "figure 5 (synthetic sweep)": lambda arrested, tmp: _scenario(
        fig5.build(True, tmp / "store", run_sweep=synthetic_sweep)
    ),
    "figure 6 (synthetic sweep)": lambda arrested, tmp: _scenario(
        fig6.build(True, tmp / "store", run_sweep=synthetic_sweep)
    ),
    "figure S3 (synthetic sweep)": lambda arrested, tmp: _scenario(
        figS3.build(True, tmp / "store", run_sweep=synthetic_sweep)
    ),
    "figure 3 (short runs)": lambda arrested, tmp: _scenario(fig3.build(True, run=_short_run)),
    "figure 4 cases (short runs)": lambda arrested, tmp: _scenario(
        fig4_cases.build(True, runner=_short_case, progress=False)
    ),
}


@pytest.mark.parametrize(
    "kind",
    [*KINDS, pytest.param("phase boundary", marks=pytest.mark.xdist_group("boundary-1e4"))],
)
def test_to_si_scales_every_variable_in_memory_and_from_its_file(kind, request, tmp_path):
    if kind == "phase boundary":
        ds = request.getfixturevalue("boundary_at_1e4")
    else:
        ds = KINDS[kind](request.getfixturevalue("arrested"), tmp_path)
    # one spelling of the model units: what osmofilm writes today is never a legacy one
    legacy = {
        name: var.attrs["units"]
        for name, var in ds.variables.items()
        if str(var.attrs.get("units", "")).replace(" ", "") in LEGACY_UNIT_SPELLINGS
    }
    assert not legacy, f"units in a spelling of 0.2: {legacy}"
    assert check_to_si(ds) > 0
    path = tmp_path / "result.nc"
    osmofilm.save(ds, path)
    assert check_to_si(osmofilm.load(path)) > 0
    # another set of scales: the factors are read from it, not from the defaults
    other = osmofilm.Scales.calibrated(surface_tension=40e-3, height=2e-7)
    check_to_si(ds, other)


@pytest.mark.parametrize(
    "path", sorted(glob.glob(os.path.join(ROOT, "data", "*.nc"))), ids=os.path.basename
)
def test_to_si_scales_every_variable_of_a_committed_scenario_file(path):
    with xr.open_dataset(path) as ds:
        assert check_to_si(ds.load()) > 0
