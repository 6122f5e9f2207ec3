"""Result Datasets: construction from solver output, and netCDF save/load.

A result is an :class:`xarray.Dataset` with dims ``time`` and ``x``; every
variable carries ``units`` and ``long_name``; global attributes hold every
parameter (``param_<name>``), the grid and solver settings (``grid_*``,
``solver_*``), the osmofilm version and ``Conventions``.  Attributes are kept
to netCDF-native types (str, float, int, 1-D arrays) so that a save/load round
trip is exact.

Units (CF-1.8)
--------------
The model is dimensionless.  Every dimensionless variable has ``units = "1"``
(a valid UDUNITS unit) and a ``scale`` attribute naming the model scale it is
measured in, e.g. ``scale = "h_a (adsorption-layer thickness)"``.  The
dimensionless time is no CF time coordinate (it has no calendar and no
"since"), and CF readers take any dimension named ``time`` for one: a file
therefore names that dimension ``t`` (:data:`FILE_TIME_DIM`), and :func:`load`
gives it back as ``time``.  :func:`to_si` returns a copy in SI units ("m", "s",
"Pa", "m s-1", ...) through :class:`osmofilm.Scales
<osmofilm.model.parameters.Scales>`; there ``time`` is a CF time coordinate,
"s since" a placeholder reference date (the start of the run).

What a file stores
------------------
:func:`save` stores what it is given, with CF attributes: it computes no
observables (they belong to :mod:`osmofilm.study`, a layer above this one; add
them to the Dataset first to keep them).  ``save(ds, path)``
(``fields="default"``) writes

- the prognostic profiles ``h``, ``psi``, ``xi`` (and ``exchange`` when tracked),
  and ``phi`` and ``pressure``, which
  :func:`osmofilm.observables <osmofilm.study.analysis.observables>` and
  :func:`osmofilm.resume <osmofilm.run.driver.resume>` read (the pressure is the DAE's
  algebraic unknown on the computational grid and cannot be recovered from profiles
  interpolated onto the output grid);
- the per-time integrals (``volume``, ``biomass``, ``free_energy``,
  ``grand_potential``, ``exchanged_volume``) and any other series over time the
  Dataset holds (e.g. the observables of
  :func:`osmofilm.observables <osmofilm.study.analysis.observables>` if added);
- the run record (``tracked_front``, ``regrid_*``, ``requested_time``) and the
  ``checkpoint_*`` state that :func:`osmofilm.resume <osmofilm.run.driver.resume>`
  continues from.

``chemical_potential``, ``osmotic_flux`` and ``growth`` are pointwise functions
of the stored fields and are left out unless ``fields="all"``.  :func:`load`
returns exactly what the file holds and computes nothing; ``load(path,
derived=True)`` or :func:`derive` adds the left-out fields explicitly.  The
attributes ``stored_fields`` and ``omitted_fields`` of a file say which is which.
"""

from __future__ import annotations

import errno
import os
import re
import signal
import socket
import tempfile
import threading
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from ..model import physics
from ..model.grid import Grid
from ..model.parameters import Parameters, Scales, parameters_of
from ..model.spec import DEFAULT_MODEL
from ..version import __version__

__all__ = [
    "build_dataset",
    "save",
    "check_writable",
    "save_or_rescue",
    "WriteError",
    "FileVersionWarning",
    "WriteWarning",
    "written_by",
    "remove_leftovers",
    "load",
    "derive",
    "to_si",
    "parameters_of",
    "netcdf_attrs",
    "cf_units",
    "MODEL_SCALES",
    "LEGACY_UNIT_SPELLINGS",
    "model_scale_key",
    "DEFAULT_FIELDS",
    "DERIVED_FIELDS",
    "FILE_TIME_DIM",
    "SI_TIME_UNITS",
]

CONVENTIONS = "CF-1.8"

#: The model's scales: a variable measured in the scale ``key`` has ``units = "1"``
#: and ``scale = description`` in a file; :func:`to_si` multiplies it by
#: ``factor(scales)`` and labels it with the UDUNITS string ``si_units``.
#: Keys are written without spaces ("h_a/T").
MODEL_SCALES: dict[str, tuple[str, Callable[[Scales], float], str]] = {
    "h_a": ("h_a (adsorption-layer thickness)", lambda sc: sc.height, "m"),
    "L": ("L = sqrt(gamma_h/A) h_a^2 (lateral length scale)", lambda sc: sc.length, "m"),
    "T": ("T = 3 eta_0 gamma_h h_a^5 / A^2 (time scale)", lambda sc: sc.time, "s"),
    "1/T": ("1/T (rate scale)", lambda sc: 1.0 / sc.time, "s-1"),
    "L/T": ("L/T (velocity scale)", lambda sc: sc.velocity, "m s-1"),
    "h_a/T": ("h_a/T (film height per time)", lambda sc: sc.height / sc.time, "m s-1"),
    "h_a/L": ("h_a/L (slope)", lambda sc: sc.height / sc.length, "1"),
    "h_aL": ("h_a L (area of a profile per unit width)", lambda sc: sc.height * sc.length, "m2"),
    "gamma_hh_a/L^2": (
        "gamma_h h_a / L^2 (pressure scale, = A / h_a^3)",
        lambda sc: sc.pressure,
        "Pa",
    ),
    "gamma_hh_a^2/L": (
        "gamma_h h_a^2 / L (energy per unit width)",
        lambda sc: sc.surface_tension * sc.height**2 / sc.length,
        "J m-1",
    ),
    "gamma_hh_a^2/L^2": (
        "gamma_h h_a^2 / L^2 (energy per area)",
        lambda sc: sc.surface_tension * sc.height**2 / sc.length**2,
        "J m-2",
    ),
    "L^2/T": ("L^2/T (diffusivity scale)", lambda sc: sc.length**2 / sc.time, "m2 s-1"),
    # A surfactant's amount per area is measured in its saturation amount, which the
    # model's scales do not fix: SI files keep it relative (units "1").
    "Gamma_sat": (
        "Gamma_sat (surfactant amount per area at which production stops)",
        lambda sc: 1.0,
        "1",
    ),
    "Gamma_sat/T": ("Gamma_sat/T (surfactant production)", lambda sc: 1.0 / sc.time, "s-1"),
    "Gamma_satL": ("Gamma_sat L (surfactant per unit width)", lambda sc: sc.length, "m"),
    # Integrals over a disc (radial geometry).
    "Gamma_satL^2": ("Gamma_sat L^2 (surfactant amount)", lambda sc: sc.length**2, "m2"),
    "h_aL^2": ("h_a L^2 (volume)", lambda sc: sc.height * sc.length**2, "m3"),
    "gamma_hh_a^2": ("gamma_h h_a^2 (energy)", lambda sc: sc.surface_tension * sc.height**2, "J"),
}
_SCALE_BY_DESCRIPTION = {desc: key for key, (desc, _, _) in MODEL_SCALES.items()}

FIELD_META = {
    "h": ("film height", "h_a"),
    "psi": ("effective biomass height", "h_a"),
    "xi": ("substrate displacement", "h_a"),
    "phi": ("biomass volume fraction", "1"),
    "pressure": ("film pressure p = f_w'(h) - (h+xi)_xx", "gamma_h h_a / L^2"),
    "chemical_potential": (
        "biomass chemical potential mu_Psi = ln(phi/(1-phi))/Wm",
        "gamma_h h_a / L^2",
    ),
    "osmotic_flux": ("osmotic solvent flux into the film j_o", "h_a / T"),
    "growth": ("biomass production j_g", "h_a / T"),
    "exchange": ("cumulative osmotic exchange int_0^t j_o dt", "h_a"),
}

SCALAR_META = {
    "free_energy": ("free energy F", "gamma_h h_a^2 / L"),
    "grand_potential": ("grand potential F + Pi_s int h dx", "gamma_h h_a^2 / L"),
    "volume": ("film volume int h dx", "h_a L"),
    "biomass": ("biomass int Psi dx", "h_a L"),
    "exchanged_volume": ("cumulative osmotic exchange int int j_o dx dt", "h_a L"),
}
#: The same integrals over the disc of a radial grid (dA = 2 pi r dr).
RADIAL_SCALAR_META = {
    "free_energy": ("free energy F", "gamma_h h_a^2"),
    "grand_potential": ("grand potential F + Pi_s int h dA", "gamma_h h_a^2"),
    "volume": ("film volume int h dA", "h_a L^2"),
    "biomass": ("biomass int Psi dA", "h_a L^2"),
    "exchanged_volume": ("cumulative osmotic exchange int int j_o dA dt", "h_a L^2"),
}

#: Profiles a file keeps by default (``save(fields="default")``); see the module docstring.
DEFAULT_FIELDS = ("h", "psi", "xi", "phi", "pressure", "exchange")
#: Profiles left out by default: pointwise functions of the stored ones (:func:`derive`).
DERIVED_FIELDS = ("chemical_potential", "osmotic_flux", "growth")
#: The name a file gives the dimensionless ``time`` dimension: CF readers (and the
#: IOOS compliance checker) take a dimension named ``time`` for a calendar time.
FILE_TIME_DIM = "t"
#: The SI time coordinate's units (CF needs a reference date; the model has no
#: calendar, so the date stands for the start of the run).
SI_TIME_UNITS = "s since 1970-01-01 00:00:00"


def cf_units(model_units: str) -> dict:
    """CF attributes for a quantity measured in the model scale ``model_units``:
    ``{"units": "1", "scale": ...}`` for a model scale, else ``{"units": model_units}``.

    Parameters
    ----------
    model_units : str
        A key of :data:`MODEL_SCALES` ("h_a", "L", "T", "1/T", "L/T", "h_a/T",
        "h_a/L", "h_a L", "gamma_h h_a / L^2", "gamma_h h_a^2 / L", and for
        integrals over a disc "h_a L^2", "gamma_h h_a^2"; spaces are
        ignored) or any other units string (e.g. "1", "Pa").

    Returns
    -------
    dict
        ``units`` and, for a model scale, ``scale`` (its description).

    Examples
    --------
    >>> from osmofilm.io.results import cf_units
    >>> cf_units("h_a")
    {'units': '1', 'scale': 'h_a (adsorption-layer thickness)'}
    >>> cf_units("gamma_h h_a / L^2")["scale"]
    'gamma_h h_a / L^2 (pressure scale, = A / h_a^3)'
    >>> cf_units("Pa")
    {'units': 'Pa'}
    """
    key = model_scale_key(model_units)
    if key is not None:
        return {"units": "1", "scale": MODEL_SCALES[key][0]}
    return {"units": model_units}


#: Spellings of model units written by osmofilm 0.2 (``T-1``, ``L T-1``), read as the
#: one spelling of :data:`MODEL_SCALES` so that files written then still convert.
LEGACY_UNIT_SPELLINGS = {"T-1": "1/T", "LT-1": "L/T"}
#: Symbols of the model's scales: a units string made of them that is not a key of
#: :data:`MODEL_SCALES` is a misspelt model unit, which :func:`to_si` must not pass
#: through unconverted as if it were SI.
_MODEL_SYMBOLS = frozenset({"L", "T", "h_a", "gamma_h", "A", "eta_0"})


def model_scale_key(units) -> str | None:
    """The :data:`MODEL_SCALES` key of a units string, or None for SI or pure numbers.

    Spaces are ignored and 0.2's spellings (:data:`LEGACY_UNIT_SPELLINGS`) are read as
    today's.

    Parameters
    ----------
    units : str
        A ``units`` attribute (e.g. "L/T", "gamma_h h_a / L^2", "m s-1", "1").

    Returns
    -------
    str or None
        The key, or None if ``units`` names no model scale.

    Raises
    ------
    ValueError
        ``units`` is written in the model's symbols (L, T, h_a, ...) but is no key of
        :data:`MODEL_SCALES`: converting it is unknown, and leaving it would label a
        model value as SI.

    Examples
    --------
    >>> from osmofilm.io.results import model_scale_key
    >>> model_scale_key("L T-1"), model_scale_key("gamma_h h_a / L^2"), model_scale_key("m")
    ('L/T', 'gamma_hh_a/L^2', None)
    >>> model_scale_key("L^3")
    Traceback (most recent call last):
        ...
    ValueError: units 'L^3' are in model scales but no key of MODEL_SCALES ...
    """
    key = str(units).replace(" ", "")
    key = LEGACY_UNIT_SPELLINGS.get(key, key)
    if key in MODEL_SCALES:
        return key
    if _MODEL_SYMBOLS.intersection(re.findall(r"[A-Za-z_0-9]+", key)):
        raise ValueError(
            f"units {units!r} are in model scales but no key of MODEL_SCALES "
            f"(known: {', '.join(MODEL_SCALES)})"
        )
    return None


def _scale_key(attrs) -> str | None:
    """The MODEL_SCALES key of a variable, from a ``scale`` attribute or its units."""
    if "scale" in attrs and attrs["scale"] in _SCALE_BY_DESCRIPTION:
        return _SCALE_BY_DESCRIPTION[attrs["scale"]]
    return model_scale_key(attrs.get("units", ""))


def _cf_attrs(attrs: dict) -> dict:
    """``attrs`` with model-scale units turned into ``units = "1"`` plus ``scale``."""
    key = _scale_key(attrs)
    if key is None or attrs.get("units") == "1":
        return dict(attrs)
    return {**attrs, **cf_units(key)}


def netcdf_attrs(values: dict, prefix: str = "") -> dict:
    """Flatten ``values`` into netCDF-native attributes (bool -> int, lists -> arrays).

    Nested dicts become ``<key>_<subkey>`` names, None becomes ``"none"``,
    numbers become float or int, length-1 sequences a float (netCDF reads them
    back as scalars), longer numeric ones a 1-D float array and anything else
    its ``str``.

    Parameters
    ----------
    values : dict
        Attribute values, possibly nested.
    prefix : str
        Prepended to every name.

    Returns
    -------
    dict
        Flat ``{name: str, int, float or 1-D numpy.ndarray}``.

    Examples
    --------
    >>> from osmofilm.io.results import netcdf_attrs
    >>> attrs = netcdf_attrs({"solver": {"rtol": 1e-6, "jacobian": "band"}, "stable": True,
    ...                       "centres": [50.0], "limit": None}, prefix="run_")
    >>> sorted(attrs)
    ['run_centres', 'run_limit', 'run_solver_jacobian', 'run_solver_rtol', 'run_stable']
    >>> attrs["run_solver_rtol"], attrs["run_stable"], attrs["run_centres"], attrs["run_limit"]
    (1e-06, 1, 50.0, 'none')
    >>> netcdf_attrs({"times": [0, 1, 2]})["times"]
    array([0., 1., 2.])
    """
    out = {}
    for key, value in values.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(netcdf_attrs(value, prefix=f"{name}_"))
        elif value is None:
            out[name] = "none"
        elif isinstance(value, (bool, np.bool_)):
            out[name] = int(value)
        elif isinstance(value, (int, np.integer)):
            out[name] = int(value)
        elif isinstance(value, (float, np.floating)):
            out[name] = float(value)
        elif isinstance(value, str):
            out[name] = value
        else:
            arr = np.asarray(value)
            if arr.dtype.kind not in "biuf":
                out[name] = str(value)
            elif arr.size == 1:  # netCDF reads a length-1 attribute back as a scalar
                out[name] = float(arr.item())
            else:
                out[name] = arr.astype(float).ravel()
    return out


def model_profiles(model: str = DEFAULT_MODEL) -> dict:
    """(long_name, units) of the profiles a model adds to the paper's, by name: its
    further fields, potentials and sources (e.g. the surfactant's), from its
    specification (:mod:`osmofilm.model.spec`).

    Examples
    --------
    >>> from osmofilm.io.results import model_profiles
    >>> model_profiles("paper")
    {}
    >>> sorted(model_profiles("surfactant"))
    ['production', 'surfactant', 'surfactant_potential']
    """
    from ..model.spec import get_model

    spec = get_model(model)
    out = {}
    for f in spec.fields:
        if f.name not in FIELD_META:
            out[f.name] = (f.long_name, f.units)
    for b in spec.potentials:
        if b.name not in FIELD_META:
            out[b.name] = (b.long_name, b.units)
    for source in spec.sources:
        if source.name not in FIELD_META:
            out[source.name] = (source.long_name, source.units)
    return out


def model_source_names(model: str = DEFAULT_MODEL) -> tuple:
    """The names of a model's sources (pointwise functions of the stored fields, which
    a file leaves out by default and :func:`derive` adds back).

    Examples
    --------
    >>> from osmofilm.io.results import model_source_names
    >>> model_source_names("surfactant")
    ('osmotic_flux', 'growth', 'production')
    """
    from ..model.spec import get_model

    return tuple(s.name for s in get_model(model).sources)


def model_state_names(model: str = DEFAULT_MODEL) -> tuple:
    """The names of a model's fields and potentials beyond the paper's (what a run records
    of its further unknowns at every output time).

    Examples
    --------
    >>> from osmofilm.io.results import model_state_names
    >>> model_state_names("surfactant")
    ('surfactant', 'surfactant_potential')
    """
    from ..model.spec import get_model

    spec = get_model(model)
    names = [f.name for f in spec.fields] + [b.name for b in spec.potentials]
    return tuple(n for n in names if n not in FIELD_META)


def model_amounts(model: str = DEFAULT_MODEL, radial: bool = False) -> dict:
    """The integrals of the further conserved fields of a model, by scalar name
    (``<field>_amount``): (field, long_name, units).

    Examples
    --------
    >>> from osmofilm.io.results import model_amounts
    >>> model_amounts("surfactant")
    {'surfactant_amount': ('surfactant', 'int surfactant dx', 'Gamma_sat L')}
    """
    from ..model.spec import get_model

    out = {}
    for f in get_model(model).conserved:
        if f.name in FIELD_META:
            continue
        measure = "dA" if radial else "dx"
        units = f"{f.units} L^2" if radial else f"{f.units} L"
        out[f"{f.name}_amount"] = (f.name, f"int {f.name} {measure}", units)
    return out


def build_dataset(
    grid: Grid,
    times: np.ndarray,
    fields: dict[str, np.ndarray],
    params: Parameters,
    attrs: dict | None = None,
    scalars: dict[str, np.ndarray] | None = None,
) -> xr.Dataset:
    """Assemble a result Dataset.

    Parameters
    ----------
    grid : Grid
        The nodes, used as the ``x`` coordinate (units of L), N of them.
    times : array_like, shape (K,)
        Output times (units of T).
    fields : dict
        ``h``, ``psi``, ``xi`` (units of h_a), ``pressure`` (units of
        gamma_h h_a / L^2), optionally ``chemical_potential`` (default:
        computed from phi) and ``exchange`` (h_a), each of shape (K, N).
    params : Parameters
        Model parameters (stored as ``param_*`` attributes; they also give
        ``osmotic_flux`` and ``growth``).
    attrs : dict
        Extra global attributes (grid, solver settings and statistics, status),
        flattened by :func:`netcdf_attrs`.
    scalars : dict, optional
        Per-time integrals (volume, biomass, free_energy, grand_potential,
        exchanged_volume), each of shape (K,), computed elsewhere (on the
        computational grids); by default they are computed from ``fields`` on
        ``grid``.

    Returns
    -------
    xarray.Dataset
        Dims (time: K, x: N).  Profiles over (time, x): ``h``, ``psi``, ``xi``,
        ``phi``, ``pressure``, ``chemical_potential``, ``osmotic_flux`` (j_o),
        ``growth`` (j_g) and ``exchange`` if given; integrals over (time,):
        those of ``scalars`` (default ``free_energy``, ``grand_potential``,
        ``volume``, ``biomass``, and ``exchanged_volume`` with the exchange).
        Every variable has ``long_name`` and CF units (:func:`cf_units`).
        Attributes: ``title``, ``Conventions``, ``source``,
        ``osmofilm_version``, ``references``, ``units_note``, ``param_<name>``
        and the flattened ``attrs``.

    Examples
    --------
    >>> from osmofilm.io.results import build_dataset
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> h = np.ones((2, grid.size))  # the bare adsorption layer at two times
    >>> fields = {"h": h, "psi": 0.5 * h, "xi": np.zeros_like(h), "pressure": np.zeros_like(h)}
    >>> ds = build_dataset(grid, [0.0, 1.0], fields, osmofilm.Parameters(), {"status": "made"})
    >>> ds.h.dims, ds.sizes["time"], ds.sizes["x"]
    (('time', 'x'), 2, 11)
    >>> ds.volume.values.tolist(), float(ds.phi.max())
    ([10.0, 10.0], 0.5)
    >>> ds.h.attrs["units"], ds.h.attrs["scale"]
    ('1', 'h_a (adsorption-layer thickness)')
    >>> ds.attrs["status"], ds.attrs["param_softness"]
    ('made', 10000.0)
    """
    times = np.asarray(times, dtype=float)
    model = str((attrs or {}).get("model", DEFAULT_MODEL))
    h, psi, xi = (np.asarray(fields[k], dtype=float) for k in ("h", "psi", "xi"))
    p = np.asarray(fields["pressure"], dtype=float)
    phi = psi / h
    data = {
        "h": h,
        "psi": psi,
        "xi": xi,
        "phi": phi,
        "pressure": p,
        # A run resumed from a file saved with the default fields has no stored
        # chemical potential: it is a pointwise function of phi (which the DAE
        # satisfies to its tolerance atol_potentials).
        "chemical_potential": (
            np.asarray(fields["chemical_potential"], dtype=float)
            if "chemical_potential" in fields
            else physics.biomass_potential(phi, params.wetting_parameter, model)
        ),
        "osmotic_flux": physics.osmotic_flux(p, phi, params, model),
        "growth": physics.growth_flux(h, psi, params, model),
    }
    if "exchange" in fields:
        data["exchange"] = np.asarray(fields["exchange"], dtype=float)
    extra = model_profiles(model)
    for name in extra:
        if name in fields:
            data[name] = np.asarray(fields[name], dtype=float)
    further = {k: v for k, v in fields.items() if k in extra}
    rows = physics.source_rates(
        {"h": h, "psi": psi, "xi": xi, **further}, params, model, {"pressure": p, **further}
    )
    for name, value in rows.items():
        if name in extra and name not in data:
            data[name] = value
    radial = grid.geometry == "radial"
    # A dimensionless time: no standard_name 'time' and no axis 'T', which would make
    # CF readers expect a calendar time 'units since epoch'.
    ds = xr.Dataset(
        coords={
            "time": (
                "time",
                times,
                {"long_name": "time (dimensionless, in units of T)", **cf_units("T")},
            ),
            "x": (
                "x",
                np.asarray(grid.nodes, dtype=float),
                {
                    "long_name": (
                        "radius r from the colony centre"
                        if radial
                        else "distance from the drop centre (mirror end at 0)"
                    ),
                    **cf_units("L"),
                },
            ),  # no axis "X": CF tools would take it for a longitude
        }
    )
    for name, values in data.items():
        long_name, units = FIELD_META[name] if name in FIELD_META else extra[name]
        ds[name] = (("time", "x"), values, {"long_name": long_name, **cf_units(units)})
    if scalars is None:
        fields_extra = {k: data[k] for k in extra if k in data}
        scalars = {
            "free_energy": physics.free_energy(grid, h, psi, xi, params, model, fields_extra),
            "grand_potential": physics.grand_potential(
                grid, h, psi, xi, params, model, fields_extra
            ),
            "volume": grid.integrate(h),
            "biomass": grid.integrate(psi),
        }
        if "exchange" in data:
            scalars["exchanged_volume"] = grid.integrate(data["exchange"])
        for name, (field, _, _) in model_amounts(model, radial).items():
            if field in data:
                scalars[name] = grid.integrate(data[field])
    amounts = model_amounts(model, radial)
    for name, values in scalars.items():
        if name in amounts:
            _, long_name, units = amounts[name]
        else:
            long_name, units = (RADIAL_SCALAR_META if radial else SCALAR_META)[name]
        ds[name] = (
            "time",
            np.asarray(values, dtype=float),
            {"long_name": long_name, **cf_units(units)},
        )
    ds.attrs.update(
        {
            "title": "osmofilm simulation of a biofilm on an osmotically active soft substrate",
            "Conventions": CONVENTIONS,
            "source": f"osmofilm {__version__}",
            "osmofilm_version": __version__,
            "references": "A. Pietz, K. John, U. Thiele, The role of substrate mechanics in "
            "osmotic biofilm spreading",
            "units_note": "dimensionless (units \"1\"; each variable's 'scale' attribute names "
            "its model scale): heights in h_a, lengths in L = sqrt(gamma_h/A) h_a^2, "
            "times in T = 3 eta_0 gamma_h h_a^5 / A^2; osmofilm.to_si converts to SI. "
            "A file names the time dimension 't' (it is no calendar time); osmofilm.load "
            "restores 'time'",
        }
    )
    ds.attrs.update(netcdf_attrs(params.as_dict(), prefix="param_"))
    ds.attrs.update(netcdf_attrs(attrs or {}))
    return ds


def _is_run(ds: xr.Dataset) -> bool:
    """A simulation result (profiles over time and x), as opposed to sweeps, scenarios, ..."""
    return "h" in ds and ds["h"].dims == ("time", "x")


def _selected_fields(ds: xr.Dataset, fields) -> list[str]:
    """Names of the profile variables (dims time, x) of ``ds`` to drop for ``fields``."""
    profiles = [n for n in ds.data_vars if ds[n].dims == ("time", "x")]
    if isinstance(fields, str):
        if fields == "all":
            return []
        if fields == "default":
            model = str(ds.attrs.get("model", DEFAULT_MODEL))
            derived = DERIVED_FIELDS + model_source_names(model)
            return [n for n in profiles if n in derived]
        raise ValueError(
            f"fields must be 'default', 'all' or a list of field names, got {fields!r}"
        )
    keep = list(fields)
    unknown = [n for n in keep if n not in profiles]
    if unknown:
        raise ValueError(
            f"fields: no profile named {unknown[0]!r} in the dataset "
            f"(profiles: {', '.join(profiles)})"
        )
    required = [n for n in ("h", "psi", "xi") if n not in keep]
    if required:
        raise ValueError(f"fields must include h, psi and xi (missing {', '.join(required)})")
    return [n for n in profiles if n not in keep]


def _for_file(ds: xr.Dataset, fields="default") -> xr.Dataset:
    """The Dataset as :func:`save` writes it: fields chosen, CF units, no int64."""
    out = ds.copy()
    if _is_run(out):
        drop = _selected_fields(out, fields)
        stored = [n for n in out.data_vars if out[n].dims == ("time", "x") and n not in drop]
        out = out.drop_vars(drop)
        out.attrs["stored_fields"] = " ".join(stored)
        out.attrs["omitted_fields"] = " ".join(drop) if drop else "none"
        if drop:
            out.attrs["omitted_fields_note"] = (
                "pointwise functions of the stored fields; "
                "osmofilm.load(path, derived=True) adds them"
            )
    elif not isinstance(fields, str) or fields not in ("default", "all"):
        raise ValueError("fields applies to simulation results only")
    dimensionless = out.attrs.get("osmofilm_units") != "SI"
    scales = Scales()
    for name in list(out.variables):
        var = out.variables[name]
        attrs = _cf_attrs(var.attrs)
        if "long_name" not in attrs and "standard_name" not in attrs:
            attrs["long_name"] = _default_long_name(str(name))
        if dimensionless and "scale" in attrs:  # the number that makes it SI, with its unit
            key = _SCALE_BY_DESCRIPTION.get(str(attrs["scale"]))
            if key is not None:
                _, factor, si_units = MODEL_SCALES[key]
                attrs.update(si_factor=float(factor(scales)), si_units=si_units)
        if var.dtype == np.int64 or var.dtype == np.uint64 or var.dtype.kind == "b":
            values = var.values
            if values.size and (
                values.min() < np.iinfo(np.int32).min or values.max() > np.iinfo(np.int32).max
            ):
                raise ValueError(f"variable {name!r} does not fit a 32-bit integer")
            var = var.astype(np.int32)
        var.attrs = attrs
        if name in out.coords:
            out = out.assign_coords({name: var})
        else:
            out[name] = var
    if dimensionless:
        out.attrs.update(_standalone_attrs(out.attrs, scales))
    out.attrs = {k: _attr_int32(v) for k, v in out.attrs.items()}
    if "history" not in out.attrs:
        from datetime import datetime, timezone

        stamp = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
        out.attrs["history"] = f"{stamp} written by osmofilm {__version__}"
    return out


#: What a variable that its maker left without a ``long_name`` is, by the last part of
#: its name (the steady solvers' and the figures' bookkeeping; CF asks every variable
#: for one).
_LONG_NAMES = {
    "front": "front position",
    "front_final": "front position at the end",
    "front_critical": "front position at the critical point",
    "h_max": "maximal film height",
    "arclength": "arclength along the branch",
    "fold": "fold of the branch (1) or not (0)",
    "on_value": "point at the requested parameter value (1) or not (0)",
    "newton_iterations": "Newton iterations of the point",
    "residual": "scaled residual of the point",
    "centre": "band centre of the mesh",
    "leading_growth_rate": "leading growth rate of a perturbation (stability)",
    "stability_scale": "scale of the stability computation",
    "stability": "stability of the state",
    "stable": "stable (1) or not (0)",
    "point": "index of the point",
    "path_point": "index of the point along the path",
    "sample": "index of the sample",
    "snapshot": "index of the snapshot",
    "snapshot_time": "time of the snapshot",
    "sample_time": "time of the sample",
    "status": "status",
    "regime": "regime",
    "speed": "spreading speed",
    "speed_error": "standard error of the spreading speed",
    "t_final": "time at the end of the run",
    "ridge_final": "wetting ridge height at the end of the run",
    "wall_time_s": "wall time of the run",
    "steps": "time steps of the run",
    "agrees": "the two answers agree (1) or not (0)",
    "geometry": "geometry of the domain",
    "case": "case",
    "x": "position",
}


def _default_long_name(name: str) -> str:
    """A ``long_name`` for a variable that has none: a model parameter's meaning, the
    entry of :data:`_LONG_NAMES` for its name (or its last part after a prefix such as
    ``case_`` or ``end_``), else the name in words."""
    import dataclasses

    from ..model.spec import available_models, model_parameters

    meanings = {}
    for model in available_models():
        for f in dataclasses.fields(model_parameters(model)):
            meanings.setdefault(f.name, f.metadata["meaning"])
    words = name.split("_")
    for start in range(len(words)):
        tail = "_".join(words[start:])
        text = _LONG_NAMES.get(tail) or meanings.get(tail) or FIELD_META.get(tail, (None,))[0]
        if text:
            prefix = " ".join(words[:start])
            return f"{text} ({prefix})" if prefix else text
    return name.replace("_", " ")


def _standalone_attrs(attrs: dict, scales: Scales) -> dict:
    """What makes a dimensionless file readable without osmofilm: the SI value of each
    scale of the default calibration (numbers, with their formulas) and the unit of
    every ``param_*`` (one ``name: unit`` list)."""
    from ..model.parameters import parameter_units

    units = []
    for key in attrs:
        if key.startswith("param_"):
            try:
                units.append(f"{key[len('param_') :]}: {parameter_units(key[len('param_') :])}")
            except ValueError:  # a newer version's parameter
                continue
    out = {
        "si_scale_height_m": scales.height,
        "si_scale_length_m": scales.length,
        "si_scale_time_s": scales.time,
        "si_scale_pressure_Pa": scales.pressure,
        "si_scale_surface_tension_N_per_m": scales.surface_tension,
        "si_scales_note": (
            "the default calibration (osmofilm.Scales()): h_a = si_scale_height_m, "
            "L = sqrt(gamma_h/A) h_a^2 = si_scale_length_m, T = 3 eta_0 gamma_h h_a^5 / A^2 "
            "= si_scale_time_s, gamma_h h_a / L^2 = A / h_a^3 = si_scale_pressure_Pa; a "
            "variable in a model scale has units '1', its scale named in 'scale', and is "
            "value * si_factor in si_units (osmofilm.to_si does this, with any Scales)"
        ),
    }
    if units:
        out["parameter_units"] = "; ".join(units)
    return out


def _attr_int32(value):
    """netCDF4 writes Python ints as 64-bit attributes; keep them 32-bit where they fit."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        if np.iinfo(np.int32).min <= int(value) <= np.iinfo(np.int32).max:
            return np.int32(value)
    return value


@contextmanager
def _signals_deferred():
    """Hold SIGINT and SIGTERM until the block is done, then act on them.

    A KeyboardInterrupt raised inside ``to_netcdf`` can leave xarray's (non-reentrant)
    file lock held, and closing the file then waits on it for ever; so a write is
    finished (or abandoned cleanly) first and the interrupt comes right after.
    Only the main thread can change signal handlers; elsewhere this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []

    def hold(signum, frame):
        received.append(signum)

    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        handler = signal.getsignal(sig)
        if handler in (signal.SIG_IGN, None):
            continue
        try:
            previous[sig] = signal.signal(sig, hold)
        except (ValueError, OSError):  # pragma: no cover - e.g. an embedded interpreter
            pass
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if received:
            sig = received[0]
            handler = previous.get(sig)
            if callable(handler):
                handler(sig, None)  # e.g. raises KeyboardInterrupt, now that the file is whole
            else:
                os.kill(os.getpid(), sig)  # SIG_DFL: end as the signal would have


def save(ds: xr.Dataset, path, fields="default") -> Path:
    """Write ``ds`` to netCDF4 at ``path`` atomically; returns the path.

    The file is written to a temporary file in the same folder, flushed to disk
    and then renamed over ``path``, so a crash leaves either the old or the new
    file, never a truncated one.

    ``save`` stores what ``ds`` holds and computes nothing: the observables over time
    (:func:`osmofilm.observables <osmofilm.study.analysis.observables>`) are in the
    file if they are in ``ds``.  A simulation result gets the attributes
    ``stored_fields`` and ``omitted_fields``; every variable gets CF units
    (:func:`cf_units`), a dimensionless ``time`` dimension is named ``t`` in the file
    (:data:`FILE_TIME_DIM`; :func:`load` restores it) and a ``history`` attribute
    records the writing.

    Parameters
    ----------
    ds : xarray.Dataset
        A simulation result (:func:`osmofilm.simulate <osmofilm.run.driver.simulate>`), or
        a sweep or scenario dataset.
    path : path
        Target file (netCDF4); missing folders are created.
    fields : 'default', 'all' or list of str
        Which profiles of a simulation result to store (see the module
        docstring): 'default' leaves out ``chemical_potential``,
        ``osmotic_flux`` and ``growth``; 'all' stores every profile; a list
        names the profiles to keep (must include h, psi and xi).  Series over
        time and the ``checkpoint_*`` state are always stored.
        Other datasets (sweeps, scenarios) are written whole.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    TypeError
        ``ds`` is not a Dataset.
    ValueError
        Unknown ``fields``, or ``fields`` other than 'default'/'all' for a
        non-simulation dataset.
    WriteError
        The file could not be written (a full disk, whatever the netCDF library
        reports it as; a folder that cannot be made): ``path`` is then unchanged
        and no temporary file is left.  :func:`save_or_rescue` writes a copy
        elsewhere instead.

    Examples
    --------
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> str(osmofilm.save(ds, "run.nc"))
    'run.nc'
    >>> stored = osmofilm.load("run.nc")
    >>> stored.attrs["stored_fields"]
    'h psi xi phi pressure'
    >>> "front_position" in stored, "osmotic_flux" in stored
    (False, False)

    The observables are stored when the Dataset holds them:

    >>> obs = osmofilm.observables(ds)
    >>> ds = ds.assign({name: obs[name] for name in obs.data_vars if name not in ds})
    >>> "front_position" in osmofilm.load(osmofilm.save(ds, "run.nc"))
    True
    >>> str(osmofilm.save(ds, "all.nc", fields="all"))
    'all.nc'
    >>> "osmotic_flux" in osmofilm.load("all.nc")
    True
    """
    path = Path(path)
    if not isinstance(ds, xr.Dataset):
        raise TypeError(f"save expects an xarray.Dataset, got {type(ds).__name__}")
    ds = _file_labels(_file_time_dim(_file_bookkeeping(_for_file(ds, fields))))
    folder = path.parent if str(path.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WriteError(path, exc) from exc
    with _signals_deferred():
        _write(ds, path, folder)
    return path


def _file_time_dim(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with a dimensionless ``time`` dimension renamed :data:`FILE_TIME_DIM`."""
    if (
        "time" in ds.dims
        and "time" in ds.variables
        and (
            ds["time"].attrs.get("units") == "1"
            or ds["time"].attrs.get("model_scale") == MODEL_SCALES["T"][0]  # an SI copy
        )
        and FILE_TIME_DIM not in ds.variables
        and FILE_TIME_DIM not in ds.dims
    ):
        return ds.rename({"time": FILE_TIME_DIM})
    return ds


#: The prefixes of a run's attributes that only osmofilm reads (to continue it, to
#: rebuild its grids), which a file keeps in the one JSON attribute :data:`BOOKKEEPING`.
BOOKKEEPING_PREFIXES = ("checkpoint_", "grid_", "output_grid_", "run_")
BOOKKEEPING = "osmofilm_bookkeeping"


def _json_value(value):
    if isinstance(value, np.ndarray):
        return [_json_value(v) for v in value.tolist()]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, (list, tuple)):
        return [_json_value(v) for v in value]
    return value


def _file_bookkeeping(ds: xr.Dataset) -> xr.Dataset:
    """A run's internal attributes (:data:`BOOKKEEPING_PREFIXES`: the checkpoint state's
    time, grid and mesh motion, the grids' settings, the band centres used) gathered
    into one JSON attribute :data:`BOOKKEEPING`, out of the way of the ones a reader
    wants; :func:`load` spreads them out again."""
    if not _is_run(ds):
        return ds
    import json

    inner = {k: v for k, v in ds.attrs.items() if k.startswith(BOOKKEEPING_PREFIXES)}
    if not inner:
        return ds
    out = ds.copy()
    out.attrs = {k: v for k, v in ds.attrs.items() if k not in inner}
    out.attrs[BOOKKEEPING] = json.dumps({k: _json_value(v) for k, v in inner.items()})
    out.attrs[f"{BOOKKEEPING}_note"] = (
        "what osmofilm reads to continue the run (osmofilm.resume) and to rebuild its grids "
        "(the checkpoint_*, grid_*, output_grid_* and run_* attributes as one JSON object)"
    )
    return out


def _memory_bookkeeping(ds: xr.Dataset) -> xr.Dataset:
    """The inverse of :func:`_file_bookkeeping` (a list of one number comes back as the
    number, as netCDF gives a one-element attribute, longer lists as arrays)."""
    if BOOKKEEPING not in ds.attrs:
        return ds
    import json

    try:
        inner = json.loads(ds.attrs[BOOKKEEPING])
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"attribute {BOOKKEEPING!r} is not a JSON object ({exc}; {written_by(ds.attrs)})"
        ) from None
    attrs = {k: v for k, v in ds.attrs.items() if k not in (BOOKKEEPING, f"{BOOKKEEPING}_note")}
    for key, value in inner.items():
        if isinstance(value, list):
            value = value[0] if len(value) == 1 else np.asarray(value)
        attrs.setdefault(key, value)
    ds.attrs = attrs
    return ds


#: The attribute that marks a file's variable as the labels of a dimension (see
#: :func:`_file_labels`).
LABELS_OF = "osmofilm_labels_of"


def _file_labels(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with each dimension coordinate that CF's coordinate variables cannot be
    (text, or numbers not strictly monotonic: the cases of a figure, snapshot times that
    repeat) written as the variable ``<name>_labels`` along the dimension, marked by the
    attribute :data:`LABELS_OF`; :func:`load` restores it."""
    renames = {}
    for name in list(ds.dims):
        if name not in ds.coords or ds[name].ndim != 1:
            continue
        values = ds[name].values
        if values.dtype.kind in "iuf" and values.size > 0:
            step = np.diff(values.astype(float))
            if values.size < 2 or np.all(step > 0) or np.all(step < 0):
                continue
        label = f"{name}_labels"
        if label in ds.variables:
            continue
        renames[name] = label
    for name, label in renames.items():
        var = ds[name]
        ds = ds.drop_vars(name).assign_coords({label: (name, var.values, dict(var.attrs))})
        ds[label].attrs[LABELS_OF] = name
    return ds


def _memory_labels(ds: xr.Dataset) -> xr.Dataset:
    """The inverse of :func:`_file_labels`."""
    for label in [n for n in ds.variables if LABELS_OF in ds[n].attrs]:
        name = str(ds[label].attrs[LABELS_OF])
        if name in ds.variables or ds[label].dims != (name,):
            continue
        var = ds[label]
        attrs = {k: v for k, v in var.attrs.items() if k != LABELS_OF}
        ds = ds.drop_vars(label).assign_coords({name: (name, var.values, attrs)})
    return ds


def _memory_time_dim(ds: xr.Dataset) -> xr.Dataset:
    """The inverse of :func:`_file_time_dim` (files of earlier versions have ``time``)."""
    if (
        FILE_TIME_DIM in ds.dims
        and FILE_TIME_DIM in ds.variables
        and "time" not in ds.variables
        and MODEL_SCALES["T"][0]
        in (ds[FILE_TIME_DIM].attrs.get("scale"), ds[FILE_TIME_DIM].attrs.get("model_scale"))
    ):
        return ds.rename({FILE_TIME_DIM: "time"})
    return ds


def check_writable(path) -> Path:
    """Make sure a file can be written at ``path`` before a long computation starts.

    Creates the missing folders (as :func:`save` would), refuses a path that is a
    folder, and writes and removes a probe file beside the target, so that a typo
    in an output path fails in a second instead of after the run.

    Parameters
    ----------
    path : path
        The file that will be written.

    Returns
    -------
    pathlib.Path
        ``path`` as a Path.

    Raises
    ------
    ValueError
        The path is a folder, or its folder cannot be created or written to (the
        message names the path and the reason).

    Examples
    --------
    >>> from osmofilm.io.results import check_writable
    >>> check_writable("out/run.nc").name
    'run.nc'
    >>> check_writable("/proc/run.nc")
    Traceback (most recent call last):
    ...
    ValueError: cannot write /proc/run.nc: ...
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"cannot write {path}: it is a folder, give a file name")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(prefix=f".{path.name}.", suffix=".probe", dir=path.parent):
            pass
    except OSError as exc:
        raise ValueError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


class WriteError(OSError):
    """A file could not be written, whatever the library below raised.

    :func:`save` raises it for every failure of the write itself: a full disk (which
    netCDF may report as ``RuntimeError: NetCDF: HDF error`` rather than as ENOSPC), a
    quota, a folder that went away, a read-only file system.  It is an OSError, so code
    that catches OSError for file trouble catches it; ``errno`` is that of the
    underlying OSError, if there was one, and ``__cause__`` the original exception.

    Examples
    --------
    >>> from osmofilm.io.results import WriteError
    >>> err = WriteError("/data/run.nc", RuntimeError("NetCDF: HDF error"))
    >>> print(err)
    could not write /data/run.nc: RuntimeError: NetCDF: HDF error (a full disk or quota?)
    >>> isinstance(err, OSError), err.path
    (True, '/data/run.nc')
    """

    def __init__(self, path, cause: BaseException):
        code = getattr(cause, "errno", None) if isinstance(cause, OSError) else None
        reason = f"{type(cause).__name__}: {cause}"
        if not isinstance(cause, OSError) or code in (errno.ENOSPC, errno.EDQUOT):
            reason += " (a full disk or quota?)"
        super().__init__(code, f"could not write {path}: {reason}")
        self.path, self.reason = str(path), reason

    def __str__(self) -> str:
        return self.strerror


class FileVersionWarning(UserWarning):
    """A file holds settings this osmofilm version does not know, as a newer version
    would write them; they are ignored (the warning names them and both versions).

    Examples
    --------
    >>> import warnings
    >>> from osmofilm.io.results import FileVersionWarning, written_by
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warnings.warn(f"run.nc ({written_by({'osmofilm_version': '9.0'})}): "
    ...                   "config_mesh key 'spin' unknown, ignored", FileVersionWarning)
    >>> print(caught[0].message)  # doctest: +ELLIPSIS
    run.nc (written by osmofilm 9.0; this is osmofilm ...): config_mesh key 'spin' unknown, ignored
    """


class WriteWarning(UserWarning):
    """A write failed and the work went on: a checkpoint that could not be written (the
    file keeps the last one), or a result that went to a rescue copy instead of its
    path (the message says where).

    Examples
    --------
    >>> import warnings
    >>> from osmofilm.io.results import WriteWarning
    >>> issubclass(WriteWarning, UserWarning)
    True
    """


def written_by(attrs) -> str:
    """'written by osmofilm <its version>; this is osmofilm <ours>', for messages about
    a file's contents (``attrs``: its global attributes).

    Examples
    --------
    >>> from osmofilm.io.results import written_by
    >>> written_by({"osmofilm_version": "0.2.0"})  # doctest: +ELLIPSIS
    'written by osmofilm 0.2.0; this is osmofilm ...'
    """
    return (
        f"written by osmofilm {attrs.get('osmofilm_version', 'unknown')}; "
        f"this is osmofilm {__version__}"
    )


def save_or_rescue(ds: xr.Dataset, path, fields="default") -> tuple[Path, str | None]:
    """:func:`save`, and where that fails, the same file under a fallback name.

    The fallback is ``osmofilm-rescued-<name>`` in the working directory or, if that
    cannot be written either, in the system's temporary folder: a result is never
    lost to a full disk or a folder that went away during the run.  Every failure of
    the write counts (:class:`WriteError`: an OSError such as ENOSPC, or what the
    netCDF library raises instead, e.g. ``RuntimeError: NetCDF: HDF error``).

    Parameters
    ----------
    ds : xarray.Dataset
        What to write.
    path : path
        The intended file.
    fields : 'default', 'all' or list of str
        As for :func:`save`.

    Returns
    -------
    (pathlib.Path, str or None)
        The file written, and None or the reason the intended path failed.

    Raises
    ------
    WriteError
        Neither the intended path nor a fallback could be written (the message
        names every place tried).
    ValueError, TypeError
        ``ds`` or ``fields`` is invalid (as for :func:`save`; nothing is written).

    Examples
    --------
    >>> import xarray as xr
    >>> from osmofilm.io.results import save_or_rescue
    >>> written, why = save_or_rescue(xr.Dataset({"a": ("n", [1.0, 2.0])}), "ok.nc")
    >>> written.name, why
    ('ok.nc', None)
    >>> written, why = save_or_rescue(xr.Dataset({"a": ("n", [1.0])}), "/proc/x/run.nc")
    >>> written.name, why is not None
    ('osmofilm-rescued-run.nc', True)
    """
    try:
        return save(ds, path, fields=fields), None
    except WriteError as exc:
        reason = exc.reason
    except OSError as exc:  # e.g. the folder cannot be created
        reason = f"{type(exc).__name__}: {exc}"
    name = f"osmofilm-rescued-{Path(path).name}"
    tried = []
    for folder in (Path.cwd(), Path(tempfile.gettempdir())):
        try:
            return save(ds, folder / name, fields=fields), reason
        except OSError as exc:
            tried.append(f"{folder / name} ({getattr(exc, 'reason', exc)})")
    raise WriteError(path, OSError(f"{reason}; nor a rescue copy: {'; '.join(tried)}")) from None


#: Temporary files of :func:`save` are named ``.<name>.<host>-<pid>.<random>.tmp``, so
#: that a leftover of a killed writer can be told from a write in progress.
_TMP = re.compile(r"^\.(?P<name>.+?)\.(?:(?P<host>[^.]*)-(?P<pid>\d+)\.)?[^.]+\.(?:tmp|probe)$")
#: A temporary file without a live writer on this host is removed once it is this old
#: (seconds); one of another host (a shared file system) or of an earlier version, whose
#: writer cannot be asked, after a day.
_FOREIGN_TMP_AGE = 86400.0


def _host() -> str:
    return socket.gethostname().replace(".", "_").replace("-", "_") or "host"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. EPERM: it exists
        return True
    return True


def remove_leftovers(folder, name: str | None = None) -> list[Path]:
    """Remove the temporary files that killed writers left in ``folder``.

    :func:`save` writes ``.<name>.<host>-<pid>.<random>.tmp`` and renames it over the
    target; a process killed during the write (SIGKILL, a power cut) leaves that
    hidden file behind.  A leftover is removed when its writer is a process of this
    host that no longer runs; one of another host, or from an earlier osmofilm version
    (no host and pid in the name), when it is older than a day.  :func:`save` calls this
    for its target and a sweep for its store.

    Parameters
    ----------
    folder : path
        The folder to clean.
    name : str, optional
        Only the leftovers of this target file (default: of any file).

    Returns
    -------
    list of pathlib.Path
        The files removed.

    Examples
    --------
    >>> import os
    >>> from pathlib import Path
    >>> from osmofilm.io.results import remove_leftovers
    >>> Path(".run.nc.otherhost-4242.k2j4abcd.tmp").touch()  # another host's write
    >>> Path(".run.nc.k2j4abce.tmp").touch()  # an earlier version's, from 1970:
    >>> os.utime(".run.nc.k2j4abce.tmp", (0, 0))
    >>> [p.name for p in remove_leftovers(".", "run.nc")]
    ['.run.nc.k2j4abce.tmp']
    """
    folder = Path(folder)
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    host, now = _host(), time.time()
    for entry in entries:
        match = _TMP.match(entry.name)
        if match is None or (name is not None and match["name"] != name):
            continue
        try:
            if match["pid"] is not None and match["host"] == host:
                stale = int(match["pid"]) != os.getpid() and not _alive(int(match["pid"]))
            else:
                stale = now - entry.stat().st_mtime > _FOREIGN_TMP_AGE
            if stale:
                os.unlink(entry.path)
                removed.append(Path(entry.path))
        except OSError:  # gone meanwhile, or not ours to remove
            continue
    return removed


def _write(ds: xr.Dataset, path: Path, folder: Path) -> None:
    """Write ``ds`` to a temporary file in ``folder``, fsync it and rename it to ``path``;
    every failure of the write is a :class:`WriteError` (the temporary file removed)."""
    remove_leftovers(folder, path.name)
    try:
        fd, tmp = tempfile.mkstemp(
            prefix=f".{path.name}.{_host()}-{os.getpid()}.", suffix=".tmp", dir=folder
        )
    except OSError as exc:
        raise WriteError(path, exc) from exc
    os.close(fd)
    try:
        # Lossless zlib compression: profiles are smooth and the adsorption layer is flat.
        encoding = {
            name: {"zlib": True, "complevel": 4, "shuffle": True}
            for name, var in ds.data_vars.items()
            if var.dtype.kind == "f"
        }
        # CF: coordinate variables carry no _FillValue (xarray adds NaN by default).
        for name in ds.coords:
            encoding[name] = {"_FillValue": None}
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        # mkstemp makes the file private (0600); give it the usual permissions.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            if os.path.exists(tmp):
                os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, Exception) and not isinstance(exc, (TypeError, ValueError)):
            # a full disk is ENOSPC, or whatever netCDF/HDF5 make of it (RuntimeError)
            raise WriteError(path, exc) from exc
        raise


def load(path, derived: bool = False) -> xr.Dataset:
    """Read an osmofilm result written by :func:`~osmofilm.io.results.save` (fully into memory).

    Returns exactly what the file holds (see the module docstring for what
    :func:`save` stores); nothing is recomputed unless ``derived=True``, which
    adds the profiles left out at saving (:func:`derive`).

    Parameters
    ----------
    path : path
        A netCDF file written by :func:`save` (a run, a sweep, a scenario).
    derived : bool
        Add ``chemical_potential``, ``osmotic_flux`` and ``growth`` if the file
        left them out (simulation results only).

    Returns
    -------
    xarray.Dataset
        For a run: dims (time, x) with the stored profiles (default ``h``,
        ``psi``, ``xi``, ``phi``, ``pressure``), the integrals and observables
        over (time,), the run record and the ``checkpoint_*`` state; variables
        in model scales carry ``units = "1"`` and a ``scale`` attribute.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    ValueError
        The file is not a readable netCDF file, or not osmofilm output.

    Examples
    --------
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> path = osmofilm.save(ds, "run.nc")
    >>> stored = osmofilm.load(path)
    >>> stored.h.dims, stored.sizes["time"] == ds.sizes["time"]
    (('time', 'x'), True)
    >>> bool((stored.h == ds.h).all())  # the round trip is exact
    True
    >>> "growth" in stored, "growth" in osmofilm.load(path, derived=True)
    (False, True)
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such file: {path}")
    try:
        # Times stay numbers: the SI time of files before 0.3 is "s since" a placeholder date.
        ds = xr.load_dataset(path, engine="netcdf4", decode_times=False, decode_timedelta=False)
    except Exception as exc:  # netCDF4 raises OSError/RuntimeError with opaque codes
        raise ValueError(
            f"{path} is not a readable netCDF file (truncated or corrupted?): {exc}"
        ) from None
    if "osmofilm_version" not in ds.attrs:
        raise ValueError(
            f"{path} is a netCDF file but not osmofilm output (no 'osmofilm_version' attribute)"
        )
    ds = _memory_bookkeeping(_memory_labels(_memory_time_dim(ds)))
    return derive(ds) if derived else ds


def derive(ds: xr.Dataset) -> xr.Dataset:
    """A copy of a simulation result with the profiles :func:`save` leaves out by
    default (``chemical_potential``, ``osmotic_flux``, ``growth``, and ``phi``)
    computed from the stored ``h``, ``psi`` and ``pressure`` by pointwise identities
    of the model (no derivatives).  ``osmotic_flux`` and ``growth`` come out as
    the run computed them; ``chemical_potential`` is the DAE's algebraic unknown,
    which satisfies its identity to the integration tolerance ``atol_potentials``,
    so the derived one differs from the run's by at most about that on the
    computational grid.  Where the output grid is not the computational one (a
    moving or regridded mesh), the run's profiles were interpolated onto it
    and the identity holds only to the interpolation error (relative 1e-3 in
    the tests).

    Parameters
    ----------
    ds : xarray.Dataset
        A dimensionless simulation result (``h`` over (time, x)), e.g. from
        :func:`load`.

    Returns
    -------
    xarray.Dataset
        A copy with the missing profiles over (time, x): ``phi`` (1),
        ``chemical_potential`` (gamma_h h_a / L^2), ``osmotic_flux`` (needs
        ``pressure``) and ``growth`` (h_a / T), each with a ``comment``
        attribute naming this function.

    Raises
    ------
    ValueError
        ``ds`` is not a simulation result, or is an SI copy (:func:`to_si`).

    Examples
    --------
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> stored = osmofilm.load(osmofilm.save(ds, "run.nc"))
    >>> full = osmofilm.io.results.derive(stored)
    >>> full.osmotic_flux.dims, full.growth.attrs["scale"]
    (('time', 'x'), 'h_a/T (film height per time)')
    >>> float(abs(full.growth - ds.growth).max()) < 1e-12  # as the run computed it
    True
    """
    if not _is_run(ds):
        raise ValueError("derive needs a simulation result (variable h over time and x)")
    if ds.attrs.get("osmofilm_units") == "SI":
        raise ValueError("derive needs the dimensionless result, not an SI copy (to_si)")
    params = parameters_of(ds)
    model = str(ds.attrs.get("model", DEFAULT_MODEL))
    out = ds.copy()
    h, psi = out["h"].values, out["psi"].values
    phi = out["phi"].values if "phi" in out else psi / h
    made = {}
    if "phi" not in out:
        made["phi"] = phi
    if "chemical_potential" not in out:
        made["chemical_potential"] = physics.biomass_potential(phi, params.wetting_parameter, model)
    if "osmotic_flux" not in out and "pressure" in out:
        made["osmotic_flux"] = physics.osmotic_flux(out["pressure"].values, phi, params, model)
    if "growth" not in out:
        made["growth"] = physics.growth_flux(h, psi, params, model)
    extra = model_profiles(model)
    sources = [n for n in model_source_names(model) if n in extra and n not in out]
    if sources:
        given = {k: out[k].values for k in extra if k in out}
        pots = {k: out[k].values for k in ("pressure", *given) if k in out}
        rates = physics.source_rates(
            {"h": h, "psi": psi, "xi": out["xi"].values, **given}, params, model, pots
        )
        made.update({n: rates[n] for n in sources})
    for name, values in made.items():
        long_name, units = FIELD_META[name] if name in FIELD_META else extra[name]
        out[name] = (
            ("time", "x"),
            np.asarray(values, dtype=float),
            {
                "long_name": long_name,
                **cf_units(units),
                "comment": "computed from the stored fields by osmofilm.io.results.derive",
            },
        )
    return out


#: The SI ``time`` coordinate: elapsed seconds since the start of the run, which plain
#: xarray reads as floats (no CF time coordinate: the model has no calendar).
_SI_TIME_ATTRS = {
    "long_name": "time since the start of the run",
    "units": "s",
}


def to_si(ds: xr.Dataset, scales: Scales | None = None) -> xr.Dataset:
    """A copy of ``ds`` (a result, its observables, a sweep, ...) in SI units.

    Every variable and coordinate measured in a model scale (``scale`` attribute, or the
    model units of an in-memory Dataset) is multiplied by that scale from ``scales``
    (default :class:`osmofilm.Scales <osmofilm.model.parameters.Scales>`, the paper's
    calibration): heights by H = h_a, lengths by L, times by T, pressures by
    gamma_h h_a / L^2, fluxes and speeds accordingly; its ``units`` become UDUNITS
    strings ("m", "s", "Pa", "m s-1", ...).  The ``time`` coordinate is the time
    elapsed since the start of the run in ``s`` (floats, no calendar: a file names
    its dimension ``t``, which plain xarray reads as numbers, not dates).
    Dimensionless quantities (phi, softness, ...) and the ``param_*`` attributes are
    unchanged.  The copy has no ``checkpoint_*`` state (it is
    for reading, not for :func:`osmofilm.resume <osmofilm.run.driver.resume>`) and carries
    ``osmofilm_units = "SI"`` and the scales used (``si_scale_*`` attributes).

    Parameters
    ----------
    ds : xarray.Dataset
        Dimensionless osmofilm output (in memory or loaded from a file).
    scales : osmofilm.model.parameters.Scales, optional
        The model scales in SI units (default ``Scales()``).

    Returns
    -------
    xarray.Dataset
        Same dims and variables (without ``checkpoint_*``); converted variables
        carry ``units`` (UDUNITS) and ``model_scale`` instead of ``scale``.

    Raises
    ------
    ValueError
        ``ds`` is already in SI units, ``scales`` is not a Scales, or a variable's
        units are written in the model's symbols but name no key of
        :data:`MODEL_SCALES` (see :func:`model_scale_key`).
    TypeError
        ``ds`` is not a Dataset.

    Examples
    --------
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> si = osmofilm.to_si(ds)
    >>> si.x.attrs["units"], si.pressure.attrs["units"], si.regrid_time.attrs["units"]
    ('m', 'Pa', 's')
    >>> si.time.attrs["units"], si.time.attrs["long_name"]
    ('s', 'time since the start of the run')
    >>> scales = osmofilm.Scales()
    >>> abs(float(si.x[-1]) - 300 * scales.length) < 1e-15
    True
    >>> abs(float(si.h[0, 0]) - float(ds.h[0, 0]) * scales.height) < 1e-15
    True
    >>> si.attrs["osmofilm_units"], "checkpoint_h" in si
    ('SI', False)
    """
    scales = Scales() if scales is None else scales
    if not isinstance(scales, Scales):
        raise ValueError(f"scales must be an osmofilm.Scales, got {type(scales).__name__}")
    if not isinstance(ds, xr.Dataset):
        raise TypeError(f"to_si expects an xarray.Dataset, got {type(ds).__name__}")
    if ds.attrs.get("osmofilm_units") == "SI":
        raise ValueError("dataset is already in SI units")
    state = [n for n in ds.variables if str(n).startswith("checkpoint_")]
    out = ds.drop_vars(state)
    for name in list(out.variables):
        var = out.variables[name]
        try:
            key = _scale_key(var.attrs)
        except ValueError as err:
            raise ValueError(f"to_si: variable {name!r}: {err}") from None
        if key is None:
            continue
        _, factor, si_units = MODEL_SCALES[key]
        attrs = {k: v for k, v in var.attrs.items() if k not in ("scale", "si_factor", "si_units")}
        attrs.update(units=si_units, model_scale=MODEL_SCALES[key][0])
        if name == "time" and key == "T" and var.dims == ("time",):
            attrs.update(_SI_TIME_ATTRS)
        new = var.astype(float) * factor(scales)
        new.attrs = attrs
        if name in out.coords:
            out = out.assign_coords({name: new})
        else:
            out[name] = new
    out.attrs = {
        k: v
        for k, v in out.attrs.items()
        if not k.startswith("checkpoint_") and k != "si_scales_note"
    }
    out.attrs.update(
        osmofilm_units="SI",
        units_note="SI units (osmofilm.to_si); param_* attributes stay "
        "dimensionless; 'model_scale' names each variable's model scale",
        si_scale_length_m=scales.length,
        si_scale_time_s=scales.time,
        si_scale_height_m=scales.height,
        si_scale_pressure_Pa=scales.pressure,
        si_scale_surface_tension_N_per_m=scales.surface_tension,
    )
    return out
