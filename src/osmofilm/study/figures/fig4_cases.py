"""Fig. 4a-f and 4i: the paper's explicit cases, run as they are, on both domain readings.

The phase diagram's grid (:mod:`~osmofilm.study.figures.fig4`) holds neither
g = 6e-6 nor g = 2e-7, so the paper's six profile cases (a-f) and its two flux
cases (i) are run here one by one: each to its class (arrested, or a front near
the domain end), with h, xi, psi and j_o at fixed times, the front and the
wetting ridge over time, the class, the speed, and the paper's class beside it.
The full variant runs every case on both readings of the paper's domain
(:mod:`~osmofilm.study.domains`), the quick one on the default reading only.
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import xarray as xr

from ...io.results import load, save
from ...model.grid import uniform_grid
from ...model.parameters import Parameters
from ...run.config import OutputSettings, RunConfig, StopRules, numerics_summary
from ...run.driver import SimulationError, simulate
from ..analysis import classify, observables, ridge, spreading_speed, verdict
from ..domains import DEFAULT_DOMAIN, DOMAINS, describe_domain, domain_choice
from ..sweeps.settings import SweepSettings
from ..sweeps.store import point_name
from .style import REGIME_STYLE, T_LABEL, X_LABEL, pyplot

__all__ = [
    "build",
    "draw",
    "case_config",
    "flux_panel",
    "run_case",
    "CASES",
    "FLUX_CASES",
    "SNAPSHOT_TIMES",
]

NAME = "fig4-cases"
#: What ``build`` runs (``osmofilm.study.scenarios.run_scenario`` records their numerics):
#: 'sweep' (its ``run_sweep``), 'run' (its ``run``) or None (it records them itself).
RUNNER = None
FIGURE = "Fig. 4a-f, 4i"
DESCRIPTION = (
    "the paper's explicit Fig. 4 cases (a-f: g = 6e-6, 2e-7 at s = 1e-2, 1e3, 1e7; "
    "i: s = 300, 9000 at g = 1.3e-6), with h, xi, j_o, class and speed, on both domain readings"
)

#: The cases by panel: (growth rate (1/T), softness, the class the paper gives).
CASES: dict[str, tuple[float, float, str]] = {
    "a": (6e-6, 1e-2, "spreading"),
    "b": (6e-6, 1e3, "spreading"),
    "c": (6e-6, 1e7, "spreading"),
    "d": (2e-7, 1e-2, "arrested"),
    "e": (2e-7, 1e3, "arrested"),
    "f": (2e-7, 1e7, "arrested"),
    "i-300": (1.3e-6, 300.0, "spreading"),
    "i-9000": (1.3e-6, 9000.0, "arrested"),
}
#: Times (units of T) of the stored profiles; each run adds its last time.
SNAPSHOT_TIMES = (0.0, 1e6, 1e7, 1e8)
#: Spacing (units of L) of the uniform x on which profiles are stored.
PROFILE_SPACING = 0.5


def case_config(quick: bool, domain: str = DEFAULT_DOMAIN) -> tuple[float, RunConfig]:
    """(t_end, RunConfig) of every case: the default mesh and tolerances, to 1e9 with
    240 samples, stopped once arrested or 50 L before the domain end.

    Quick and full runs are the same (a shorter run would leave the arrested cases
    undecided: they arrest at 5e8-9e8); the quick variant runs fewer domains.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_cases import case_config
    >>> t_end, config = case_config(True, "centred-2000")
    >>> t_end, config.domain.length, config.stop.when_arrested
    (1000000000.0, 1000.0, True)
    """
    config = RunConfig(
        domain=domain_choice(domain),
        output=OutputSettings(count=240),
        stop=StopRules(when_arrested=True),
    )
    return 1e9, config


def _cache_name(params: Parameters, t_end: float, config: RunConfig) -> str:
    # The sweeps' point key (parameters, settings, residual backend, version).
    return point_name(params, SweepSettings(t_end=t_end, config=config)).replace(
        "point-", "case-", 1
    )


def run_case(
    growth_rate: float, softness: float, t_end: float, config: RunConfig, cache=None, run=simulate
) -> xr.Dataset:
    """One case's run, read from ``cache`` (a folder) when it was made before.

    A run that fails keeps the output it reached (its ``status`` says so); a
    finished one is written to ``cache`` so an interrupted scenario resumes.

    Parameters
    ----------
    growth_rate, softness : float
        The case (1/T, 1).
    t_end : float
        Last output time (units of T).
    config : RunConfig
        Its configuration (:func:`case_config`).
    cache : path, optional
        Folder of finished runs (``case-<hash>.nc``: parameters, t_end,
        configuration, version).
    run : callable
        :func:`~osmofilm.run.driver.simulate` or a stand-in with its arguments
        ``(params, t_end, config=...)``.

    Examples
    --------
    >>> from osmofilm.study.figures.fig4_cases import run_case
    >>> config = osmofilm.RunConfig(domain=osmofilm.Domain(300))
    >>> ds = run_case(6e-6, 1e3, 1e3, config)
    >>> ds.attrs["status"], float(ds.time[-1])
    ('completed', 1000.0)
    """
    params = Parameters(softness=softness, growth_rate=growth_rate)
    path = None if cache is None else Path(cache) / _cache_name(params, t_end, config)
    if path is not None and path.exists():
        return load(path, derived=True)
    try:
        ds = run(params, t_end, config=config)
    except SimulationError as exc:
        if isinstance(exc, KeyboardInterrupt):
            raise
        return exc.dataset
    if path is not None:
        save(ds, path)
    return ds


#: The steady solvers are asked only about runs at least this long (units of T):
#: their guess must be near its end state (:func:`osmofilm.verdict`'s ``min_time``).
STEADY_CHECK_AFTER = 1e8


def _steady_check(growth_rate, softness, ds, reduced, steady, front=None) -> dict:
    """The case's class by :func:`osmofilm.verdict` from its run's last state."""
    out = {
        "regime_stepped": reduced["regime"],
        "regime_source": "time stepping",
        "steady_front": np.nan,
    }
    if "checkpoint_h" not in ds:  # a stand-in without a state: time stepping only
        return out
    judged = verdict(
        ds,
        Parameters(softness=softness, growth_rate=growth_rate),
        min_time=STEADY_CHECK_AFTER,
        arrested=steady,
        front=front,
    )
    out.update(
        regime=judged.regime,
        regime_source=judged.source,
        steady_front=judged.steady_front,
        verdict_reason=judged.reason,
    )
    return out


def _run_job(job):
    return run_case(*job)


def _padded(values, size: int) -> np.ndarray:
    out = np.full(size, np.nan)
    out[: len(values)] = values
    return out


def _reduce(ds: xr.Dataset, x: np.ndarray, samples: int) -> dict:
    """The case's profiles at the snapshot times, its observables over its samples
    (NaN-padded to ``samples``) and its class, speed and run statistics."""
    obs = observables(ds)
    fit = spreading_speed(obs)
    t = ds.time.values
    snaps = [float(t[np.argmin(np.abs(t - s))]) for s in SNAPSHOT_TIMES if s <= t[-1]]
    snaps = list(dict.fromkeys(snaps + [float(t[-1])]))
    out = {}
    for name in ("h", "xi", "psi", "osmotic_flux"):
        prof = np.full((len(SNAPSHOT_TIMES) + 1, x.size), np.nan)
        for k, s in enumerate(snaps):
            prof[k] = np.interp(x, ds.x.values, ds[name].sel(time=s).values)
        out[name] = prof
    snap_t = np.full(len(SNAPSHOT_TIMES) + 1, np.nan)
    snap_t[: len(snaps)] = snaps
    out["snapshot_time"] = snap_t
    ridge_pos = np.array([ridge(ds.x.values, ds.xi.values[k])[1] for k in range(t.size)])
    series = {
        "front_position": obs.front_position.values,
        "ridge_position": ridge_pos,
        "ridge_height": obs.ridge_height.values,
        "contact_angle": obs.contact_angle.values,
        "h_max": obs.h_max.values,
        "volume": obs.volume.values,
    }
    for name, values in series.items():
        out[name] = _padded(values, samples)
    out["sample_time"] = _padded(t, samples)
    out.update(
        regime=classify(obs),
        speed=fit.speed,
        speed_error=fit.error,
        t_final=float(t[-1]),
        status=str(ds.attrs.get("status", "?")),
        steps=int(ds.attrs.get("stats_steps", -1)),
        wall_time_s=float(ds.attrs.get("stats_wall_time_s", np.nan)),
        front_final=float(obs.front_position.values[-1]),
        ridge_final=float(ridge_pos[-1]),
    )
    return out


def build(
    quick: bool,
    store=None,
    workers: int = 2,
    progress: bool = True,
    *,
    domain: str = DEFAULT_DOMAIN,
    domains=None,
    runner=simulate,
    steady=None,
    front=None,
):
    """Run the paper's explicit Fig. 4 cases and keep what panels a-f and i show.

    Parameters
    ----------
    quick : bool
        Run the cases on ``domain`` only, instead of on every reading of
        :data:`~osmofilm.study.domains.DOMAINS` (the runs are the same,
        :func:`case_config`).
    store : path, optional
        Folder whose ``cases`` subfolder keeps the finished runs.
    workers : int
        Processes running cases at once (1 with a stand-in ``run``).
    progress : bool
        Print a line per finished case on stderr.
    domain : str
        The reading drawn first (and the only one run when quick).
    domains : sequence of str, optional
        The readings to run (default: as ``quick`` says).
    runner : callable
        :func:`~osmofilm.run.driver.simulate` or a stand-in with its arguments
        ``(params, t_end, config=...)``.
    steady, front : callable, optional
        The steady solvers :func:`osmofilm.verdict
        <osmofilm.study.analysis.verdict>` asks from a case's last state once its
        run reached t = 1e8 (default :func:`~osmofilm.run.steady.arrested_state`,
        called with ``(params, guess=run, method='pinned')``, and
        :func:`~osmofilm.run.fronts.travelling_front`, ``(params, guess=run,
        speed=v0)``); the case's class is the verdict's (e.g. 'arrested' at a
        stable steady state whose front lies within 1 L of the run's last one).

    Returns
    -------
    xarray.Dataset
        Over (domain, case): ``regime`` (the verdict; ``regime_stepped``: time
        stepping's class; ``regime_source``: 'time stepping' or 'steady solver';
        ``verdict_reason``: the rule that decided),
        ``steady_front`` (L, NaN where not asked), ``paper_regime``, ``agrees`` (1 where
        the class is the paper's), ``speed``, ``speed_error`` (L/T), ``t_final``
        (T), ``front_final``, ``ridge_final`` (L), ``steps``, ``wall_time_s``;
        ``growth_rate`` (1/T) and ``softness`` over case; over (domain, case,
        snapshot, x): ``h``, ``xi``, ``psi`` (h_a) and ``osmotic_flux``
        (h_a/T), with ``snapshot_time`` (T) over (domain, case, snapshot);
        over (domain, case, sample), NaN after a run's last sample:
        ``sample_time`` (T), ``front_position``, ``ridge_position`` (L),
        ``ridge_height``, ``h_max`` (h_a), ``contact_angle`` (h_a/L) and
        ``volume`` (h_a L, half domain).  Attributes ``domain`` and
        ``domain_description`` (the first reading).

    Examples
    --------
    With a short stand-in run (the real ones take a few minutes in all):

    >>> from osmofilm.study.figures import fig4_cases
    >>> def short(params, t_end, config):
    ...     return osmofilm.simulate(params, 10.0, config=config.replace(
    ...         domain=osmofilm.Domain(200), output=osmofilm.OutputSettings(count=4)))
    >>> ds = fig4_cases.build(True, runner=short, progress=False)
    >>> ds.regime.dims, ds.sizes["case"], ds.attrs["domain"]
    (('domain', 'case'), 8, 'half-2000')
    >>> str(ds.paper_regime.sel(case="f").values)
    'arrested'
    """
    import sys

    if domains is None:
        domains = [domain] if quick else [domain] + [d for d in DOMAINS if d != domain]
    length = max(domain_choice(d).length for d in domains)
    x = uniform_grid(length, PROFILE_SPACING).nodes
    cache = None if store is None else Path(store) / "cases"
    jobs = []
    for d in domains:
        t_end, config = case_config(quick, d)
        for g, s, _ in CASES.values():
            jobs.append((g, s, t_end, config, cache, runner))
    if workers > 1 and runner is simulate:
        with ProcessPoolExecutor(min(workers, os.cpu_count() or 1)) as pool:
            results = list(pool.map(_run_job, jobs))
    else:
        results = [_run_job(job) for job in jobs]
    samples = max(ds.sizes["time"] for ds in results)
    reduced = []
    for job, ds in zip(jobs, results):
        r = _reduce(ds, x, samples)
        r.update(_steady_check(job[0], job[1], ds, r, steady, front))
        reduced.append(r)
        if progress:
            print(
                f"fig4-cases: g = {job[0]:g}, s = {job[1]:g}: {r['regime']} "
                f"(t = {r['t_final']:.3g}, {r['steps']} steps)",
                file=sys.stderr,
            )
    nd, nc = len(domains), len(CASES)

    def grid(key, dtype=float):
        return np.array([r[key] for r in reduced], dtype=dtype).reshape(
            (nd, nc) + np.shape(reduced[0][key])
        )

    cases = list(CASES)
    paper = np.array([c[2] for c in CASES.values()])
    regime = grid("regime", object).astype(str)
    ds = xr.Dataset(
        coords={
            "domain": ("domain", list(domains), {"long_name": "domain reading"}),
            "case": ("case", cases, {"long_name": "panel of the paper's Fig. 4"}),
            "snapshot": ("snapshot", np.arange(len(SNAPSHOT_TIMES) + 1)),
            "x": ("x", x, {"long_name": "position", "units": "L"}),
            "sample": ("sample", np.arange(samples)),
        }
    )
    ds["growth_rate"] = ("case", [c[0] for c in CASES.values()], {"units": "1/T"})
    ds["softness"] = ("case", [c[1] for c in CASES.values()], {"units": "1"})
    ds["paper_regime"] = ("case", paper, {"long_name": "the paper's class"})
    ds["regime"] = (("domain", "case"), regime, {"long_name": "osmofilm's class"})
    ds["agrees"] = (("domain", "case"), (regime == paper).astype("i1"), {"units": "1"})
    units = {
        "speed": "L/T",
        "speed_error": "L/T",
        "t_final": "T",
        "front_final": "L",
        "ridge_final": "L",
        "wall_time_s": "s",
        "steps": "1",
    }
    for key, unit in units.items():
        ds[key] = (("domain", "case"), grid(key), {"units": unit})
    ds["status"] = (("domain", "case"), grid("status", object).astype(str))
    ds["regime_stepped"] = (("domain", "case"), grid("regime_stepped", object).astype(str))
    ds["regime_source"] = (("domain", "case"), grid("regime_source", object).astype(str))
    reasons = [r.get("verdict_reason", "") for r in reduced]
    ds["verdict_reason"] = (
        ("domain", "case"),
        np.array(reasons, object).reshape(nd, nc).astype(str),
    )
    ds["steady_front"] = (("domain", "case"), grid("steady_front"), {"units": "L"})
    ds["snapshot_time"] = (("domain", "case", "snapshot"), grid("snapshot_time"), {"units": "T"})
    for key, unit in (("h", "h_a"), ("xi", "h_a"), ("psi", "h_a"), ("osmotic_flux", "h_a/T")):
        ds[key] = (("domain", "case", "snapshot", "x"), grid(key), {"units": unit})
    for key, unit in (
        ("front_position", "L"),
        ("ridge_position", "L"),
        ("ridge_height", "h_a"),
        ("contact_angle", "h_a/L"),
        ("h_max", "h_a"),
        ("volume", "h_a L"),
    ):
        ds[key] = (("domain", "case", "sample"), grid(key), {"units": unit})
    ds["sample_time"] = (("domain", "case", "sample"), grid("sample_time"), {"units": "T"})
    ds.attrs.update(
        numerics=numerics_summary(*case_config(quick, domains[0])),
        domain=domains[0],
        domain_description=describe_domain(domains[0]),
        snapshot_times=np.array(SNAPSHOT_TIMES),
        note=(
            "each case runs until arrested, 50 L before the domain end, or t_end; "
            "profiles at the snapshot times nearest SNAPSHOT_TIMES and at the last time"
        ),
    )
    return ds


#: The cases of panel (i) and their colours (the paper's dark and light green).
FLUX_CASES = {"i-300": "darkgreen", "i-9000": "yellowgreen"}


def flux_panel(ax, x, curves) -> None:
    """Panel (i): j_o profiles with their wetting ridge dotted.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    x : numpy.ndarray, shape (N,)
        Positions (units of L).
    curves : sequence of (j_o, ridge, label)
        Per case of :data:`FLUX_CASES`, in its order: j_o on ``x`` (h_a/T, shape
        (N,)), the ridge position (L) and the legend label.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from osmofilm.study.figures.fig4_cases import flux_panel
    >>> fig, ax = plt.subplots()
    >>> x = np.linspace(0.0, 500.0, 501)
    >>> flux_panel(ax, x, [(np.exp(-((x - 300.0) / 10.0) ** 2), 305.0, "s = 300")])
    >>> float(ax.get_xlim()[1])  # 1.1 x the ridge + 30
    365.5
    >>> plt.close(fig)
    """
    xmax = 0.0
    for (jo, ridge_x, label), colour in zip(curves, FLUX_CASES.values()):
        ax.plot(x, jo, color=colour, label=label)
        if np.isfinite(ridge_x):
            ax.axvline(ridge_x, color=colour, ls=":", lw=1)
            xmax = max(xmax, 1.1 * ridge_x + 30.0)
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set(
        xlim=(0.0, min(xmax, x[-1]) or x[-1]),
        xlabel=X_LABEL,
        ylabel="j_o / (h_a/T)",
        title="(i) osmotic flux, g = 1.3e-6 (dotted: wetting ridge)",
    )
    ax.legend(fontsize=8)


def _title(ds, d: int, case: str) -> tuple[str, str]:
    """Panel title and colour: the case, osmofilm's class (and speed) against the paper's."""
    g = float(ds.growth_rate.sel(case=case))
    s = float(ds.softness.sel(case=case))
    regime = str(ds.regime.isel(domain=d).sel(case=case).values)
    paper = str(ds.paper_regime.sel(case=case).values)
    text = f"g = {g:g}, s = {s:g}\nosmofilm: {regime}"
    if "regime_source" in ds and str(ds.regime_source.isel(domain=d).sel(case=case).values) != (
        "time stepping"
    ):
        text += " (steady solver)"
    if regime == "spreading":
        text += f", v = {float(ds.speed.isel(domain=d).sel(case=case)):.3g}"
    if regime == paper:
        return text + f"; paper: {paper}", "k"
    return text + f"\nDIFFERS from the paper: {paper}", "C3"


def draw(ds: xr.Dataset):
    """Fig. 4a-f and i from the explicit cases: substrate xi and film surface xi + h at
    the snapshot times (a-f), the osmotic flux j_o with the ridge marked (i), and
    class and speed on each domain reading.

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`build` returns (or a fig4-cases file).

    Returns
    -------
    matplotlib.figure.Figure
        Nine panels (not shown, not saved).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from osmofilm.study.figures import fig4_cases
    >>> from osmofilm.study.sweeps.synthetic import synthetic_cases
    >>> fig = fig4_cases.draw(synthetic_cases(True))
    >>> len(fig.axes)
    9
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    plt = pyplot()
    fig, axes = plt.subplots(3, 3, figsize=(13, 11))
    x = ds.x.values
    d0 = 0
    for ax, case in zip(axes[:2].ravel(), "abcdef"):
        times = ds.snapshot_time.isel(domain=d0).sel(case=case).values
        colours = plt.cm.viridis(np.linspace(0, 0.9, times.size))
        front = float(ds.front_final.isel(domain=d0).sel(case=case))
        xmax = min(x[-1], max(150.0, 1.25 * front)) if np.isfinite(front) else x[-1]
        for k, t in enumerate(times):
            if not np.isfinite(t):
                continue
            h = ds.h.isel(domain=d0, snapshot=k).sel(case=case).values
            xi = ds.xi.isel(domain=d0, snapshot=k).sel(case=case).values
            ax.plot(x, xi + h, color=colours[k], lw=1.2, label=f"t = {t:.2g}")
            ax.plot(x, xi, color=colours[k], lw=0.8, ls="--")
        text, colour = _title(ds, d0, case)
        ax.set_title(f"({case}) {text}", fontsize=8, color=colour)
        ax.set(xlim=(0, xmax), xlabel=X_LABEL, ylabel="xi + h (solid), xi (dashed) / h_a")
        ax.legend(fontsize=6, loc="upper right")
    curves = []
    for case in FLUX_CASES:
        if case not in ds.case:
            continue
        c = ds.isel(domain=d0).sel(case=case)
        last = int(np.flatnonzero(np.isfinite(c.snapshot_time.values))[-1])
        label = f"s = {float(c.softness):g}: {c.regime.values}, t = {float(c.t_final):.2g}"
        curves.append((c.osmotic_flux.values[last], float(c.ridge_final), label))
    flux_panel(axes[2, 0], x, curves)
    axes[2, 0].title.set_fontsize(8)
    ax = axes[2, 1]
    for case in ds.case.values:
        t = ds.sample_time.isel(domain=d0).sel(case=case).values
        r = ds.front_position.isel(domain=d0).sel(case=case).values
        ax.plot(t, r, label=str(case))
    ax.set(xscale="log", xlabel=T_LABEL, ylabel="front r / L", title="front position")
    ax.title.set_fontsize(8)
    ax.legend(fontsize=6, ncol=2)
    ax = axes[2, 2]
    cases = list(ds.case.values)
    for d, name in enumerate(ds.domain.values):
        for k, case in enumerate(cases):
            regime = str(ds.regime.isel(domain=d).sel(case=case).values)
            v = float(ds.speed.isel(domain=d).sel(case=case))
            y = v if regime == "spreading" and np.isfinite(v) else 0.0
            style = dict(REGIME_STYLE.get(regime, REGIME_STYLE["undecided"]))
            style["mec"] = f"C{d}"
            style["mfc"] = f"C{d}" if regime != "undecided" else "white"
            ax.plot(k + 0.15 * d, y, ms=6, **style)
        ax.plot([], [], "o", color=f"C{d}", label=str(name))
    ax.set_xticks(range(len(cases)), cases)
    ax.set(ylabel="speed v / (L/T) (0: not spreading)", title="class and speed by domain reading")
    ax.title.set_fontsize(8)
    ax.legend(fontsize=7)
    fig.suptitle(
        f"Fig. 4a-f, i: the paper's explicit cases, domain {ds.attrs.get('domain', '?')} "
        "(o spreading, x arrested, open square undecided)",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    return fig
