"""What a run has produced so far: output samples, per-time integrals, mesh events.

:class:`History` collects the samples the driver records at output times (each on
the grid the solver used then), the integrals taken on that grid, the tracked
front, band centres and regrid events, and turns them into the result Dataset
(:func:`osmofilm.results.build_dataset`): profiles on one output grid, every
integral as computed on the computational grid.  It can be rebuilt from a result
Dataset, so that a resumed run returns the whole history.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from . import physics
from .front import front_position
from .grid import Grid, refined_grid
from .parameters import Parameters
from .results import build_dataset, netcdf_attrs

__all__ = ["History", "PROFILE_FIELDS", "SCALAR_NAMES"]

#: Profiles kept at every output time (``exchange`` only when tracked).
PROFILE_FIELDS = ("h", "psi", "xi", "pressure", "chemical_potential", "exchange")
#: Integrals kept at every output time.
SCALAR_NAMES = ("free_energy", "grand_potential", "volume", "biomass", "exchanged_volume")


class History:
    """Samples of one run (possibly continued from a checkpoint)."""

    def __init__(self, params: Parameters, track_exchange: bool):
        self.params, self.track_exchange = params, track_exchange
        self.samples: list[tuple[float, Grid, dict]] = []
        self.fronts: list[float] = []
        self.scalars: dict[str, list] = {k: [] for k in SCALAR_NAMES}
        self.regrids: list[tuple[float, float, float, int]] = []
        self.centres: list[float] = []

    @property
    def times(self) -> list[float]:
        return [s[0] for s in self.samples]

    @property
    def last_time(self) -> float:
        return self.samples[-1][0] if self.samples else -np.inf

    def record(self, t: float, grid: Grid, fields: dict, centre: float | None) -> None:
        """Keep ``fields`` (physical node values on ``grid``) as the output at time ``t``."""
        h, psi, xi = fields["h"], fields["psi"], fields["xi"]
        self.samples.append((float(t), grid, fields))
        self.fronts.append(front_position(grid.nodes, h))
        if centre is not None and (not self.centres or self.centres[-1] != centre):
            self.centres.append(float(centre))
        sc, params = self.scalars, self.params
        sc["free_energy"].append(physics.free_energy(grid, h, psi, xi, params))
        sc["grand_potential"].append(physics.grand_potential(grid, h, psi, xi, params))
        sc["volume"].append(grid.integrate(h))
        sc["biomass"].append(grid.integrate(psi))
        if self.track_exchange:
            sc["exchanged_volume"].append(grid.integrate(fields["exchange"]))

    def add_centre(self, centre: float) -> None:
        if not self.centres or self.centres[-1] != centre:
            self.centres.append(float(centre))

    def add_regrid(self, t: float, old_centre: float, new_centre: float, nodes: int) -> None:
        self.regrids.append((float(t), float(old_centre), float(new_centre), int(nodes)))

    # -- the Dataset -----------------------------------------------------------------
    def to_dataset(self, attrs: dict, times_requested, band_layout: dict | None) -> xr.Dataset:
        """The result Dataset; ``band_layout`` (fine_spacing, band, max_spacing, growth)
        builds the output grid when the samples lie on different grids."""
        grids = [s[1] for s in self.samples]
        same = all(g is grids[0] or np.array_equal(g.nodes, grids[0].nodes) for g in grids)
        if same:
            out_grid = grids[0]
        else:
            out_grid = refined_grid(grids[0].length, centres=sorted(set(self.centres)),
                                    **band_layout)
            if grids[0].geometry != "planar":
                out_grid = out_grid.with_geometry(grids[0].geometry)
        fields = {}
        for name in self.samples[0][2]:
            fields[name] = np.stack([v[name] if same else np.interp(out_grid.nodes, g.nodes, v[name])
                                     for _, g, v in self.samples])
        scalars = {k: np.array(v) for k, v in self.scalars.items() if v}
        attrs = dict(attrs, run={**attrs.get("run", {}), "centres": np.array(self.centres)})
        ds = build_dataset(out_grid, np.array(self.times), fields, self.params, attrs,
                           scalars=scalars)
        if not same:
            ds.attrs["output_grid_note"] = (
                "profiles linearly interpolated onto one grid fine around every band position "
                "used; integrals computed on the computational grids")
            ds.attrs.update(netcdf_attrs(out_grid.settings, prefix="output_grid_"))
        ds["tracked_front"] = ("time", np.array(self.fronts, dtype=float),
                               {"long_name": "front position found on the computational grid "
                                             "during the run", "units": "L"})
        ev = np.array(self.regrids, dtype=float).reshape(-1, 4)
        ds["regrid_time"] = ("regrid", ev[:, 0], {"long_name": "time of regrid", "units": "T"})
        ds["regrid_old_centre"] = ("regrid", ev[:, 1],
                                   {"long_name": "band centre before", "units": "L"})
        ds["regrid_new_centre"] = ("regrid", ev[:, 2],
                                   {"long_name": "band centre after", "units": "L"})
        ds["regrid_nodes"] = ("regrid", ev[:, 3].astype(np.int32),
                              {"long_name": "nodes of the new grid", "units": "1"})
        ds["requested_time"] = ("requested_time", np.asarray(times_requested, dtype=float),
                                {"long_name": "output times requested", "units": "T"})
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, params: Parameters, track_exchange: bool) -> "History":
        """The history stored in a result Dataset (profiles on its output grid)."""
        history = cls(params, track_exchange)
        grid = Grid(ds["x"].values, settings={"kind": "output"},
                    geometry=str(ds.attrs.get("grid_geometry", "planar")))
        names = [n for n in PROFILE_FIELDS if n in ds]
        for k, t in enumerate(ds["time"].values):
            history.samples.append((float(t), grid, {n: ds[n].values[k] for n in names}))
        history.fronts = list(ds["tracked_front"].values)
        for name in SCALAR_NAMES:
            if name in ds:
                history.scalars[name] = list(ds[name].values)
        history.regrids = [tuple(row) for row in np.stack(
            [ds[f"regrid_{k}"].values for k in ("time", "old_centre", "new_centre", "nodes")],
            axis=1)]
        history.centres = list(np.atleast_1d(ds.attrs["run_centres"]))
        return history
