"""Fig. 4: the (s, g) phase diagram of the spreading speed, v(s) and j_o(x).

:func:`phase_sweep` runs the diagram (80 points, shared with Fig. S3 and the
phi_eq = 0.5 row of Fig. 6); :func:`build` keeps speeds, regimes and final
profiles, :func:`draw` shows the paper's six profile cases (the nearest stored
ones), the diagram, v(s) per g with error bars and osmotic flux profiles.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...model.parameters import Parameters
from ...run.config import MeshSettings, OutputSettings, RunConfig, StopRules
from ..domains import DEFAULT_DOMAIN, domain_attrs, with_domain
from ..sweeps import SweepSettings, sweep
from . import fig4_cases
from .style import (
    G_LABEL,
    REGIME_STYLE,
    S_LABEL,
    V_LABEL,
    X_LABEL,
    edges,
    nearest,
    pyplot,
    regime_legend,
)

__all__ = ["build", "draw", "phase_axes", "phase_settings", "phase_sweep"]

NAME = "fig4"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = "sweep"
FIGURE = "Fig. 4"
DESCRIPTION = "(s, g) phase diagram of the spreading speed; v(s); j_o(x)"

#: Profiles drawn in (a-f): the paper's cases, growth rates (1/T) by softnesses.
PROFILE_GROWTH_RATES = (6e-6, 2e-7)
PROFILE_SOFTNESS = (1e-2, 1e3, 1e7)
#: Osmotic flux profiles drawn in (i): the paper's g and its spreading and
#: arrested softness.
FLUX_GROWTH_RATE = 1.3e-6
FLUX_SOFTNESS = (300.0, 9000.0)


#: The verdict's evidence kept per cell: the sweep's variable and its name here.
VERDICT_VARIABLES = {
    "regime_source": "regime_source",
    "verdict_stepped": "regime_stepped",
    "verdict_reason": "verdict_reason",
    "verdict_steady_front": "steady_front",
    "verdict_steady_stability": "steady_stability",
    "verdict_steady_leading_growth_rate": "steady_leading_growth_rate",
    "verdict_steady_residual": "steady_residual",
    "verdict_front_speed": "front_speed",
}


def phase_axes(quick: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(softness, growth_rate) of the phase diagram (1, 1/T).

    The full diagram: 10 softnesses x 8 growth rates; the quick one a 5 x 5 subset
    of them (every other decade of s), cheaper by fewer points, not by a coarser
    mesh.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4 import phase_axes
    >>> softness, growth = phase_axes()
    >>> softness.size, growth.size, growth.max()
    (10, 8, np.float64(1.2e-05))
    >>> softness, growth = phase_axes(quick=True)
    >>> softness.tolist(), growth.tolist()
    ([0.01, 1.0, 100.0, 10000.0, 1000000.0], [5e-07, 1.3e-06, 2e-06, 5.3e-06, 1.2e-05])
    """
    if quick:
        return np.logspace(-2, 6, 5), np.array([5e-7, 1.3e-6, 2e-6, 5.3e-6, 1.2e-5])
    softness = np.logspace(-2, 7, 10)
    growth = np.array([5e-7, 1e-6, 1.3e-6, 2e-6, 3e-6, 5.3e-6, 8e-6, 1.2e-5])
    return softness, growth


def phase_settings(quick: bool) -> SweepSettings:
    """Run settings of the phase diagrams (Fig. 4, S3 and 6).

    The default mesh (the moving mesh for these active films, fine spacing
    0.125: fronts within 0.1 % of converged, benchmarks/convergence/REPORT.md);
    a coarser band would pin fronts to the nodes.  A run stops once its front is
    stationary or near the domain end, so the long full runs (to 1e9) cost only
    where the front still creeps, next to the arrest boundary.  The quick
    diagram runs to 1e8: shorter, on the same mesh (time stepping alone leaves
    the cells whose fronts creep next to the boundary undecided, 8 of 25; the
    verdict below decides them, as the full diagram does).  The full one samples
    240 log-spaced and 120 evenly spaced times (60 and 30 when quick), so that a
    fast front that reaches the domain end by t = 3e7 still has a late window for
    its speed fit (with 60 to 1e9 it had 3 samples there, and no speed).  Every
    cell is classed by :func:`osmofilm.verdict <osmofilm.study.analysis.verdict>`
    (``verdict=True``): time stepping, then Newton and the travelling front from
    the run's own last state, so that no cell's class contradicts the steady
    solvers and the creeping cells next to the boundary are decided.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4 import phase_settings
    >>> phase_settings(True).t_end, phase_settings(False).t_end, phase_settings(True).verdict
    (100000000.0, 1000000000.0, True)
    """
    return SweepSettings(
        verdict=True,
        t_end=1e8 if quick else 1e9,
        config=RunConfig(
            mesh=MeshSettings(),
            output=OutputSettings(count=60 if quick else 240),
            stop=StopRules(when_arrested=True),
        ),
    )


def phase_sweep(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
):
    """The (s, g) sweep that Fig. 4 and Fig. S3 reduce: :func:`phase_settings` on the
    named ``domain``.

    Parameters
    ----------
    quick, store, workers, progress, domain, run_sweep :
        As for :func:`build`.

    Returns
    -------
    xarray.Dataset
        The sweep's result over (softness, growth_rate).

    Examples
    --------
    >>> from osmofilm.study.figures.fig4 import phase_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> dict(phase_sweep(True, "store", run_sweep=synthetic_sweep).speed.sizes)
    {'softness': 5, 'growth_rate': 5}
    >>> sw = phase_sweep(True, "store", domain="centred-2000", run_sweep=synthetic_sweep)
    >>> float(sw.profile_x[-1])
    1000.0
    """
    softness, growth = phase_axes(quick)
    return run_sweep(
        Parameters(),
        store=store,
        settings=with_domain(phase_settings(quick), domain),
        workers=workers,
        progress=progress,
        softness=softness,
        growth_rate=growth,
    )


def build(
    quick: bool,
    store,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    run_sweep=sweep,
    cases=fig4_cases.build,
):
    """Run the phase diagram and keep what Fig. 4 shows.

    Parameters
    ----------
    quick : bool
        25 points to 1e8 instead of 80 to 1e9 (:func:`phase_axes`), the same mesh.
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
    cases : callable or None
        The paper's explicit cases of panels (a-f, i):
        :func:`osmofilm.study.figures.fig4_cases.build` (run on ``domain``, in
        the same store, so the fig4-cases scenario shares them), a stand-in such
        as :func:`~osmofilm.study.sweeps.synthetic.synthetic_cases`, or None
        (the panels then show the nearest cells of the diagram).

    Returns
    -------
    xarray.Dataset
        Over ``case`` (with cases): ``case_h``, ``case_xi`` (h_a) and
        ``case_osmotic_flux`` (h_a/T) over (case, case_x) at ``case_time`` (T:
        an arrested case's last time, a spreading one's last snapshot before its
        front passes 0.6 of the domain), ``case_front`` and ``case_ridge`` (L)
        then, ``case_regime``, ``case_paper_regime``, ``case_regime_source``,
        ``case_speed`` (L/T), ``case_front_final`` (L), ``case_t_final`` (T),
        ``case_growth_rate`` and ``case_softness``.
        Over (softness, growth_rate): ``speed``, ``speed_error`` (L/T),
        ``regime`` (:func:`osmofilm.verdict <osmofilm.study.analysis.verdict>`),
        ``regime_source`` ('time stepping' or 'steady solver'), the verdict's
        evidence ``regime_stepped`` (time stepping's class), ``verdict_reason``,
        ``steady_front`` (L), ``steady_stability``,
        ``steady_leading_growth_rate`` (1/T), ``steady_residual``,
        ``front_speed`` (the travelling front's, L/T), ``status``, ``t_final``
        (T), ``front_final`` (L);
        ``osmotic_flux`` (h_a/T) and ``h`` (h_a) over (softness, growth_rate,
        profile_x); attributes ``profile_growth_rates``, ``profile_softness``
        (the profile cases to draw), ``flux_growth_rate`` and ``flux_softness``
        (the flux profiles to draw), ``domain`` and ``domain_description``.

    Examples
    --------
    >>> from osmofilm.study.figures import fig4
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_cases
    >>> ds = fig4.build(True, "store", run_sweep=synthetic_sweep, cases=synthetic_cases)
    >>> ds.h.dims, ds.attrs["flux_growth_rate"]
    (('softness', 'growth_rate', 'profile_x'), 1.3e-06)
    """
    sw = phase_sweep(quick, store, workers, progress, domain=domain, run_sweep=run_sweep)
    ds = xr.Dataset(
        coords={"softness": sw.softness, "growth_rate": sw.growth_rate, "profile_x": sw.profile_x}
    )
    for var in ("speed", "speed_error", "regime", "status", "t_final"):
        ds[var] = sw[var]
    for var, name in VERDICT_VARIABLES.items():
        if var in sw:
            ds[name] = sw[var]
    ds["front_final"] = sw.final_front_position
    ds["osmotic_flux"] = sw.final_osmotic_flux
    ds["h"] = sw.final_h
    ds.attrs.update(
        profile_growth_rates=np.array(PROFILE_GROWTH_RATES),
        profile_softness=np.array(PROFILE_SOFTNESS),
        flux_growth_rate=FLUX_GROWTH_RATE,
        flux_softness=np.array(FLUX_SOFTNESS),
    )
    ds.attrs["note"] = (
        "speed: late-window slope of the front position (L/T), meaningful "
        "where regime == 'spreading'"
    )
    ds.attrs.update(domain_attrs(domain))
    if cases is not None:
        ds = ds.merge(
            _case_variables(cases(quick, store, workers, progress, domain=domain, domains=[domain]))
        )
    return ds


def _case_variables(cs: xr.Dataset) -> xr.Dataset:
    """The explicit cases' last profiles and results, renamed for the fig4 file."""
    cs = cs.isel(domain=0)
    times = cs.snapshot_time.values  # (case, snapshot), NaN past a run's end
    # A spreading film is drawn at its last snapshot before the front passes 0.6 of
    # the domain (the paper shows fronts mid-way), an arrested one at its last time.
    length = float(cs.x.values[-1])
    last = []
    for k, t in enumerate(times):
        pick = int(np.flatnonzero(np.isfinite(t))[-1])
        front = cs.front_position.values[k]
        passed = np.flatnonzero(np.nan_to_num(front, nan=-1.0) >= 0.6 * length)
        if passed.size:
            t_mid = float(cs.sample_time.values[k, passed[0]])
            before = np.flatnonzero(np.isfinite(t) & (t <= t_mid))
            pick = int(before[-1]) if before.size else pick
        last.append(pick)
    last = np.array(last)
    out = xr.Dataset(
        coords={
            "case": cs.case.values,
            "case_x": ("case_x", cs.x.values, dict(cs.x.attrs)),
        }
    )
    for name in ("h", "xi", "osmotic_flux"):
        values = np.stack([cs[name].values[k, last[k]] for k in range(last.size)])
        out[f"case_{name}"] = (("case", "case_x"), values, dict(cs[name].attrs))
    drawn = np.array([times[k, last[k]] for k in range(last.size)])
    out["case_time"] = ("case", drawn, {"long_name": "time of the drawn profiles", "units": "T"})
    at = [int(np.nanargmin(np.abs(cs.sample_time.values[k] - drawn[k]))) for k in range(last.size)]
    for name, new in (("front_position", "case_front"), ("ridge_position", "case_ridge")):
        out[new] = (
            "case",
            [cs[name].values[k, at[k]] for k in range(last.size)],
            {"long_name": f"{name.replace('_', ' ')} at case_time", "units": "L"},
        )
    for name, new in (
        ("regime", "case_regime"),
        ("paper_regime", "case_paper_regime"),
        ("regime_source", "case_regime_source"),
        ("speed", "case_speed"),
        ("front_final", "case_front_final"),
        ("t_final", "case_t_final"),
        ("growth_rate", "case_growth_rate"),
        ("softness", "case_softness"),
    ):
        out[new] = ("case", cs[name].values, dict(cs[name].attrs))
    return out


def _draw_case(ax, ds, case: str, letter: str) -> None:
    """One of panels (a-f): the case's film surface and substrate at its last time."""
    x = ds.case_x.values
    c = ds.sel(case=case)
    h, xi = c.case_h.values, c.case_xi.values
    r = float(c.case_front)
    ax.fill_between(x, xi, xi + h, color="C0", alpha=0.35, lw=0)
    ax.plot(x, xi + h, "C0", label="film surface h + ξ")
    ax.plot(x, xi, "C1", ls="--", label="substrate ξ")
    xmax = min(x[-1], max(150.0, 1.25 * r)) if np.isfinite(r) else x[-1]
    regime, paper = str(c.case_regime.values), str(c.case_paper_regime.values)
    text = f"osmofilm: {regime}"
    if regime == "spreading":
        text += f", v = {float(c.case_speed):.3g}"
    if "steady" in str(c.case_regime_source.values):
        text += " (steady solver)"
    colour = "k" if regime == paper else "C3"
    text += f"; paper: {paper}" + ("" if regime == paper else " (DIFFERS)")
    ax.set(
        xlim=(0, xmax),
        xlabel=X_LABEL,
        ylabel="height / h_a",
    )
    ax.set_title(
        f"({letter}) s = {float(c.case_softness):.3g}, g = {float(c.case_growth_rate):.2g}, "
        f"t = {float(c.case_time):.3g}\n{text}",
        fontsize=9,
        color=colour,
    )
    ax.legend(fontsize=7, loc="upper right")


def _draw_flux_cases(ax, ds) -> None:
    """Panel (i) from the explicit cases: j_o at the drawn time, the ridge dotted."""
    curves = []
    for case in fig4_cases.FLUX_CASES:
        c = ds.sel(case=case)
        label = (
            f"s = {float(c.case_softness):g}: {c.case_regime.values}, t = {float(c.case_time):.2g}"
        )
        curves.append((c.case_osmotic_flux.values, float(c.case_ridge), label))
    fig4_cases.flux_panel(ax, ds.case_x.values, curves)


def draw(ds: xr.Dataset):
    """Fig. 4: (a-f) the paper's explicit cases (film surface and substrate at their
    last time; files without them: the diagram's nearest cells, h only), (g) phase
    diagram (cells the steady solvers decided ringed, :func:`osmofilm.verdict
    <osmofilm.study.analysis.verdict>`), (h) v(s) with error bars, (i) j_o
    profiles with the ridge.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig4 file).

    Returns
    -------
    matplotlib.figure.Figure
        Nine panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig4
    >>> from osmofilm.study.sweeps.synthetic import synthetic_sweep
    >>> from osmofilm.study.sweeps.synthetic import synthetic_cases
    >>> fig = fig4.draw(fig4.build(True, "store", run_sweep=synthetic_sweep, cases=synthetic_cases))
    >>> fig.axes[6].get_title()
    '(g) phase diagram: colour = v where spreading'
    >>> matplotlib.pyplot.close(fig)
    """
    plt = pyplot()
    fig = plt.figure(figsize=(18, 13))
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 1.35])
    softness, growth = ds.softness.values, ds.growth_rate.values
    regime = ds.regime.values.astype(str)  # (softness, growth_rate)
    speed = ds.speed.values
    error = ds.speed_error.values if "speed_error" in ds else np.zeros_like(speed)
    x = ds.profile_x.values
    # (a-f): the paper shows g = 6e-6 (spreading) and g = 2e-7 (arrested) for
    # s = 1e-2, 1e3, 1e7; draw the nearest stored cases (h only: xi is not stored).
    # Files of osmofilm 0.2 and before (data/fig4-*.nc) predate the attributes.
    growths = ds.attrs.get("profile_growth_rates", PROFILE_GROWTH_RATES)
    softnesses = ds.attrs.get("profile_softness", PROFILE_SOFTNESS)
    cases = [(float(g), float(s)) for g in growths for s in softnesses]
    explicit = "case_h" in ds
    for n, (g_target, s_target) in enumerate(cases):
        ax = fig.add_subplot(grid[n // 3, n % 3])
        if explicit:
            _draw_case(ax, ds, "abcdef"[n], "abcdef"[n])
            continue
        i, j = nearest(softness, s_target), nearest(growth, g_target)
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
        edges(softness, True),
        edges(growth, True),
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
    legend = regime_legend(ax, regime[regime != "spreading"], loc="upper right", framealpha=0.9)
    if "regime_source" in ds:  # files of osmofilm.verdict: ring the steady solver's cells
        steady = ds.regime_source.values.astype(str).T == "steady solver"
        if steady.any():
            ring = ax.plot(
                S[steady],
                G[steady],
                marker="o",
                ms=12,
                ls="none",
                mfc="none",
                mec="C3",
                label="decided by the steady solver",
            )[0]
            handles = list(legend.legend_handles) if legend is not None else []
            ax.legend(handles=handles + [ring], loc="upper right", fontsize=7, framealpha=0.9)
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
    # (i) j_o profiles: the paper shows s = 300 (spreading) and 9000 (arrested) at
    # g = 1.3e-6 (files of osmofilm 0.2 and before predate the attributes).
    ax = fig.add_subplot(grid[2, 2])
    if explicit:
        _draw_flux_cases(ax, ds)
        fig.suptitle(
            "Fig. 4: dynamical phase behaviour ((a-f, i) the paper's explicit cases: "
            "spreading ones mid-way, arrested ones at their last time; (g, h) the diagram's runs)",
            y=1.0,
        )
        fig.tight_layout()
        return fig
    j = nearest(growth, float(ds.attrs.get("flux_growth_rate", FLUX_GROWTH_RATE)))
    s_spread, s_other = (float(v) for v in ds.attrs.get("flux_softness", FLUX_SOFTNESS))
    picks = []
    spreading = np.flatnonzero(regime[:, j] == "spreading")
    if spreading.size:
        picks.append(spreading[nearest(softness[spreading], s_spread)])
    other = np.flatnonzero(regime[:, j] != "spreading")
    if other.size:
        picks.append(other[nearest(softness[other], s_other)])
    arrested = np.flatnonzero(regime[:, j] == "arrested")
    if arrested.size and (not picks or regime[picks[-1], j] != "arrested"):
        picks.append(arrested[nearest(softness[arrested], s_other)])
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
