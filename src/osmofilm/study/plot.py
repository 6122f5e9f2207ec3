"""Figures from result files: a single run, a sweep or a scenario dataset (needs the 'plot' extra).

:func:`plot_file` draws the figure that fits a file: a scenario dataset (its
``scenario`` attribute: fig2, fig3, fig4, figS3, fig5, fig6) with that scenario's
drawing (:mod:`osmofilm.study.figures`), a sweep (``swept`` attribute) as speed
over the swept axes, a run with profiles as profiles and observables, and an
observables-only file (e.g. ``data/convergence/*.nc``) as its time series.

Nothing here chooses a matplotlib backend: a notebook keeps its own, and a
script without a display chooses one before drawing, as the command line does
(``matplotlib.use("Agg")``).
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from ..io.results import load
from .figures.run import draw_run, draw_series
from .figures.style import pyplot
from .figures.sweep import draw_sweep
from .scenarios import SCENARIOS

__all__ = ["plot_file", "plot_dataset"]


def plot_file(path, output=None, si: bool = False) -> Path:
    """Draw the figure for an osmofilm netCDF file; returns the PNG path (default: beside it).

    The figure is the one :func:`plot_dataset` draws for the file's contents
    (run, observables, sweep or scenario), saved at 110 dpi.

    Parameters
    ----------
    path : path
        A file written by :func:`osmofilm.save <osmofilm.io.results.save>`,
        :func:`osmofilm.sweep <osmofilm.study.sweeps.driver.sweep>` or
        :func:`osmofilm.study.scenarios.run_scenario`.
    output : path, optional
        The PNG to write (default: ``path`` with the suffix ``.png``); missing
        folders are created.
    si : bool
        Axes in SI units (runs and time series only; see :func:`plot_dataset`).

    Returns
    -------
    pathlib.Path
        The PNG written.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.plot import plot_file
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> png = plot_file(osmofilm.save(ds, "run.nc"))
    >>> png.name, png.stat().st_size > 10_000  # beside the file
    ('run.png', True)
    """

    path = Path(path)
    ds = load(path)
    output = Path(output) if output is not None else path.with_suffix(".png")
    fig = plot_dataset(ds, si=si)
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110, bbox_inches="tight")
    pyplot().close(fig)
    return output


def plot_dataset(ds: xr.Dataset, si: bool = False):
    """A matplotlib Figure for a run result, a sweep or a scenario dataset.

    Which figure is decided by the dataset: a ``scenario`` attribute (fig2,
    fig3, fig4, figS3, fig5, fig6) gives that scenario's drawing
    (``SCENARIOS[name].draw``), a ``swept`` attribute
    :func:`~osmofilm.study.figures.sweep.draw_sweep`, observables without an
    ``x`` dim :func:`~osmofilm.study.figures.run.draw_series`, and a run with
    profiles over (time, x) :func:`~osmofilm.study.figures.run.draw_run`.  Axes
    are labelled in the model's scales (x / L, t / T, heights / h_a, ...).

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` (or
        :func:`osmofilm.load <osmofilm.io.results.load>`), of
        :func:`osmofilm.observables <osmofilm.study.analysis.observables>`,
        :func:`osmofilm.sweep <osmofilm.study.sweeps.driver.sweep>` or
        :func:`osmofilm.study.scenarios.run_scenario`.
    si : bool
        Axes of a run or a time series in SI units with the default calibration
        (:func:`~osmofilm.study.figures.run.axis_units`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not shown, not saved; close it when done).

    Raises
    ------
    ValueError
        ``si`` for a sweep or a scenario (their figures compare dimensionless
        parameters; fig6 draws its SI speeds itself).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from osmofilm.study.plot import plot_dataset
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> fig = plot_dataset(ds)
    >>> len(fig.axes), fig.axes[1].get_title()
    (6, 'biomass Psi')
    >>> plt.close(fig)

    A scenario's dataset gets its figure (here from made-up sweep points):

    >>> from osmofilm.study.figures import fig4
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> data = fig4.build(True, "store", run_sweep=synthetic_sweep, cases=None)
    >>> fig = plot_dataset(data.assign_attrs(scenario="fig4"))
    >>> fig.axes[6].get_title()
    '(g) phase diagram: colour = v where spreading'
    >>> plt.close(fig)
    """
    scenario = ds.attrs.get("scenario")
    if si and (scenario or "swept" in ds.attrs):
        raise ValueError("SI axes are drawn for runs and time series, not for sweeps or scenarios")
    if scenario:
        return stamp(SCENARIOS[scenario].draw(ds), ds)
    if "swept" in ds.attrs:
        return draw_sweep(ds)
    if "x" not in ds.dims and "front_position" in ds:
        return draw_series(ds, si=si)
    return draw_run(ds, si=si)


def stamp(fig, ds):
    """Write what made a scenario's figure under its bottom edge: the scenario, quick
    or full, its domain choice (if it has one), its runs' numerics (t_end, mesh,
    tolerances) and the osmofilm version (from the dataset's attributes; returns
    ``fig``).

    The line hangs below the figure's area, so that it covers no axis label; a figure
    saved with ``bbox_inches="tight"`` (as :func:`plot_file` saves it) includes it.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from osmofilm.study.plot import stamp
    >>> fig = stamp(plt.figure(), xr.Dataset(attrs={"scenario": "fig4", "resolution": "full",
    ...     "numerics": "t_end 1e+09", "osmofilm_version": "0.3"}))
    >>> fig.texts[-1].get_text()
    'fig4 (full): t_end 1e+09; osmofilm 0.3'
    >>> fig = stamp(plt.figure(), xr.Dataset(attrs={"scenario": "fig3", "resolution": "quick",
    ...     "domain": "centred-2000"}))
    >>> fig.texts[-1].get_text()
    'fig3 (quick, domain centred-2000); osmofilm ?'
    >>> plt.close("all")
    """
    a = ds.attrs
    # Older scenario files predate the domain choice and lack it.
    domain = f", domain {a['domain']}" if a.get("domain") else ""
    text = f"{a.get('scenario', '?')} ({a.get('resolution', '?')}{domain})"
    if a.get("numerics"):
        text += f": {a['numerics']}"
    text += f"; osmofilm {a.get('osmofilm_version', '?')}"
    fig.text(0.995, -0.005, text, ha="right", va="top", fontsize=7, color="0.35")
    return fig
