"""Figures from result files: a single run, or a scenario dataset (needs the 'plot' extra)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot_file", "plot_dataset"]


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("plotting needs matplotlib: pip install 'osmofilm[plot]'") from exc
    return plt


def plot_file(path, output=None) -> Path:
    """Draw the figure for an osmofilm netCDF file; returns the PNG path (default: beside it)."""
    from .results import load

    path = Path(path)
    ds = load(path)
    output = Path(output) if output is not None else path.with_suffix(".png")
    fig = plot_dataset(ds)
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110, bbox_inches="tight")
    _pyplot().close(fig)
    return output


def plot_dataset(ds: xr.Dataset):
    """A matplotlib Figure for a run result, a sweep or a scenario dataset."""
    scenario = ds.attrs.get("scenario")
    if scenario:
        return {"fig2": _fig2, "fig3": _fig3, "fig4": _fig4, "figS3": _figS3, "fig5": _fig5,
                "fig6": _fig6}[scenario](ds)
    if "swept" in ds.attrs:
        return _sweep(ds)
    return _run(ds)


def _run(ds):
    from .observables import observables

    plt = _pyplot()
    obs = observables(ds)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    times = ds.time.values
    pick = np.unique(np.linspace(0, times.size - 1, 6).round().astype(int))
    r_max = np.nanmax(obs.front_position.values)
    xmax = min(float(ds.x[-1]), 1.3 * r_max + 50) if np.isfinite(r_max) else float(ds.x[-1])
    for k in pick:
        axes[0, 0].plot(ds.x, ds.h[k], label=f"t = {times[k]:.3g}")
        axes[0, 1].plot(ds.x, ds.xi[k])
    axes[0, 0].set(xlim=(0, xmax), xlabel="x / L", ylabel="h / h_a", title="film height")
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].set(xlim=(0, xmax), xlabel="x / L", ylabel="xi / h_a", title="substrate")
    t = obs.time.values[1:]
    axes[1, 0].semilogx(t, obs.front_position[1:], label="front r")
    axes[1, 0].set(xlabel="t / T", ylabel="r / L", title="front position")
    axes[1, 1].semilogx(t, obs.h_max[1:], label="h_max")
    axes[1, 1].semilogx(t, obs.ridge_height[1:], label="ridge height")
    axes[1, 1].legend()
    axes[1, 1].set(xlabel="t / T")
    p = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    fig.suptitle(f"s = {p.get('softness', float('nan')):g}, g = {p.get('growth_rate', float('nan')):g}"
                 f" ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig


def _sweep(ds):
    plt = _pyplot()
    axes_names = ds.attrs["swept"].split()
    fig, ax = plt.subplots(figsize=(7, 5))
    speed = ds.speed.where(ds.regime == "spreading")
    if len(axes_names) == 1:
        ax.semilogx(ds[axes_names[0]], speed, "o-")
        ax.set(xlabel=axes_names[0], ylabel="speed / (L/T)")
    else:
        a, b = axes_names[:2]
        im = ax.pcolormesh(ds[a], ds[b], speed.transpose(b, a, ...).values, shading="nearest")
        ax.set_xscale("log" if a == "softness" else "linear")
        fig.colorbar(im, label="speed / (L/T)")
        ax.set(xlabel=a, ylabel=b)
    return fig


def _fig2(ds):
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    s = ds.softness.values
    for target in (1e-1, 1e3, 1e7):
        k = int(np.argmin(np.abs(np.log(s / target))))
        line, = axes[0].plot(ds.profile_x, ds.h[k] + ds.xi[k], label=f"surface, s = {s[k]:.3g}")
        axes[0].plot(ds.profile_x, ds.xi[k], "--", color=line.get_color())
    axes[0].set(xlim=(0, 400), xlabel="x / L", ylabel="height / h_a",
                title="passive equilibria (solid: h + xi, dashed: xi)")
    axes[0].legend(fontsize=7)
    axes[1].loglog(s, ds.ridge_height, "o", label="osmofilm")
    from .scenarios import PASSIVE_REGIMES

    for regime, (lo, hi) in PASSIVE_REGIMES.items():
        b, a = ds.attrs[f"exponent_{regime}"], ds.attrs[f"prefactor_{regime}"]
        sel = (s >= lo) & (s <= hi)
        if np.isfinite(b) and sel.any():
            xs = s[sel]
            axes[1].loglog(xs, a * xs**b, "-", label=f"{regime}: s^{b:.2f}")
    for key in ("transition_rigid_soft", "transition_soft_very_soft"):
        if np.isfinite(ds.attrs.get(key, np.nan)):
            axes[1].axvline(ds.attrs[key], color="grey", ls=":")
    axes[1].set(xlabel="softness s", ylabel="ridge height", title="wetting ridge (Fig. 2d)")
    axes[1].legend(fontsize=7)
    axes[2].semilogx(s, ds.volume, "o-", label="equilibrium")
    axes[2].semilogx(s, ds.volume_initial, "k--", label="initial")
    axes[2].set(xlabel="softness s", ylabel="V (half domain)", title="volume (Fig. S1)")
    axes[2].legend()
    fig.tight_layout()
    return fig


def _fig3(ds):
    plt = _pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    for row, name in enumerate(("arrest", "spread")):
        ax = axes[row, 0]
        for k, t in enumerate(ds[f"snapshot_{name}"].values):
            x = ds[f"x_{name}"]
            line, = ax.plot(x, ds[f"h_{name}"][k] + ds[f"xi_{name}"][k], label=f"t = {t:.3g}")
            ax.plot(x, ds[f"xi_{name}"][k], "--", color=line.get_color(), lw=0.8)
        ax.set(xlim=(0, 1.2 * float(np.nanmax(ds[f"front_position_{name}"])) + 20),
               xlabel="x / L", ylabel="h + xi, xi", title=f"{name}: profiles")
        ax.legend(fontsize=6)
        t = ds[f"time_{name}"].values[1:]
        axes[row, 1].plot(t, ds[f"volume_{name}"][1:], label="V")
        axes[row, 1].plot(t, ds[f"biomass_{name}"][1:], label="int Psi")
        axes[row, 1].set(xscale="log", xlabel="t / T", title="volume and biomass")
        axes[row, 1].legend()
        ax2 = axes[row, 2]
        ax2.plot(t, ds[f"front_position_{name}"][1:], label="r")
        ax2.plot(t, ds[f"h_max_{name}"][1:], label="h_max")
        ax2.plot(t, ds[f"ridge_height_{name}"][1:], label="ridge")
        ax2.plot(t, 100 * ds[f"contact_angle_{name}"][1:], label="100 theta_h")
        ax2.set(xscale="log", xlabel="t / T", title=f"regime: {ds.attrs[f'regime_{name}']}")
        ax2.legend(fontsize=7)
    fig.tight_layout()
    return fig


def _fig4(ds):
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.5))
    speed = ds.speed.where(ds.regime == "spreading")
    im = axes[0].pcolormesh(ds.softness, ds.growth_rate, speed.T.values, shading="nearest")
    arrested = (ds.regime == "arrested").T.values
    S, G = np.meshgrid(ds.softness, ds.growth_rate)
    axes[0].plot(S[arrested], G[arrested], "kx", label="arrested")
    und = (ds.regime == "undecided").T.values
    axes[0].plot(S[und], G[und], "k.", label="undecided")
    axes[0].set(xscale="log", yscale="log", xlabel="s", ylabel="g", title="spreading speed")
    axes[0].legend(fontsize=7)
    fig.colorbar(im, ax=axes[0], label="v / (L/T)")
    for g in ds.growth_rate.values:
        axes[1].semilogx(ds.softness, speed.sel(growth_rate=g), "o-", label=f"g = {g:.2g}")
    axes[1].set(xlabel="s", ylabel="v / (L/T)", title="v(s)")
    axes[1].legend(fontsize=6)
    for regime in ("spreading", "arrested"):
        hit = np.argwhere((ds.regime == regime).values)
        if hit.size:
            i, j = hit[len(hit) // 2]
            axes[2].plot(ds.profile_x, ds.osmotic_flux[i, j],
                         label=f"{regime}: s = {float(ds.softness[i]):.2g}, g = {float(ds.growth_rate[j]):.2g}")
    axes[2].axhline(0, color="grey", lw=0.5)
    axes[2].set(xlabel="x / L", ylabel="j_o", title="osmotic flux (final state)")
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _figS3(ds):
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for g in ds.growth_rate.values:
        axes[0].loglog(ds.softness, ds.ridge_height.sel(growth_rate=g), "o-", label=f"g = {g:.2g}")
    axes[0].set(xlabel="s", ylabel="ridge height", title="active films: ridge vs s")
    axes[0].legend(fontsize=6)
    for s in ds.softness.values[::2]:
        axes[1].semilogx(ds.growth_rate, ds.ridge_height.sel(softness=s), "o-", label=f"s = {s:.2g}")
    axes[1].set(xlabel="g", ylabel="ridge height", title="ridge vs g")
    axes[1].legend(fontsize=6)
    fig.tight_layout()
    return fig


def _fig5(ds):
    plt = _pyplot()
    n = ds.sizes["softness"]
    fig, axes = plt.subplots(1, n, figsize=(4 * n, 4), sharey=True, squeeze=False)
    for k in range(n):
        ax = axes[0, k]
        r = float(ds.front_position[k])
        x = ds.profile_x.values - r
        ax.plot(x, ds.osmotic_pressure_difference[k], label="Pi - Pi_s")
        ax.plot(x, ds.osmotic_pressure_entropic[k], "--", label="entropic")
        ax.plot(x, ds.osmotic_pressure_interface[k], ":", label="interfacial")
        ax.axhline(0, color="grey", lw=0.5)
        ax.axvline(0, color="grey", lw=0.5)
        ax.set(xlim=(-40, 20), xlabel="x - r", title=f"s = {float(ds.softness[k]):.3g} "
               f"({str(ds.regime.values[k])})")
    axes[0, 0].set_ylabel("osmotic pressure difference")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _fig6(ds):
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    im = axes[0].pcolormesh(ds.shear_modulus, ds.phi_eq, ds.speed_si.values, shading="nearest")
    fig.colorbar(im, ax=axes[0], label="v / (um/min)")
    from .scenarios import HYDROGEL_PATHS

    for name in HYDROGEL_PATHS:
        axes[0].plot(ds[f"{name}_modulus"], ds[f"{name}_phi_eq"], lw=2, label=name)
        axes[1].plot(ds[f"{name}_modulus"], ds[f"{name}_speed"],
                     label=f"{HYDROGEL_PATHS[name]}: {ds.attrs.get(f'trend_{name}')}")
    axes[0].set(xscale="log", xlabel="G' / Pa", ylabel="phi_eq", title="(phi_eq, G') at g = 5.3e-6")
    axes[0].legend(fontsize=7)
    axes[1].set(xscale="log", xlabel="G' / Pa", ylabel="v / (um/min)", title="hydrogel scenarios")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    return fig
