"""Fig. 3 and S2: an arresting and a spreading film on one substrate, over time.

Two runs at s = 1e4: g = 1.3e-6 (the film arrests) and g = 5.3e-6 (it spreads).
:func:`build` keeps their observables over time and profiles at the paper's
snapshot times, how far each front is from stationary at the end
(:func:`front_creep`) and where the spreading film's ridge falls near the domain
end (:func:`ridge_end_effect`); :func:`draw` shows both rows, the spreading one
on linear time axes with the onset of steady spreading (:func:`spreading_onset`),
and the short-time transient of Fig. S2 on log axes.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import xarray as xr

from ...model.parameters import Parameters
from ...run.config import RunConfig
from ...run.driver import default_times, simulate
from ..analysis import classify, observables, spreading_speed
from ..domains import DEFAULT_DOMAIN, domain_attrs, with_domain
from .style import T_LABEL, X_LABEL, pyplot, short_number

__all__ = [
    "build",
    "draw",
    "spreading_onset",
    "front_creep",
    "ridge_end_effect",
    "Creep",
    "RUNS",
    "SOFTNESS",
    "SNAPSHOT_TIMES",
    "SHORT_TIME",
]

NAME = "fig3"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "run"
FIGURE = "Fig. 3, S2"
DESCRIPTION = "time evolution at s = 1e4 for g = 1.3e-6 (arrest) and g = 5.3e-6 (spreading)"

#: The runs' growth rates (units of 1/T).
RUNS = {"arrest": 1.3e-6, "spread": 5.3e-6}
#: The substrate of both runs.
SOFTNESS = 1e4
#: The paper's snapshot times (units of T) of each run.
SNAPSHOT_TIMES = {
    "arrest": [0, 5.49e6, 1.37e7, 3.16e7, 4.44e8],
    "spread": [0, 1.3e6, 3.1e6, 1e7, 3e7, 5e7, 7e7, 9e7],
}
#: The end (units of T) of the short-time transient of Fig. S2 drawn on log axes.
SHORT_TIME = 2e6
#: Relative fall of the ridge height below its maximum that :func:`ridge_end_effect`
#: takes for the domain end's effect (the plateau's own wiggles are < 1e-3).
RIDGE_DROP = 0.01


class Creep(NamedTuple):
    """How a front still moves late in a run (:func:`front_creep`).

    Parameters
    ----------
    change : float
        Largest ``|r - r(t_end)| / r(t_end)`` over ``[t_end/3, t_end]``, the window
        of :func:`osmofilm.run.front.stationary_front` (dimensionless; that test
        calls the front stationary below its tolerance, 1e-3 by default).
    speed : float
        dr/dt at ``t_end`` from the fit below (L/T; NaN without a fit).
    decay_time : float
        e-folding time of dr/dt, from a fit of log(dr/dt) linear in t over the
        window (T; NaN if dr/dt does not decay there).
    limit : float
        ``r(t_end) + speed * decay_time``: where an exponentially slowing front
        stops (L; NaN without a decay).

    Examples
    --------
    >>> from osmofilm.study.figures.fig3 import Creep
    >>> Creep(change=0.025, speed=1.4e-9, decay_time=6.3e7, limit=380.8).limit
    380.8
    """

    change: float
    speed: float
    decay_time: float
    limit: float


def build(
    quick: bool,
    store=None,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run=simulate,
):
    """Run the arresting and the spreading film and keep what Fig. 3 shows.

    Parameters
    ----------
    quick : bool
        Shorter runs (1e8 and 3e7 instead of 4.44e8 and 9e7), on the same mesh.
    store, workers, progress :
        Unused (two single runs, no sweep); there for the common signature.
    domain : str
        A named domain choice of :data:`osmofilm.study.domains.DOMAINS`.
    run : callable
        :func:`~osmofilm.run.driver.simulate`, or a stand-in with its
        arguments ``(params, t_end, times=..., config=...)`` (the default
        configuration on the chosen domain).

    Returns
    -------
    xarray.Dataset
        For each run ``<r>`` in (arrest, spread): ``front_position_<r>``,
        ``ridge_position_<r>`` (L), ``volume_<r>``, ``biomass_<r>`` (h_a L),
        ``h_max_<r>``, ``ridge_height_<r>`` (h_a), ``contact_angle_<r>`` over
        ``time_<r>`` (T); ``h_<r>``, ``xi_<r>``, ``psi_<r>`` (h_a) over
        (``snapshot_<r>``, ``x_<r>``); attributes ``regime_<r>``, ``speed_<r>``,
        ``speed_error_<r>`` (L/T), ``front_creep_<field>_<r>`` (the fields of
        :func:`front_creep`), ``ridge_drop_time_<r>`` (T) and
        ``ridge_drop_distance_<r>`` (L) (:func:`ridge_end_effect`, NaN unless
        spreading), ``growth_rate_<r>`` (1/T), ``softness``,
        ``front_final_<r>``, ``h_max_final_<r>``, the run statistics,
        ``domain`` and ``domain_description``.

    Examples
    --------
    With short stand-in runs (the real ones take minutes):

    >>> from osmofilm.study.figures import fig3
    >>> def short(params, t_end, times, config):
    ...     return osmofilm.simulate(params, 1e3, times=times[times <= 1e3], config=config,
    ...                              domain=osmofilm.Domain(300))
    >>> ds = fig3.build(True, run=short)
    >>> ds.attrs["growth_rate_arrest"], ds.attrs["growth_rate_spread"], ds.attrs["softness"]
    (1.3e-06, 5.3e-06, 10000.0)
    >>> ds.h_spread.dims
    ('snapshot_spread', 'x_spread')
    """
    t_end = {"arrest": 1e8 if quick else 4.44e8, "spread": 3e7 if quick else 9e7}
    config = with_domain(RunConfig(), domain)
    ds = xr.Dataset()
    for name, g in RUNS.items():
        snaps = [t for t in SNAPSHOT_TIMES[name] if t <= t_end[name]]
        times = np.union1d(default_times(t_end[name], 60), snaps[1:])
        result = run(
            Parameters(softness=SOFTNESS, growth_rate=g),
            t_end[name],
            times=times,
            config=config,
        )
        obs = observables(result)
        dim = f"time_{name}"
        for var in (
            "front_position",
            "volume",
            "biomass",
            "h_max",
            "ridge_height",
            "ridge_position",
            "contact_angle",
        ):
            ds[f"{var}_{name}"] = (dim, obs[var].values, dict(obs[var].attrs))
        ds = ds.assign_coords({dim: (dim, obs.time.values, {"units": "T"})})
        snap = result.sel(time=snaps, method="nearest")
        xdim = f"x_{name}"
        ds = ds.assign_coords(
            {
                xdim: (xdim, result.x.values, {"units": "L"}),
                f"snapshot_{name}": (
                    f"snapshot_{name}",
                    snap.time.values,
                    {"long_name": "time of the profile snapshot", "units": "T"},
                ),
            }
        )
        for var in ("h", "xi", "psi"):
            ds[f"{var}_{name}"] = (
                (f"snapshot_{name}", xdim),
                snap[var].values,
                dict(result[var].attrs),
            )
        fit = spreading_speed(obs)
        regime = classify(obs)
        ds.attrs[f"regime_{name}"] = regime
        t_obs, r_obs = obs.time.values, obs.front_position.values
        creep = front_creep(t_obs, r_obs)
        for field, value in creep._asdict().items():
            ds.attrs[f"front_creep_{field}_{name}"] = value
        # Only a spreading front reaches the domain end; an arresting film's ridge
        # settles from above for other reasons.
        drop_t, drop_d = (
            ridge_end_effect(t_obs, r_obs, obs.ridge_height.values, float(result.x[-1]))
            if regime == "spreading"
            else (float("nan"), float("nan"))
        )
        ds.attrs[f"ridge_drop_time_{name}"] = drop_t
        ds.attrs[f"ridge_drop_distance_{name}"] = drop_d
        ds.attrs[f"speed_{name}"] = fit.speed
        ds.attrs[f"speed_error_{name}"] = fit.error
        ds.attrs[f"growth_rate_{name}"] = g
        ds.attrs[f"front_final_{name}"] = float(obs.front_position[-1])
        ds.attrs[f"h_max_final_{name}"] = float(obs.h_max[-1])
        ds.attrs[f"wall_time_s_{name}"] = float(result.attrs["stats_wall_time_s"])
        ds.attrs[f"steps_{name}"] = int(result.attrs["stats_steps"])
        ds.attrs[f"regrids_{name}"] = int(result.attrs["stats_regrids"])
    ds.attrs["softness"] = SOFTNESS
    ds.attrs["note"] = f"s = {SOFTNESS:g} from the h0max = 20 drop on [0, {config.domain.length:g}]"
    ds.attrs.update(domain_attrs(domain))
    return ds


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

    >>> from osmofilm.study.figures.fig3 import spreading_onset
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


def front_creep(t, r) -> Creep:
    """How far a front is from stationary at the end of a run, and where it heads.

    A front that arrests slows down exponentially; over the last 2/3 of the run
    its local speed dr/dt (finite differences of the samples) is fitted as
    ``exp(a + b t)``, which gives its speed at the end, its e-folding time
    ``-1/b`` and the position it tends to.

    Parameters
    ----------
    t, r : array_like, shape (K,)
        Sample times (units of T) and front positions (units of L); pairs with
        a non-finite entry are left out.

    Returns
    -------
    Creep
        NaN fields where they cannot be told (fewer than 3 forward local speeds
        in the window, or a speed that does not decay).

    Examples
    --------
    A front that approaches 100 with dr/dt decaying e-fold per 1e7:

    >>> from osmofilm.study.figures.fig3 import front_creep
    >>> t = np.linspace(0.0, 6e7, 61)
    >>> creep = front_creep(t, 100.0 - 50.0 * np.exp(-t / 1e7))
    >>> round(creep.decay_time / 1e7, 3), round(creep.limit, 3), round(creep.change, 4)
    (1.0, 100.0, 0.0665)
    >>> front_creep(t, 50.0 + 1e-6 * t).decay_time  # a steady front does not decay
    nan
    """
    t, r = np.asarray(t, float), np.asarray(r, float)
    ok = np.isfinite(t) & np.isfinite(r)
    t, r = t[ok], r[ok]
    nan = float("nan")
    if t.size < 3:
        return Creep(nan, nan, nan, nan)
    window = t >= t[-1] / 3.0
    change = float(np.max(np.abs(r[window] - r[-1])) / abs(r[-1]))
    mid, v = 0.5 * (t[1:] + t[:-1]), np.diff(r) / np.diff(t)
    sel = (mid >= t[-1] / 3.0) & (v > 0)
    if np.count_nonzero(sel) < 3:
        return Creep(change, nan, nan, nan)
    b, a = np.polyfit(mid[sel], np.log(v[sel]), 1)
    speed = float(np.exp(a + b * t[-1]))
    if not b < 0:
        return Creep(change, speed, nan, nan)
    decay = float(-1.0 / b)
    return Creep(change, speed, decay, float(r[-1] + speed * decay))


def ridge_end_effect(t, r, ridge_height, length: float, drop: float = RIDGE_DROP):
    """When the ridge of a spreading film starts to fall as its front nears the domain end.

    Near the end ``xi(far end)`` is no longer the undisturbed level, so the ridge
    height ``max(xi) - xi(far end)`` falls.  Its reference is the ridge with the
    front at mid-domain (the first sample with ``r >= length / 2``, far from both
    ends); the fall is the first later sample from which on the ridge stays more
    than ``drop`` (relative) below that.

    Parameters
    ----------
    t, r, ridge_height : array_like, shape (K,)
        Sample times (T), front positions (L) and ridge heights (h_a).
    length : float
        The domain length (units of L).
    drop : float
        Relative fall below the reference (dimensionless).

    Returns
    -------
    tuple of float
        (time in T, distance ``length - r`` of the front from the end then in L),
        or (NaN, NaN) if the front never reached mid-domain or the ridge does
        not fall so.

    Examples
    --------
    >>> from osmofilm.study.figures.fig3 import ridge_end_effect
    >>> t = np.linspace(0.0, 10.0, 11)
    >>> ridge = np.array([0, 5, 12, 10, 10, 10, 10, 9.8, 9, 7, 4.0])  # an early overshoot
    >>> ridge_end_effect(t, 100.0 * t, ridge, length=1000.0)
    (7.0, 300.0)
    >>> ridge_end_effect(t, 100.0 * t, np.full(11, 10.0), length=1000.0)
    (nan, nan)
    """
    t, r, ridge_height = (np.asarray(a, float) for a in (t, r, ridge_height))
    nan = float("nan")
    mid = np.flatnonzero(r >= 0.5 * length)
    if mid.size == 0 or not np.isfinite(ridge_height[mid[0]]):
        return nan, nan
    low = ridge_height < (1.0 - drop) * ridge_height[mid[0]]
    low[: mid[0] + 1] = False
    if not low[-1]:
        return nan, nan
    k = int(np.flatnonzero(~low)[-1]) + 1  # the first sample of the last stretch below
    return float(t[k]), float(length - r[k])


#: The paper's Fig. S2 transient at g = 1.3e-6, as the text reads it: r recedes
#: from 49 to 32 (units of L) while theta_h rises to ~2.6 (units of h_a/L).
PAPER_SHORT_TIME = "paper (Fig. S2): r 49 → 32, θ_h → ~2.6"


def _creep(ds: xr.Dataset, name: str) -> Creep:
    """The stored :func:`front_creep` of run ``name``, or (older files) computed."""
    stored = [ds.attrs.get(f"front_creep_{field}_{name}") for field in Creep._fields]
    if all(v is not None for v in stored):
        return Creep(*(float(v) for v in stored))
    return front_creep(ds[f"time_{name}"].values, ds[f"front_position_{name}"].values)


def _regime_note(ds: xr.Dataset, name: str, regime: str) -> str:
    """Text for the extension panel of a run the paper calls arrested: osmofilm's
    class and, if not arrested, how far from stationary the front ended."""
    creep = _creep(ds, name)
    t_end = float(ds[f"time_{name}"].values[-1])
    text = f"paper: arrested by t ≈ 4.4e8\nosmofilm, t = {t_end:.3g}: {regime}"
    if regime == "arrested" or not np.isfinite(creep.change):
        return text
    text += (
        f", still creeping:\nr moved {100 * creep.change:.2g} % over [t/3, t]"
        "\n(stationary: < 0.1 %)"
    )
    if np.isfinite(creep.limit):
        r_end = float(ds[f"front_position_{name}"].values[-1])
        text += (
            f"; dr/dt = {creep.speed:.2g} L/T,\ndecays e-fold per {creep.decay_time:.2g} T"
            f"\n→ r → {creep.limit:.4g} (+{100 * (creep.limit / r_end - 1):.2g} %)"
        )
    return text


def _short_times(ax, ds: xr.Dataset, name: str, paper: str | None) -> None:
    """Fig. S2: r, the ridge position and theta_h over t <= SHORT_TIME on log axes, with
    the sequence read off the samples (theta_h falls, r recedes, theta_h rises)."""
    t = ds[f"time_{name}"].values
    keep = (t > 0) & (t <= SHORT_TIME)
    tk = t[keep]
    r = ds[f"front_position_{name}"].values[keep]
    theta = ds[f"contact_angle_{name}"].values[keep]
    ax.plot(tk, r, "k", label="front r")
    if f"ridge_position_{name}" in ds:  # older files predate it
        ax.plot(tk, ds[f"ridge_position_{name}"].values[keep], "0.5", ls="--", label="ridge x")
    ax.set(
        xscale="log",
        xlabel="t / T (log)",
        ylabel="r, ridge position / L",
        title="short times (Fig. S2): r, ridge, θ_h",
    )
    ax_th = ax.twinx()
    ax_th.plot(tk, theta, "C1", label="θ_h")
    ax_th.set_ylabel("θ_h / (h_a/L)", color="C1")
    ax_th.tick_params(axis="y", colors="C1")
    lines = ax.get_lines() + ax_th.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=7, loc="upper left")
    if tk.size < 3 or not np.isfinite(r).any():
        return
    k_r = int(np.nanargmin(r))
    k_fall = int(np.nanargmin(theta[: k_r + 1]))
    k_rise = k_r + int(np.nanargmax(theta[k_r:]))
    text = (
        f"θ_h falls {theta[0]:.2f} → {theta[k_fall]:.2f} (t ≈ {tk[k_fall]:.1g}),\n"
        f"r recedes {r[0]:.0f} → {r[k_r]:.0f} (t ≈ {tk[k_r]:.1g}),\n"
        f"θ_h rises to {theta[k_rise]:.2f} (t ≈ {tk[k_rise]:.1g})"
    )
    if paper:
        text += f"\n{paper}"
    ax.text(0.02, 0.5, text, transform=ax.transAxes, fontsize=7, va="center", color="0.25")


def draw(ds: xr.Dataset):
    """Fig. 3 and S2: rows for the arresting and the spreading film.

    Columns: (a/b) film and substrate profiles, biomass profiles, (c/d) volume and
    biomass, front position, heights and contact angle, and the short-time
    transient of Fig. S2 (t <= :data:`SHORT_TIME` on log axes: r, the ridge
    position and theta_h).  The arresting film is shown on log time axes (it
    swells over decades), the spreading one on linear axes (its growth is
    linear), with the onset of steady spreading and the fall of the ridge as
    the front nears the domain end marked.  A run the paper calls arrested but
    that is not by osmofilm's classification says so on its extension panel.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig3 file; files without
        ``ridge_position_<r>`` or the creep attributes draw without the ridge
        position and compute the creep from the front).

    Returns
    -------
    matplotlib.figure.Figure
        2 x 6 panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig3
    >>> def short(params, t_end, times, config):
    ...     return osmofilm.simulate(params, 1e3, times=times[times <= 1e3], config=config,
    ...                              domain=osmofilm.Domain(300))
    >>> fig = fig3.draw(fig3.build(True, run=short))
    >>> fig.axes[0].get_title()
    '(a) g = 1.3e-06: surface h + ξ (solid), substrate ξ (dashed)'
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    fig, axes = plt.subplots(2, 6, figsize=(28, 8.8))
    # Files of osmofilm 0.2 and before (data/fig3-*.nc) predate these attributes.
    g = {name: float(ds.attrs.get(f"growth_rate_{name}", RUNS[name])) for name in RUNS}
    softness = float(ds.attrs.get("softness", SOFTNESS))
    for row, name in enumerate(("arrest", "spread")):
        ax_prof, ax_psi, ax_vol, ax_r, ax_h, ax_short = axes[row]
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
        if name == "arrest" and regime != "arrested":
            # The paper's arrest, not reached by osmofilm's test: name the run by
            # its measured class, and say how far from stationary it ended.
            info = f"measured regime: {regime}"
            ax_r.text(
                0.02,
                0.97,
                _regime_note(ds, name, regime),
                transform=ax_r.transAxes,
                va="top",
                fontsize=7,
                color="firebrick",
            )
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
            _ridge_drop(ax_h, ds, name, softness, scale)
        _short_times(ax_short, ds, name, PAPER_SHORT_TIME if name == "arrest" else None)
    fig.suptitle(
        f"Fig. 3, S2: active films at s = {short_number(softness)} (top: g = {g['arrest']:.2g},"
        f" the paper's arrest, log time; bottom: g = {g['spread']:.2g}, spreading, linear time;"
        " right: the short-time transient)",
        y=1.0,
    )
    fig.tight_layout()
    return fig


def _ridge_drop(ax, ds: xr.Dataset, name: str, softness: float, scale: float) -> None:
    """Mark where the ridge of the spreading run falls as its front nears the domain
    end (stored by :func:`build`, or found again in older files)."""
    t = ds[f"time_{name}"].values
    r = ds[f"front_position_{name}"].values
    ridge = ds[f"ridge_height_{name}"].values
    length = float(ds[f"x_{name}"].values[-1])
    when = float(ds.attrs.get(f"ridge_drop_time_{name}", np.nan))
    distance = float(ds.attrs.get(f"ridge_drop_distance_{name}", np.nan))
    if f"ridge_drop_time_{name}" not in ds.attrs:
        when, distance = ridge_end_effect(t, r, ridge, length)
    if not np.isfinite(when):
        return
    # The substrate's decay length sqrt((1 + sigma) s) with the file's tension ratio
    # (the default, 0.1, where the file does not say).
    sigma = float(ds.attrs.get("param_tension_ratio", 0.1))
    decay = float(np.sqrt((1.0 + sigma) * softness))
    ax.axvline(when / scale, color="C3", ls=":", lw=1)
    before = float(ridge[np.searchsorted(t, when) - 1])
    ax.text(
        0.1,
        0.03,
        f"dotted: ridge Δξ −{100 * RIDGE_DROP:.0f} % at t ≈ {when:.2g}, the front\n"
        f"{distance:.0f} L ≈ {distance / decay:.1f} √((1+σ)s) from the domain end: ξ(L)\n"
        f"is no longer undisturbed (Δξ {before:.0f} → {ridge[-1]:.0f} by t = {t[-1]:.2g})",
        transform=ax.transAxes,
        va="bottom",
        fontsize=7,
        color="C3",
    )
