"""Result Datasets: construction from solver output, and netCDF save/load.

A result is an :class:`xarray.Dataset` with dims ``time`` and ``x``; every
variable carries ``units`` and ``long_name``; global attributes hold every
parameter (``param_<name>``), the grid and solver settings (``grid_*``,
``solver_*``), the osmofilm version and ``Conventions``.  Attributes are kept
to netCDF-native types (str, float, int, 1-D arrays) so that a save/load round
trip is exact.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__, physics
from .grid import Grid
from .parameters import Parameters

__all__ = ["build_dataset", "save", "load", "parameters_of", "netcdf_attrs"]

CONVENTIONS = "CF-1.8"

FIELD_META = {
    "h": ("film height", "h_a"),
    "psi": ("effective biomass height", "h_a"),
    "xi": ("substrate displacement", "h_a"),
    "phi": ("biomass volume fraction", "1"),
    "pressure": ("film pressure p = f_w'(h) - (h+xi)_xx", "gamma_h h_a / L^2"),
    "chemical_potential": ("biomass chemical potential mu_Psi = ln(phi/(1-phi))/Wm",
                           "gamma_h h_a / L^2"),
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


def netcdf_attrs(values: dict, prefix: str = "") -> dict:
    """Flatten ``values`` into netCDF-native attributes (bool -> int, lists -> arrays)."""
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


def build_dataset(grid: Grid, times: np.ndarray, fields: dict[str, np.ndarray],
                  params: Parameters, attrs: dict | None = None,
                  scalars: dict[str, np.ndarray] | None = None) -> xr.Dataset:
    """Assemble a result Dataset.

    Parameters
    ----------
    grid : Grid
        The nodes, used as the ``x`` coordinate.
    times : ndarray, shape (T,)
    fields : dict
        ``h``, ``psi``, ``xi``, ``pressure``, ``chemical_potential`` (and optionally
        ``exchange``), each of shape (T, N).
    params : Parameters
    attrs : dict
        Extra global attributes (grid, solver settings and statistics, status).
    scalars : dict, optional
        Per-time integrals (volume, biomass, free_energy, grand_potential,
        exchanged_volume) computed elsewhere (on the computational grids); by
        default they are computed from ``fields`` on ``grid``.
    """
    times = np.asarray(times, dtype=float)
    h, psi, xi = (np.asarray(fields[k], dtype=float) for k in ("h", "psi", "xi"))
    p = np.asarray(fields["pressure"], dtype=float)
    phi = psi / h
    data = {
        "h": h, "psi": psi, "xi": xi, "phi": phi, "pressure": p,
        "chemical_potential": np.asarray(fields["chemical_potential"], dtype=float),
        "osmotic_flux": physics.osmotic_flux(p, phi, params),
        "growth": physics.growth_flux(h, psi, params),
    }
    if "exchange" in fields:
        data["exchange"] = np.asarray(fields["exchange"], dtype=float)
    ds = xr.Dataset(coords={
        "time": ("time", times, {"units": "T", "long_name": "time", "standard_name": "time",
                                 "axis": "T"}),
        "x": ("x", np.asarray(grid.nodes, dtype=float),
              {"units": "L", "long_name": "distance from the drop centre (mirror end at 0)",
               "axis": "X"}),
    })
    for name, values in data.items():
        long_name, units = FIELD_META[name]
        ds[name] = (("time", "x"), values, {"long_name": long_name, "units": units})
    if scalars is None:
        scalars = {
            "free_energy": physics.free_energy(grid, h, psi, xi, params),
            "grand_potential": physics.grand_potential(grid, h, psi, xi, params),
            "volume": grid.integrate(h),
            "biomass": grid.integrate(psi),
        }
        if "exchange" in data:
            scalars["exchanged_volume"] = grid.integrate(data["exchange"])
    for name, values in scalars.items():
        long_name, units = SCALAR_META[name]
        ds[name] = ("time", np.asarray(values, dtype=float),
                    {"long_name": long_name, "units": units})
    ds.attrs.update({
        "title": "osmofilm simulation of a biofilm on an osmotically active soft substrate",
        "Conventions": CONVENTIONS,
        "source": f"osmofilm {__version__}",
        "osmofilm_version": __version__,
        "references": "A. Pietz, K. John, U. Thiele, The role of substrate mechanics in "
                      "osmotic biofilm spreading",
        "units_note": "dimensionless: heights in h_a, lengths in L = sqrt(gamma_h/A) h_a^2, "
                      "times in T = 3 eta_0 gamma_h h_a^5 / A^2",
    })
    ds.attrs.update(netcdf_attrs(params.as_dict(), prefix="param_"))
    ds.attrs.update(netcdf_attrs(attrs or {}))
    return ds


def parameters_of(ds: xr.Dataset) -> Parameters:
    """The :class:`Parameters` stored in a result's attributes."""
    values = {}
    for name in Parameters.names():
        key = f"param_{name}"
        if key not in ds.attrs:
            raise ValueError(f"dataset lacks attribute {key!r}: not an osmofilm result")
        values[name] = float(ds.attrs[key])
    return Parameters(**values)


def save(ds: xr.Dataset, path) -> Path:
    """Write ``ds`` to netCDF4 at ``path`` atomically; returns the path.

    The file is written to a temporary file in the same folder, flushed to disk
    and then renamed over ``path``, so a crash leaves either the old or the new
    file, never a truncated one.
    """
    path = Path(path)
    if not isinstance(ds, xr.Dataset):
        raise TypeError(f"save expects an xarray.Dataset, got {type(ds).__name__}")
    folder = path.parent if str(path.parent) else Path(".")
    folder.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    os.close(fd)
    try:
        # Lossless zlib compression: profiles are smooth and the adsorption layer is flat.
        encoding = {name: {"zlib": True, "complevel": 4, "shuffle": True}
                    for name, var in ds.data_vars.items() if var.dtype.kind == "f"}
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        # mkstemp makes the file private (0600); give it the usual permissions.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def load(path) -> xr.Dataset:
    """Read an osmofilm result written by :func:`save` (fully into memory).

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    ValueError
        The file is not a readable netCDF file, or not osmofilm output.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such file: {path}")
    try:
        ds = xr.load_dataset(path, engine="netcdf4")
    except Exception as exc:  # netCDF4 raises OSError/RuntimeError with opaque codes
        raise ValueError(f"{path} is not a readable netCDF file (truncated or corrupted?): "
                         f"{exc}") from None
    if "osmofilm_version" not in ds.attrs:
        raise ValueError(f"{path} is a netCDF file but not osmofilm output "
                         f"(no 'osmofilm_version' attribute)")
    return ds
