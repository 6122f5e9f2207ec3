"""The paper's figures as named, documented studies: the registry and how to run one.

Each scenario is one module of :mod:`osmofilm.study.figures` (its builder beside
its drawing).  Its builder runs the simulations (through
:func:`osmofilm.study.sweeps.sweep`, so points are parallel, resumable and shared
between scenarios with equal settings), reduces them to the quantities the
figure shows and every parameter the drawing needs; :func:`run_scenario` writes
that as one netCDF dataset ``<name>-<quick|full>.nc``, which
:func:`osmofilm.study.plot.plot_file` draws.  Every scenario has a ``quick``
resolution (minutes on 2 cores) and a ``full`` one (the paper's parameter
ranges), and runs on one of the named domain choices of
:mod:`osmofilm.study.domains` (a file of a choice other than the default is
``<name>-<quick|full>-<domain>.nc``).
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import xarray as xr

from ..defaults import SCENARIO_OUT
from ..hints import unknown_name_message
from ..io.results import save
from ..model.parameters import Parameters
from ..model.spec import DEFAULT_MODEL, model_parameters
from ..run.config import RunConfig, numerics_summary
from ..run.driver import simulate
from ..version import __version__
from .domains import DEFAULT_DOMAIN, domain_choice
from .figures import (
    fig2,
    fig3,
    fig4,
    fig4_boundary,
    fig4_cases,
    fig4_radial,
    fig4_regions,
    fig5,
    fig6,
    figS3,
)

__all__ = ["SCENARIOS", "Scenario", "numerics_summary", "run_scenario", "scenario_file_name"]


@dataclass(frozen=True)
class Scenario:
    """One of the paper's figures as a study: its name, what it shows, how to
    compute its dataset and how to draw it.

    The scenarios are the values of :data:`SCENARIOS`; run one with
    :func:`run_scenario` (or ``osmofilm scenario <name>``) and draw it with
    :func:`osmofilm.study.plot.plot_file`.

    Attributes
    ----------
    name : str
        Key in :data:`SCENARIOS` and stem of the output file (``fig2``, ``fig3``,
        ``fig4``, ``fig4-cases``, ``fig4-boundary``, ``fig4-regions``, ``fig4-radial``,
        ``figS3``, ``fig5``, ``fig6``).
    figure : str
        The figures of the paper (and its SI) it reproduces, e.g. ``"Fig. 3, S2"``.
    description : str
        One line on what is computed.
    build : callable
        ``build(quick, store, workers, progress, *, domain) -> xarray.Dataset``:
        runs the simulations (sweeps keep their points in the folder ``store``)
        on the named domain choice and reduces them to the figure's quantities.
    runs : {'sweep', 'run'} or None
        What ``build`` computes with, which :func:`run_scenario` passes through
        to record its numerics: 'sweep' (``build``'s ``run_sweep``, by default
        :func:`osmofilm.sweep <osmofilm.study.sweeps.driver.sweep>`), 'run'
        (``build``'s ``run``, by default :func:`osmofilm.simulate`) or None
        (``build`` records them itself).
    draw : callable
        ``draw(dataset) -> matplotlib.figure.Figure``: the figure of what
        ``build`` returned (or of its file).

    Examples
    --------
    >>> from osmofilm.study.scenarios import SCENARIOS, Scenario
    >>> sorted(SCENARIOS)  # doctest: +NORMALIZE_WHITESPACE
    ['fig2', 'fig3', 'fig4', 'fig4-boundary', 'fig4-cases', 'fig4-radial', 'fig4-regions',
     'fig5', 'fig6', 'figS3']
    >>> fig3 = SCENARIOS["fig3"]
    >>> isinstance(fig3, Scenario), fig3.figure
    (True, 'Fig. 3, S2')
    >>> fig3.description
    'time evolution at s = 1e4 for g = 1.3e-6 (arrest) and g = 5.3e-6 (spreading)'
    >>> fig3.draw.__module__
    'osmofilm.study.figures.fig3'
    """

    name: str
    figure: str
    description: str
    build: Callable[[bool, Path, int, bool], xr.Dataset]
    draw: Callable
    runs: str | None = None

    @classmethod
    def of(cls, module) -> Scenario:
        """The scenario of a figure module (its ``NAME``, ``FIGURE``,
        ``DESCRIPTION``, ``build``, ``draw`` and ``RUNNER``).

        Examples
        --------
        >>> from osmofilm.study.figures import fig5
        >>> from osmofilm.study.scenarios import Scenario
        >>> Scenario.of(fig5).name
        'fig5'
        """
        return cls(
            module.NAME, module.FIGURE, module.DESCRIPTION, module.build, module.draw, module.RUNNER
        )


#: The scenarios by name (fig2, fig3, fig4, fig4-cases, fig4-boundary, fig4-regions,
#: fig4-radial, figS3, fig5, fig6), see :class:`Scenario`.
SCENARIOS: dict[str, Scenario] = {
    m.NAME: Scenario.of(m)
    for m in (
        fig2,
        fig3,
        fig4,
        fig4_cases,
        fig4_boundary,
        fig4_regions,
        fig4_radial,
        figS3,
        fig5,
        fig6,
    )
}


def scenario_file_name(name: str, quick: bool = True, domain: str = DEFAULT_DOMAIN) -> str:
    """The file name of a scenario's dataset: ``<name>-<quick|full>.nc`` on the default
    domain choice, ``<name>-<quick|full>-<domain>.nc`` on another.

    Raises
    ------
    ValueError
        An unknown domain choice (with the nearest known one).

    Examples
    --------
    >>> from osmofilm.study.scenarios import scenario_file_name
    >>> scenario_file_name("fig3", quick=False)
    'fig3-full.nc'
    >>> scenario_file_name("fig3", domain="centred-2000")
    'fig3-quick-centred-2000.nc'
    """
    domain_choice(domain)  # an unknown name fails here, with the nearest known one
    stem = f"{name}-{'quick' if quick else 'full'}"
    return f"{stem}.nc" if domain == DEFAULT_DOMAIN else f"{stem}-{domain}.nc"


#: The scenarios whose data come (also) from the steady solvers (verdicts, phase
#: boundaries, travelling fronts): ``model=`` reaches them through their hooks
#: (:func:`_steady_hooks`).
STEADY_SCENARIOS = frozenset({"fig4", "fig4-boundary", "fig4-cases", "fig4-radial", "fig4-regions"})


def _with_model(function: Callable, model: str) -> Callable:
    """``function`` called with ``model=model`` and every Parameters argument in the
    model's class (a verdict inside reads the model from its run)."""

    def convert(value):
        return _in_model(value, model) if isinstance(value, Parameters) else value

    def with_model(*args, **kwargs):
        args = tuple(convert(a) for a in args)
        kwargs = {k: convert(v) for k, v in kwargs.items()}
        return function(*args, model=model, **kwargs)

    return with_model


def _steady_hooks(name: str, model: str) -> dict:
    """Keyword arguments for the ``build`` of scenario ``name`` that make its steady
    solvers (and the runs outside its sweeps) compute with ``model``."""
    if model == DEFAULT_MODEL or name not in STEADY_SCENARIOS:
        return {}
    from ..run.boundaries import phase_boundary
    from ..run.continuation import speed_curve
    from .figures import fig4_cases

    if name == "fig4":
        return {"cases": functools.partial(fig4_cases.build, runner=_with_model(simulate, model))}
    hooks = {
        "fig4-boundary": {"boundary": phase_boundary, "curves": speed_curve},
        "fig4-radial": {"boundary": phase_boundary},
        "fig4-regions": {"boundary": phase_boundary},
        "fig4-cases": {"runner": simulate},
    }[name]
    return {key: _with_model(function, model) for key, function in hooks.items()}


def _in_model(params, model: str):
    """``params`` (the paper's class, as a figure module builds them) as parameters of
    ``model``'s class: a variant's class extends the paper's, its own parameters at
    their defaults."""
    from ..model.spec import model_parameters

    cls = model_parameters(model)
    if params is None or isinstance(params, cls):
        return params
    return cls(**params.as_dict())


def _recording(
    runs: str | None, used: list, inner: Callable | None = None, model: str = DEFAULT_MODEL
) -> dict:
    """Keyword arguments for a scenario's ``build`` that pass its sweeps (``run_sweep``)
    or runs (``run``) through ``inner`` (default :func:`osmofilm.sweep
    <osmofilm.study.sweeps.driver.sweep>` or :func:`osmofilm.simulate`), noting the
    numerics of each in ``used``, and computing with ``model``."""
    if runs == "sweep":
        from .sweeps.driver import sweep

        sweep = inner or sweep

        def recording_sweep(*args, **kwargs):
            settings = kwargs.get("settings")
            if settings is not None:
                used.append(numerics_summary(settings.t_end, settings.config))
                if model != DEFAULT_MODEL:
                    kwargs["settings"] = dataclasses.replace(settings, model=model)
            if model != DEFAULT_MODEL:
                if args:
                    args = (_in_model(args[0], model), *args[1:])
                if "base" in kwargs:
                    kwargs["base"] = _in_model(kwargs["base"], model)
            return sweep(*args, **kwargs)

        return {"run_sweep": recording_sweep}
    if runs == "run":
        run = inner or simulate

        def recording_run(*args, **kwargs):
            if model != DEFAULT_MODEL:
                kwargs["model"] = model
                if args:
                    args = (_in_model(args[0], model), *args[1:])
                if "params" in kwargs:
                    kwargs["params"] = _in_model(kwargs["params"], model)
            ds = run(*args, **kwargs)
            config = RunConfig.from_dataset(ds)
            used.append(numerics_summary(config.t_end, config))
            return ds

        return {"run": recording_run}
    return {}


def run_scenario(
    name: str,
    quick: bool = True,
    out=SCENARIO_OUT,
    workers: int = 2,
    progress: bool = True,
    domain: str = DEFAULT_DOMAIN,
    model: str = DEFAULT_MODEL,
) -> tuple[xr.Dataset, Path]:
    """Run scenario ``name`` and write ``out/<name>-<quick|full>.nc``; returns (dataset, path).

    On a domain choice other than the default the file is
    ``out/<name>-<quick|full>-<domain>.nc`` (:func:`scenario_file_name`).

    Sweeps keep their points in ``out/store/<quick|full>``, so an interrupted
    scenario resumes and scenarios with equal settings share runs (fig4 and
    figS3 share all of them).  ``quick`` takes minutes on 2 cores; ``full``
    covers the paper's parameter ranges and takes far longer.

    Parameters
    ----------
    name : str
        A key of :data:`SCENARIOS`: 'fig2', 'fig3', 'fig4', 'fig4-cases', 'fig4-boundary',
        'fig4-radial', 'figS3', 'fig5' or 'fig6'.
    quick : bool
        The quick resolution (shorter runs and, for most scenarios, fewer points
        or a coarser fine spacing) instead of the full one.
    out : path
        Output folder (default ``osmofilm-scenarios``).
    workers : int
        Local worker processes of the sweeps.
    progress : bool
        Show the sweeps' progress on stderr.
    domain : str
        A named domain choice of :data:`osmofilm.study.domains.DOMAINS`:
        'half-2000' (default: [0, 2000] with the mirror end at the drop's
        centre) or 'centred-2000' (the drop centred on [-1000, 1000], computed on
        [0, 1000]).
    model : str
        A registered model (default the paper's): every simulation, sweep and steady
        solver of the scenario computes with it (a variant's own parameters at their
        defaults), and the file is ``<name>-<quick|full>[-<domain>]-<model>.nc``.

    Returns
    -------
    dataset : xarray.Dataset
        The figure's data, in the model's units (lengths L, heights h_a, times
        T, speeds L/T, pressures gamma_h h_a / L^2), with attributes
        ``scenario``, ``figure``, ``description``, ``resolution``,
        ``numerics`` (:func:`numerics_summary` of each kind of run it made),
        ``osmofilm_version`` and ``Conventions`` added to what the figure
        module's ``build`` returns (its variables are listed there, e.g.
        :func:`osmofilm.study.figures.fig4.build`; among its attributes
        ``domain`` and ``domain_description``).
    path : pathlib.Path
        The file written (:func:`scenario_file_name`).

    Raises
    ------
    ValueError
        Unknown ``name`` or ``domain`` (with the nearest known one), or a
        domain choice other than the default for a scenario whose ``build``
        takes none; both before anything runs.

    Examples
    --------
    Running a scenario takes minutes even when quick, so only the call is shown
    (skipped here); a misspelt name fails at once:

    >>> from osmofilm.study.scenarios import run_scenario
    >>> ds, path = run_scenario("fig2", quick=True, workers=2)  # doctest: +SKIP
    >>> try:
    ...     run_scenario("Fig3")
    ... except ValueError as exc:
    ...     print(str(exc).split(" (")[0])
    unknown scenario 'Fig3'; did you mean 'fig3'?
    >>> try:
    ...     run_scenario("fig3", domain="centered")
    ... except ValueError as exc:
    ...     print(str(exc).split(" (")[0])
    unknown domain choice 'centered'; did you mean 'centred-2000'?
    """

    if name not in SCENARIOS:
        raise ValueError(unknown_name_message("scenario", name, SCENARIOS))
    scenario = SCENARIOS[name]
    file_name = scenario_file_name(name, quick, domain)  # checks the domain's name
    model_parameters(model)  # an unknown model fails here, naming the known ones
    if model != DEFAULT_MODEL:
        file_name = file_name[: -len(".nc")] + f"-{model}.nc"
    out = Path(out)
    resolution = "quick" if quick else "full"
    used: list[str] = []
    ds = scenario.build(
        quick,
        out / "store" / resolution,
        workers,
        progress,
        domain=domain,
        **_recording(scenario.runs, used, model=model),
        **_steady_hooks(name, model),
    )
    ds.attrs.update(
        model=model,
        scenario=name,
        figure=scenario.figure,
        description=scenario.description,
        resolution=resolution,
        numerics="; ".join(dict.fromkeys(used)) or ds.attrs.get("numerics", "not recorded"),
        osmofilm_version=__version__,
        Conventions="CF-1.8",
    )
    path = save(ds, out / file_name)
    return ds, path
