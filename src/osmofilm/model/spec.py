"""A thin-film model as data: fields, energy, mobility, sources and substrate law.

A model of osmofilm is a gradient-dynamics specification, written once, in
symbols (sympy expressions of the fields and the parameters)::

    fields      conserved ones (moved by the film's fluxes: h, Psi, ...) and
                relaxing ones (the substrate xi), each with its evaluation floor
    energy      named densities: local terms f(u) and square-gradient terms
                a(u) |d s / dx|^2 / 2 of a linear combination s of the fields
    potentials  the algebraic unknowns: each the variation of some energy terms
                with respect to one conserved field (the pressure p = delta
                (wetting + capillarity) / delta h, ...)
    mobility    Q[field, potential]: the flux of a conserved field is
                -sum_b Q[field, b] d(potential_b)/dx
    sources     non-conserved rates of the conserved fields (osmotic exchange,
                growth, production), in the fields, the potentials and the
                full variations delta F / delta u (``variation(u)``)
    relaxation  for each relaxing field its rate constant K: u' = -K delta F / delta u

Nothing else is written by the author of a model: no derivative, no kernel, no
layout.  :mod:`osmofilm.model.pointwise` turns a specification into the pointwise
functions and their derivatives (generated with sympy), and
:mod:`osmofilm.solve.assembly` and :mod:`osmofilm.solve.kernels` assemble the
residual and its Jacobian for every grid and mesh from those.

Models register themselves by name (:func:`register`); the files of
:mod:`osmofilm.model.variants` are found by :func:`get_model` and so are the entry
points of the group ``osmofilm.models`` of other installed packages.  A
specification is built on first use (sympy is imported then, not with osmofilm).

Units: heights in h_a, lengths in L, times in T, energies per area in
gamma_h h_a^2 / L^2 (the paper's scales, :mod:`osmofilm.model.parameters`).
"""

from __future__ import annotations

import dataclasses
import importlib
import pkgutil
from dataclasses import dataclass, field
from typing import Any, Callable

__all__ = [
    "Field",
    "Potential",
    "SquareGradient",
    "Source",
    "ModelSpec",
    "register",
    "get_model",
    "available_models",
    "model_parameters",
    "checked_parameters",
    "DEFAULT_MODEL",
]

#: The model a run uses unless told otherwise: the paper's.
DEFAULT_MODEL = "paper"


@dataclass(frozen=True)
class Field:
    """A field of the model (one unknown per node).

    Parameters
    ----------
    name : str
        Its name in results and code (a Python identifier, e.g. ``"h"``).
    long_name : str
        What it is, for the results' attributes.
    kind : {'conserved', 'relaxing'}
        'conserved': moved by the film's fluxes and changed by sources (its
        unknowns are cell contents on a moving mesh); 'relaxing': changed by
        its relaxation ``u' = -K delta F / delta u`` alone (the substrate).
    units : str
        Its unit (default ``"h_a"``).
    floor : float, optional
        Terms are evaluated at ``max(u, floor)`` (a trial Newton iterate below
        it gives large finite residuals instead of NaN; the Jacobian ignores it).
    fraction_of : str, optional
        Name of a conserved field v: terms are evaluated at u clipped to
        ``[eps v, (1 - eps) v]`` (u / v a fraction in (0, 1)).
    eps : float
        The clip of ``fraction_of`` (dimensionless); default 0.
    fraction_name : str, optional
        The name of the fraction u / v in messages (default ``"<u>/<v>"``).
    initial : float or str, optional
        The value a run starts the field at when its initial
        :class:`~osmofilm.model.initial.State` does not give it: a number, or the
        name of a parameter of the model (e.g. ``"initial_surfactant"``).  Fields
        without one (h, Psi, xi) must be given.

    Notes
    -----
    A field with a floor > 0 must stay > 0 and a fraction in (0, 1): that is the
    physical range every solver checks its iterates against
    (:func:`osmofilm.model.pointwise.first_unphysical`).  A floor of 0 (an amount
    that may vanish, such as a surfactant's) only clips the evaluation: a
    round-off below 0 then moves nothing, since its mobilities vanish there.

    Examples
    --------
    >>> from osmofilm.model.spec import Field
    >>> Field("h", "film height", "conserved", floor=1e-2).floor
    0.01
    >>> Field("h", "film height", "flowing")
    Traceback (most recent call last):
    ...
    ValueError: field 'h': kind must be 'conserved' or 'relaxing'
    """

    name: str
    long_name: str
    kind: str
    units: str = "h_a"
    floor: float | None = None
    fraction_of: str | None = None
    eps: float = 0.0
    fraction_name: str | None = None
    initial: float | str | None = None

    def __post_init__(self):
        if self.kind not in ("conserved", "relaxing"):
            raise ValueError(f"field {self.name!r}: kind must be 'conserved' or 'relaxing'")
        if not self.name.isidentifier():
            raise ValueError(f"field name {self.name!r} is not an identifier")


@dataclass(frozen=True)
class Potential:
    """An algebraic unknown: the variation of some energy terms with respect to a field.

    Parameters
    ----------
    name : str
        Its name in results and code (e.g. ``"pressure"``).
    long_name : str
        What it is.
    field : str
        The conserved field it is the variation with respect to.
    energy : tuple of str
        The energy terms (keys of :attr:`ModelSpec.energy`) it is the variation of;
        the other terms' variations with respect to ``field`` must be local (they
        enter the full variation ``delta F / delta field`` the sources may use).
    units : str
        Default ``"gamma_h h_a / L^2"``.

    Examples
    --------
    >>> from osmofilm.model.spec import Potential
    >>> Potential("pressure", "film pressure p", "h", ("wetting", "capillarity")).field
    'h'
    """

    name: str
    long_name: str
    field: str
    energy: tuple
    units: str = "gamma_h h_a / L^2"


@dataclass(frozen=True)
class SquareGradient:
    """The energy density ``coefficient |d combination / dx|^2 / 2``.

    Parameters
    ----------
    coefficient : sympy expression
        a(u) > 0, of the parameters and (optionally) the fields.
    combination : sympy expression
        s, a linear combination of the fields with parameter coefficients (e.g.
        ``h + xi``, the free surface).

    Examples
    --------
    >>> import sympy
    >>> from osmofilm.model.spec import SquareGradient
    >>> h, xi = sympy.symbols("h xi")
    >>> SquareGradient(1, h + xi).combination
    h + xi
    """

    coefficient: Any
    combination: Any


@dataclass(frozen=True)
class Source:
    """A non-conserved rate of a conserved field (per area and time).

    Parameters
    ----------
    name : str
        Its name in results (e.g. ``"osmotic_flux"``).
    long_name : str
        What it is.
    field : str
        The conserved field it changes.
    rate : sympy expression
        The rate (units of the field per T), in the fields, the potentials and
        the variations ``ModelSpec.variation(u)``.
    units : str
        Default ``"h_a / T"``.
    switch : str, optional
        A parameter whose value 0 makes the rate vanish: the term is then
        skipped (e.g. ``"growth_rate"``).
    tracked : bool
        Integrate this rate per node as the cumulative ``exchange`` unknown when
        a run asks for it (one source of a model at most).

    Examples
    --------
    >>> import sympy
    >>> from osmofilm.model.spec import Source
    >>> g, psi = sympy.symbols("growth_rate psi")
    >>> Source("growth", "biomass growth", "psi", g * psi, switch="growth_rate").switch
    'growth_rate'
    """

    name: str
    long_name: str
    field: str
    rate: Any
    units: str = "h_a / T"
    switch: str | None = None
    tracked: bool = False


@dataclass
class ModelSpec:
    """A thin-film model in gradient-dynamics form (see the module docstring).

    Parameters
    ----------
    name : str
        The registered name (e.g. ``"paper"``).
    description : str
        One line: what the model is.
    parameters : type
        The dataclass of its parameters (validated like
        :class:`osmofilm.model.parameters.Parameters`); the expressions' parameter
        symbols are its attributes (properties included), by name.
    fields : tuple of Field
        Conserved fields first is not required; the first conserved field is the
        film height (its potential drives the film's flux).
    energy : dict of str to expression, SquareGradient or tuple of those
        The energy density terms by name.
    potentials : tuple of Potential
        One per conserved field.
    mobility : dict of (str, str) to expression
        Q[field, potential] (units of h_a^3 / (3 eta_0)); absent pairs are 0.
    sources : tuple of Source
    relaxation : dict of str to expression
        The rate constant K of each relaxing field (units of 1/T per unit of
        the variation).
    symbols : dict of str to sympy.Symbol
        Every symbol of the expressions by name: fields, parameters and the
        variations ``delta_<field>`` (filled by :func:`symbols`).

    Examples
    --------
    >>> from osmofilm.model.spec import get_model
    >>> spec = get_model("paper")
    >>> [f.name for f in spec.conserved], [f.name for f in spec.relaxing]
    (['h', 'psi'], ['xi'])
    >>> spec.tracked.name, sorted(spec.energy)
    ('osmotic_flux', ['capillarity', 'mixing', 'substrate', 'wetting'])
    """

    name: str
    description: str
    parameters: type
    fields: tuple
    energy: dict
    potentials: tuple
    mobility: dict
    sources: tuple = ()
    relaxation: dict = field(default_factory=dict)
    symbols: dict = field(default_factory=dict)

    def __post_init__(self):
        names = [f.name for f in self.fields] + [p.name for p in self.potentials]
        if len(set(names)) != len(names):
            raise ValueError(f"model {self.name!r}: field and potential names repeat: {names}")
        conserved = [f.name for f in self.fields if f.kind == "conserved"]
        relaxing = [f.name for f in self.fields if f.kind == "relaxing"]
        if sorted(p.field for p in self.potentials) != sorted(conserved):
            raise ValueError(f"model {self.name!r}: one potential per conserved field {conserved}")
        if sorted(self.relaxation) != sorted(relaxing):
            raise ValueError(f"model {self.name!r}: one relaxation per relaxing field {relaxing}")
        for u, b in self.mobility:
            if u not in conserved or b not in [p.name for p in self.potentials]:
                raise ValueError(f"model {self.name!r}: mobility entry ({u!r}, {b!r}) unknown")
        for source in self.sources:
            if source.field not in conserved:
                raise ValueError(f"source {source.name!r}: {source.field!r} is not conserved")
        if sum(s.tracked for s in self.sources) > 1:
            raise ValueError(f"model {self.name!r}: at most one tracked source")
        for p in self.potentials:
            unknown = set(p.energy) - set(self.energy)
            if unknown:
                raise ValueError(f"potential {p.name!r}: unknown energy terms {sorted(unknown)}")

    # -- views ------------------------------------------------------------------------
    @property
    def conserved(self) -> tuple:
        """The conserved fields, in the order given."""
        return tuple(f for f in self.fields if f.kind == "conserved")

    @property
    def relaxing(self) -> tuple:
        """The relaxing fields, in the order given."""
        return tuple(f for f in self.fields if f.kind == "relaxing")

    @property
    def tracked(self):
        """The tracked source, or None."""
        return next((s for s in self.sources if s.tracked), None)

    def symbol(self, name: str):
        """The sympy symbol of a field, parameter or variation (``delta_<field>``)."""
        return self.symbols[name]

    def variation(self, field_name: str):
        """The symbol standing for delta F / delta ``field_name`` in source rates."""
        return self.symbols[f"delta_{field_name}"]


def symbols(fields, parameters: type) -> dict:
    """The sympy symbols of a model: its fields, its variations and its parameters.

    Parameters
    ----------
    fields : iterable of Field
    parameters : type
        The parameter dataclass: one positive real symbol per dataclass field and
        per float property (e.g. ``substrate_mobility``).

    Returns
    -------
    dict of str to sympy.Symbol
        By name: the conserved fields (positive), the others (real),
        ``delta_<field>`` and the parameters (positive).

    Examples
    --------
    >>> from osmofilm import Parameters
    >>> from osmofilm.model.spec import Field, symbols
    >>> s = symbols([Field("h", "film height", "conserved")], Parameters)
    >>> s["h"], s["delta_h"], s["softness"], s["substrate_mobility"]
    (h, delta_h, softness, substrate_mobility)
    """
    import sympy as sp

    out = {}
    for f in fields:
        out[f.name] = sp.Symbol(f.name, real=True, positive=f.kind == "conserved")
        out[f"delta_{f.name}"] = sp.Symbol(f"delta_{f.name}", real=True)
    names = [f.name for f in dataclasses.fields(parameters)]
    names += property_names(parameters)
    for name in names:
        if name not in out:
            out[name] = sp.Symbol(name, positive=True)
    return out


def property_names(parameters: type) -> list[str]:
    """The names of the float properties of a parameter class, inherited ones included
    (e.g. ``substrate_mobility`` of a subclass of Parameters).

    Examples
    --------
    >>> from osmofilm import Parameters
    >>> from osmofilm.model.spec import property_names
    >>> property_names(Parameters)
    ['substrate_osmotic_pressure', 'substrate_mobility']
    """
    out = []
    for klass in reversed(parameters.__mro__):
        for name, value in vars(klass).items():
            if isinstance(value, property) and name not in out:
                out.append(name)
    return out


# -- the registry ------------------------------------------------------------------------
_BUILDERS: dict[str, tuple[Callable[[], ModelSpec], type, str]] = {}
_SOURCES: dict[str, str] = {}
_BUILT: dict[str, ModelSpec] = {}
_DISCOVERED = False


def register(name: str, parameters: type, description: str = ""):
    """Register a model builder under ``name`` (a decorator).

    Parameters
    ----------
    name : str
        The name ``model=`` selects (e.g. ``"wetting-23"``).
    parameters : type
        The model's parameter dataclass (known without building the model).
    description : str
        One line for listings.

    Returns
    -------
    callable
        The decorator; the builder takes no argument and returns a
        :class:`ModelSpec`, and is called on first use only.

    Examples
    --------
    A variant file registers its builder (here the paper's model under a second name):

    >>> from osmofilm import Parameters
    >>> from osmofilm.model.spec import available_models, register
    >>> from osmofilm.model.variants.paper import film_model, wetting_energy
    >>> @register("paper-copy", Parameters, "the paper's model again")
    ... def paper_copy():
    ...     return film_model("paper-copy", "the paper's model again", wetting_energy)
    >>> available_models()["paper-copy"]
    "the paper's model again"
    >>> from osmofilm.model import spec
    >>> _ = spec._BUILDERS.pop("paper-copy")
    """

    def decorate(builder):
        _BUILDERS[name] = (builder, parameters, description)
        _BUILT.pop(name, None)
        # The source as imported (read now: a file edited later must not change the key
        # under which this code's generated terms are cached).
        _SOURCES[name] = _module_source(builder)
        builder.model_name = name
        return builder

    return decorate


def _discover() -> None:
    global _DISCOVERED
    if _DISCOVERED:
        return
    _DISCOVERED = True
    from . import variants

    for info in pkgutil.iter_modules(variants.__path__, variants.__name__ + "."):
        importlib.import_module(info.name)
    from importlib.metadata import entry_points

    for entry in entry_points(group="osmofilm.models"):
        try:
            entry.load()
        except Exception as exc:  # pragma: no cover - a broken third-party model file
            import warnings

            warnings.warn(
                f"the model of entry point {entry.name!r} ({entry.value}) failed to load: {exc}",
                stacklevel=2,
            )


def available_models() -> dict[str, str]:
    """The registered models: ``{name: description}``, sorted by name.

    Examples
    --------
    >>> from osmofilm.model.spec import available_models
    >>> "paper" in available_models() and "wetting-23" in available_models()
    True
    """
    _discover()
    return {name: _BUILDERS[name][2] for name in sorted(_BUILDERS)}


def _registered(name) -> tuple:
    """(builder, parameter class, description) of a registered model; ValueError naming
    the models otherwise."""
    _discover()
    if name not in _BUILDERS:
        known = ", ".join(repr(n) for n in sorted(_BUILDERS))
        raise ValueError(f"model must be one of {known}, got {name!r}")
    return _BUILDERS[name]


def checked_parameters(params, model: str = DEFAULT_MODEL) -> None:
    """Raise ValueError unless ``params`` is of the parameter class of ``model``.

    Examples
    --------
    >>> from osmofilm.model.spec import checked_parameters
    >>> checked_parameters(osmofilm.Parameters(), "wetting-23")
    >>> checked_parameters({"softness": 1.0}, "paper")
    Traceback (most recent call last):
    ...
    ValueError: params must be an osmofilm.Parameters (the parameters of model 'paper'), got dict
    """
    parameter_class = _registered(model)[1]
    if not isinstance(params, parameter_class):
        raise ValueError(
            f"params must be an osmofilm.{parameter_class.__name__} (the parameters of model "
            f"{model!r}), got {type(params).__name__}"
        )


def model_parameters(name: str = DEFAULT_MODEL) -> type:
    """The parameter dataclass of a registered model (without building it).

    Raises
    ------
    ValueError
        If no model of that name is registered.

    Examples
    --------
    >>> from osmofilm.model.spec import model_parameters
    >>> model_parameters("wetting-23").__name__, model_parameters("surfactant").__name__
    ('Parameters', 'SurfactantParameters')
    >>> model_parameters("papers")
    Traceback (most recent call last):
    ...
    ValueError: model must be one of 'paper', 'surfactant', 'wetting-23', got 'papers'
    """
    return _registered(name)[1]


def get_model(name: str = DEFAULT_MODEL) -> ModelSpec:
    """The specification of a registered model, built on first use.

    Parameters
    ----------
    name : str
        A registered name (:func:`available_models`); default the paper's model.

    Returns
    -------
    ModelSpec

    Raises
    ------
    ValueError
        If no model of that name is registered.

    Examples
    --------
    >>> from osmofilm.model.spec import get_model
    >>> spec = get_model("paper")
    >>> [f.name for f in spec.fields], [p.name for p in spec.potentials]
    (['h', 'psi', 'xi'], ['pressure', 'chemical_potential'])
    """
    if isinstance(name, ModelSpec):
        return name
    builder = _registered(name)[0]
    if name not in _BUILT:
        spec = builder()
        if spec.name != name:
            raise ValueError(f"model registered as {name!r} calls itself {spec.name!r}")
        _BUILT[name] = spec
    return _BUILT[name]


def _module_source(builder) -> str:
    import inspect
    import sys

    module = sys.modules.get(builder.__module__)
    try:
        return inspect.getsource(module) if module is not None else ""
    except (OSError, TypeError):  # pragma: no cover - built in an interactive session
        return inspect.getsource(builder) if hasattr(builder, "__code__") else repr(builder)


def builder_source(name: str) -> str:
    """The source text of the module that defines model ``name`` (for cache keys).

    Examples
    --------
    >>> from osmofilm.model.spec import builder_source
    >>> '@register("wetting-23"' in builder_source("wetting-23")
    True
    """
    _registered(name)
    return _SOURCES[name]
