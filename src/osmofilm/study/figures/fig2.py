"""Fig. 2 and S1: passive equilibria, the wetting ridge and the volume against softness.

Passive drops (g = 0) relax to t = 1e7 on substrates from rigid to very soft;
:func:`build` sweeps the softness and fits the ridge height's power law in each
regime, :func:`draw` shows profiles, the ridge height with the fits, and the
volume.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ...model.parameters import Parameters
from ...run.config import InitialDrop, MeshSettings, OutputSettings, RunConfig, StopRules
from ..domains import DEFAULT_DOMAIN, domain_attrs, with_domain
from ..sweeps import SweepSettings, sweep
from .style import S_LABEL, X_LABEL, pyplot

__all__ = ["build", "draw", "settings", "fit_power_law", "regime_ranges", "PASSIVE_REGIMES"]

NAME = "fig2"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 2, S1"
DESCRIPTION = (
    "passive equilibria: profiles, ridge height and volume vs s with fitted exponents per regime"
)

#: Softness ranges (lo, hi) of the three passive scaling regimes of the ridge height.
PASSIVE_REGIMES = {"rigid": (0.0, 1.0), "soft": (10.0, 1e4), "very_soft": (1e5, math.inf)}
#: Softnesses whose profiles are drawn (the nearest stored ones).
PROFILE_SOFTNESS = (1e-1, 1e3, 1e7)
#: The paper's initial volume V0 (units of h_a L), of the whole drop on [-L, L].
PAPER_VOLUME = 3.6e4


def fit_power_law(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(exponent, prefactor) of the least-squares fit y = a x^b in log-log space.

    Used for the scaling regimes of the ridge height with softness.

    Parameters
    ----------
    x, y : numpy.ndarray, shape (K,)
        Samples; pairs with a non-finite or non-positive entry are left out.

    Returns
    -------
    tuple of float
        (b, a), in the units y / x^b; (NaN, NaN) with fewer than 2 usable pairs.

    Examples
    --------
    >>> from osmofilm.study.figures.fig2 import fit_power_law
    >>> s = np.array([1e1, 1e2, 1e3, np.nan, 0.0])  # the last two are left out
    >>> b, a = fit_power_law(s, 3.0 * s**0.5)
    >>> round(b, 6), round(a, 6)
    (0.5, 3.0)
    >>> fit_power_law(np.array([1.0]), np.array([2.0]))
    (nan, nan)
    """
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if np.count_nonzero(ok) < 2:
        return float("nan"), float("nan")
    b, loga = np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)
    return float(b), float(np.exp(loga))


def settings(quick: bool) -> SweepSettings:
    """The sweep's run settings: passive drops of h0max = 100 to t = 1e7.

    Examples
    --------
    >>> from osmofilm.study.figures import fig2
    >>> mesh = fig2.settings(quick=True).config.mesh
    >>> mesh.resolved(osmofilm.Parameters()).fine_spacing  # the passive drops' layout
    0.25
    """
    return SweepSettings(
        t_end=1e7,
        config=RunConfig(
            mesh=MeshSettings(),
            output=OutputSettings(count=30),
            initial=InitialDrop(100.0),
            stop=StopRules(when_arrested=False),
        ),
    )


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
):
    """Sweep the softness of passive drops and reduce it to Fig. 2's quantities.

    Parameters
    ----------
    quick : bool
        10 softnesses instead of 19 (the same mesh).
    store : path
        The sweep's store folder.
    workers : int
        Local worker processes.
    progress : bool
        Show the sweep's progress.
    domain : str
        A named domain choice of :data:`osmofilm.study.domains.DOMAINS`.
    run_sweep : callable
        :func:`~osmofilm.study.sweeps.driver.sweep`, or a stand-in with its
        arguments such as
        :func:`~osmofilm.study.sweeps.synthetic.synthetic_sweep`.

    Returns
    -------
    xarray.Dataset
        Over (softness): ``ridge_height`` (h_a), ``volume``, ``volume_initial``
        (h_a L), ``contact_angle`` (h_a/L), ``status``; ``h``, ``xi`` (h_a)
        over (softness, profile_x); attributes ``exponent_<regime>``,
        ``prefactor_<regime>``, ``transition_<a>_<b>`` (softness where
        neighbouring fits cross), ``regime_range_<regime>`` (the fit range of
        softness), ``profile_softness`` (the profiles to draw), ``growth_rate``
        (0), ``time`` (T), ``domain`` and ``domain_description``.

    Examples
    --------
    On made-up points (a real sweep takes minutes):

    >>> from osmofilm.study.figures import fig2
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> ds = fig2.build(True, "store", run_sweep=synthetic_sweep)
    >>> ds.sizes["softness"], ds.attrs["regime_range_soft"].tolist()
    (10, [10.0, 10000.0])
    >>> fig2.build(True, "store", domain="centred-2000", run_sweep=synthetic_sweep).attrs["domain"]
    'centred-2000'
    >>> ds = fig2.build(True, "store", workers=2)  # doctest: +SKIP
    """
    softness = (
        np.array([1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7])
        if quick
        else np.logspace(-2, 7, 19)
    )
    base = Parameters(growth_rate=0.0)
    run_settings = with_domain(settings(quick), domain)
    sw = run_sweep(
        base,
        store=store,
        settings=run_settings,
        workers=workers,
        progress=progress,
        softness=softness,
    )
    ds = xr.Dataset(coords={"softness": sw.softness, "profile_x": sw.profile_x})
    ds["ridge_height"] = sw.final_ridge_height
    ds["volume"] = sw.final_volume
    ds["volume_initial"] = sw.volume.isel(sample_time=0)
    ds["contact_angle"] = sw.final_contact_angle
    ds["h"] = sw.final_h
    ds["xi"] = sw.final_xi
    ds["status"] = sw.status
    s, ridge = sw.softness.values, ds["ridge_height"].values
    fits = {}
    for regime, (lo, hi) in PASSIVE_REGIMES.items():
        sel = (s >= lo) & (s <= hi)
        fits[regime] = fit_power_law(s[sel], ridge[sel])
        ds.attrs[f"exponent_{regime}"] = fits[regime][0]
        ds.attrs[f"prefactor_{regime}"] = fits[regime][1]
        ds.attrs[f"regime_range_{regime}"] = np.array([lo, hi])
    # Transition softness: where neighbouring power laws cross.
    for a, b in (("rigid", "soft"), ("soft", "very_soft")):
        (ea, pa), (eb, pb) = fits[a], fits[b]
        ds.attrs[f"transition_{a}_{b}"] = (
            float(np.exp(np.log(pb / pa) / (ea - eb)))
            if np.isfinite(ea + eb) and ea != eb
            else float("nan")
        )
    ds.attrs["profile_softness"] = np.array(PROFILE_SOFTNESS)
    ds.attrs["growth_rate"] = base.growth_rate
    ds.attrs["time"] = float(sw.sample_time[-1])
    ds.attrs["note"] = (
        f"passive drops (g = 0), h0max = 100 on [0, {run_settings.length:g}], observables at "
        "t = 1e7 (quasi-equilibrium); ridge height depends on the domain "
        "for s >~ 1e6"
    )
    ds.attrs.update(domain_attrs(domain))
    return ds


def regime_ranges(ds: xr.Dataset) -> dict[str, tuple[float, float]]:
    """The passive regimes' softness ranges stored in ``ds`` (fig2 or figS3 data).

    Files of osmofilm 0.2 and before (the committed ``data/*.nc``) predate the
    ``regime_range_*`` attributes: they get :data:`PASSIVE_REGIMES`, the ranges
    they were built with.

    Parameters
    ----------
    ds : xarray.Dataset
        A fig2 or figS3 dataset.

    Returns
    -------
    dict of str to (float, float)
        Regime name to (lowest, highest) softness.

    Examples
    --------
    >>> import xarray as xr
    >>> from osmofilm.study.figures.fig2 import regime_ranges
    >>> regime_ranges(xr.Dataset(attrs={"regime_range_rigid": [0.0, 2.0]}))["rigid"]
    (0.0, 2.0)
    >>> regime_ranges(xr.Dataset())["soft"]  # an old file
    (10.0, 10000.0)
    """
    out = {}
    for name, default in PASSIVE_REGIMES.items():
        lo, hi = ds.attrs.get(f"regime_range_{name}", default)
        out[name] = (float(lo), float(hi))
    return out


def draw(ds: xr.Dataset):
    """Fig. 2: profiles at three softnesses, the ridge height with the regimes' power
    laws, and the volume (Fig. S1), all against softness.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig2 file).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig2
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> fig = fig2.draw(fig2.build(True, "store", run_sweep=synthetic_sweep))
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['x / L', 'softness s', 'softness s']
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(16, 5))
    s = ds.softness.values
    x = ds.profile_x.values
    # Files of osmofilm 0.2 and before predate the attribute.
    profile_softness = ds.attrs.get("profile_softness", PROFILE_SOFTNESS)
    for target in profile_softness:
        k = int(np.argmin(np.abs(np.log(s / target))))
        (line,) = axes[0].plot(x, ds.h[k] + ds.xi[k], label=f"surface, s = {s[k]:.3g}")
        axes[0].plot(x, ds.xi[k], "--", color=line.get_color())
    # The softest profile's far field: the model keeps int xi dx = 0, so a drop that
    # sinks in lifts the substrate far from it (the paper's profiles do not show this).
    k = int(np.argmin(np.abs(np.log(s / max(profile_softness)))))
    far = float(ds.xi.values[k][-1])
    if np.isfinite(far) and abs(far) > 1.0:
        axes[0].text(
            0.98,
            0.04,
            f"s = {s[k]:.3g}: far field lifted, ξ(L) = {far:+.1f}\n"
            "(∫ξ dx = 0: the drop sinks, the far field rises)",
            transform=axes[0].transAxes,
            ha="right",
            va="bottom",
            fontsize=7,
            color="dimgrey",
        )
    axes[0].set(
        xlim=(0, 400),
        xlabel=X_LABEL,
        ylabel="height / h_a",
        title="(a) passive equilibria (solid: h + ξ, dashed: ξ)",
    )
    axes[0].legend(fontsize=7, loc="upper right")
    axes[1].loglog(s, ds.ridge_height, "o", label="osmofilm")

    for regime, (lo, hi) in regime_ranges(ds).items():
        b, a = ds.attrs[f"exponent_{regime}"], ds.attrs[f"prefactor_{regime}"]
        sel = (s >= lo) & (s <= hi)
        if np.isfinite(b) and sel.any():
            xs = s[sel]
            axes[1].loglog(xs, a * xs**b, "-", label=f"{regime}: s^{b:.2f}")
            if regime == "very_soft" and xs.size > 1:
                # The paper's exponent -1 through the fit's first point, so the two
                # slopes are read side by side.
                y0 = a * xs[0] ** b
                axes[1].loglog(xs, y0 * (xs / xs[0]) ** -1.0, "k:", label="paper: s^-1")
                axes[1].text(
                    xs[-1],
                    0.8 * y0 * (xs[-1] / xs[0]) ** -1.0,
                    f"fit s^{b:.2f} vs\npaper s^-1",
                    fontsize=7,
                    ha="right",
                    va="top",
                    color="dimgrey",
                )
    for key in ("transition_rigid_soft", "transition_soft_very_soft"):
        if np.isfinite(ds.attrs.get(key, np.nan)):
            axes[1].axvline(ds.attrs[key], color="grey", ls="--")
    axes[1].set(
        xlabel=S_LABEL,
        ylabel="ridge height Δξ / h_a",
        title="(b) wetting ridge (Fig. 2d; dashed: fitted transitions)",
    )
    axes[1].legend(fontsize=7, loc="lower center")
    # The runs cover the half [0, L] of a drop mirrored at x = 0; the paper's V0 is
    # that of the whole drop on [-L, L], twice the half's.
    axes[2].semilogx(s, 2 * ds.volume, "o-", label="whole drop 2V, equilibrium")
    axes[2].semilogx(s, 2 * ds.volume_initial, "k--", label="whole drop 2V, initial")
    axes[2].axhline(PAPER_VOLUME, color="C3", ls=":", label=f"paper: V0 ≈ {PAPER_VOLUME:.2g}")
    v0, length = 2 * float(ds.volume_initial.values[0]), float(x[-1])
    for key in ("transition_rigid_soft", "transition_soft_very_soft"):
        if np.isfinite(ds.attrs.get(key, np.nan)):
            axes[2].axvline(ds.attrs[key], color="grey", ls="--")
    axes[2].set(
        xlabel=S_LABEL,
        ylabel="2V / (h_a L), whole drop on [-L, L]",
    )
    axes[2].set_title(
        f"(c) volume (Fig. S1): 2V0 = {v0:.3g}, {100 * (v0 / PAPER_VOLUME - 1):+.1f} % from the "
        f"paper's V0\n(2V counts the precursor film h ≈ 1 on [-L, L]: ≈ 2L = {2 * length:g})",
        fontsize=10,
    )
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    return fig
