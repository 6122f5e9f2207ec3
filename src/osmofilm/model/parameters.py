"""Dimensionless model parameters and the scales that convert them to SI units.

All quantities of the model are dimensionless: heights in units of the
adsorption-layer thickness ``H = h_a``, lateral lengths in
``L = sqrt(gamma_h / A) h_a**2`` and times in ``T = 3 eta_0 gamma_h h_a**5 / A**2``
(Pietz, John & Thiele, Table S1).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from ..hints import unknown_name_message

__all__ = [
    "Parameters",
    "Scales",
    "PARAMETER_INFO",
    "parameters_of",
    "require_positive",
    "unknown_parameter_message",
    "parameter_units",
]


def _plain(value) -> str:
    """``value`` for an error message: numbers as plain Python numbers (-1.0, never
    ``np.float64(-1.0)``), anything else by its repr."""
    if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
        try:
            return (
                repr(float(value)) if not isinstance(value, numbers.Integral) else repr(int(value))
            )
        except (TypeError, ValueError, OverflowError):
            pass
    return repr(value)


def _check(name: str, value, allowed: str, ok) -> None:
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value.item()
    # Strings ("1e4") and booleans are not numbers here, although float() takes them:
    # a parameter given as text is a mistake, not something to guess at.
    if isinstance(value, (str, bytes, bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(
            f"{name} must be a real number ({allowed}), got {_plain(value)} "
            f"of type {type(value).__name__}"
        )
    number = float(value)
    if not math.isfinite(number) or not ok(number):
        raise ValueError(f"{name} must be {allowed}, got {_plain(value)}")


def require_positive(name: str, value) -> None:
    """Raise ``ValueError`` naming ``name`` unless ``value`` is a finite number > 0.

    The one validation helper every layer uses for lengths, times, tolerances, ...
    Strings (``"1e4"``) and booleans are rejected although ``float()`` takes them.

    Parameters
    ----------
    name : str
        The name the error message gives the value (e.g. ``"length"``).
    value : real number
        The value to check, a scalar in whatever unit it has (a 0-d integer or
        float array counts as a number).

    Returns
    -------
    None
        Returns nothing if ``value`` is a finite real number > 0.

    Raises
    ------
    ValueError
        If ``value`` is not a real number, not finite, or not > 0.

    Examples
    --------
    >>> from osmofilm.model.parameters import require_positive
    >>> require_positive("length", 300.0)
    >>> require_positive("length", -1)
    Traceback (most recent call last):
        ...
    ValueError: length must be > 0 and finite, got -1
    >>> require_positive("length", "300")
    Traceback (most recent call last):
        ...
    ValueError: length must be a real number (> 0 and finite), got '300' of type str
    """
    _check(name, value, "> 0 and finite", lambda v: v > 0)


#: The allowed ranges of :class:`Parameters` fields: the text an error message gives
#: and the test a finite value passes.
_RANGES = {
    "positive": ("> 0 and finite", lambda v: v > 0),
    "non-negative": (">= 0 and finite", lambda v: v >= 0),
    "fraction": ("in the open interval (0, 1)", lambda v: 0 < v < 1),
    "above the layer": ("> 1 (the adsorption layer) and finite", lambda v: v > 1),
    "below one": ("in the interval [0, 1)", lambda v: 0 <= v < 1),
    # Checked in Parameters.__post_init__: the bound is another field.
    "above onset_height": ("> onset_height and finite", None),
}


def _parameter(default: float, symbol: str, unit: str, allowed: str, meaning: str):
    """A :class:`Parameters` field whose metadata says what it is (PARAMETER_INFO)."""
    return field(
        default=default,
        metadata={"meaning": meaning, "symbol": symbol, "unit": unit, "allowed": allowed},
    )


@dataclass(frozen=True)
class Parameters:
    """Dimensionless parameters of the osmotic biofilm model (Table S1 defaults).

    Every field is a keyword argument of the constructor, validated on
    construction and stored as a plain ``float``; the instance is frozen (use
    :meth:`replace` for a changed copy).  All values are dimensionless scalars:
    pure numbers unless a scale (T, h_a) is named (docs/model.md, "Parameters").
    Each parameter is also an attribute of the same name.

    The defaults are the paper's reference values (Table S1), in which the growth
    rate is set per figure, so ``Parameters()`` is a passive film (g = 0) on a
    substrate of softness 1e4.  The package's default run, ``osmofilm run`` and
    ``osmofilm.simulate()`` alike, is the main job instead: these values plus the
    growth of the paper's Fig. 3b, ``Parameters(softness=1e4, growth_rate=5.3e-6)``
    (``osmofilm.defaults.MAIN_JOB``).  Keeping g = 0 here keeps the parameter set the
    paper's, and a passive drop one ``Parameters()`` away.

    Parameters
    ----------
    softness : float
        Substrate softness s = L_ec**2 / L**2 (> 0), dimensionless. 1e-2 is nearly
        rigid, 1e7 very soft.  Default 1e4.
    growth_rate : float
        Biomass growth rate constant g in units of 1/T (>= 0; 0 is a passive film).
        Default 0 (Table S1 sets it per figure; the main job's is 5.3e-6).
    wetting_parameter : float
        Wm = A a**3 / (k_B T h_a**3) (> 0), dimensionless; the mixing free energy
        is scaled by 1/Wm.  Default 5.
    viscosity_ratio : float
        Viscosity of pure biomass over that of the solvent (> 0), dimensionless
        (the paper's mu).  Default 1e4.
    diffusivity : float
        Biomass diffusion constant D (>= 0), dimensionless (scaled, D = k_B T h_a /
        (2 pi A a)).  Default 1/(2 pi).
    osmotic_mobility : float
        Qo, mobility of the solvent exchange with the substrate (>= 0),
        dimensionless (scaled).  Default 0.01.
    phi_eq : float
        Biomass fraction in equilibrium with the substrate, in (0, 1); sets the
        substrate osmotic pressure Pi_s = -ln(1 - phi_eq) / Wm.  Default 0.5.
    relaxation_time : float
        Substrate relaxation time tau (> 0), in units of T
        (tau = eta_s L / (gamma_h T)).  Default 7.6.
    tension_ratio : float
        Solid-liquid over liquid-vapour surface tension, sigma (>= 0),
        dimensionless.  Default 0.1.
    max_height : float
        ``h*``, the film height at which net biomass production stops
        (> onset_height), in units of h_a.  Default 120.
    onset_height : float
        h_u, the critical height for biomass production (> 1, the adsorption
        layer), in units of h_a.  Default 2.

    Raises
    ------
    ValueError
        If a field is not a finite real number (strings and booleans are not
        numbers here) or lies outside its allowed range.

    See Also
    --------
    PARAMETER_INFO : meaning, symbol and unit of every field, read from the
        fields' metadata (``dataclasses.fields(Parameters)``), which also holds
        each field's allowed range.
    Scales : conversion of the dimensionless values to SI units.

    Examples
    --------
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> params.softness, params.phi_eq
    (10000.0, 0.5)
    >>> round(params.substrate_osmotic_pressure, 6)  # ln(2) / 5
    0.138629
    >>> osmofilm.Parameters(phi_eq=1.5)
    Traceback (most recent call last):
        ...
    ValueError: phi_eq must be in the open interval (0, 1), got 1.5
    >>> from dataclasses import fields
    >>> growth = fields(osmofilm.Parameters)[1].metadata  # what each field is
    >>> growth["symbol"], growth["unit"], growth["allowed"]
    ('g', '1/T', 'non-negative')
    """

    softness: float = _parameter(
        1.0e4,
        "s",
        "1",
        "positive",
        "substrate softness L_ec^2 / L^2 (1e-2 nearly rigid, 1e7 very soft)",
    )
    growth_rate: float = _parameter(
        0.0, "g", "1/T", "non-negative", "biomass growth rate constant (0: a passive film)"
    )
    wetting_parameter: float = _parameter(
        5.0,
        "Wm",
        "1",
        "positive",
        "wettability A a^3 / (k_B T h_a^3); scales the mixing free energy by 1/Wm",
    )
    viscosity_ratio: float = _parameter(
        1.0e4, "mu", "1", "positive", "viscosity of pure biomass over that of the solvent"
    )
    diffusivity: float = _parameter(
        1.0 / (2.0 * math.pi), "D", "1 (scaled)", "non-negative", "biomass diffusion constant"
    )
    osmotic_mobility: float = _parameter(
        0.01,
        "Qo",
        "1 (scaled)",
        "non-negative",
        "mobility of the solvent exchange with the substrate",
    )
    phi_eq: float = _parameter(
        0.5,
        "phi_eq",
        "1",
        "fraction",
        "biomass fraction in osmotic equilibrium with the substrate; sets "
        "Pi_s = -ln(1 - phi_eq) / Wm",
    )
    relaxation_time: float = _parameter(7.6, "tau", "T", "positive", "substrate relaxation time")
    tension_ratio: float = _parameter(
        0.1, "sigma", "1", "non-negative", "solid-liquid over liquid-vapour surface tension"
    )
    max_height: float = _parameter(
        120.0,
        "h*",
        "h_a",
        "above onset_height",
        "maximal biofilm height: net biomass production stops at "
        "Psi = max_height * phi_eq (> onset_height)",
    )
    onset_height: float = _parameter(
        2.0,
        "h_u",
        "h_a",
        "above the layer",
        "critical film height for biomass production (> 1)",
    )

    def __post_init__(self) -> None:
        for f in fields(self):
            allowed, ok = _RANGES[f.metadata["allowed"]]
            if ok is not None:
                _check(f.name, getattr(self, f.name), allowed, ok)
        _check(
            "max_height",
            self.max_height,
            f"> onset_height ({_plain(self.onset_height)}) and finite",
            lambda v: v > float(self.onset_height),
        )
        # Store plain floats so that equality, hashing and netCDF attributes behave.
        for f in fields(self):
            object.__setattr__(self, f.name, float(getattr(self, f.name)))

    @property
    def substrate_osmotic_pressure(self) -> float:
        """Pi_s = -ln(1 - phi_eq) / Wm, the osmotic pressure of the substrate chemostat.

        A scalar in units of gamma_h h_a / L**2 (the unit of the film pressure);
        a thick flat film with phi = phi_eq is in osmotic equilibrium with it.

        Examples
        --------
        >>> round(osmofilm.Parameters().substrate_osmotic_pressure, 4)
        0.1386
        """
        return -math.log1p(-self.phi_eq) / self.wetting_parameter

    @property
    def substrate_mobility(self) -> float:
        """sqrt(s) / tau, the rate constant of the substrate relaxation.

        A dimensionless scalar k: the substrate relaxes as
        ``d xi / dt = -k mu_xi`` (xi in h_a, t in T, mu_xi in gamma_h h_a / L**2).

        Examples
        --------
        >>> round(osmofilm.Parameters(softness=1e4).substrate_mobility, 4)  # 100 / 7.6
        13.1579
        """
        return math.sqrt(self.softness) / self.relaxation_time

    def as_dict(self) -> dict[str, float]:
        """All fields as a plain ``{name: value}`` dictionary.

        Returns
        -------
        dict of str to float
            Field name to value, in declaration order (:meth:`names`); the
            inverse of :meth:`from_dict`.

        Examples
        --------
        >>> d = osmofilm.Parameters(softness=10.0).as_dict()
        >>> d["softness"], len(d)
        (10.0, 11)
        >>> osmofilm.Parameters.from_dict(d) == osmofilm.Parameters(softness=10.0)
        True
        """
        return asdict(self)

    def replace(self, **changes) -> "Parameters":
        """A copy with some fields changed (validated again).

        Parameters
        ----------
        **changes : float
            New values of fields, by name (dimensionless, as in the constructor).

        Returns
        -------
        Parameters
            The new, validated instance; ``self`` is unchanged.

        Raises
        ------
        ValueError
            For a name that is not a field (the message suggests the closest
            field) or a value outside its allowed range.

        Examples
        --------
        >>> passive = osmofilm.Parameters(softness=1e2)
        >>> active = passive.replace(growth_rate=5.3e-6)
        >>> active.growth_rate, active.softness, passive.growth_rate
        (5.3e-06, 100.0, 0.0)
        >>> passive.replace(softnes=1.0)
        Traceback (most recent call last):
            ...
        ValueError: unknown parameter 'softnes'; did you mean 'softness'? (known: ...)
        """
        unknown = set(changes) - set(self.names())
        if unknown:
            raise ValueError(unknown_parameter_message(sorted(unknown)[0]))
        return replace(self, **changes)

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The field names, in declaration order.

        Returns
        -------
        tuple of str
            The 11 field names, ``('softness', 'growth_rate', ...)``.

        Examples
        --------
        >>> osmofilm.Parameters.names()[:3]
        ('softness', 'growth_rate', 'wetting_parameter')
        """
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_dict(cls, values: dict) -> "Parameters":
        """Build from a mapping, ignoring nothing: unknown keys raise ``ValueError``.

        Parameters
        ----------
        values : mapping of str to float
            Field name to (dimensionless) value; missing fields take their
            defaults.

        Returns
        -------
        Parameters
            The validated instance.

        Raises
        ------
        ValueError
            For a key that is not a field, or a value outside its allowed range.

        Examples
        --------
        >>> osmofilm.Parameters.from_dict({"softness": 1e2, "growth_rate": 1.3e-6}).softness
        100.0
        >>> osmofilm.Parameters.from_dict({"sofness": 1e2})
        Traceback (most recent call last):
            ...
        ValueError: unknown parameter 'sofness'; did you mean 'softness'? (known: ...)
        """
        unknown = set(values) - set(cls.names())
        if unknown:
            raise ValueError(unknown_parameter_message(sorted(unknown)[0]))
        return cls(**values)


#: Meaning, symbol and unit of every :class:`Parameters` field (for help texts and
#: file metadata), read from the fields' metadata.  Units are those of the
#: dimensionless model: ``1`` is a pure number, ``T`` the time scale, ``h_a`` the
#: adsorption-layer thickness.
PARAMETER_INFO: dict[str, dict[str, str]] = {
    f.name: {key: f.metadata[key] for key in ("meaning", "symbol", "unit")}
    for f in fields(Parameters)
}


def parameter_units(name: str) -> str:
    """The ``units`` attribute of a :class:`Parameters` field in a file.

    The model unit of :data:`PARAMETER_INFO` without its remarks, so that a
    parameter written as a variable (a continuation's parameter axis, a fold's
    coordinate) converts to SI like any other (``growth_rate`` is ``1/T``,
    ``relaxation_time`` is ``T``, ``softness`` a pure number).

    Parameters
    ----------
    name : str
        A :class:`Parameters` field name, or one of a registered model's own
        parameter class.

    Returns
    -------
    str
        The unit, e.g. "1/T", "T", "h_a" or "1".

    Raises
    ------
    ValueError
        ``name`` is no parameter of any registered model.

    Examples
    --------
    >>> from osmofilm.model.parameters import parameter_units
    >>> parameter_units("growth_rate"), parameter_units("diffusivity")
    ('1/T', '1')
    >>> parameter_units("surface_diffusivity")  # of the variant 'surfactant'
    'L^2/T'
    """
    if name in PARAMETER_INFO:
        return PARAMETER_INFO[name]["unit"].split(" (")[0]
    from .spec import available_models, model_parameters

    for model in available_models():  # a variant's own parameter
        for f in fields(model_parameters(model)):
            if f.name == name:
                return f.metadata["unit"].split(" (")[0]
    raise ValueError(unknown_parameter_message(name))


def unknown_parameter_message(name: str) -> str:
    """'unknown parameter ...; did you mean ...?' for a misspelt Parameters field.

    Parameters
    ----------
    name : str
        The name that is not a field of :class:`Parameters`.

    Returns
    -------
    str
        The error message: the name, the closest field name if there is one
        (:func:`osmofilm.hints.unknown_name_message`), and all known names.

    Examples
    --------
    >>> from osmofilm.model.parameters import unknown_parameter_message
    >>> unknown_parameter_message("softnes")
    "unknown parameter 'softnes'; did you mean 'softness'? (known: softness, growth_rate, ...)"
    """

    return unknown_name_message("parameter", name, Parameters.names())


@dataclass(frozen=True)
class Scales:
    """Conversion between the model's dimensionless units and SI units.

    The paper calibrates its scales against experiment rather than deriving them
    from a Hamaker constant: ``s G' = gamma_h d / L**2 = 2e7 Pa`` and
    ``L / T = 2.8 mm/s`` with the gel thickness ``d = 1 mm`` and
    ``gamma_h = 70 mN/m``.  Those two numbers fix ``L`` (1.87 um) and ``T``
    (0.67 ms).  Use :meth:`from_material` to derive the scales from
    ``gamma_h``, ``A``, ``h_a`` and ``eta_0`` instead.

    The defaults are that calibration (the same as :meth:`calibrated` with its
    defaults).  Every field is a keyword argument of the constructor and must be
    a finite scalar > 0 (``ValueError`` otherwise); the instance is frozen.
    Each parameter is also an attribute of the same name.

    Parameters
    ----------
    surface_tension : float
        gamma_h in N/m.  Default 70e-3.
    gel_thickness : float
        d in m.  Default 1e-3.
    length : float
        Lateral scale L in m.  Default sqrt(gamma_h d / 2e7 Pa) = 1.87e-6.
    time : float
        Time scale T in s.  Default L / (2.8 mm/s) = 6.68e-4.
    height : float
        Vertical scale H = h_a in m.  Default 1e-7.

    Examples
    --------
    >>> scales = osmofilm.Scales()
    >>> print(f"L = {scales.length * 1e6:.2f} um, T = {scales.time * 1e3:.2f} ms")
    L = 1.87 um, T = 0.67 ms
    >>> print(f"{scales.to_si(2000.0, 'length') * 1e3:.2f} mm")  # the default domain
    3.74 mm
    """

    surface_tension: float = 70e-3
    gel_thickness: float = 1e-3
    length: float = math.sqrt(70e-3 * 1e-3 / 2e7)
    time: float = math.sqrt(70e-3 * 1e-3 / 2e7) / 2.8e-3
    height: float = 1e-7

    def __post_init__(self) -> None:
        for f in fields(self):
            _check(f.name, getattr(self, f.name), "> 0 and finite", lambda v: v > 0)

    @classmethod
    def calibrated(
        cls,
        softness_modulus: float = 2e7,
        velocity_scale: float = 2.8e-3,
        surface_tension: float = 70e-3,
        gel_thickness: float = 1e-3,
        height: float = 1e-7,
    ) -> "Scales":
        """Scales fixed by a calibration ``s G' = softness_modulus`` (Pa) and ``L/T`` (m/s).

        ``L = sqrt(gamma_h d / (s G'))`` and ``T = L / velocity_scale``.

        Parameters
        ----------
        softness_modulus : float
            s G' = gamma_h d / L**2 in Pa, > 0 (the paper: 2e7).
        velocity_scale : float
            L / T in m/s, > 0 (the paper: 2.8e-3).
        surface_tension : float
            gamma_h in N/m.
        gel_thickness : float
            d in m.
        height : float
            H = h_a in m.

        Returns
        -------
        Scales
            The scales; the defaults give ``Scales()``.

        Examples
        --------
        >>> osmofilm.Scales.calibrated() == osmofilm.Scales()
        True
        >>> scales = osmofilm.Scales.calibrated(softness_modulus=8e7)  # a stiffer gel
        >>> print(f"L = {scales.length * 1e6:.3f} um, L/T = {scales.velocity * 1e3:.1f} mm/s")
        L = 0.935 um, L/T = 2.8 mm/s
        """
        _check("softness_modulus", softness_modulus, "> 0 and finite", lambda v: v > 0)
        _check("velocity_scale", velocity_scale, "> 0 and finite", lambda v: v > 0)
        length = math.sqrt(surface_tension * gel_thickness / softness_modulus)
        return cls(
            surface_tension=surface_tension,
            gel_thickness=gel_thickness,
            length=length,
            time=length / velocity_scale,
            height=height,
        )

    @classmethod
    def from_material(
        cls,
        surface_tension: float = 70e-3,
        hamaker: float = 1e-18,
        adsorption_height: float = 1e-7,
        viscosity: float = 1e-3,
        gel_thickness: float = 1e-3,
    ) -> "Scales":
        """Scales from gamma_h (N/m), A (J), h_a (m) and eta_0 (Pa s) by their definitions.

        ``L = sqrt(gamma_h / A) h_a**2``, ``T = 3 eta_0 gamma_h h_a**5 / A**2``
        and ``H = h_a``.

        Parameters
        ----------
        surface_tension : float
            gamma_h in N/m, > 0.
        hamaker : float
            Hamaker constant A in J, > 0.
        adsorption_height : float
            Adsorption-layer thickness h_a in m, > 0.
        viscosity : float
            Solvent viscosity eta_0 in Pa s, > 0.
        gel_thickness : float
            Gel thickness d in m, > 0 (enters only :attr:`softness_modulus`).

        Returns
        -------
        Scales
            The material scales (not the paper's calibration).

        Examples
        --------
        >>> scales = osmofilm.Scales.from_material()
        >>> print(f"L = {scales.length * 1e6:.2f} um, T = {scales.time * 1e3:.1f} ms")
        L = 2.65 um, T = 2.1 ms
        >>> round(scales.pressure, 6)  # A / h_a**3 in Pa
        1000.0
        """
        for name, value in [
            ("surface_tension", surface_tension),
            ("hamaker", hamaker),
            ("adsorption_height", adsorption_height),
            ("viscosity", viscosity),
            ("gel_thickness", gel_thickness),
        ]:
            _check(name, value, "> 0 and finite", lambda v: v > 0)
        length = math.sqrt(surface_tension / hamaker) * adsorption_height**2
        time = 3.0 * viscosity * surface_tension * adsorption_height**5 / hamaker**2
        return cls(
            surface_tension=surface_tension,
            gel_thickness=gel_thickness,
            length=length,
            time=time,
            height=adsorption_height,
        )

    @property
    def velocity(self) -> float:
        """Velocity scale L/T in m/s (a scalar; the unit of spreading speeds).

        Examples
        --------
        >>> round(osmofilm.Scales().velocity, 6)
        0.0028
        """
        return self.length / self.time

    @property
    def pressure(self) -> float:
        """Pressure scale gamma_h H / L**2 in Pa (of the film pressure p, chemical
        potentials and osmotic pressures; equal to A / h_a**3 for material scales).

        Examples
        --------
        >>> round(osmofilm.Scales().pressure, 6)
        2000.0
        """
        return self.surface_tension * self.height / self.length**2

    @property
    def softness_modulus(self) -> float:
        """s G' = gamma_h d / L**2 in Pa (a scalar: softness times shear modulus).

        Examples
        --------
        >>> round(osmofilm.Scales().softness_modulus)
        20000000
        """
        return self.surface_tension * self.gel_thickness / self.length**2

    def shear_modulus(self, softness):
        """Shear modulus G' (Pa) of a substrate of dimensionless softness ``softness``.

        Parameters
        ----------
        softness : float or array_like
            Dimensionless softness s (> 0), any shape.

        Returns
        -------
        float or ndarray
            ``G' = softness_modulus / s`` in Pa, the shape of ``softness``.

        Examples
        --------
        >>> round(osmofilm.Scales().shear_modulus(1e4), 6)  # Pa
        2000.0
        """
        return self.softness_modulus / softness

    def softness(self, shear_modulus):
        """Dimensionless softness of a substrate with shear modulus ``shear_modulus`` (Pa).

        Parameters
        ----------
        shear_modulus : float or array_like
            G' in Pa (> 0), any shape.

        Returns
        -------
        float or ndarray
            ``s = softness_modulus / G'`` (dimensionless), the shape of
            ``shear_modulus``; the inverse of :meth:`shear_modulus`.

        Examples
        --------
        >>> round(osmofilm.Scales().softness(2e3), 6)  # a 2 kPa gel
        10000.0
        """
        return self.softness_modulus / shear_modulus

    def to_si(self, value, kind: str):
        """Convert a dimensionless ``value`` of ``kind`` ('length', 'height', 'time',
        'velocity', 'rate', 'pressure') to SI units (m, m, s, m/s, 1/s, Pa).

        Parameters
        ----------
        value : float or array_like
            Dimensionless value(s), any shape: lengths in L, heights in h_a, times
            in T, velocities in L/T, rates in 1/T, pressures in gamma_h h_a / L**2.
        kind : {'length', 'height', 'time', 'velocity', 'rate', 'pressure'}
            What ``value`` is.

        Returns
        -------
        float or ndarray
            ``value`` times the scale, in SI units, the shape of ``value``.

        Raises
        ------
        ValueError
            For an unknown ``kind``.

        Examples
        --------
        >>> scales = osmofilm.Scales()
        >>> print(f"{scales.to_si(120.0, 'height') * 1e6:.1f} um")  # h* = 120 h_a
        12.0 um
        >>> print(f"{scales.to_si(1e7, 'time') / 3600:.2f} h")
        1.86 h
        """
        factor = {
            "length": self.length,
            "height": self.height,
            "time": self.time,
            "velocity": self.velocity,
            "rate": 1.0 / self.time,
            "pressure": self.pressure,
        }
        if kind not in factor:
            raise ValueError(f"kind must be one of {sorted(factor)}, got {kind!r}")
        return value * factor[kind]

    def from_si(self, value, kind: str):
        """Inverse of :meth:`to_si`: an SI value as a dimensionless one.

        Parameters
        ----------
        value : float or array_like
            Value(s) in SI units (m, m, s, m/s, 1/s or Pa), any shape.
        kind : {'length', 'height', 'time', 'velocity', 'rate', 'pressure'}
            What ``value`` is.

        Returns
        -------
        float or ndarray
            The dimensionless value(s) (in L, h_a, T, L/T, 1/T or
            gamma_h h_a / L**2), the shape of ``value``.

        Examples
        --------
        >>> round(osmofilm.Scales().from_si(1e-3, "length"), 1)  # 1 mm in units of L
        534.5
        """
        return value / self.to_si(1.0, kind)


def parameters_of(ds) -> Parameters:
    """The parameters stored in the attributes of a result Dataset ``ds``, of the class of
    its model (``attrs['model']``, default the paper's :class:`Parameters`).

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.run.driver.simulate` (or one loaded from
        netCDF, or anything derived from it that kept its attributes, such as
        :func:`osmofilm.study.analysis.observables`): each field is read from the
        attribute ``param_<name>``.

    Returns
    -------
    Parameters
        The validated parameters of the run.

    Raises
    ------
    ValueError
        If an attribute ``param_<name>`` is missing (not an osmofilm result).

    Examples
    --------
    >>> import xarray as xr
    >>> from osmofilm.model.parameters import parameters_of
    >>> params = osmofilm.Parameters(softness=1e2, growth_rate=1.3e-6)
    >>> ds = xr.Dataset(attrs={f"param_{k}": v for k, v in params.as_dict().items()})
    >>> parameters_of(ds) == params
    True
    >>> parameters_of(xr.Dataset())
    Traceback (most recent call last):
        ...
    ValueError: dataset lacks attribute 'param_softness': not an osmofilm result
    """
    from .spec import DEFAULT_MODEL, model_parameters

    cls = model_parameters(str(ds.attrs.get("model", DEFAULT_MODEL)))
    values = {}
    for name in cls.names():
        key = f"param_{name}"
        if key not in ds.attrs:
            raise ValueError(f"dataset lacks attribute {key!r}: not an osmofilm result")
        values[name] = float(ds.attrs[key])
    return cls(**values)
