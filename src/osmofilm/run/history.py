"""What a run has produced so far: output samples, per-time integrals, mesh events.

:class:`History` collects the samples the driver records at output times (each on
the grid the solver used then), the integrals taken on that grid, the tracked
front, band centres and regrid events, and turns them into the result Dataset
(:func:`osmofilm.io.results.build_dataset`): profiles on one output grid, every
integral as computed on the computational grid.  It can be rebuilt from a result
Dataset, so that a resumed run returns the whole history.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..io.results import build_dataset, cf_units, model_amounts, model_state_names, netcdf_attrs
from ..model import physics
from ..model.grid import Grid, refined_grid
from ..model.parameters import Parameters
from ..model.spec import DEFAULT_MODEL
from ..run.front import front_position

__all__ = ["History", "PROFILE_FIELDS", "SCALAR_NAMES"]

#: Profiles kept at every output time (``exchange`` only when tracked).
PROFILE_FIELDS = ("h", "psi", "xi", "pressure", "chemical_potential", "exchange")
#: Integrals kept at every output time.
SCALAR_NAMES = ("free_energy", "grand_potential", "volume", "biomass", "exchanged_volume")


class History:
    """Samples of one run (possibly continued from a checkpoint).

    The driver calls :meth:`record` at every output time (and :meth:`add_centre`,
    :meth:`add_regrid` when the band moves); :meth:`to_dataset` turns the
    samples into the result Dataset and :meth:`from_dataset` rebuilds a history
    from one.

    Parameters
    ----------
    params : Parameters
        Model parameters of the run (for the energies and the Dataset).
    track_exchange : bool
        Whether the samples carry the exchange ``e`` (then ``exchanged_volume``
        is integrated too).

    Attributes
    ----------
    params, track_exchange :
        As given.
    samples : list of (float, Grid, dict)
        Per output time: the time (units of T), the grid the solver used and the
        node fields on it (``h``, ``psi``, ``xi``, ``pressure``,
        ``chemical_potential``, and ``exchange``; each shape (N,) of that grid).
    fronts : list of float
        Front position at each sample (units of L; NaN without a film).
    scalars : dict of str to list of float
        The integrals of :data:`SCALAR_NAMES` at each sample, taken on the
        sample's grid (``exchanged_volume`` empty unless ``track_exchange``).
    regrids : list of (float, float, float, int)
        Regrid events: time (units of T), old and new band centre (units of L)
        and node count of the new grid.
    centres : list of float
        The band centres used, in order (units of L).

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.run.history import History
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> dae = FilmDAE(params, grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> fields = dae.fields(0.0, y)
    >>> x = fields.pop("x")  # the nodes; a sample holds the fields only
    >>> history = History(params, track_exchange=False)
    >>> history.record(0.0, grid, fields, centre=50.0)
    >>> history.record(10.0, grid, fields, centre=50.0)  # the same state, for brevity
    >>> history.times, history.last_time, history.centres, round(history.fronts[0], 1)
    ([0.0, 10.0], 10.0, [50.0], 48.9)
    >>> ds = history.to_dataset({"status": "completed"}, [0.0, 10.0], band_layout=None)
    >>> ds.sizes["time"], ds.sizes["x"] == grid.size, ds.sizes["regrid"]
    (2, True, 0)
    >>> bool(np.isclose(float(ds.volume[1]), grid.integrate(fields["h"])))
    True
    >>> History.from_dataset(ds, params, track_exchange=False).times
    [0.0, 10.0]
    """

    def __init__(self, params: Parameters, track_exchange: bool, model: str = DEFAULT_MODEL):
        self.params, self.track_exchange, self.model = params, track_exchange, model
        self.samples: list[tuple[float, Grid, dict]] = []
        self.fronts: list[float] = []
        #: The model's further fields and potentials (beyond the paper's) and the
        #: integrals of its further conserved fields (io.results.model_amounts).
        self._further = model_state_names(model)
        self._amounts = model_amounts(model)
        self.scalars: dict[str, list] = {k: [] for k in SCALAR_NAMES + tuple(self._amounts)}
        self.regrids: list[tuple[float, float, float, int]] = []
        self.centres: list[float] = []

    @property
    def times(self) -> list[float]:
        """The sample times (units of T)."""
        return [s[0] for s in self.samples]

    @property
    def last_time(self) -> float:
        """The last sample time (units of T), -inf before the first sample."""
        return self.samples[-1][0] if self.samples else -np.inf

    def record(self, t: float, grid: Grid, fields: dict, centre: float | None) -> None:
        """Keep ``fields`` (physical node values on ``grid``) as the output at time ``t``."""
        h, psi, xi = fields["h"], fields["psi"], fields["xi"]
        self.samples.append((float(t), grid, fields))
        self.fronts.append(front_position(grid.nodes, h))
        if centre is not None and (not self.centres or self.centres[-1] != centre):
            self.centres.append(float(centre))
        sc, params = self.scalars, self.params
        extra = {k: fields[k] for k in self._further if k in fields}
        model = self.model
        sc["free_energy"].append(physics.free_energy(grid, h, psi, xi, params, model, extra))
        sc["grand_potential"].append(
            physics.grand_potential(grid, h, psi, xi, params, model, extra)
        )
        sc["volume"].append(grid.integrate(h))
        sc["biomass"].append(grid.integrate(psi))
        if self.track_exchange:
            sc["exchanged_volume"].append(grid.integrate(fields["exchange"]))
        for name, (field, _, _) in self._amounts.items():
            sc[name].append(grid.integrate(fields[field]))

    def add_centre(self, centre: float) -> None:
        """Note the band centre ``centre`` (units of L) unless it is the last one noted."""
        if not self.centres or self.centres[-1] != centre:
            self.centres.append(float(centre))

    def add_regrid(self, t: float, old_centre: float, new_centre: float, nodes: int) -> None:
        """Note a regrid at time t (units of T) from ``old_centre`` to ``new_centre``
        (units of L) onto a grid of ``nodes`` nodes."""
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
            out_grid = refined_grid(
                grids[0].length, centres=sorted(set(self.centres)), **band_layout
            )
            if grids[0].geometry != "planar":
                out_grid = out_grid.with_geometry(grids[0].geometry)
        fields = {}
        for name in self.samples[0][2]:
            fields[name] = np.stack(
                [
                    v[name] if same else np.interp(out_grid.nodes, g.nodes, v[name])
                    for _, g, v in self.samples
                ]
            )
        scalars = {k: np.array(v) for k, v in self.scalars.items() if v}
        attrs = dict(attrs, run={**attrs.get("run", {}), "centres": np.array(self.centres)})
        ds = build_dataset(
            out_grid, np.array(self.times), fields, self.params, attrs, scalars=scalars
        )
        if not same:
            ds.attrs["output_grid_note"] = (
                "profiles linearly interpolated onto one grid fine around every band position "
                "used; integrals computed on the computational grids"
            )
            ds.attrs.update(netcdf_attrs(out_grid.settings, prefix="output_grid_"))
        ds["tracked_front"] = (
            "time",
            np.array(self.fronts, dtype=float),
            {
                "long_name": "front position found on the computational grid during the run",
                **cf_units("L"),
            },
        )
        ev = np.array(self.regrids, dtype=float).reshape(-1, 4)
        ds["regrid_time"] = ("regrid", ev[:, 0], {"long_name": "time of regrid", **cf_units("T")})
        ds["regrid_old_centre"] = (
            "regrid",
            ev[:, 1],
            {"long_name": "band centre before", **cf_units("L")},
        )
        ds["regrid_new_centre"] = (
            "regrid",
            ev[:, 2],
            {"long_name": "band centre after", **cf_units("L")},
        )
        ds["regrid_nodes"] = (
            "regrid",
            ev[:, 3].astype(np.int32),
            {"long_name": "nodes of the new grid", "units": "1"},
        )
        ds["requested_time"] = (
            "requested_time",
            np.asarray(times_requested, dtype=float),
            {"long_name": "output times requested", **cf_units("T")},
        )
        return ds

    @classmethod
    def from_dataset(
        cls, ds: xr.Dataset, params: Parameters, track_exchange: bool, model: str = DEFAULT_MODEL
    ) -> "History":
        """The history stored in a result Dataset (profiles on its output grid)."""
        history = cls(params, track_exchange, model)
        grid = Grid(
            ds["x"].values,
            settings={"kind": "output"},
            geometry=str(ds.attrs.get("grid_geometry", "planar")),
        )
        names = [n for n in PROFILE_FIELDS + history._further if n in ds]
        for k, t in enumerate(ds["time"].values):
            history.samples.append((float(t), grid, {n: ds[n].values[k] for n in names}))
        history.fronts = list(ds["tracked_front"].values)
        for name in history.scalars:
            if name in ds:
                history.scalars[name] = list(ds[name].values)
        history.regrids = [
            tuple(row)
            for row in np.stack(
                [ds[f"regrid_{k}"].values for k in ("time", "old_centre", "new_centre", "nodes")],
                axis=1,
            )
        ]
        history.centres = list(np.atleast_1d(ds.attrs["run_centres"]))
        return history
