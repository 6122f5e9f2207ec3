"""Fig. 6: spreading against the substrate's osmotic pressure and stiffness.

:func:`build` sweeps (phi_eq, s) at g = 5.3e-6, maps softness to the shear
modulus G' (paper calibration) and follows three hydrogel paths through the
(phi_eq, G') plane; :func:`draw` shows both planes and the speed along each path.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model.parameters import Parameters, Scales
from ..sweeps import sweep
from .fig4 import phase_settings
from .style import REGIME_STYLE, S_LABEL, V_LABEL, edges, pyplot, regime_legend, short_number

__all__ = ["build", "draw", "GROWTH_RATE", "HYDROGEL_PATHS", "HYDROGEL_REF", "REFERENCE_PHI_EQ"]

NAME = "fig6"
FIGURE = "Fig. 6"
DESCRIPTION = "(phi_eq, s) phase diagram at g = 5.3e-6, mapped to G'; three hydrogel scenarios"

#: The growth rate of every run (units of 1/T).
GROWTH_RATE = 5.3e-6
#: phi_eq where every hydrogel path passes through its reference modulus.
REFERENCE_PHI_EQ = 0.5
#: G' at phi_eq = 0.5 (Pa) of the plotted paths (one common reference).
HYDROGEL_REF = {"fixed_phi_eq": 1e4, "linear": 1e4, "power_3": 1e4}
HYDROGEL_REF_SCAN = (2e3, 5e3, 1e4, 2e4, 5e4)

HYDROGEL_PATHS = {
    "fixed_phi_eq": "G' varied at phi_eq = 0.5 (PAA, cross-linker)",
    "linear": "G' proportional to phi_eq (PAA concentration)",
    "power_3": "G' proportional to phi_eq^3 (agar)",
}
#: Line styles of the paths.
PATH_STYLE = {
    "fixed_phi_eq": dict(color="C3", ls="-"),
    "linear": dict(color="C0", ls="-."),
    "power_3": dict(color="C2", ls="--"),
}


def build(quick: bool, store, workers: int = 2, progress: bool = True, *, run_sweep=sweep):
    """Sweep (phi_eq, s) at g = 5.3e-6 and follow the hydrogel paths of Fig. 6.

    Parameters
    ----------
    quick : bool
        4 softnesses (1e2 to 1e5) and the quick phase settings instead of 6
        (1e1 to 1e6) and the full ones.
    store : path
        The sweep's store folder.
    workers : int
        Local worker processes.
    progress : bool
        Show the sweep's progress.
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
        ``<path>_speed`` (um/min) over (path_point); attributes ``trend_*``,
        ``reference_modulus_<path>`` (Pa), ``reference_phi_eq``,
        ``growth_rate`` (1/T) and ``calibration``.

    Examples
    --------
    >>> from osmofilm.study.figures import fig6
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> ds = fig6.build(True, "store", run_sweep=synthetic_sweep)
    >>> ds.speed.dims, ds.sizes["path_point"], ds.attrs["reference_phi_eq"]
    (('phi_eq', 'softness'), 41, 0.5)
    """
    # Integer powers of ten, so that the phi_eq = 0.5 row is shared with fig4.
    phi_eq = np.array([0.3, 0.4, 0.5, 0.6, 0.7])
    softness = np.logspace(2, 5, 4) if quick else np.logspace(1, 6, 6)
    settings = phase_settings(quick)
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
    # path is tabulated for several G'_ref; the plotted paths use HYDROGEL_REF.
    phi_ref = REFERENCE_PHI_EQ
    phi_path = np.linspace(phi_eq.min(), phi_eq.max(), 41)
    log_s = np.log10(sw.softness.values)
    table = ds["speed_si"].values  # (phi_eq, softness)
    moduli_range = scales.shear_modulus(np.array([softness.max(), softness.min()]))

    def path(name, g_ref):
        if name == "fixed_phi_eq":
            span = np.geomspace(
                max(g_ref / 30, moduli_range[0]), min(g_ref * 30, moduli_range[1]), 41
            )
            return np.full_like(phi_path, phi_ref), span
        exponent = {"linear": 1.0, "power_3": 3.0}[name]
        return phi_path, g_ref * (phi_path / phi_ref) ** exponent

    ds = ds.assign_coords(path_point=np.arange(41))
    for name in HYDROGEL_PATHS:
        for g_ref in HYDROGEL_REF_SCAN:
            phis, moduli = path(name, g_ref)
            v = _bilinear(phi_eq, log_s, table, phis, np.log10(scales.softness(moduli)))
            finite = np.isfinite(v)
            ds.attrs[f"trend_{name}_at_{g_ref:.0f}Pa"] = _trend(moduli[finite], v[finite])
        phis, moduli = path(name, HYDROGEL_REF[name])
        v = _bilinear(phi_eq, log_s, table, phis, np.log10(scales.softness(moduli)))
        ds[f"{name}_modulus"] = ("path_point", moduli, {"units": "Pa"})
        ds[f"{name}_phi_eq"] = ("path_point", phis)
        ds[f"{name}_speed"] = (
            "path_point",
            v,
            {"units": "um/min", "long_name": HYDROGEL_PATHS[name]},
        )
        finite = np.isfinite(v)
        ds.attrs[f"trend_{name}"] = _trend(moduli[finite], v[finite])
        ds.attrs[f"reference_modulus_{name}"] = HYDROGEL_REF[name]
    ds.attrs["calibration"] = (
        f"s G' = {scales.softness_modulus:.3g} Pa, L/T = {scales.velocity * 1e3:.3g} mm/s (paper)"
    )
    ds.attrs["reference_phi_eq"] = REFERENCE_PHI_EQ
    ds.attrs["growth_rate"] = GROWTH_RATE
    ds.attrs["note"] = f"g = {GROWTH_RATE:g}; speed only where the film spreads"
    return ds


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


def draw(ds: xr.Dataset):
    """Fig. 6: (a) v in the (s, phi_eq) plane, (b) v in um/min in the (G', phi_eq)
    plane with the three hydrogel paths, (c-e) v along each path.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig6 file).

    Returns
    -------
    matplotlib.figure.Figure
        Five panels and their colour bars (not shown, not saved).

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
    plt = pyplot()
    # Files of osmofilm 0.2 and before (data/fig6-*.nc) predate these attributes.
    g = float(ds.attrs.get("growth_rate", GROWTH_RATE))
    phi_ref = float(ds.attrs.get("reference_phi_eq", REFERENCE_PHI_EQ))

    fig = plt.figure(figsize=(18, 10))
    grid = fig.add_gridspec(2, 6, height_ratios=[1.1, 1])
    softness, phi_eq = ds.softness.values, ds.phi_eq.values
    regime = ds.regime.values.astype(str)  # (phi_eq, softness)
    modulus = ds.shear_modulus.values
    S, P = np.meshgrid(softness, phi_eq)
    Gm, _ = np.meshgrid(modulus, phi_eq)
    ax = fig.add_subplot(grid[0, 0:3])
    im = ax.pcolormesh(
        edges(softness, True), edges(phi_eq, False), ds.speed.values, shading="flat", cmap="Blues"
    )
    fig.colorbar(im, ax=ax, label=V_LABEL)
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
        ax.plot(ds[f"{name}_modulus"], ds[f"{name}_phi_eq"], lw=2.5, label=name, **PATH_STYLE[name])
    ax.set(
        xscale="log",
        xlabel="shear modulus G' / Pa",
        ylabel="φ_eq",
        title=f"(b) in the (G', φ_eq) plane ({ds.attrs.get('calibration', 'paper calibration')})",
    )
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3)
    for n, name in enumerate(HYDROGEL_PATHS):
        ax = fig.add_subplot(grid[1, 2 * n : 2 * n + 2])
        ax.plot(ds[f"{name}_modulus"], ds[f"{name}_speed"], lw=2, **PATH_STYLE[name])
        ref = ds.attrs.get(f"reference_modulus_{name}")
        if ref is not None:
            ax.axvline(float(ref), color="grey", ls=":", lw=1)
        trend = ds.attrs.get(f"trend_{name}", "?")
        ax.set(
            xscale="log",
            xlabel="shear modulus G' / Pa",
            ylabel="v / (µm/min)",
            title=f"({'cde'[n]}) {HYDROGEL_PATHS[name]}\ntrend: {trend}"
            + (f" (dotted: G'_ref = {float(ref):.3g} Pa at φ_eq = {phi_ref:g})" if ref else ""),
        )
        ax.title.set_fontsize(9)
    fig.suptitle(
        "Fig. 6: spreading speed against substrate osmotic pressure and stiffness "
        "(experimental points of Asp et al. not available)",
        y=1.0,
    )
    fig.tight_layout()
    return fig
