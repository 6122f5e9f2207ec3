"""Parameters and scales (osmofilm.model.parameters): Table S1's defaults, the paper's
calibration, validation that names the parameter."""

import math

import pytest

from osmofilm import Parameters, Scales


def test_defaults_are_table_s1():
    p = Parameters()
    assert (p.wetting_parameter, p.viscosity_ratio, p.osmotic_mobility, p.phi_eq) == (
        5,
        1e4,
        0.01,
        0.5,
    )
    assert p.diffusivity == pytest.approx(1 / (2 * math.pi))
    assert (p.relaxation_time, p.tension_ratio, p.max_height, p.onset_height) == (7.6, 0.1, 120, 2)
    assert p.substrate_osmotic_pressure == pytest.approx(math.log(2) / 5)


@pytest.mark.parametrize(
    "name, value",
    [
        ("softness", 0.0),
        ("softness", -1.0),
        ("softness", float("inf")),
        ("softness", float("nan")),
        ("growth_rate", -1e-6),
        ("wetting_parameter", 0.0),
        ("viscosity_ratio", -1.0),
        ("diffusivity", -0.1),
        ("osmotic_mobility", -0.01),
        ("phi_eq", 0.0),
        ("phi_eq", 1.0),
        ("phi_eq", 1.5),
        ("relaxation_time", 0.0),
        ("tension_ratio", -0.1),
        ("onset_height", 1.0),
        ("onset_height", 0.5),
        ("max_height", 2.0),
        ("max_height", 1.5),
        ("softness", "soft"),
        ("growth_rate", None),
    ],
)
def test_bad_parameter_names_itself(name, value):
    with pytest.raises(ValueError) as err:
        Parameters(**{name: value})
    assert name in str(err.value)
    assert repr(value) in str(err.value)


def test_max_height_must_exceed_onset():
    with pytest.raises(ValueError, match="max_height"):
        Parameters(onset_height=50.0, max_height=40.0)


def test_replace_and_unknown_name_suggests():
    p = Parameters().replace(softness=3.0)
    assert p.softness == 3.0
    with pytest.raises(ValueError, match="did you mean 'softness'"):
        Parameters().replace(sofness=3.0)


def test_paper_calibration_scales():
    sc = Scales()  # s G' = 2e7 Pa, L/T = 2.8 mm/s, d = 1 mm, gamma_h = 70 mN/m
    assert sc.length == pytest.approx(1.87e-6, rel=1e-2)  # paper: 1.9 um
    assert sc.time == pytest.approx(6.7e-4, rel=1e-2)  # paper: "7 s^-4", i.e. 7e-4 s
    assert sc.velocity == pytest.approx(2.8e-3)
    assert sc.softness_modulus == pytest.approx(2e7)
    assert sc.shear_modulus(1e4) == pytest.approx(2e3)
    assert sc.softness(sc.shear_modulus(123.0)) == pytest.approx(123.0)
    assert sc.from_si(sc.to_si(0.5, "velocity"), "velocity") == pytest.approx(0.5)


def test_scales_from_material_follow_definitions():
    sc = Scales.from_material(
        surface_tension=0.07, hamaker=1e-18, adsorption_height=1e-7, viscosity=1e-3
    )
    assert sc.length == pytest.approx(math.sqrt(0.07 / 1e-18) * 1e-14)
    assert sc.time == pytest.approx(3 * 1e-3 * 0.07 * 1e-35 / 1e-36)
    other = Scales.calibrated(softness_modulus=1e6, velocity_scale=1e-3)
    assert other.softness_modulus == pytest.approx(1e6)
    with pytest.raises(ValueError, match="hamaker"):
        Scales.from_material(hamaker=-1.0)
    with pytest.raises(ValueError, match="kind"):
        sc.to_si(1.0, "furlongs")


@pytest.mark.parametrize("value", ["1e4", b"1e4", True, False, [1.0], None])
def test_non_numbers_are_rejected_naming_the_parameter(value):
    with pytest.raises(ValueError, match=r"softness must be a real number .* of type"):
        Parameters(softness=value)


def test_messages_show_plain_numbers():
    import numpy as np

    with pytest.raises(ValueError) as err:
        Parameters(softness=np.float64(-1.0))
    assert "got -1.0" in str(err.value) and "np." not in str(err.value)
    with pytest.raises(ValueError) as err:
        Parameters(onset_height=np.float64(50.0), max_height=np.float64(40.0))
    assert "np." not in str(err.value) and "40.0" in str(err.value)
    # numpy numbers and 0-d arrays are numbers
    assert Parameters(softness=np.float32(3.0), growth_rate=np.array(1e-6)).softness == 3.0
    assert type(Parameters(softness=np.int64(5)).softness) is float


def test_every_parameter_has_meaning_symbol_and_unit():
    from osmofilm.model.parameters import PARAMETER_INFO

    assert list(PARAMETER_INFO) == list(Parameters.names())
    for name, info in PARAMETER_INFO.items():
        assert info["meaning"] and info["symbol"] and info["unit"], name


def test_pressure_scale():
    sc = Scales()
    assert sc.pressure == pytest.approx(sc.surface_tension * sc.height / sc.length**2)
    assert sc.to_si(2.0, "pressure") == pytest.approx(2 * sc.pressure)
    material = Scales.from_material(hamaker=1e-18, adsorption_height=1e-7)
    assert material.pressure == pytest.approx(1e-18 / 1e-21)  # A / h_a^3


def test_the_initial_drop_takes_numpy_numbers_and_says_what_is_wrong_in_plain_numbers():
    import numpy as np

    from osmofilm import State, parabolic_drop, refined_grid

    grid = refined_grid(length=300.0)
    assert parabolic_drop(grid, h0max=np.int64(20)).h[0] == pytest.approx(20.0)
    for bad in (np.float64(0.5), True, "20"):
        with pytest.raises(ValueError, match="h0max must be a finite number") as err:
            parabolic_drop(grid, h0max=bad)
        assert "np." not in str(err.value)
    with pytest.raises(ValueError, match=r"h\[1\] = 0.0$"):
        State(np.array([1.0, 0.0]), np.array([0.5, 0.5]), np.zeros(2))


def test_each_field_enforces_the_range_its_metadata_names():
    """The metadata is the one statement of a field's range: a value just outside
    it is rejected naming the field, a value just inside is taken."""
    from dataclasses import fields

    outside = {
        "positive": (0.0, 1e-300),
        "non-negative": (-1e-300, 0.0),
        "fraction": (1.0, 0.999),
        "above the layer": (1.0, 1.001),
        "above onset_height": (2.0, 2.001),  # onset_height's default is 2
    }
    for f in fields(Parameters):
        bad, good = outside[f.metadata["allowed"]]
        with pytest.raises(ValueError, match=f"^{f.name} must be"):
            Parameters(**{f.name: bad})
        assert getattr(Parameters(**{f.name: good}), f.name) == good
