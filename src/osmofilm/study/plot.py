"""Figures from result files: a single run, a sweep or a scenario dataset (needs the 'plot' extra).

:func:`plot_file` draws the figure that fits a file: a scenario dataset (its
``scenario`` attribute: fig2, fig3, fig4, figS3, fig5, fig6) as the paper's
figure of that name, a sweep (``swept`` attribute) as speed over the swept
axes, a run with profiles as profiles and observables, and an observables-only
file (e.g. ``data/convergence/*.nc``) as its time series.  Every axis carries
its quantity and unit in the model's scales (h_a, L, T; pressures in
gamma_h h_a / L^2); regimes are marked alike in every figure: filled circles
spreading, crosses arrested, open squares undecided.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..io.results import load
from ..model.parameters import parameters_of
from ..model.physics import osmotic_flux
from ..study.analysis import observables
from ..study.scenarios import HYDROGEL_PATHS, PASSIVE_REGIMES

__all__ = ["plot_file", "plot_dataset", "spreading_onset"]

#: Marker styles of the three regimes (and of failed points) in every figure.
REGIME_STYLE = {
    "spreading": dict(marker="o", linestyle="none", mfc="C0", mec="C0"),
    "arrested": dict(marker="x", linestyle="none", mfc="k", mec="k", mew=1.5),
    "undecided": dict(marker="s", linestyle="none", mfc="white", mec="k", mew=1.0),
    "failed": dict(marker="^", linestyle="none", mfc="red", mec="red"),
}

# Axis labels with units (model scales).
X_LABEL = "x / L"
T_LABEL = "t / T"
S_LABEL = "softness s"
G_LABEL = "growth rate g / (1/T)"
V_LABEL = "speed v / (L/T)"
DPI_LABEL = r"$/(\gamma_h h_a / L^2)$"


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("plotting needs matplotlib: pip install 'osmofilm[plot]'") from exc
    return plt


def plot_file(path, output=None) -> Path:
    """Draw the figure for an osmofilm netCDF file; returns the PNG path (default: beside it).

    The figure is the one :func:`plot_dataset` draws for the file's contents
    (run, observables, sweep or scenario), saved at 110 dpi.

    Parameters
    ----------
    path : path
        A file written by :func:`osmofilm.save <osmofilm.io.results.save>`,
        :func:`osmofilm.sweep <osmofilm.study.sweeps.sweep>` or
        :func:`osmofilm.study.scenarios.run_scenario`.
    output : path, optional
        The PNG to write (default: ``path`` with the suffix ``.png``); missing
        folders are created.

    Returns
    -------
    pathlib.Path
        The PNG written.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import osmofilm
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
    fig = plot_dataset(ds)
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110, bbox_inches="tight")
    _pyplot().close(fig)
    return output


def plot_dataset(ds: xr.Dataset):
    """A matplotlib Figure for a run result, a sweep or a scenario dataset.

    Which figure is decided by the dataset: a ``scenario`` attribute (fig2,
    fig3, fig4, figS3, fig5, fig6) gives the paper's figure of that name, a
    ``swept`` attribute the speed over the swept axes (a line for one axis, a
    map for two), observables without an ``x`` dim their time series, and a
    run with profiles over (time, x) a 2 x 3 panel figure: film surface and
    substrate, biomass and osmotic flux at six times, then the front position,
    heights, and volume and biomass over time.  Axes are labelled in the
    model's scales (x / L, t / T, heights / h_a, ...).

    Parameters
    ----------
    ds : xarray.Dataset
        A result of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>` (or
        :func:`osmofilm.load <osmofilm.io.results.load>`), of
        :func:`osmofilm.observables <osmofilm.study.analysis.observables>`,
        :func:`osmofilm.sweep <osmofilm.study.sweeps.sweep>` or
        :func:`osmofilm.study.scenarios.run_scenario`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not shown, not saved; close it when done).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> import osmofilm
    >>> from osmofilm.study.plot import plot_dataset
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300))
    >>> fig = plot_dataset(ds)
    >>> len(fig.axes), fig.axes[1].get_title()
    (6, 'biomass Psi')
    >>> fig.axes[0].get_xlabel()
    'x / L'
    >>> plt.close(fig)

    A sweep over one axis (here made up by hand) is drawn as speed over it:

    >>> import xarray as xr
    >>> sweep = xr.Dataset({"speed": ("softness", [0.0, 2e-3]),
    ...                     "regime": ("softness", ["arrested", "spreading"])},
    ...                    coords={"softness": [1e2, 1e4]}, attrs={"swept": "softness"})
    >>> fig = plot_dataset(sweep)
    >>> len(fig.axes), fig.axes[0].get_xscale(), fig.axes[0].get_ylabel()
    (1, 'log', 'speed v / (L/T)')
    >>> plt.close(fig)
    """
    scenario = ds.attrs.get("scenario")
    if scenario:
        return {
            "fig2": _fig2,
            "fig3": _fig3,
            "fig4": _fig4,
            "figS3": _figS3,
            "fig5": _fig5,
            "fig6": _fig6,
        }[scenario](ds)
    if "swept" in ds.attrs:
        return _sweep(ds)
    if "x" not in ds.dims and "front_position" in ds:
        return _series(ds)
    return _run(ds)


# -- helpers --------------------------------------------------------------------------
def _regime_legend(ax, regimes, loc="best", fontsize=7, **kwargs):
    """Add legend entries for the regime markers that occur in ``regimes``."""
    handles = []
    present = set(np.asarray(regimes).ravel().astype(str))
    for name, style in REGIME_STYLE.items():
        if name in present:
            handles.append(
                ax.plot([], [], color="none" if name == "undecided" else None, label=name, **style)[
                    0
                ]
            )
    if handles:
        return ax.legend(handles=handles, loc=loc, fontsize=fontsize, **kwargs)
    return None


def _edges(values, log: bool) -> np.ndarray:
    """Cell edges around ``values`` (midpoints, in log space if ``log``) for pcolormesh."""
    v = np.asarray(values, dtype=float)
    u = np.log(v) if log else v
    if u.size == 1:
        e = np.array([u[0] - 0.5, u[0] + 0.5])
    else:
        mid = 0.5 * (u[1:] + u[:-1])
        e = np.concatenate([[2 * u[0] - mid[0]], mid, [2 * u[-1] - mid[-1]]])
    return np.exp(e) if log else e


def _nearest(values, target, log=True) -> int:
    values = np.asarray(values, dtype=float)
    d = np.abs(np.log(values / target)) if log else np.abs(values - target)
    return int(np.argmin(d))


def _params_title(ds) -> str:
    p = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    return (
        f"s = {p.get('softness', float('nan')):g}, g = {p.get('growth_rate', float('nan')):g}, "
        f"phi_eq = {p.get('phi_eq', float('nan')):g}"
    )


def spreading_onset(t, r, speed, tolerance: float = 0.05) -> float:
    """Onset of steady spreading: the first sample time from which on the local front
    speed dr/dt (finite differences of the samples) stays within ``tolerance``
    (relative) of ``speed``.  NaN if ``speed`` is not a positive number or the
    series never settles.

    Parameters
    ----------
    t, r : array_like, shape (K,)
        Sample times (units of T) and front positions (units of L); pairs with
        a non-finite entry are left out.
    speed : float
        The steady spreading speed (units of L/T), e.g. from
        :func:`osmofilm.spreading_speed <osmofilm.study.analysis.spreading_speed>`.
    tolerance : float
        Largest relative deviation of the local speed from ``speed``.

    Returns
    -------
    float
        The onset time (units of T), or NaN (fewer than 3 samples, no positive
        speed, or the last local speed is off).

    Examples
    --------
    A front that creeps at 0.5 and from t = 40 on spreads at 2:

    >>> import numpy as np
    >>> from osmofilm.study.plot import spreading_onset
    >>> t = np.linspace(0.0, 100.0, 11)
    >>> r = np.where(t < 40, 0.5 * t, 20 + 2 * (t - 40))
    >>> spreading_onset(t, r, speed=2.0)  # the sample at 40 still sees the kink
    50.0
    >>> spreading_onset(t, r, speed=3.0)
    nan
    """
    t, r = np.asarray(t, float), np.asarray(r, float)
    ok = np.isfinite(t) & np.isfinite(r)
    t, r = t[ok], r[ok]
    if t.size < 3 or not (np.isfinite(speed) and speed > 0):
        return float("nan")
    local = np.gradient(r, t)
    bad = np.flatnonzero(np.abs(local / speed - 1.0) > tolerance)
    if bad.size == 0:
        return float(t[0])
    if bad[-1] >= t.size - 1:
        return float("nan")
    return float(t[bad[-1] + 1])


# -- a single run ----------------------------------------------------------------------
def _run(ds):

    plt = _pyplot()
    obs = observables(ds)
    fig, axes = plt.subplots(2, 3, figsize=(15, 7.5))
    times = ds.time.values
    pick = np.unique(np.linspace(0, times.size - 1, 6).round().astype(int))
    r_max = np.nanmax(obs.front_position.values)
    xmax = min(float(ds.x[-1]), 1.3 * r_max + 50) if np.isfinite(r_max) else float(ds.x[-1])
    colours = plt.cm.viridis(np.linspace(0, 0.9, pick.size))
    if "osmotic_flux" in ds:
        j_o = ds.osmotic_flux.values
    else:  # files keep only the prognostic fields, phi and p by default
        j_o = osmotic_flux(ds.pressure.values, ds.phi.values, parameters_of(ds))
    for c, k in zip(colours, pick):
        axes[0, 0].plot(ds.x, ds.h[k] + ds.xi[k], color=c, label=f"t = {times[k]:.3g}")
        axes[0, 0].plot(ds.x, ds.xi[k], "--", color=c, lw=0.8)
        axes[0, 1].plot(ds.x, ds.psi[k], color=c)
        axes[0, 2].plot(ds.x, j_o[k], color=c)
    axes[0, 0].set(
        xlim=(0, xmax),
        xlabel=X_LABEL,
        ylabel="height / h_a",
        title="film surface h + xi (solid), substrate xi (dashed)",
    )
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].set(xlim=(0, xmax), xlabel=X_LABEL, ylabel="Psi / h_a", title="biomass Psi")
    axes[0, 2].axhline(0, color="grey", lw=0.5)
    axes[0, 2].set(
        xlim=(0, xmax), xlabel=X_LABEL, ylabel="j_o / (h_a/T)", title="osmotic flux into the film"
    )
    _time_panels(axes[1], obs)
    fig.suptitle(f"{_params_title(ds)} ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig


def _time_panels(axes, obs):
    """r(t); h_max and ridge height; V and int Psi, on log time axes."""
    t = obs.time.values
    late = t > 0
    axes[0].plot(t[late], obs.front_position.values[late], "C0")
    axes[0].set(
        xscale="log",
        xlabel=T_LABEL,
        ylabel="front position r / L",
        title="front (inflection point of h)",
    )
    axes[1].plot(t[late], obs.h_max.values[late], "C0", label="h_max")
    axes[1].plot(t[late], obs.ridge_height.values[late], "C3", label="ridge height Δξ")
    axes[1].set(xscale="log", xlabel=T_LABEL, ylabel="height / h_a", title="heights")
    axes[1].legend(fontsize=7)
    if "volume" in obs and "biomass" in obs:
        axes[2].plot(t[late], obs.volume.values[late], "C0", label="V = ∫h dx")
        axes[2].plot(t[late], obs.biomass.values[late], "C2", label="∫Psi dx")
        axes[2].set(
            xscale="log", xlabel=T_LABEL, ylabel="volume / (h_a L)", title="volume and biomass"
        )
        axes[2].legend(fontsize=7)
    elif "contact_angle" in obs:
        axes[2].plot(t[late], obs.contact_angle.values[late], "C1")
        axes[2].set(xscale="log", xlabel=T_LABEL, ylabel="θ_h / (h_a/L)", title="contact angle")


def _series(ds):
    """Observables over time without profiles (e.g. the convergence runs)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    _time_panels(axes, ds)
    fig.suptitle(f"{_params_title(ds)} ({ds.attrs.get('status')})")
    fig.tight_layout()
    return fig


# -- a sweep ---------------------------------------------------------------------------
def _sweep(ds):
    plt = _pyplot()
    axes_names = ds.attrs["swept"].split()
    regime = ds.regime.values.astype(str)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    if len(axes_names) == 1:
        a = axes_names[0]
        x = ds[a].values
        speed = ds.speed.values
        err = ds.speed_error.values if "speed_error" in ds else None
        spreading = regime == "spreading"
        ax.errorbar(
            x[spreading],
            speed[spreading],
            yerr=None if err is None else err[spreading],
            color="C0",
            capsize=3,
            **REGIME_STYLE["spreading"],
        )
        for name in ("undecided", "arrested", "failed"):
            sel = regime == name
            if sel.any():
                y = np.where(np.isfinite(speed[sel]), speed[sel], 0.0)
                ax.plot(
                    x[sel], y if name == "undecided" else np.zeros(sel.sum()), **REGIME_STYLE[name]
                )
        ax.set(
            xscale="log" if a == "softness" else "linear",
            xlabel=a,
            ylabel=V_LABEL,
            title="spreading speed (open: undecided, late-window slope; x: arrested, at 0)",
        )
        _regime_legend(ax, regime)
    else:
        a, b = axes_names[:2]
        speed = ds.speed.where(ds.regime == "spreading").transpose(b, a, ...).values
        while speed.ndim > 2:
            speed = speed[..., 0]
        im = ax.pcolormesh(
            _edges(ds[a].values, a == "softness"),
            _edges(ds[b].values, b in ("softness", "growth_rate")),
            speed,
            shading="flat",
            cmap="Blues",
        )
        fig.colorbar(im, ax=ax, label=V_LABEL + " (spreading points)")
        reg = ds.regime.transpose(b, a, ...).values.astype(str)
        while reg.ndim > 2:
            reg = reg[..., 0]
        A, B = np.meshgrid(ds[a].values, ds[b].values)
        for name in ("arrested", "undecided", "failed"):
            sel = reg == name
            if sel.any():
                ax.plot(A[sel], B[sel], **REGIME_STYLE[name])
        ax.set(
            xscale="log" if a == "softness" else "linear",
            yscale="log" if b in ("softness", "growth_rate") else "linear",
            xlabel=a,
            ylabel=b,
            title="spreading speed over the sweep",
        )
        _regime_legend(ax, reg)
    fig.tight_layout()
    return fig


# -- Fig. 2 and S1 ---------------------------------------------------------------------
def _fig2(ds):
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    s = ds.softness.values
    for target in (1e-1, 1e3, 1e7):
        k = int(np.argmin(np.abs(np.log(s / target))))
        (line,) = axes[0].plot(ds.profile_x, ds.h[k] + ds.xi[k], label=f"surface, s = {s[k]:.3g}")
        axes[0].plot(ds.profile_x, ds.xi[k], "--", color=line.get_color())
    axes[0].set(
        xlim=(0, 400),
        xlabel=X_LABEL,
        ylabel="height / h_a",
        title="passive equilibria (solid: h + xi, dashed: xi)",
    )
    axes[0].legend(fontsize=7)
    axes[1].loglog(s, ds.ridge_height, "o", label="osmofilm")

    for regime, (lo, hi) in PASSIVE_REGIMES.items():
        b, a = ds.attrs[f"exponent_{regime}"], ds.attrs[f"prefactor_{regime}"]
        sel = (s >= lo) & (s <= hi)
        if np.isfinite(b) and sel.any():
            xs = s[sel]
            axes[1].loglog(xs, a * xs**b, "-", label=f"{regime}: s^{b:.2f}")
    for key in ("transition_rigid_soft", "transition_soft_very_soft"):
        if np.isfinite(ds.attrs.get(key, np.nan)):
            axes[1].axvline(ds.attrs[key], color="grey", ls="--")
    axes[1].set(
        xlabel=S_LABEL,
        ylabel="ridge height Δξ / h_a",
        title="wetting ridge (Fig. 2d; dashed: fitted transitions)",
    )
    axes[1].legend(fontsize=7)
    axes[2].semilogx(s, ds.volume, "o-", label="equilibrium")
    axes[2].semilogx(s, ds.volume_initial, "k--", label="initial")
    for key in ("transition_rigid_soft", "transition_soft_very_soft"):
        if np.isfinite(ds.attrs.get(key, np.nan)):
            axes[2].axvline(ds.attrs[key], color="grey", ls="--")
    axes[2].set(xlabel=S_LABEL, ylabel="V / (h_a L), half domain", title="volume (Fig. S1)")
    axes[2].legend()
    fig.tight_layout()
    return fig


# -- Fig. 3 and S2 ---------------------------------------------------------------------
def _fig3(ds):
    """Rows: the arresting (g = 1.3e-6) and the spreading (g = 5.3e-6) film at s = 1e4.

    Columns: (a/b) film and substrate profiles, biomass profiles, (c/d) volume and
    biomass, front position, heights and contact angle.  The arresting film is
    shown on log time axes (it swells over decades), the spreading one on linear
    axes (its growth is linear), with the onset of steady spreading marked.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(2, 5, figsize=(24, 8.6))
    # The scenario's growth rates (the dataset does not store them).
    g = {
        "arrest": float(ds.attrs.get("growth_rate_arrest", 1.3e-6)),
        "spread": float(ds.attrs.get("growth_rate_spread", 5.3e-6)),
    }
    for row, name in enumerate(("arrest", "spread")):
        ax_prof, ax_psi, ax_vol, ax_r, ax_h = axes[row]
        snaps = ds[f"snapshot_{name}"].values
        x = ds[f"x_{name}"].values
        linear = name == "spread"
        # Colours by snapshot order, dark = early (the paper's snapshot times are
        # log-spaced in (a) and linear in (b), so order is the readable key).
        colours = plt.cm.viridis(np.linspace(0.0, 0.9, max(snaps.size, 1)))
        r_all = ds[f"front_position_{name}"].values
        xmax = min(float(x[-1]), 1.15 * float(np.nanmax(r_all)) + 30)
        for k, t in enumerate(snaps):
            h = ds[f"h_{name}"].values[k]
            xi = ds[f"xi_{name}"].values[k]
            ax_prof.plot(x, h + xi, color=colours[k], label=f"t = {t:.3g}")
            ax_prof.plot(x, xi, "--", color=colours[k], lw=0.9)
            ax_psi.plot(x, ds[f"psi_{name}"].values[k], color=colours[k])
        ax_prof.axhline(0, color="grey", lw=0.5)
        ax_prof.set(
            xlim=(0, xmax),
            xlabel=X_LABEL,
            ylabel="height / h_a",
            title=f"({'ab'[row]}) g = {g[name]:.2g}: surface h + ξ (solid), substrate ξ (dashed)",
        )
        ax_prof.legend(fontsize=7, ncol=2 if snaps.size > 5 else 1)
        ax_psi.set(xlim=(0, xmax), xlabel=X_LABEL, ylabel="Ψ / h_a", title="biomass profile Ψ")

        t = ds[f"time_{name}"].values
        keep = t > 0 if not linear else np.ones(t.size, bool)
        tk = t[keep]
        scale = 1e7 if linear else 1.0
        tx = tk / scale
        t_label = "t / (1e7 T)" if linear else T_LABEL
        ax_vol.plot(tx, ds[f"volume_{name}"].values[keep], "C0", label="V = ∫h dx")
        ax_vol.plot(tx, ds[f"biomass_{name}"].values[keep], "C2", label="∫Ψ dx")
        ax_vol.set(xlabel=t_label, ylabel="volume / (h_a L)", title="volume and biomass")
        ax_vol.legend(fontsize=8)
        ax_r.plot(tx, ds[f"front_position_{name}"].values[keep], "k")
        regime = ds.attrs.get(f"regime_{name}", "?")
        speed = float(ds.attrs.get(f"speed_{name}", np.nan))
        err = float(ds.attrs.get(f"speed_error_{name}", np.nan))
        info = f"regime: {regime}"
        if regime == "spreading" and np.isfinite(speed):
            info += f", v = {speed:.4g} ± {err:.1g} L/T"
        ax_r.set(xlabel=t_label, ylabel="front position r / L", title=f"extension r ({info})")
        ax_h.plot(tx, ds[f"h_max_{name}"].values[keep], "C0", label="h_max")
        ax_h.plot(tx, ds[f"ridge_height_{name}"].values[keep], "C3", label="ridge Δξ")
        ax_h.set(xlabel=t_label, ylabel="height / h_a", title="heights and contact angle")
        ax_th = ax_h.twinx()
        ax_th.plot(tx, ds[f"contact_angle_{name}"].values[keep], "C1", label="θ_h")
        ax_th.set_ylabel("contact angle θ_h / (h_a/L)", color="C1")
        ax_th.tick_params(axis="y", colors="C1")
        lines = ax_h.get_lines() + ax_th.get_lines()
        ax_h.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="center right")
        for ax in (ax_vol, ax_r, ax_h):
            ax.set_xscale("linear" if linear else "log")
        if linear:
            onset = spreading_onset(t, ds[f"front_position_{name}"].values, speed)
            if np.isfinite(onset):
                for ax in (ax_vol, ax_r, ax_h):
                    ax.axvline(onset / scale, color="grey", ls="--", lw=1)
                ax_r.text(
                    onset / scale,
                    0.95,
                    f" onset of steady spreading\n t ≈ {onset:.2g} (dr/dt within 5 % of v)",
                    transform=ax_r.get_xaxis_transform(),
                    va="top",
                    fontsize=7,
                    color="grey",
                )
    fig.suptitle(
        "Fig. 3, S2: active films at s = 1e4 (top: arrest, log time; "
        "bottom: spreading, linear time)",
        y=1.0,
    )
    fig.tight_layout()
    return fig


# -- Fig. 4 ----------------------------------------------------------------------------
def _fig4(ds):
    """(a-f) final film profiles of the stored cases nearest to the paper's explicit
    ones, (g) phase diagram, (h) v(s) with error bars, (i) j_o profiles."""
    plt = _pyplot()
    fig = plt.figure(figsize=(18, 13))
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 1.35])
    softness, growth = ds.softness.values, ds.growth_rate.values
    regime = ds.regime.values.astype(str)  # (softness, growth_rate)
    speed = ds.speed.values
    error = ds.speed_error.values if "speed_error" in ds else np.zeros_like(speed)
    x = ds.profile_x.values
    # (a-f): the paper shows g = 6e-6 (spreading) and g = 2e-7 (arrested) for
    # s = 1e-2, 1e3, 1e7; draw the nearest stored cases (h only: xi is not stored).
    cases = [(6e-6, s) for s in (1e-2, 1e3, 1e7)] + [(2e-7, s) for s in (1e-2, 1e3, 1e7)]
    for n, (g_target, s_target) in enumerate(cases):
        ax = fig.add_subplot(grid[n // 3, n % 3])
        i, j = _nearest(softness, s_target), _nearest(growth, g_target)
        h = ds.h.values[i, j]
        r = float(ds.front_final.values[i, j]) if "front_final" in ds else np.nan
        ax.fill_between(x, 0, h, color="C0", alpha=0.35, lw=0)
        ax.plot(x, h, "C0")
        if np.isfinite(r):
            ax.axvline(r, color="grey", ls=":", lw=1)
        xmax = min(x[-1], 1.2 * r + 40) if np.isfinite(r) else x[-1]
        ax.set(
            xlim=(0, xmax),
            ylim=(0, None),
            xlabel=X_LABEL,
            ylabel="h / h_a",
            title=f"({'abcdef'[n]}) s = {softness[i]:.3g}, g = {growth[j]:.2g} "
            f"(paper: {g_target:.1g}): {regime[i, j]}",
        )
        ax.text(
            0.98,
            0.95,
            f"t = {float(ds.t_final.values[i, j]):.3g}\nr = {r:.4g}",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8,
            bbox=dict(fc="white", ec="none", alpha=0.85),
        )
    # (g) phase diagram.
    ax = fig.add_subplot(grid[2, 0])
    v = np.where(regime == "spreading", speed, np.nan)
    im = ax.pcolormesh(
        _edges(softness, True),
        _edges(growth, True),
        v.T,
        shading="flat",
        cmap="Blues",
        vmin=0,
        vmax=np.nanmax(v) if np.isfinite(v).any() else 1,
    )
    S, G = np.meshgrid(softness, growth)
    for name in ("arrested", "undecided", "failed"):
        sel = regime.T == name
        if sel.any():
            ax.plot(S[sel], G[sel], ms=7, **REGIME_STYLE[name])
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=S_LABEL,
        ylabel=G_LABEL,
        title="(g) phase diagram: colour = v where spreading",
    )
    _regime_legend(ax, regime[regime != "spreading"], loc="upper right", framealpha=0.9)
    fig.colorbar(im, ax=ax, label=V_LABEL)
    # (h) v(s) per g, error bars where stored; undecided points open at their late slope.
    ax = fig.add_subplot(grid[2, 1])
    colours = plt.cm.plasma(np.linspace(0, 0.85, growth.size))
    for j, g in enumerate(growth):
        spreading = regime[:, j] == "spreading"
        vj = np.where(spreading, speed[:, j], np.nan)
        ax.errorbar(
            softness,
            vj,
            yerr=np.where(spreading, error[:, j], np.nan),
            color=colours[j],
            marker="o",
            ms=4,
            capsize=3,
            label=f"g = {g:.2g}",
        )
        und = regime[:, j] == "undecided"
        if und.any():
            ax.plot(
                softness[und],
                np.clip(speed[und, j], 0, None),
                marker="s",
                ls="none",
                mfc="white",
                mec=colours[j],
            )
    ax.set(
        xscale="log",
        xlabel=S_LABEL,
        ylabel=V_LABEL,
        title="(h) v(s): filled spreading (± speed_error), open undecided",
    )
    ax.legend(fontsize=7, ncol=2)
    # (i) j_o profiles: the paper shows s = 300 (spreading) and 9000 (arrested) at g = 1.3e-6.
    ax = fig.add_subplot(grid[2, 2])
    j = _nearest(growth, 1.3e-6)
    picks = []
    spreading = np.flatnonzero(regime[:, j] == "spreading")
    if spreading.size:
        picks.append(spreading[_nearest(softness[spreading], 300.0)])
    other = np.flatnonzero(regime[:, j] != "spreading")
    if other.size:
        picks.append(other[_nearest(softness[other], 9000.0)])
    arrested = np.flatnonzero(regime[:, j] == "arrested")
    if arrested.size and (not picks or regime[picks[-1], j] != "arrested"):
        picks.append(arrested[_nearest(softness[arrested], 9000.0)])
    xmax = 0.0
    for c, i in zip(("C2", "C8", "C7"), picks):
        ax.plot(
            x, ds.osmotic_flux.values[i, j], color=c, label=f"s = {softness[i]:.3g}: {regime[i, j]}"
        )
        r = float(ds.front_final.values[i, j]) if "front_final" in ds else np.nan
        if np.isfinite(r):
            ax.axvline(r, color=c, ls=":", lw=1)
            xmax = max(xmax, 1.15 * r + 30)
    ax.axhline(0, color="grey", lw=0.5)
    ax.set(
        xlim=(0, xmax or x[-1]),
        xlabel=X_LABEL,
        ylabel="j_o / (h_a/T)",
        title=f"(i) osmotic flux, g = {growth[j]:.2g} (dotted: front r)",
    )
    ax.legend(fontsize=8)
    fig.suptitle(
        "Fig. 4: dynamical phase behaviour (profiles at the end of each run; "
        "paper's cases replaced by the nearest stored ones)",
        y=1.0,
    )
    fig.tight_layout()
    return fig


# -- Fig. S3 ---------------------------------------------------------------------------
def _regime_shading(ax):
    """Shade the fit ranges of the passive scaling regimes (scenarios.PASSIVE_REGIMES)."""

    shades = {"rigid": "#efefef", "soft": "#e3eefa", "very_soft": "#fbebe0"}
    lo_ax, hi_ax = ax.get_xlim()
    for name, (lo, hi) in PASSIVE_REGIMES.items():
        a, b = max(lo, lo_ax), min(hi, hi_ax)
        ax.axvspan(a, b, color=shades[name], zorder=0)
        ax.text(
            np.sqrt(a * b),
            0.97,
            name.replace("_", " "),
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=9,
            color="dimgrey",
        )
    ax.set_xlim(lo_ax, hi_ax)


def _regime_markers(ax, x, y, regime, colour, ms=5):
    """Draw y(x) with the marker of each point's regime in ``colour``."""
    for name, style in REGIME_STYLE.items():
        sel = regime == name
        if sel.any():
            st = dict(style, mec=colour)
            if name in ("spreading", "failed"):
                st["mfc"] = colour
            ax.plot(x[sel], y[sel], ms=ms, **st)


def _figS3(ds):
    """(a) ridge height vs s per g with the passive scaling regimes and s^1, s^1/2,
    s^-1 guide lines, (b) ridge height vs g per s; markers by regime."""
    plt = _pyplot()

    fig, axes = plt.subplots(1, 2, figsize=(14, 6.2))
    softness, growth = ds.softness.values, ds.growth_rate.values
    ridge = ds.ridge_height.values  # (softness, growth_rate)
    regime = ds.regime.values.astype(str)
    ax = axes[0]
    colours = plt.cm.plasma(np.linspace(0, 0.85, growth.size))
    for j, g in enumerate(growth):
        ax.plot(softness, ridge[:, j], "-", color=colours[j], lw=1, label=f"g = {g:.2g}")
        _regime_markers(ax, softness, ridge[:, j], regime[:, j], colours[j])
    ax.set(xscale="log", yscale="log")
    ax.set_xlim(softness.min() / 2, softness.max() * 2)
    top = np.nanmax(ridge)
    ax.set_ylim(np.nanmin(ridge[ridge > 0]) / 3, top * 8)
    # Guide lines of the passive exponents over each regime's fit range, drawn a
    # factor 2 above the largest ridge height at the regime's first point.
    for (_name, (lo, hi)), b, text in zip(
        PASSIVE_REGIMES.items(), (1.0, 0.5, -1.0), ("∝ s", "∝ s$^{1/2}$", "∝ s$^{-1}$")
    ):
        inside = np.flatnonzero((softness >= lo) & (softness <= hi))
        if inside.size == 0:
            continue
        k = inside[0]
        y0 = 2.0 * np.nanmax(ridge[k])
        if not np.isfinite(y0) or y0 <= 0:
            continue
        s0 = softness[k]
        s1 = softness[inside[-1]] if inside.size > 1 else 10 * s0
        xs = np.geomspace(s0, s1, 20)
        ax.plot(xs, y0 * (xs / s0) ** b, "k--", lw=1)
        xm = np.sqrt(s0 * s1)
        ax.text(xm, 1.8 * y0 * (xm / s0) ** b, text, fontsize=10, ha="center", va="bottom")
    _regime_shading(ax)
    ax.set(
        xlabel=S_LABEL,
        ylabel="ridge height Δξ / h_a",
        title="(a) ridge height vs s (shaded: fit ranges of the passive regimes;\n"
        "dashed: guide lines of the passive exponents)",
    )
    _regime_legend(ax, regime)  # marker handles, shown in the legend below
    ax.legend(fontsize=8, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    ax = axes[1]
    colours = plt.cm.viridis(np.linspace(0, 0.9, softness.size))
    for i, s in enumerate(softness):
        ax.plot(growth, ridge[i], "-", color=colours[i], lw=1, label=f"s = {s:.2g}")
        _regime_markers(ax, growth, ridge[i], regime[i], colours[i])
    ax.set(
        xscale="log",
        yscale="log",
        xlabel=G_LABEL,
        ylabel="ridge height Δξ / h_a",
        title="(b) ridge height vs g",
    )
    _regime_legend(ax, regime)  # marker handles, shown in the legend below
    ax.legend(fontsize=8, ncol=5, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    fig.suptitle(
        "Fig. S3: wetting ridge of active films (last sample with the front in the "
        "inner 3/4 of the domain)"
    )
    fig.tight_layout()
    return fig


# -- Fig. 5 ----------------------------------------------------------------------------
def _fig5(ds):
    """One panel per quantity: ΔΠ, its entropic and interfacial parts, and h, all
    softnesses overlaid and aligned on the front r (the scenario data hold no
    ridge position); (a) has an inset around the contact line."""
    plt = _pyplot()
    softness = ds.softness.values
    regime = ds.regime.values.astype(str)
    x = ds.profile_x.values
    fig, axes = plt.subplots(1, 4, figsize=(22, 5.4))
    colours = plt.cm.viridis(np.linspace(0, 0.9, softness.size))
    quantities = [
        ("osmotic_pressure_difference", "(a) ΔΠ = Π − Π_s", "ΔΠ " + DPI_LABEL),
        ("osmotic_pressure_entropic", "(b) entropic part ΔΠ_entropic", "ΔΠ_entropic " + DPI_LABEL),
        (
            "osmotic_pressure_interface",
            "(c) interfacial part ΔΠ_interface",
            "ΔΠ_interface " + DPI_LABEL,
        ),
        ("h", "(d) film height", "h / h_a"),
    ]
    window = (-40.0, 20.0)
    zoom = (-4.0, 8.0)
    inset = axes[0].inset_axes([0.64, 0.3, 0.34, 0.6])
    for ax, (name, title, ylabel) in zip(axes, quantities):
        targets = [ax] + ([inset] if name == "osmotic_pressure_difference" else [])
        for k in range(softness.size):
            xs = x - float(ds.front_position.values[k])
            y = ds[name].values[k]
            style = "-" if regime[k] == "spreading" else "--"
            for target in targets:
                target.plot(
                    xs,
                    y,
                    style,
                    color=colours[k],
                    lw=1.4,
                    label=f"s = {softness[k]:.3g} ({regime[k]})",
                )
        for target, (a, b) in zip(targets, (window, zoom)):
            lo, hi = np.inf, -np.inf
            for k in range(softness.size):
                xs = x - float(ds.front_position.values[k])
                y = ds[name].values[k]
                sel = (xs >= a) & (xs <= b) & np.isfinite(y)
                if sel.any():
                    lo, hi = min(lo, y[sel].min()), max(hi, y[sel].max())
            if np.isfinite(lo):
                pad = 0.06 * ((hi - lo) or 1.0)
                target.set_ylim(lo - pad, hi + pad)
            target.set_xlim(a, b)
            target.axhline(0, color="grey", lw=0.5)
            target.axvline(0, color="grey", ls="--", lw=0.8)
            target.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
        ax.set(xlabel="(x − r) / L", ylabel=ylabel, title=title)
    inset.set_title("around the contact line", fontsize=8)
    inset.tick_params(labelsize=7)
    axes[3].legend(fontsize=8, loc="upper right")
    g = ds.attrs.get("growth_rate", 1.3e-6)  # the scenario's g (not stored in the dataset)
    fig.suptitle(
        f"Fig. 5: osmotic pressure difference across the contact line, g = {float(g):.2g} "
        "(final profiles; solid: spreading, dashed: arrested/undecided; "
        "aligned on the front r, grey dashed line)"
    )
    fig.tight_layout()
    return fig


# -- Fig. 6 ----------------------------------------------------------------------------
PATH_STYLE = {
    "fixed_phi_eq": dict(color="C3", ls="-"),
    "linear": dict(color="C0", ls="-."),
    "power_3": dict(color="C2", ls="--"),
}


def _fig6(ds):
    """(a) v in the (s, phi_eq) plane, (b) v in um/min in the (G', phi_eq) plane with
    the three hydrogel paths, (c-e) v along each path."""
    plt = _pyplot()

    fig = plt.figure(figsize=(18, 10))
    grid = fig.add_gridspec(2, 6, height_ratios=[1.1, 1])
    softness, phi_eq = ds.softness.values, ds.phi_eq.values
    regime = ds.regime.values.astype(str)  # (phi_eq, softness)
    modulus = ds.shear_modulus.values
    S, P = np.meshgrid(softness, phi_eq)
    Gm, _ = np.meshgrid(modulus, phi_eq)
    ax = fig.add_subplot(grid[0, 0:3])
    im = ax.pcolormesh(
        _edges(softness, True), _edges(phi_eq, False), ds.speed.values, shading="flat", cmap="Blues"
    )
    fig.colorbar(im, ax=ax, label=V_LABEL)
    for name in ("arrested", "undecided", "failed"):
        sel = regime == name
        if sel.any():
            ax.plot(S[sel], P[sel], ms=8, **REGIME_STYLE[name])
    _regime_legend(
        ax, regime[regime != "spreading"], loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3
    )
    ax.set(
        xscale="log",
        xlabel=S_LABEL,
        ylabel="φ_eq",
        title="(a) spreading speed in the (s, φ_eq) plane, g = 5.3e-6",
    )
    ax = fig.add_subplot(grid[0, 3:6])
    im = ax.pcolormesh(
        _edges(modulus, True),
        _edges(phi_eq, False),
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
            + (f" (dotted: G'_ref = {float(ref):.3g} Pa at φ_eq = 0.5)" if ref else ""),
        )
        ax.title.set_fontsize(9)
    fig.suptitle(
        "Fig. 6: spreading speed against substrate osmotic pressure and stiffness "
        "(experimental points of Asp et al. not available)",
        y=1.0,
    )
    fig.tight_layout()
    return fig
