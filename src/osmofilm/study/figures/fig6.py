"""Fig. 6: spreading against the substrate's osmotic pressure and stiffness.

:func:`build` sweeps (phi_eq, s) at g = 5.3e-6, maps softness to the shear
modulus G' (paper calibration) and follows three hydrogel paths through the
(phi_eq, G') plane; :func:`draw` shows both planes and the speed along each path.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model.parameters import Parameters, Scales
from ..domains import DEFAULT_DOMAIN, describe_domain, with_domain
from ..sweeps import sweep
from .fig4 import phase_settings
from .style import REGIME_STYLE, S_LABEL, V_LABEL, edges, pyplot, regime_legend, short_number

__all__ = [
    "build",
    "draw",
    "GROWTH_RATE",
    "HYDROGEL_PATHS",
    "HYDROGEL_REF",
    "HYDROGEL_REF_SCAN",
    "PATH_LABEL",
    "PAPER_TREND",
    "REFERENCE_PHI_EQ",
]

NAME = "fig6"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 6"
DESCRIPTION = "(phi_eq, s) phase diagram at g = 5.3e-6, mapped to G'; three hydrogel scenarios"

#: The growth rate of every run (units of 1/T).
GROWTH_RATE = 5.3e-6
#: phi_eq where every hydrogel path passes through its reference modulus.
REFERENCE_PHI_EQ = 0.5
#: G' at phi_eq = 0.5 (Pa) of the plotted paths (one common reference).
HYDROGEL_REF = {"fixed_phi_eq": 1e4, "linear": 1e4, "power_3": 1e4}
#: The reference moduli G'_ref (Pa) scanned for each path's placement.  Where a
#: path lies in the (phi_eq, G') plane decides its trend; the G' ranges of the
#: substrates of Asp et al. (2022) that would fix the placement were not
#: available to this package (no copy of the paper's Methods or Fig. 4 data),
#: so the placement is scanned instead of taken from the experiment.
HYDROGEL_REF_SCAN = (2e3, 5e3, 1e4, 2e4, 5e4, 1e5, 2e5)
#: Softnesses of the full variant: the integer powers of ten 1e1 to 1e6 (shared
#: with fig4's phi_eq = 0.5 row) and the half powers between them, so that the
#: trends along the paths rest on 11 computed softnesses instead of 6.
FULL_SOFTNESS = np.sort(np.concatenate([10.0 ** np.arange(1, 7), 10.0 ** (np.arange(1, 6) + 0.5)]))

HYDROGEL_PATHS = {
    "fixed_phi_eq": "G' varied at phi_eq = 0.5 (PAA, cross-linker)",
    "linear": "G' proportional to phi_eq (PAA concentration)",
    "power_3": "G' proportional to phi_eq^3 (agar)",
}
#: The paths in words (legends, titles, tables).
PATH_LABEL = {
    "fixed_phi_eq": "cross-linker varied at fixed φ_eq (PAA + Bis)",
    "linear": "G' ∝ φ_eq (PAA concentration)",
    "power_3": "G' ∝ φ_eq³ (agar concentration)",
}
#: The trend of the speed against G' along each path in the paper's Fig. 6c-e
#: (MODEL.md, 'Mapping to experiment'; the paper's section 'Comparison with experiments').
PAPER_TREND = {"fixed_phi_eq": "rising", "linear": "non-monotonic", "power_3": "falling"}
#: Points along each drawn path.
PATH_POINTS = 161
#: Line styles of the paths.
PATH_STYLE = {
    "fixed_phi_eq": dict(color="C3", ls="-"),
    "linear": dict(color="C0", ls="-."),
    "power_3": dict(color="C2", ls="--"),
}


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
):
    """Sweep (phi_eq, s) at g = 5.3e-6 and follow the hydrogel paths of Fig. 6.

    Parameters
    ----------
    quick : bool
        4 softnesses (1e2 to 1e5) and the quick phase settings instead of
        FULL_SOFTNESS (11, 1e1 to 1e6 in half decades) and the full ones.
    store : path
        The sweep's store folder.
    workers : int
        Local worker processes.
    progress : bool
        Show the sweep's progress.
    domain : str
        A named domain choice of :mod:`osmofilm.study.domains`
        ('half-2000', the default, or 'centred-2000').
    run_sweep : callable
        :func:`~osmofilm.study.sweeps.driver.sweep`, or a stand-in with its
        arguments such as
        :func:`~osmofilm.study.sweeps.synthetic.synthetic_sweep`.

    Returns
    -------
    xarray.Dataset
        Over (phi_eq, softness): ``speed`` (L/T, NaN unless spreading),
        ``speed_si`` (um/min), ``regime``; ``shear_modulus`` (Pa) over
        (softness); ``<path>_modulus`` (Pa), ``<path>_phi_eq``,
        ``<path>_speed`` (um/min) over (path_point, PATH_POINTS); the nodes
        where each path meets the computed grid, ``<path>_node_modulus`` (Pa),
        ``_node_phi_eq``, ``_node_speed`` (um/min) and ``_node_kind`` over
        (<path>_node); ``placement_trend`` over (path, reference_modulus):
        the trend along each path by its placement G'_ref (Pa, HYDROGEL_REF_SCAN);
        ``paper_trend`` over (path).  Attributes ``trend_*``,
        ``paper_trend_<path>``, ``reference_modulus_<path>`` (Pa),
        ``reference_phi_eq``, ``growth_rate`` (1/T), ``calibration``,
        ``velocity_scale_um_per_min`` (um/min per L/T), ``placement``,
        ``domain`` and ``domain_description``.

    Examples
    --------
    >>> from osmofilm.study.figures import fig6
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> ds = fig6.build(True, "store", run_sweep=synthetic_sweep)
    >>> ds.speed.dims, ds.sizes["path_point"], ds.attrs["reference_phi_eq"]
    (('phi_eq', 'softness'), 161, 0.5)
    >>> ds.placement_trend.dims, ds.attrs["domain"]
    (('path', 'reference_modulus'), 'half-2000')
    """
    # Integer powers of ten, so that the phi_eq = 0.5 row is shared with fig4.
    phi_eq = np.array([0.3, 0.4, 0.5, 0.6, 0.7])
    softness = np.logspace(2, 5, 4) if quick else FULL_SOFTNESS
    settings = with_domain(phase_settings(quick), domain)
    sw = run_sweep(
        Parameters(growth_rate=GROWTH_RATE),
        store=store,
        settings=settings,
        workers=workers,
        progress=progress,
        phi_eq=phi_eq,
        softness=softness,
    )
    scales = Scales()
    speed = sw.speed.where(sw.regime == "spreading")
    ds = xr.Dataset(coords={"phi_eq": sw.phi_eq, "softness": sw.softness})
    ds["speed"] = speed
    ds["regime"] = sw.regime
    ds["shear_modulus"] = (
        "softness",
        scales.shear_modulus(sw.softness.values),
        {"units": "Pa", "long_name": "G' = (s G') / s"},
    )
    ds["speed_si"] = speed * scales.velocity * 1e6 * 60
    ds["speed_si"].attrs = {"units": "um/min", "long_name": "spreading speed"}
    # Each hydrogel path passes through G'_ref at REFERENCE_PHI_EQ.  Where it lies
    # decides the trend (the speed depends strongly on G' only on soft gels,
    # G' <~ 2e4 Pa, while phi_eq always slows spreading), so the trend of every
    # path is tabulated for several G'_ref (placement_trend); the drawn paths
    # use HYDROGEL_REF.
    log_s = np.log10(sw.softness.values)
    table = ds["speed_si"].values  # (phi_eq, softness)
    ds = ds.assign_coords(
        path=("path", list(HYDROGEL_PATHS), {"long_name": "hydrogel path"}),
        reference_modulus=(
            "reference_modulus",
            np.array(HYDROGEL_REF_SCAN, float),
            {"units": "Pa", "long_name": "G'_ref: G' of the path at phi_eq = reference_phi_eq"},
        ),
        path_point=np.arange(PATH_POINTS),
    )
    trends = np.empty((len(HYDROGEL_PATHS), len(HYDROGEL_REF_SCAN)), dtype=object)
    for i, name in enumerate(HYDROGEL_PATHS):
        for j, g_ref in enumerate(HYDROGEL_REF_SCAN):
            phis, moduli = _path(name, g_ref, phi_eq, softness, scales)
            v = _bilinear(phi_eq, log_s, table, phis, np.log10(scales.softness(moduli)))
            finite = np.isfinite(v)
            trends[i, j] = _trend(moduli[finite], v[finite])
            ds.attrs[f"trend_{name}_at_{g_ref:.0f}Pa"] = trends[i, j]
        phis, moduli = _path(name, HYDROGEL_REF[name], phi_eq, softness, scales)
        v = _bilinear(phi_eq, log_s, table, phis, np.log10(scales.softness(moduli)))
        ds[f"{name}_modulus"] = ("path_point", moduli, {"units": "Pa"})
        ds[f"{name}_phi_eq"] = ("path_point", phis, {"units": "1"})
        ds[f"{name}_speed"] = (
            "path_point",
            v,
            {"units": "um/min", "long_name": PATH_LABEL[name]},
        )
        # Where the path meets a computed phi_eq row or softness column: between
        # these nodes the speed is interpolated, and its kinks sit on them.
        node_phi, node_modulus, node_kind = _nodes(
            name, HYDROGEL_REF[name], phi_eq, softness, scales
        )
        node = f"{name}_node"
        ds[f"{name}_node_modulus"] = (node, node_modulus, {"units": "Pa"})
        ds[f"{name}_node_phi_eq"] = (node, node_phi, {"units": "1"})
        ds[f"{name}_node_speed"] = (
            node,
            _bilinear(phi_eq, log_s, table, node_phi, np.log10(scales.softness(node_modulus))),
            {"units": "um/min", "long_name": "speed where the path meets the computed grid"},
        )
        ds[f"{name}_node_kind"] = (
            node,
            node_kind,
            {"long_name": "'grid point' (computed), 'phi_eq row' or 'softness column'"},
        )
        finite = np.isfinite(v)
        ds.attrs[f"trend_{name}"] = _trend(moduli[finite], v[finite])
        ds.attrs[f"paper_trend_{name}"] = PAPER_TREND[name]
        ds.attrs[f"reference_modulus_{name}"] = HYDROGEL_REF[name]
    ds["placement_trend"] = (
        ("path", "reference_modulus"),
        trends.astype(str),
        {
            "long_name": "trend of the speed against G' along each path, "
            "by the path's placement G'_ref at phi_eq = reference_phi_eq",
        },
    )
    ds["paper_trend"] = (
        "path",
        np.array([PAPER_TREND[n] for n in HYDROGEL_PATHS]),
        {"long_name": "trend in the paper's Fig. 6c-e"},
    )
    ds.attrs["placement"] = (
        f"G'_ref scanned ({short_number(min(HYDROGEL_REF_SCAN))} to "
        f"{short_number(max(HYDROGEL_REF_SCAN))} Pa), not taken from the experiment: the G' "
        "ranges of the substrates of Asp et al. (2022, PNAS Nexus 1, pgac025) were not "
        "available to place the paths"
    )
    ds.attrs["calibration"] = (
        f"s G' = {scales.softness_modulus:.3g} Pa, L/T = {scales.velocity * 1e3:.3g} mm/s (paper)"
    )
    ds.attrs["reference_phi_eq"] = REFERENCE_PHI_EQ
    ds.attrs["growth_rate"] = GROWTH_RATE
    ds.attrs["domain"] = domain
    ds.attrs["domain_description"] = describe_domain(domain)
    ds.attrs["velocity_scale_um_per_min"] = scales.velocity * 1e6 * 60
    ds.attrs["note"] = f"g = {GROWTH_RATE:g}; speed only where the film spreads"
    return ds


def _path(name, g_ref, phi_eq, softness, scales):
    """(phi_eq, G' in Pa) at PATH_POINTS points along path ``name`` through G'_ref."""
    phi_ref = REFERENCE_PHI_EQ
    if name == "fixed_phi_eq":
        lo, hi = scales.shear_modulus(np.array([softness.max(), softness.min()]))
        span = np.geomspace(max(g_ref / 30, lo), min(g_ref * 30, hi), PATH_POINTS)
        return np.full(PATH_POINTS, phi_ref), span
    exponent = {"linear": 1.0, "power_3": 3.0}[name]
    phis = np.linspace(phi_eq.min(), phi_eq.max(), PATH_POINTS)
    return phis, g_ref * (phis / phi_ref) ** exponent


def _nodes(name, g_ref, phi_eq, softness, scales):
    """Where path ``name`` meets the computed grid: (phi_eq, G' in Pa, kind), by G'."""
    phis, moduli = _path(name, g_ref, phi_eq, softness, scales)
    lo, hi = moduli.min(), moduli.max()
    grid_moduli = scales.shear_modulus(np.asarray(softness, float))
    if name == "fixed_phi_eq":
        # On a computed phi_eq row every computed softness is a computed point.
        g = np.sort(
            grid_moduli[(grid_moduli >= lo * (1 - 1e-9)) & (grid_moduli <= hi * (1 + 1e-9))]
        )
        return np.full(g.size, phis[0]), g, np.array(["grid point"] * g.size)
    exponent = {"linear": 1.0, "power_3": 3.0}[name]
    row_g = g_ref * (phi_eq / REFERENCE_PHI_EQ) ** exponent
    col_phi = REFERENCE_PHI_EQ * (grid_moduli / g_ref) ** (1.0 / exponent)
    inside = (col_phi >= phi_eq.min()) & (col_phi <= phi_eq.max())
    phi = np.concatenate([phi_eq, col_phi[inside]])
    g = np.concatenate([row_g, grid_moduli[inside]])
    kind = np.array(["phi_eq row"] * phi_eq.size + ["softness column"] * int(inside.sum()))
    # A row and a column met at once: a computed grid point.
    for k in range(phi_eq.size):
        if np.any(np.isclose(grid_moduli, row_g[k], rtol=1e-6)):
            kind[k] = "grid point"
    keep = np.ones(phi.size, bool)
    keep[phi_eq.size :] = ~np.array(
        [np.any(np.isclose(row_g, gc, rtol=1e-6)) for gc in grid_moduli[inside]], bool
    )
    order = np.argsort(g[keep])
    return phi[keep][order], g[keep][order], kind[keep][order]


def _bilinear(xs, ys, table, x, y):
    """Bilinear interpolation of table[i, j] at (xs[i], ys[j]); NaN outside or on NaN cells."""
    from scipy.interpolate import RegularGridInterpolator

    f = RegularGridInterpolator((xs, ys), table, bounds_error=False, fill_value=np.nan)
    return f(np.column_stack([x, y]))


def _trend(x: np.ndarray, v: np.ndarray) -> str:
    """'rising', 'falling' or 'non-monotonic' (an interior maximum beyond 2 %)."""
    if v.size < 3:
        return "undetermined"
    order = np.argsort(x)
    v = v[order]
    k = int(np.argmax(v))
    if 0 < k < v.size - 1 and v[k] > 1.02 * max(v[0], v[-1]):
        return "non-monotonic"
    return "rising" if v[-1] > v[0] else "falling"


def _placement_table(ds: xr.Dataset):
    """(paths, G'_ref in Pa, trends[path][ref]) from ``placement_trend`` or the ``trend_*_at_*Pa``
    attributes of older files; None if neither is there."""
    if "placement_trend" in ds:
        refs = [float(g) for g in ds.reference_modulus.values]
        paths = [str(n) for n in ds.path.values]
        return paths, refs, ds.placement_trend.values.astype(str).tolist()
    refs = sorted(
        {
            float(k.rsplit("_at_", 1)[1][:-2])
            for k in ds.attrs
            if k.startswith("trend_") and "_at_" in k and k.endswith("Pa")
        }
    )
    if not refs:
        return None
    paths = list(HYDROGEL_PATHS)
    trends = [[str(ds.attrs.get(f"trend_{n}_at_{g:.0f}Pa", "?")) for g in refs] for n in paths]
    return paths, refs, trends


def _two_and_five(value: float, _position) -> str:
    """A minor tick's label on a log axis: 2 or 5 times a power of ten, else none."""
    if not value > 0:
        return ""
    exponent = int(np.floor(np.log10(value) + 1e-9))
    mantissa = value / 10.0**exponent
    if min(abs(mantissa - 2.0), abs(mantissa - 5.0)) > 1e-6:
        return ""
    return rf"${mantissa:.0f}\times10^{{{exponent}}}$"


def draw(ds: xr.Dataset):
    """Fig. 6: (a) v in the (s, phi_eq) plane, (b) v in um/min in the (G', phi_eq)
    plane with the three hydrogel paths, (c-e) v along each path with the
    computed nodes marked and the paper's trend against ours, and a table of
    each path's trend against its placement G'_ref.

    Panel a gives speeds in L/T; panel b and the paths' panels in um/min (paper
    calibration L/T = 2.8 mm/s), the paths' with L/T on a second scale.  Older
    files lack the nodes, the table variable and the paper trends: those parts
    are left out (the table is taken from the ``trend_*_at_*Pa`` attributes when
    they are there).

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig6 file).

    Returns
    -------
    matplotlib.figure.Figure
        Five panels, their colour bars and the placement table (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig6
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> fig = fig6.draw(fig6.build(True, "store", run_sweep=synthetic_sweep))
    >>> fig.axes[0].get_title()
    '(a) spreading speed in the (s, φ_eq) plane, g = 5.3e-6'
    >>> matplotlib.pyplot.close(fig)
    """
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter

    plt = pyplot()
    # Older fig6 files (made before 2026-12-25) lack these attributes.
    g = float(ds.attrs.get("growth_rate", GROWTH_RATE))
    phi_ref = float(ds.attrs.get("reference_phi_eq", REFERENCE_PHI_EQ))
    per_unit = float(ds.attrs.get("velocity_scale_um_per_min", Scales().velocity * 6e7))

    fig = plt.figure(figsize=(18, 13.5), layout="constrained")
    grid = fig.add_gridspec(3, 6, height_ratios=[1.1, 1, 0.42])
    softness, phi_eq = ds.softness.values, ds.phi_eq.values
    regime = ds.regime.values.astype(str)  # (phi_eq, softness)
    modulus = ds.shear_modulus.values
    S, P = np.meshgrid(softness, phi_eq)
    Gm, _ = np.meshgrid(modulus, phi_eq)
    ax = fig.add_subplot(grid[0, 0:3])
    im = ax.pcolormesh(
        edges(softness, True), edges(phi_eq, False), ds.speed.values, shading="flat", cmap="Blues"
    )
    # One unit per colour bar: with a second scale on its other side a bar's two labels
    # read as one (panel b gives um/min; the paths' panels give both).
    fig.colorbar(im, ax=ax, label=V_LABEL)
    ax.plot(S.ravel(), P.ravel(), ".", color="grey", ms=3, label="computed (s, φ_eq)")
    for name in ("arrested", "undecided", "failed"):
        sel = regime == name
        if sel.any():
            ax.plot(S[sel], P[sel], ms=8, **REGIME_STYLE[name])
    regime_legend(
        ax, regime[regime != "spreading"], loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3
    )
    ax.set(
        xscale="log",
        xlabel=S_LABEL,
        ylabel="φ_eq",
        title=f"(a) spreading speed in the (s, φ_eq) plane, g = {short_number(g)}",
    )
    ax = fig.add_subplot(grid[0, 3:6])
    im = ax.pcolormesh(
        edges(modulus, True),
        edges(phi_eq, False),
        ds.speed_si.values,
        shading="flat",
        cmap="Blues",
    )
    fig.colorbar(im, ax=ax, label="v / (µm/min)")
    for name in ("arrested", "undecided", "failed"):
        sel = regime == name
        if sel.any():
            ax.plot(Gm[sel], P[sel], ms=8, **REGIME_STYLE[name])
    for name in HYDROGEL_PATHS:
        ax.plot(
            ds[f"{name}_modulus"],
            ds[f"{name}_phi_eq"],
            lw=2.5,
            label=PATH_LABEL[name],
            **PATH_STYLE[name],
        )
    ax.set(
        xscale="log",
        xlabel="shear modulus G' / Pa",
        ylabel="φ_eq",
        title=f"(b) in the (G', φ_eq) plane ({ds.attrs.get('calibration', 'paper calibration')})",
    )
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3)
    node_style = {
        "grid point": dict(marker="o", mfc="k", mec="k"),
        "phi_eq row": dict(marker="o", mfc="white", mec="k"),
        "softness column": dict(marker="s", mfc="white", mec="k"),
    }
    node_words = {
        "grid point": "computed point",
        "phi_eq row": "path meets a computed φ_eq",
        "softness column": "path meets a computed s",
    }
    for n, name in enumerate(HYDROGEL_PATHS):
        ax = fig.add_subplot(grid[1, 2 * n : 2 * n + 2])
        ax.plot(ds[f"{name}_modulus"], ds[f"{name}_speed"], lw=2, **PATH_STYLE[name])
        if not np.isfinite(ds[f"{name}_speed"].values).any():
            along = ds[f"{name}_modulus"].values
            ax.set_xlim(along.min(), along.max() * (1 + 1e-6))
            ax.text(
                0.5, 0.5, "no spreading film along this path", ha="center", transform=ax.transAxes
            )
        handles = []
        if f"{name}_node_kind" in ds:
            kinds = ds[f"{name}_node_kind"].values.astype(str)
            gm, vm = ds[f"{name}_node_modulus"].values, ds[f"{name}_node_speed"].values
            for kind, style in node_style.items():
                sel = (kinds == kind) & np.isfinite(vm)
                if sel.any():
                    ax.plot(gm[sel], vm[sel], ls="none", ms=5, zorder=3, **style)
                    handles.append(Line2D([], [], ls="none", ms=5, label=node_words[kind], **style))
        ref = ds.attrs.get(f"reference_modulus_{name}")
        if ref is not None:
            ax.axvline(float(ref), color="grey", ls=":", lw=1)
        trend = str(ds.attrs.get(f"trend_{name}", "?"))
        # The paper's trend is the paper's (a constant); ours is read from the data.
        # Both go in the legend's title, which loc="best" keeps off the curve.
        paper = ds.attrs.get(f"paper_trend_{name}", PAPER_TREND.get(name))
        title = None
        if paper is not None and trend != "?":
            same = str(paper) == trend
            title = f"paper: {paper}; osmofilm: {trend}" + ("" if same else " (differs)")
        if handles or title:
            legend = ax.legend(
                handles=handles, title=title, fontsize=7, title_fontsize=9, loc="best"
            )
            if title:
                legend.get_title().set_color("k" if same else "firebrick")
                legend.get_title().set_fontweight("normal" if same else "bold")
                legend.get_frame().set_edgecolor("grey" if same else "firebrick")
        ax.set(
            xscale="log",
            xlabel="shear modulus G' / Pa",
            ylabel="v / (µm/min)",
            title=f"({'cde'[n]}) {PATH_LABEL[name]}"
            + (f"\n(dotted: G'_ref = {float(ref):.3g} Pa at φ_eq = {phi_ref:g})" if ref else ""),
        )
        right = ax.secondary_yaxis(
            "right", functions=(lambda u: u / per_unit, lambda v: v * per_unit)
        )
        right.set_ylabel("v / (L/T)")
        # Over about a decade of G' matplotlib labels most minor ticks and their labels
        # run into each other: label 2 and 5 times a power of ten only.
        decades = np.log10(ax.get_xlim()[1] / ax.get_xlim()[0])
        if 0.6 < decades < 2.0:
            ax.xaxis.set_minor_formatter(FuncFormatter(_two_and_five))
        ax.title.set_fontsize(9)
    table = _placement_table(ds)
    if table is not None:
        paths, refs, trends = table
        ax = fig.add_subplot(grid[2, :])
        ax.axis("off")
        paper = [str(ds.attrs.get(f"paper_trend_{n}", PAPER_TREND.get(n, "?"))) for n in paths]
        cells = [[PATH_LABEL.get(n, n)] + row + [p] for n, row, p in zip(paths, trends, paper)]
        width = 1.0 / (len(refs) + 3.5)
        tab = ax.table(
            cellText=cells,
            colLabels=["path \\ G'_ref"] + [f"{short_number(r)} Pa" for r in refs] + ["paper"],
            colWidths=[2.5 * width] + [width] * (len(refs) + 1),
            cellLoc="center",
            bbox=[0.0, 0.0, 1.0, 1.0],
        )
        tab.auto_set_font_size(False)
        tab.set_fontsize(9)
        for (i, j), cell in tab.get_celld().items():
            if i >= 1 and 1 <= j <= len(refs) and cells[i - 1][j] == paper[i - 1]:
                cell.set_facecolor("#d9f0d3")
        ax.set_title(
            f"trend of v against G' along each path, by its placement G'_ref at φ_eq = {phi_ref:g} "
            "(green: as in the paper; "
            + str(ds.attrs.get("placement", "G'_ref scanned")).split(",")[0]
            + ")",
            fontsize=9,
        )
    fig.suptitle(
        "Fig. 6: spreading speed against substrate osmotic pressure and stiffness "
        "(experimental points of Asp et al. not available)",
    )
    return fig
