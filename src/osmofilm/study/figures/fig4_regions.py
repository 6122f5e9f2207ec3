"""The (s, g) plane as the model has it: the three boundaries, the fold set, its cusps and bands.

:func:`osmofilm.run.boundaries.phase_boundary` gives, per softness, g_front (the
travelling front stops), g_arrest_max (the largest g of a stable arrested cap),
the default drop's g_c and every fold of the branch of caps.  :func:`build`
computes them on a grid of softnesses refined around the cusps of the fold set
(where two folds are born or merge and the S-shape of the branch appears or
vanishes), locates the cusps as the softnesses where the number of folds
changes, repeats the boundaries between and above the cusps on a domain twice as
long (L = 4000 against the default 2000: there the fold sits at a cap of about
half the domain, so the domain end sets it), and overlays Fig. 4's time-stepped
classes (the sweep it shares with ``fig4``).  :func:`draw` shades the bistable band (g_front <
g < g_arrest_max: a stable cap and an advancing front coexist) and the creeping gap
(g_arrest_max < g < g_front: neither; the film creeps to the domain end).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...run.boundaries import phase_boundary
from ...run.config import Domain
from ..domains import DEFAULT_DOMAIN, domain_attrs, domain_choice
from ..sweeps import sweep
from . import fig4
from .fig4_boundary import side_of_boundary
from .style import G_LABEL, S_LABEL, pyplot, regime_legend, regime_markers

__all__ = ["build", "draw", "region_softness", "check_softness", "cusps"]

NAME = "fig4-regions"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 4 (regions)"
DESCRIPTION = (
    "g_front, g_arrest_max, the default drop's g_c and the fold set with its cusps over "
    "the time-stepped phase diagram, with a domain-length check"
)

#: The domain-length check repeats the boundaries on a domain this many times longer.
LONGER = 2.0


def region_softness(quick: bool) -> np.ndarray:
    """Softnesses of the boundaries: quick 9 values 1e-2 ... 1e6 plus 5 between 1e4 and
    2e5; full 4 per decade 1e-2 ... 1e7 plus 16 per decade between 1.5e4 and 1.5e5 (the
    window of the cusps).

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_regions import region_softness
    >>> [region_softness(q).size for q in (True, False)]
    [14, 54]
    """
    if quick:
        coarse, window = np.logspace(-2, 6, 9), np.geomspace(1.5e4, 1.5e5, 5)
    else:
        coarse, window = np.logspace(-2, 7, 37), np.geomspace(1.5e4, 1.5e5, 17)
    return np.unique(np.round(np.concatenate([coarse, window]), 6))


def check_softness(quick: bool) -> np.ndarray:
    """Softnesses of the domain-length check: between the cusps and above the upper one.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_regions import check_softness
    >>> check_softness(True).tolist(), check_softness(False).tolist()
    ([50000.0], [31622.7766, 50000.0, 100000.0])
    """
    return np.array([5e4]) if quick else np.array([31622.7766, 5e4, 1e5])


def cusps(softness, folds) -> list[tuple[float, float]]:
    """The brackets (s_low, s_high) where the number of folds changes between neighbouring
    softnesses: a cusp of the fold set (two folds born or merged) lies inside each.

    Parameters
    ----------
    softness : array_like, shape (S,)
        Ascending softnesses.
    folds : array_like, shape (S, F)
        The folds' growth rates (NaN-padded), as ``growth_rate_fold``.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_regions import cusps
    >>> nan = float("nan")
    >>> cusps([1e4, 2e4, 3e4, 1e5], [[1, 2, 3], [1, 2, 3], [1, nan, nan], [1, 2, 3]])
    [(20000.0, 30000.0), (30000.0, 100000.0)]
    """
    s = np.asarray(softness, float)
    count = np.count_nonzero(np.isfinite(np.asarray(folds, float)), axis=1)
    return [
        (float(s[i]), float(s[i + 1]))
        for i in range(s.size - 1)
        if count[i] != count[i + 1] and min(count[i], count[i + 1]) >= 1
    ]


def _renamed(found: xr.Dataset, dim: str) -> xr.Dataset:
    names = {"softness": dim, "fold": f"{dim}_fold", "sheet": f"{dim}_sheet"}
    return found.rename({k: v for k, v in names.items() if k in found.dims or k in found})


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
    boundary=phase_boundary,
):
    """The boundaries over :func:`region_softness`, their check on a longer domain at
    :func:`check_softness` and Fig. 4's time-stepped classes.

    Parameters
    ----------
    quick, store, workers, progress, domain, run_sweep :
        As for :func:`osmofilm.study.figures.fig4.build` (the same sweep); ``workers``
        also share the softnesses of the boundaries.
    boundary : callable
        :func:`~osmofilm.run.boundaries.phase_boundary`, or a stand-in with its call
        ``boundary(softness, domain=Domain(...), workers=n)``.

    Returns
    -------
    xarray.Dataset
        Over (softness, growth_rate): Fig. 4's ``regime`` and ``boundary_regime``
        (the side of g_c); over ``region_softness``: ``growth_rate_critical``,
        ``growth_rate_arrest_max``, ``growth_rate_front_stops`` (1/T), ``band``,
        ``status``, and over (``region_softness``, ``region_softness_fold``):
        ``growth_rate_fold``, ``front_fold`` (L), ``fold_type``, ``fold_branch``, and the
        film seed's ``film_seed_front`` (L) and ``film_seed_on_branch``; over ``check_softness``:
        ``check_growth_rate_critical``, ``check_growth_rate_arrest_max``,
        ``check_front_arrest_max`` (L), ``check_growth_rate_front_stops``,
        ``check_growth_rate_first_fold`` and ``check_stable_sheets`` on the chosen domain
        and one twice as long (dimension ``check_domain``: their lengths, L).  Attributes:
        ``cusps`` (the brackets of :func:`cusps`, flattened), ``agree`` / ``disagree``
        (cells decided by time stepping whose class g_c confirms or contradicts),
        ``undecided``, ``in_bistable_band`` (cells between g_front and g_arrest_max),
        ``domain`` and ``domain_description``.

    Examples
    --------
    >>> from osmofilm.study.figures import fig4_regions
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep, synthetic_boundary
    >>> ds = fig4_regions.build(True, "store", run_sweep=synthetic_sweep,
    ...                         boundary=synthetic_boundary)
    >>> ds.growth_rate_fold.dims, ds.check_growth_rate_arrest_max.dims
    (('region_softness', 'region_softness_fold'), ('check_softness', 'check_domain'))
    """
    diagram = fig4.build(
        quick, store, workers, progress, domain=domain, run_sweep=run_sweep, cases=None
    )
    chosen = domain_choice(domain)
    found = boundary(region_softness(quick), domain=chosen, workers=workers)
    s_check = check_softness(quick)
    length = float(getattr(chosen, "length", 2000.0))
    long = Domain(LONGER * length, getattr(chosen, "geometry", "planar"))
    checks = [
        boundary(s_check, domain=chosen, workers=workers),
        boundary(s_check, domain=long, workers=workers),
    ]
    keep = [
        "growth_rate_critical",
        "growth_rate_arrest_max",
        "growth_rate_front_stops",
        "front_critical",
        "band",
        "status",
        "growth_rate_fold",
        "front_fold",
        "fold_type",
        "fold_branch",
        "film_seed_front",
        "film_seed_on_branch",
    ]
    ds = _renamed(found[[v for v in keep if v in found]], "region_softness")
    ds = ds.assign_coords(softness=diagram.softness, growth_rate=diagram.growth_rate)
    ds["regime"] = diagram.regime
    lengths = [length, LONGER * length]
    ds = ds.assign_coords(
        check_softness=("check_softness", s_check, {"units": "1"}),
        check_domain=("check_domain", lengths, {"units": "L", "long_name": "domain length"}),
    )
    for name, unit in (
        ("growth_rate_critical", "1/T"),
        ("growth_rate_arrest_max", "1/T"),
        ("front_arrest_max", "L"),
        ("growth_rate_front_stops", "1/T"),
    ):
        ds[f"check_{name}"] = (
            ("check_softness", "check_domain"),
            np.stack([np.asarray(c[name].values, float) for c in checks], axis=1),
            {"units": unit},
        )
    ds["check_growth_rate_first_fold"] = (
        ("check_softness", "check_domain"),
        np.stack([np.asarray(c.growth_rate_fold.values[:, 0], float) for c in checks], axis=1),
        {"units": "1/T", "long_name": "the first fold of the branch from the default drop"},
    )
    if all("sheet_stability" in c for c in checks):
        ds["check_stable_sheets"] = (
            ("check_softness", "check_domain"),
            np.stack(
                [
                    (np.asarray(c.sheet_stability.values).astype(str) == "stable").sum(axis=1)
                    for c in checks
                ],
                axis=1,
            ),
            {"units": "1", "long_name": "number of stable sheets of the branch"},
        )
    side = side_of_boundary(
        ds.softness.values,
        ds.growth_rate.values,
        ds.region_softness.values,
        ds.growth_rate_critical.values,
    )
    ds["boundary_regime"] = (("softness", "growth_rate"), side)
    regime = ds.regime.values.astype(str)
    decided = np.isin(regime, ("arrested", "spreading"))
    g_a = np.interp(
        np.log10(ds.softness.values),
        np.log10(ds.region_softness.values),
        np.asarray(ds.growth_rate_arrest_max.values, float),
    )
    g_f = np.interp(
        np.log10(ds.softness.values),
        np.log10(ds.region_softness.values),
        np.asarray(ds.growth_rate_front_stops.values, float),
    )
    g = ds.growth_rate.values[None, :]
    band = (g > g_f[:, None]) & (g < g_a[:, None])
    brackets = cusps(ds.region_softness.values, ds.growth_rate_fold.values)
    ds.attrs.update(
        cusps=np.asarray(brackets, float).ravel().tolist() or [np.nan, np.nan],
        agree=int(np.count_nonzero(decided & (regime == side))),
        disagree=int(np.count_nonzero(decided & (regime != side))),
        undecided=int(np.count_nonzero(regime == "undecided")),
        in_bistable_band=int(np.count_nonzero(band)),
        note=(
            "boundary_regime: 'spreading' above the default drop's g_c(s) (interpolated in "
            "log s, log g); check_*: the boundaries on the chosen domain and one twice as long"
        ),
        **domain_attrs(domain),
    )
    return ds


def draw(ds: xr.Dataset):
    """(a) the plane: the classes of Fig. 4's cells, g_front, g_arrest_max, the fold set
    and the bands; (b) the window of the cusps relative to g_front; (c) the
    domain-length check.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig4-regions file).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig4_regions
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep, synthetic_boundary
    >>> fig = fig4_regions.draw(fig4_regions.build(
    ...     True, "store", run_sweep=synthetic_sweep, boundary=synthetic_boundary))
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['softness s', 'softness s', 'softness s']
    >>> fig4_regions.pyplot().close(fig)
    """
    plt = pyplot()
    fig = plt.figure(figsize=(14.0, 9.0), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, height_ratios=[1.25, 1.0])
    ax = fig.add_subplot(grid[0, :])
    s = ds.region_softness.values
    g_c, g_a, g_f = (
        np.asarray(ds[v].values, float)
        for v in ("growth_rate_critical", "growth_rate_arrest_max", "growth_rate_front_stops")
    )
    ax.fill_between(
        s, g_f, g_a, where=g_f < g_a, color="C2", alpha=0.25, lw=0, label="bistable band"
    )
    ax.fill_between(
        s, g_a, g_f, where=g_a <= g_f, color="C1", alpha=0.5, lw=0, label="creeping gap"
    )
    lines = ax.plot(s, g_f, "--", color="C0", lw=1.5, label="g_front (front stops)")
    lines += ax.plot(s, g_a, "-", color="C3", lw=1.5, label="g_arrest_max")
    lines += ax.plot(s, g_c, ":", color="k", lw=2.0, label="g_c (default drop)")
    folds = np.asarray(ds.growth_rate_fold.values, float)
    kinds = np.asarray(ds.fold_type.values).astype(str)
    for kind, marker in (("max", "^"), ("min", "v")):
        sel = kinds == kind
        S = np.broadcast_to(s[:, None], folds.shape)
        lines += ax.plot(
            S[sel], folds[sel], marker, ms=3.5, color="0.35", ls="none", label=f"fold ({kind} in g)"
        )
    softness, growth = ds.softness.values, ds.growth_rate.values
    regime = ds.regime.values.astype(str)
    SS, GG = np.meshgrid(softness, growth, indexing="ij")
    regime_markers(ax, SS.ravel(), GG.ravel(), regime.ravel(), "k", ms=6)
    cusp_edges = np.asarray(ds.attrs.get("cusps", []), float).reshape(-1, 2)
    for low, high in cusp_edges[np.all(np.isfinite(cusp_edges), axis=1)]:
        for a in (ax,):
            a.axvspan(low, high, color="0.85", zorder=0)
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=S_LABEL,
        ylabel=G_LABEL,
        ylim=(growth.min() / 2.5, 2.5 * growth.max()),  # room for the legends
        title=(
            f"(a) regions (grey: a cusp of the fold set lies in the span); Fig. 4 cells: "
            f"{ds.attrs.get('agree', '?')} on g_c's side, {ds.attrs.get('disagree', '?')} not, "
            f"{ds.attrs.get('undecided', '?')} undecided, "
            f"{ds.attrs.get('in_bistable_band', '?')} in the bistable band"
        ),
    )
    legend = regime_legend(ax, regime, loc="upper left", fontsize=8, colour="k")
    if legend is not None:
        ax.add_artist(legend)
    ax.legend(handles=lines, loc="lower right", fontsize=8, ncol=2)
    # (b) the window of the cusps, relative to g_front
    bx = fig.add_subplot(grid[1, 0])
    window = (s >= 5e3) & (s <= 3e5)
    rel = folds / g_f[:, None] - 1.0
    for kind, marker in (("max", "^"), ("min", "v")):
        sel = (kinds == kind) & window[:, None]
        S = np.broadcast_to(s[:, None], folds.shape)
        bx.plot(S[sel], rel[sel], marker, ms=4, color="0.35", ls="none", label=f"fold ({kind})")
    bx.plot(s[window], g_a[window] / g_f[window] - 1.0, "-", color="C3", label="g_arrest_max")
    bx.axhline(0.0, color="C0", ls="--", lw=1.2, label="g_front")
    bx.set(
        xscale="log",
        yscale="symlog",
        xlabel=S_LABEL,
        ylabel="g / g_front - 1",
        title="(b) the window of the cusps, relative to g_front",
    )
    bx.set_yscale("symlog", linthresh=1e-5)
    bx.legend(fontsize=8)
    # (c) the domain-length check
    cx = fig.add_subplot(grid[1, 1])
    s_c = ds.check_softness.values
    for k, length in enumerate(ds.check_domain.values):
        ratio = (
            ds.check_growth_rate_arrest_max.values[:, k]
            / ds.check_growth_rate_front_stops.values[:, k]
        )
        cx.plot(s_c, ratio - 1.0, "o-", color=f"C{k + 3}", label=f"g_arrest_max, L = {length:g}")
    cx.axhline(0.0, color="C0", ls="--", lw=1.2, label="g_front")
    cx.set(
        xscale="log",
        yscale="symlog",
        xlabel=S_LABEL,
        ylabel="g / g_front - 1",
        title="(c) domain length: between and above the cusps",
    )
    cx.set_yscale("symlog", linthresh=1e-5)
    cx.legend(fontsize=8)
    return fig
