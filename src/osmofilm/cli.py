"""Command line interface: osmofilm run | resume | sweep | scenario | plot | info.

This is the only module that knows about ``sys.argv``.
"""

from __future__ import annotations

import argparse
import math
import re
import signal
import sys
import warnings
from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from . import defaults
from .hints import closest
from .io.results import (
    FileVersionWarning,
    WriteWarning,
    check_writable,
    load,
    save_or_rescue,
    to_si,
)
from .model.initial import drop_radius
from .model.parameters import PARAMETER_INFO, Parameters, Scales
from .run.config import (
    GEOMETRIES,
    Domain,
    InitialDrop,
    MeshSettings,
    OutputSettings,
    RunConfig,
    StopRules,
    check_file_parameters,
    grid_nodes,
)
from .run.driver import SimulationError, resume, simulate
from .run.trackers import Checkpoint, ProgressBar
from .solve.stepper import SolverSettings
from .study.analysis import observables
from .study.domains import DEFAULT_DOMAIN, DOMAINS
from .study.plot import plot_file
from .study.scenarios import SCENARIOS, run_scenario, scenario_file_name
from .study.sweeps import SweepSettings, sweep
from .version import __version__

DESCRIPTION = (
    "Biofilm spreading on soft, osmotically active substrates "
    "(thin-film model of Pietz, John & Thiele; SUNDIALS IDA)."
)

#: Exit code of a run or sweep ended by SIGINT/SIGTERM (128 + SIGINT, as shells use).
EXIT_INTERRUPTED = 130
#: simulate() stops when the front is this close to the domain end (its default).
STOP_DISTANCE = RunConfig().stop.front_distance

#: The README's main job, an active film on a soft substrate (Fig. 3b of the paper).
DEFAULT_RUN = dict(defaults.MAIN_JOB)
DEFAULT_T_END = defaults.MAIN_JOB_T_END
#: `osmofilm sweep`'s own default: shorter runs than a single run (on the same mesh: a
#: coarser band pins fronts to the nodes).
SWEEP_T_END = 3e7


#: What argparse takes for a negative number rather than an option: its own -1 and -.5, and
#: also -1e4, -1.5e-3 (argparse's pattern has no exponent, so ``--softness -1e4`` failed
#: with "expected one argument" instead of the value's own message).
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class _Parser(argparse.ArgumentParser):
    """argparse with a 'did you mean' hint for misspelt options, and negative numbers in
    scientific notation read as values (:data:`NEGATIVE_NUMBER`)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse's own matcher (an attribute of every parser since Python 3.2)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str):
        if "unrecognized arguments" in message:
            words = message.split(":", 1)[1].split()
            options = _all_options(self)
            hints = []
            for word in words:
                if word.startswith("--"):
                    close = closest(word.split("=")[0], options)
                    if close:
                        hints.append(f"{word}: did you mean {close}?")
            if hints:
                message += " (" + "; ".join(hints) + ")"
        super().error(message)


def _all_options(parser: argparse.ArgumentParser) -> list[str]:
    """Option strings of ``parser`` and of all its subcommands (not the hidden old
    spellings: a hint names the documented one)."""
    options = []
    for action in parser._actions:
        if not isinstance(action, _OldSpelling):
            options.extend(action.option_strings)
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                options.extend(_all_options(sub))
    return options


def _option(name: str) -> str:
    """The documented spelling of the option for ``name``: ``--growth-rate`` for
    ``growth_rate`` (one style for every option: words joined by hyphens)."""
    return "--" + name.replace("_", "-")


class _OldSpelling(argparse.Action):
    """An old spelling of an option (``--growth_rate`` for ``--growth-rate``): hidden
    from ``--help`` and the usage, it still works and says the new one on stderr."""

    def __init__(self, option_strings, dest, new: str, **kwargs):
        self.new = new
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        _say(
            f"note: {option_string} is now spelt {self.new}; the old spelling still "
            "works but is deprecated"
        )
        setattr(namespace, self.dest, values)


def _add_old_spellings(parser: argparse.ArgumentParser) -> None:
    """Accept ``--name_with_underscores`` for every option ``--name-with-hyphens`` whose
    destination is ``name_with_underscores`` (the model parameters, ``--t_end``,
    ``--fine_spacing``, ``--checkpoint_every``, ``--time_limit``: the spellings of
    osmofilm 0.1), in ``parser`` and all its subcommands."""
    for action in list(parser._actions):
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _add_old_spellings(sub)
            continue
        old = f"--{action.dest}"
        new = _option(action.dest)
        if "_" not in action.dest or new not in action.option_strings:
            continue
        if isinstance(action, argparse._StoreTrueAction):  # flags are newer than 0.1
            continue
        assert isinstance(action, argparse._StoreAction), action  # takes one value
        parser.add_argument(
            old,
            action=_OldSpelling,
            new=new,
            dest=action.dest,
            type=action.type,
            choices=action.choices,
            metavar=action.metavar,
            default=argparse.SUPPRESS,
            help=argparse.SUPPRESS,
        )


def _parameter_help(name: str) -> str:
    info = PARAMETER_INFO[name]
    unit = "dimensionless" if info["unit"] == "1" else f"unit {info['unit']}"
    return f"{info['meaning']}; symbol {info['symbol']}, {unit}"


def _parameter_value(name: str):
    """argparse type of a model parameter: a number, checked by Parameters."""
    # max_height > onset_height is checked once both are known (in Parameters).
    others = {
        "onset_height": {"max_height": 1e300},
        "max_height": {"onset_height": 1.0 + 1e-9},
    }.get(name, {})

    def convert(text: str) -> float:
        value = _finite_float(text)
        try:
            Parameters(**{name: value, **others})
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc).replace(f"{name} ", "", 1)) from None
        return value

    convert.__name__ = "number"
    return convert


def _add_model_option(parser: argparse.ArgumentParser) -> None:
    """``--model NAME``: a registered model (osmofilm.model.spec.available_models)."""
    from .model.spec import DEFAULT_MODEL, available_models

    models = available_models()
    parser.add_argument(
        "--model",
        choices=tuple(models),
        default=DEFAULT_MODEL,
        help="the model: "
        + "; ".join(f"'{name}': {text}" for name, text in models.items())
        + f" (default {DEFAULT_MODEL!r})",
    )


def _add_parameter_options(parser: argparse.ArgumentParser, defaults: dict | None) -> None:
    """One option per model parameter, ``--name-with-hyphens`` (``--growth-rate``; the
    Python name ``--growth_rate`` is an old spelling, see :func:`_add_old_spellings`).

    ``defaults`` given: each option takes one number (checked by Parameters) and
    defaults to ``defaults`` or the Parameters default.  None (sweeps): each takes
    values or an axis as text, parsed by :func:`_axis`, and defaults to None.
    """
    if defaults is None:
        title = "model parameters (values or axes; see 'osmofilm run --help' for defaults)"
    else:
        title = (
            "model parameters (dimensionless model of Table S1: lengths in L, heights in "
            "h_a, times in T)"
        )
    group = parser.add_argument_group(title)
    base = Parameters()
    for name in Parameters.names():
        flags = [_option(name)]
        if defaults is None:
            kind = dict(type=str, default=None, metavar="VALUES", help=_parameter_help(name))
        else:
            default = defaults.get(name, getattr(base, name))
            kind = dict(
                type=_parameter_value(name),
                default=default,
                metavar="X",
                help=f"{_parameter_help(name)} (default {default:g})",
            )
        group.add_argument(*flags, dest=name, **kind)


# -- argparse types: bad values are errors naming the option, before any computation --
def _finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def _positive(text: str) -> float:
    value = _finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


_positive.__name__ = "positive number"


def _non_negative(text: str) -> float:
    value = _finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def _drop_height(text: str) -> float:
    value = _finite_float(text)
    if value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be > 1 (the adsorption layer h = 1), got {text}")
    return value


def _int_at_least(minimum: int):
    def convert(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {text}")
        return value

    convert.__name__ = "integer"
    return convert


def _check_drop_fits(parser: argparse.ArgumentParser, length: float, h0max: float) -> None:
    """Reject a domain in which the initial drop leaves too little room to spread."""
    radius = drop_radius(h0max)
    need = radius + 2 * STOP_DISTANCE
    if length < need:
        parser.error(
            f"argument --length: the initial drop (h0max = {h0max:g}) has radius "
            f"{radius:.1f}; the domain must be at least {need:.0f} long (radius + "
            f"{2 * STOP_DISTANCE:g}, the run stops when the front is within "
            f"{STOP_DISTANCE:g} of the end), got {length:g}"
        )


# -- shared option groups (argparse parents): each option is declared once ----------
def _quiet_options() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--quiet", action="store_true", help="no progress bar")
    return common


def _t_end_options(default: float | None, help_text: str) -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--t-end",
        dest="t_end",
        type=_positive,
        default=default,
        metavar="T",
        help=help_text,
    )
    return common


def _checkpoint_every_options() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--checkpoint-every",
        dest="checkpoint_every",
        type=_non_negative,
        default=60.0,
        metavar="SECONDS",
        help="wall-clock seconds between checkpoints (default 60; 0: at every output time)",
    )
    return common


def _config_options() -> argparse.ArgumentParser:
    """The options that build a :class:`~osmofilm.run.config.RunConfig` (:func:`_config`);
    defaults are the configuration's own."""
    base = RunConfig()
    common = argparse.ArgumentParser(add_help=False)
    group = common.add_argument_group("run configuration (osmofilm.RunConfig)")
    group.add_argument(
        "--length",
        type=_positive,
        default=base.domain.length,
        metavar="X",
        help="domain [0, length] in units of L; must leave room for the drop to "
        f"spread (default {base.domain.length:g})",
    )
    group.add_argument(
        "--geometry",
        choices=GEOMETRIES,
        default=base.domain.geometry,
        help="a planar film over x or an axisymmetric colony over the radius r "
        f"(default {base.domain.geometry})",
    )
    group.add_argument(
        "--h0max",
        type=_drop_height,
        default=base.initial.h0max,
        metavar="H",
        help="apex height of the initial drop in units of h_a, > 1 (default "
        f"{base.initial.h0max:g}, a drop of radius {drop_radius(base.initial.h0max):.1f} L)",
    )
    group.add_argument(
        "--mesh",
        choices=("auto", "moving", "regrid"),
        default=base.mesh.strategy,
        help="how the fine band follows the front: nodes that move with it "
        "(moving), or a new grid when the front has left it (regrid); auto: "
        f"moving for active films, regrid for passive ones; default {base.mesh.strategy}",
    )
    group.add_argument(
        "--fine-spacing",
        dest="fine_spacing",
        type=_positive,
        default=base.mesh.fine_spacing,
        metavar="DX",
        help=(
            f"grid spacing at the contact line in units of L (default "
            f"{defaults.FINE_SPACING:g} for active films, {defaults.PASSIVE_FINE_SPACING:g} "
            "for passive drops)"
        ),
    )
    group.add_argument(
        "--rtol",
        type=_positive,
        default=base.solver.rtol,
        help=f"relative tolerance of IDA (default {base.solver.rtol:g})",
    )
    group.add_argument(
        "--atol",
        type=_positive,
        default=base.solver.atol,
        help=f"absolute tolerance of IDA on h and Psi (default {base.solver.atol:g}; "
        "100 times it on the potentials, min(1, softness) times it on xi)",
    )
    group.add_argument(
        "--residual",
        choices=("auto", "numpy", "numba"),
        default=base.solver.residual,
        help="residual implementation: compiled with numba (the 'fast' extra) "
        "or numpy; default auto (numba if installed)",
    )
    group.add_argument(
        "--jacobian",
        choices=("band", "sparse"),
        default=base.solver.jacobian,
        help="IDA Jacobian: banded difference quotients or the analytic sparse one "
        f"(default {base.solver.jacobian})",
    )
    group.add_argument(
        "--outputs",
        type=_int_at_least(1),
        default=base.output.count,
        metavar="N",
        help="N log-spaced output times, merged with N/2 evenly spaced ones "
        f"(about 1.5 N times in the file: 90 for the default {base.output.count})",
    )
    return common


def _config(args) -> RunConfig:
    """The run configuration the options of :func:`_config_options` ask for (the
    shorthand ``--atol`` sets the potentials' tolerance to 100 times it, so that the
    default is the API's)."""
    base = RunConfig()
    return RunConfig(
        domain=Domain(args.length, args.geometry),
        mesh=MeshSettings(args.mesh, fine_spacing=args.fine_spacing),
        solver=SolverSettings(
            rtol=args.rtol,
            atol=args.atol,
            atol_potentials=base.solver.atol_potentials * args.atol / base.solver.atol,
            jacobian=args.jacobian,
            residual=args.residual,
        ),
        stop=base.stop,
        output=OutputSettings(count=args.outputs),
        initial=InitialDrop(args.h0max),
    )


def _add_run(sub, parents) -> None:
    run = sub.add_parser(
        "run",
        allow_abbrev=False,
        parents=parents,
        help="simulate one film and write a netCDF file",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Simulate one biofilm from the parabolic drop of height h0max and\n"
        "write the result to netCDF.\n\n"
        "With no options this runs the main job, the same run as osmofilm.simulate()\n"
        "with no arguments: an active film (--softness 1e4 --growth-rate 5.3e-6, the\n"
        "paper's Fig. 3b) to --t-end 4e7.  Every other parameter defaults to the paper's\n"
        "Table S1, as in osmofilm.Parameters(), where growth_rate is 0: for a passive\n"
        "film, pass --growth-rate 0.\n\n"
        "Ctrl-C or SIGTERM ends the run cleanly (exit code 130), writing what was\n"
        "reached; with --checkpoint, 'osmofilm resume FILE' continues it.",
    )
    _add_parameter_options(run, DEFAULT_RUN)
    _add_model_option(run)
    run.add_argument(
        "--fields",
        choices=("default", "all"),
        default="default",
        help="profiles to store: 'default' leaves out chemical_potential, "
        "osmotic_flux and growth (pointwise functions of the stored "
        "fields), 'all' keeps them",
    )
    run.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("osmofilm-run.nc"),
        help="netCDF file to write (default ./osmofilm-run.nc)",
    )
    run.add_argument(
        "--checkpoint",
        type=Path,
        default=None,
        metavar="FILE",
        help="also checkpoint to this file (continue with: osmofilm resume FILE)",
    )
    run.set_defaults(handler=_cmd_run)


def _add_resume(sub, parents) -> None:
    res = sub.add_parser(
        "resume",
        allow_abbrev=False,
        parents=parents,
        help="continue a checkpointed run",
        description="Continue a run written with --checkpoint (or any "
        "result file of 'osmofilm run'); the file is updated in "
        "place.  Ctrl-C or SIGTERM saves the state reached "
        "(exit code 130).",
    )
    res.add_argument("file", type=Path)
    res.set_defaults(handler=_cmd_resume)


def _add_sweep(sub, parents) -> None:
    sw = sub.add_parser(
        "sweep",
        allow_abbrev=False,
        parents=parents,
        help="run a parameter sweep",
        description="One simulation per point of the grid of the given axes. "
        "An axis is a parameter given a list 'a,b,c' or "
        "'log:START:STOP:N' (powers of ten) or 'lin:START:STOP:N'; "
        "a single value fixes a parameter.  Finished points are "
        "kept in --store, so an interrupted sweep (Ctrl-C, SIGTERM: "
        "exit code 130) resumes when the same command is run again.",
    )
    _add_parameter_options(sw, None)
    _add_model_option(sw)
    sw.add_argument(
        "--workers",
        type=_int_at_least(1),
        default=2,
        metavar="N",
        help="worker processes, one point each (default 2)",
    )
    sw.add_argument(
        "--time-limit",
        dest="time_limit",
        type=_positive,
        default=None,
        metavar="SECONDS",
        help="wall seconds per point; a point over it is recorded as 'timeout'",
    )
    sw.add_argument(
        "--store",
        type=Path,
        default=Path("osmofilm-sweep"),
        help="folder for the per-point results (default ./osmofilm-sweep)",
    )
    sw.add_argument(
        "--retry-failed",
        dest="retry_failed",
        action="store_true",
        help="also run again the points whose simulation failed (an error or a crash); "
        "points that failed for a passing cause (a full disk, the time limit, a worker "
        "that was killed or died) are run again without it",
    )
    sw.set_defaults(handler=_cmd_sweep)


def _add_scenario(sub, parents) -> None:
    sc = sub.add_parser(
        "scenario",
        allow_abbrev=False,
        parents=parents,
        help="reproduce a figure of the paper",
        description="Run one of the paper's figures as a named study.",
    )
    sc.add_argument("name", help="one of: " + ", ".join(SCENARIOS))
    level = sc.add_mutually_exclusive_group()
    level.add_argument(
        "--quick",
        dest="quick",
        action="store_true",
        default=True,
        help="reduced resolution, minutes (default)",
    )
    level.add_argument(
        "--full",
        dest="quick",
        action="store_false",
        help="the paper's ranges and resolution (long)",
    )
    sc.add_argument(
        "--out",
        type=Path,
        default=Path(defaults.SCENARIO_OUT),
        help=f"output folder (default ./{defaults.SCENARIO_OUT}; the committed "
        f"results in data/ are regenerated with --out data)",
    )
    sc.add_argument(
        "--workers", type=_int_at_least(1), default=2, help="worker processes (default 2)"
    )
    sc.add_argument(
        "--domain",
        choices=list(DOMAINS),
        default=DEFAULT_DOMAIN,
        help="the paper's 'domain of size L = 2000', read as "
        + "; or ".join(f"{name}: {DOMAINS[name][1]}" for name in DOMAINS)
        + f" (default {DEFAULT_DOMAIN}; another choice writes <name>-<quick|full>-<domain>.nc)",
    )
    sc.add_argument("--no-plot", dest="plot", action="store_false", help="do not draw the figure")
    sc.set_defaults(handler=_cmd_scenario)


def _add_plot(sub, parents) -> None:
    pl = sub.add_parser(
        "plot", allow_abbrev=False, parents=parents, help="draw the figure of a result file"
    )
    pl.add_argument("file", type=Path)
    pl.add_argument("-o", "--output", type=Path, default=None, help="PNG to write")
    pl.add_argument(
        "--si",
        action="store_true",
        help="axes of a run in SI units (um, s) with the default calibration",
    )
    pl.set_defaults(handler=_cmd_plot)


def _add_info(sub, parents) -> None:
    info = sub.add_parser(
        "info", allow_abbrev=False, parents=parents, help="summarise an osmofilm netCDF file"
    )
    info.add_argument("file", type=Path)
    info.set_defaults(handler=_cmd_info)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``osmofilm`` command and its subcommands.

    Subcommands ``run``, ``resume``, ``sweep``, ``scenario``, ``plot`` and
    ``info`` (see ``osmofilm <command> --help``), each built by its own function
    from shared option groups (argparse ``parents``), so every option is declared
    once.  Option values are checked as they are parsed (model parameters by
    :class:`~osmofilm.model.parameters.Parameters`, positive times and spacings,
    ...); a bad value or a misspelt option (with a "did you mean" hint) makes
    ``parse_args`` print the usage and raise ``SystemExit(2)``.  Every option is spelt
    with hyphens (``--growth-rate``, ``--t-end``); the underscore spellings of
    osmofilm 0.1 (``--growth_rate``, ``--t_end``) are accepted but hidden from
    ``--help``, with a deprecation note on stderr.  The ``run``
    defaults are the main job (an active film, softness 1e4,
    growth_rate 5.3e-6, to t_end = 4e7), as those of
    :func:`osmofilm.simulate <osmofilm.run.driver.simulate>`.

    Returns
    -------
    argparse.ArgumentParser
        The parser; ``parse_args`` gives a namespace with ``command``, ``handler``
        and the options of that subcommand (parameters by their Python names, times
        in units of T, lengths in L, heights in h_a, paths as ``pathlib.Path``).

    Examples
    --------
    >>> from osmofilm.cli import build_parser
    >>> args = build_parser().parse_args(["run", "--softness", "1e3"])
    >>> args.command, args.softness, args.growth_rate, args.t_end, args.mesh
    ('run', 1000.0, 5.3e-06, 40000000.0, 'auto')
    >>> build_parser().parse_args(["run", "--growth-rate", "1e-6", "--t-end", "5e6"]).t_end
    5000000.0
    >>> build_parser().parse_args(["run", "--growth_rate", "1e-6"]).growth_rate  # note on stderr
    1e-06
    >>> build_parser().parse_args(["sweep", "--softness", "log:2:5:4"]).softness  # parsed later
    'log:2:5:4'
    >>> try:
    ...     build_parser().parse_args(["run", "--softness", "-1"])  # usage on stderr
    ... except SystemExit as exit:
    ...     print("exit code", exit.code)
    exit code 2
    """
    parser = _Parser(prog="osmofilm", description=DESCRIPTION, allow_abbrev=False)
    parser.add_argument("--version", action="version", version=f"osmofilm {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    # argparse parents share their action objects and set_defaults rewrites them, so
    # each subcommand that changes a default gets its own copy of the group.
    quiet, every = _quiet_options(), _checkpoint_every_options()
    run_t_end = _t_end_options(
        DEFAULT_T_END, "final time in units of T (default 4e7, as in osmofilm.simulate)"
    )
    _add_run(sub, [_config_options(), run_t_end, every, quiet])
    _add_resume(
        sub,
        [
            _t_end_options(None, "run to this time (units of T) instead of the original one"),
            every,
            quiet,
        ],
    )
    sweep_t_end = _t_end_options(
        SWEEP_T_END,
        f"final time of every point in units of T (default {SWEEP_T_END:g}; arrested "
        "points stop earlier)",
    )
    _add_sweep(sub, [_config_options(), sweep_t_end, quiet])
    _add_scenario(sub, [quiet])
    _add_plot(sub, [])
    _add_info(sub, [])
    _add_old_spellings(parser)
    return parser


def _axis(name: str, text: str) -> np.ndarray:
    """Parse an axis: 'a,b,c', 'log:START:STOP:N' or 'lin:START:STOP:N'."""
    try:
        if text.startswith(("log:", "lin:")):
            kind, a, b, n = text.split(":")
            n = int(n)
            return (
                np.logspace(float(a), float(b), n)
                if kind == "log"
                else np.linspace(float(a), float(b), n)
            )
        return np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise ValueError(
            f"{_option(name)}: cannot read {text!r}; use 'a,b,c', 'log:START:STOP:N' or "
            "'lin:START:STOP:N'"
        ) from None


def _summary(ds) -> str:

    obs = observables(ds.isel(time=[-1]))
    r = float(obs.front_position[-1])
    return (
        f"{ds.attrs.get('status', '?')}: t = {float(ds.time[-1]):.4g}, "
        f"front r = {r:.2f}, V = {float(ds.volume[-1]):.5g}, "
        f"h_max = {float(obs.h_max[-1]):.4g}, ridge = {float(obs.ridge_height[-1]):.4g}, "
        f"{ds.attrs.get('stats_steps', '?')} steps, "
        f"{float(ds.attrs.get('stats_wall_time_s', float('nan'))):.1f} s "
        f"({ds.attrs.get('solver_residual_backend', 'numpy')} residual)"
    )


def _si_summary(ds) -> str:
    """The last state of a run in SI units (:func:`~osmofilm.io.results.to_si` with the
    default :class:`~osmofilm.model.parameters.Scales`)."""
    last = ds.isel(time=[-1])
    si, obs = to_si(last), observables(last)
    scales = Scales()
    t = float(last.time[-1]) * scales.time
    front = float(obs.front_position[-1]) * scales.length
    h_max = float(obs.h_max[-1]) * scales.height
    return (
        f"in SI (L = {scales.length * 1e6:.3g} um, T = {scales.time:.3g} s, "
        f"h_a = {scales.height * 1e9:.3g} nm): t = {t:.4g} s ({t / 3600:.3g} h), "
        f"front r = {front * 1e3:.4g} mm, h_max = {h_max * 1e6:.4g} um, "
        f"V = {float(si.volume[-1]):.4g} {si.volume.attrs['units']}"
    )


def _with_observables(ds):
    """A run's result with its observables over time (front position, contact angle,
    ...), which a file of ``osmofilm run`` keeps beside the fields."""
    obs = observables(ds)
    return ds.assign({n: obs[n] for n in obs.data_vars if n not in ds})


def _say(message: str) -> None:
    print(f"osmofilm: {message}", file=sys.stderr, flush=True)


def _interrupted_run(
    exc: BaseException, output: Path | None, checkpoint: Path | None, fields: str = "default"
) -> int:
    """Save what an interrupted run carries and say in one line how to go on."""

    ds = getattr(exc, "dataset", None)
    if ds is not None and output is not None:
        try:
            path, failed = save_or_rescue(_with_observables(ds), output, fields=fields)
            if failed is not None:
                _say(f"could not write {output} ({failed}); the partial result is in {path}")
        except BaseException as err:  # a second Ctrl-C or no room anywhere: say so, briefly
            _say(
                f"interrupted; could not write the partial result to {output}: {type(err).__name__}"
            )
            return EXIT_INTERRUPTED
        t = float(ds.time[-1])
        again = checkpoint if checkpoint is not None and checkpoint.exists() else path
        _say(
            f"interrupted at t = {t:.4g}: partial result written to {path} (status "
            f"'{ds.attrs.get('status', 'interrupted')}'); continue with: "
            f"osmofilm resume {again}"
        )
    elif checkpoint is not None and checkpoint.exists():
        _say(
            f"interrupted: the last checkpoint is in {checkpoint}; continue with: "
            f"osmofilm resume {checkpoint}"
        )
    else:
        _say("interrupted: nothing was saved (give --checkpoint FILE to be able to resume)")
    return EXIT_INTERRUPTED


def _cmd_run(args) -> int:
    params = Parameters(**{name: getattr(args, name) for name in Parameters.names()})
    # A typo in an output path must fail now, not after the run.
    check_writable(args.output)
    if args.checkpoint is not None:
        check_writable(args.checkpoint)
    trackers = [] if args.quiet else [ProgressBar()]
    if args.checkpoint is not None:
        trackers.append(Checkpoint(args.checkpoint, every=args.checkpoint_every))
    code = 0
    try:
        ds = simulate(params, args.t_end, config=_config(args), trackers=trackers, model=args.model)
    except KeyboardInterrupt as exc:
        return _interrupted_run(exc, args.output, args.checkpoint, args.fields)
    except SimulationError as exc:
        ds, code = exc.dataset, 3
        _say(f"simulation failed: {exc}")
    path, failed = save_or_rescue(_with_observables(ds), args.output, fields=args.fields)
    if failed is not None:
        _say(f"could not write {args.output} ({failed}); the result is in {path.resolve()}")
        code = code or 2
    print(f"wrote {path.resolve()}")
    print(_summary(ds))
    return code


def _cmd_resume(args) -> int:
    code = 0
    check_writable(args.file)
    checkpoint = Checkpoint(args.file, every=args.checkpoint_every)
    trackers = [checkpoint]
    if not args.quiet:
        trackers.append(ProgressBar())
    try:
        ds = resume(args.file, t_end=args.t_end, trackers=trackers)
    except KeyboardInterrupt as exc:
        # resume checkpoints into the file itself; SimulationInterrupted has written it.
        output = args.file if getattr(exc, "dataset", None) is not None else None
        return _interrupted_run(exc, output, args.file)
    except SimulationError as exc:
        ds, code = exc.dataset, 3
        _say(f"simulation failed: {exc}")
    # The checkpoint is the output: where its final write went (a warning said why).
    if checkpoint.written is None:
        _say(f"the result could not be written anywhere ({checkpoint.failure})")
        code = code or 2
    else:
        if checkpoint.failure is not None:
            _say(f"continue with: osmofilm resume {checkpoint.written.resolve()}")
            code = code or 2
        print(f"wrote {checkpoint.written.resolve()}")
    print(_summary(ds))
    return code


def _cmd_sweep(args) -> int:

    fixed, axes = {}, {}
    for name in Parameters.names():
        text = getattr(args, name)
        if text is None:
            continue
        values = _axis(name, text)
        if values.size == 1:
            fixed[name] = float(values[0])
        else:
            axes[name] = values
    if not axes:
        raise ValueError("give at least one parameter as an axis, e.g. --softness log:2:5:4")
    check_writable(args.store / "sweep.nc")
    settings = SweepSettings(
        t_end=args.t_end,
        config=_config(args).replace(stop=StopRules(when_arrested=True)),
        model=args.model,
    )
    try:
        ds = sweep(
            Parameters(**fixed),
            store=args.store,
            settings=settings,
            workers=args.workers,
            time_limit=args.time_limit,
            retry_failed=args.retry_failed,
            progress=not args.quiet,
            **axes,
        )
    except KeyboardInterrupt as exc:
        done, total = getattr(exc, "done", None), getattr(exc, "total", None)
        count = f"{done} of {total} points" if done is not None else "the finished points"
        _say(
            f"sweep interrupted: {count} kept in {args.store}; to resume, run the same "
            f"command again with --store {args.store}"
        )
        return EXIT_INTERRUPTED
    path = (args.store / "sweep.nc").resolve()
    print(f"wrote {path}")
    counts = {
        r: int((ds.regime == r).sum()) for r in ("spreading", "arrested", "undecided", "failed")
    }
    print(", ".join(f"{v} {k}" for k, v in counts.items()))
    return 1 if counts["failed"] else 0


def _headless_figures() -> None:
    """Figures go to files from the command line: the non-interactive backend (the
    library leaves a notebook's or script's backend alone)."""
    try:
        import matplotlib
    except ImportError:  # plot_file says which extra to install
        return
    matplotlib.use("Agg")


def _cmd_scenario(args) -> int:
    check_writable(args.out / scenario_file_name(args.name, args.quick, args.domain))
    ds, path = run_scenario(
        args.name,
        quick=args.quick,
        out=args.out,
        workers=args.workers,
        progress=not args.quiet,
        domain=args.domain,
    )
    print(f"wrote {path.resolve()}")
    if args.plot:
        _headless_figures()
        try:
            print(f"wrote {plot_file(path).resolve()}")
        except ImportError as exc:
            print(f"osmofilm: no figure: {exc}", file=sys.stderr)
    return 0


def _cmd_plot(args) -> int:
    _headless_figures()
    if args.output is not None:
        check_writable(args.output)
    print(f"wrote {plot_file(args.file, args.output, si=args.si).resolve()}")
    return 0


def _cmd_info(args) -> int:

    ds = load(args.file)
    params = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    if "time" in ds.dims and "x" in ds.dims:
        print(
            f"{args.file}: osmofilm {ds.attrs.get('osmofilm_version')} run, "
            f"{ds.sizes['time']} times x {ds.sizes['x']} nodes, "
            f"{ds.attrs.get('grid_geometry', 'planar')} geometry"
        )
        if any(k.startswith("config_") for k in ds.attrs):
            try:
                config = RunConfig.from_dataset(ds, source=args.file)
            except ValueError as exc:  # say what is missing, and show the rest
                print(f"configuration: unreadable: {exc}")
            else:
                spacing = config.mesh.fine_spacing
                print(
                    f"configuration: domain [0, {config.domain.length:g}], mesh "
                    f"{config.mesh.strategy!r} (fine spacing "
                    f"{'auto' if spacing is None else format(spacing, 'g')}), "
                    f"rtol {config.solver.rtol:g}, atol {config.solver.atol:g}"
                )
        check_file_parameters(ds.attrs, args.file)
        print("parameters: " + ", ".join(f"{k} = {_number(v)}" for k, v in params.items()))
        if "stored_fields" in ds.attrs:
            print(
                f"stored profiles: {ds.attrs['stored_fields']} (left out: "
                f"{ds.attrs.get('omitted_fields', 'none')}); units: dimensionless, see "
                f"each variable's 'scale' (osmofilm.to_si converts to SI)"
            )
        print(_summary(ds))
        print(_si_summary(ds))
    else:
        kind = ds.attrs.get("scenario") or (
            "sweep over " + ds.attrs["swept"] if "swept" in ds.attrs else "dataset"
        )
        print(
            f"{args.file}: osmofilm {ds.attrs.get('osmofilm_version')} {kind}; dims "
            + ", ".join(f"{k} = {v}" for k, v in ds.sizes.items())
        )
        print("variables: " + ", ".join(ds.data_vars))
    return 0


def _number(value) -> str:
    """A parameter's value as ``info`` shows it (``:g`` for numbers, else as it is)."""
    try:
        return format(float(value), "g")
    except (TypeError, ValueError):
        return str(value)


def _check_node_count(parser: argparse.ArgumentParser, args) -> None:
    """Refuse a --fine-spacing or --length whose grid would exceed
    :data:`osmofilm.defaults.MAX_NODES`, naming the option, the count and the limit."""
    base = RunConfig()
    mesh = MeshSettings(args.mesh, fine_spacing=args.fine_spacing)
    if args.command == "run":  # the spacing 'auto' takes for this film
        mesh = mesh.resolved(Parameters(growth_rate=args.growth_rate))
    layout, limit = mesh.layout(), defaults.MAX_NODES
    count = grid_nodes(args.length, layout)
    if count <= limit:
        return

    def nodes(length, fine_spacing):
        return grid_nodes(
            length, SimpleNamespace(**{**layout.as_dict(), "fine_spacing": fine_spacing})
        )

    alone = {
        "--fine-spacing": nodes(base.domain.length, layout.fine_spacing) > limit,
        "--length": nodes(args.length, base.mesh.layout().fine_spacing) > limit,
    }
    typed = [
        option
        for option, given in (
            ("--fine-spacing", args.fine_spacing is not None),
            ("--length", args.length != base.domain.length),
        )
        if given
    ]
    blamed = [o for o in typed if alone[o]] or typed or ["--fine-spacing"]
    hints = []
    if "--fine-spacing" in blamed:
        finest = _bisect(
            lambda fs: nodes(args.length, fs), layout.fine_spacing, layout.max_spacing, limit
        )
        hints.append(f"--fine-spacing >= {finest:.2g}")
    if "--length" in blamed:
        longest = _bisect(lambda x: nodes(x, layout.fine_spacing), args.length, 1.0, limit)
        hints.append(f"--length <= {longest:.3g}")
    parser.error(
        f"argument {' and '.join(blamed)}: a fine spacing of {layout.fine_spacing:g} on a "
        f"domain of length {args.length:g} would give a grid of about {count:.2g} nodes, "
        f"more than the limit of {limit:,} (osmofilm.defaults.MAX_NODES); use " + " or ".join(hints)
    )


def _bisect(count, bad: float, good: float, limit: float) -> float:
    """The value between ``bad`` (count > limit) and ``good`` where ``count`` reaches
    ``limit``, on the good side (geometric bisection)."""
    for _ in range(80):
        middle = math.sqrt(bad * good)
        if count(middle) > limit:
            bad = middle
        else:
            good = middle
    return good


@contextmanager
def _warnings_as_lines():
    """osmofilm's own warnings (a file of another version, a write that failed while
    the work went on) as one line each on stderr, like the command's other messages."""
    previous = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, (FileVersionWarning, WriteWarning)):
            _say(f"warning: {message}")
        else:
            previous(message, category, filename, lineno, file, line)

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = previous


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


@contextmanager
def _sigterm_interrupts():
    """SIGTERM (kill, a batch system's time limit) ends a command like Ctrl-C does."""
    try:
        previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    except ValueError:  # not in the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv=None) -> int:
    """Run the ``osmofilm`` command line (``osmofilm ...`` and ``python -m osmofilm ...``).

    Parses ``argv`` with :func:`build_parser` and runs the subcommand.  SIGTERM
    is handled like Ctrl-C while it runs.  Errors the user can fix (a bad value,
    a missing file, a missing optional package) are reported in one line on
    stderr, without a traceback.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit code: 0 success; 1 a sweep with failed points; 2 an error
        reported on stderr (ValueError, FileNotFoundError, ImportError; an output
        path that cannot be written is found before the run starts, and a final
        write that fails anyway leaves the result in ``osmofilm-rescued-<name>``);
        3 the simulation failed (the result so far is written); 130 interrupted
        (Ctrl-C or SIGTERM; what was reached is written where there is a file
        to write it to, see the message).

    Raises
    ------
    SystemExit
        From argparse: code 0 after ``--help`` or ``--version``, 2 for a usage
        error (including a domain too short for the initial drop).

    Examples
    --------
    A short run on a small domain, then its summary:

    >>> from osmofilm.cli import main
    >>> main(["run", "--t-end", "1e3", "--length", "300", "--outputs", "4", "--quiet",
    ...       "-o", "run.nc"])
    wrote .../run.nc
    completed: t = 1000, front r = 48.0..., V = 934.3..., h_max = 19.9..., ridge = ...
    0
    >>> main(["info", "run.nc"])
    run.nc: osmofilm ... run, 6 times x ... nodes, planar geometry
    configuration: domain [0, 300], mesh 'moving' (fine spacing 0.125), rtol 1e-06, atol 1e-06
    parameters: softness = 10000, growth_rate = 5.3e-06, ...
    stored profiles: h psi xi phi pressure (left out: chemical_potential osmotic_flux growth); ...
    completed: t = 1000, ...
    in SI (L = 1.87 um, T = 0.000668 s, h_a = 100 nm): t = 0.6682 s ..., front r = 0.0898... mm, ...
    0
    >>> main(["info", "missing.nc"])  # the message goes to stderr
    2
    >>> try:
    ...     main(["--version"])
    ... except SystemExit as exit:
    ...     print("exit code", exit.code)
    osmofilm ...
    exit code 0
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command == "run":
        _check_drop_fits(_subparser(parser, "run"), args.length, args.h0max)
    if args.command in ("run", "sweep"):
        _check_node_count(_subparser(parser, args.command), args)
    with _sigterm_interrupts(), _warnings_as_lines():
        try:
            return args.handler(args)
        except KeyboardInterrupt:  # outside a run (e.g. while loading or writing)
            _say("interrupted")
            return EXIT_INTERRUPTED
        except (ValueError, OSError, ImportError) as exc:  # OSError: a file, a full disk
            _say(f"error: {exc}")
            return 2


def _subparser(parser: argparse.ArgumentParser, name: str) -> argparse.ArgumentParser:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices[name]
    raise KeyError(name)


if __name__ == "__main__":
    sys.exit(main())
