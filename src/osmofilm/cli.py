"""Command line interface: osmofilm run | resume | sweep | scenario | arrested | front |
continuation | boundary | plot | info.

This is the only module that knows about ``sys.argv``.
"""

from __future__ import annotations

import argparse
import inspect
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
    written_by,
)
from .model.initial import drop_radius
from .model.parameters import PARAMETER_INFO, Parameters, Scales
from .run.boundaries import phase_boundary
from .run.branches import arrested_states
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
from .run.continuation import continuation
from .run.driver import SimulationError, resume, simulate
from .run.fronts import travelling_front
from .run.steady import arrested_state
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


#: Subcommands newer than 0.1: only their model parameters have old spellings.
NEW_COMMANDS = ("arrested", "front", "continuation", "boundary")


def _add_old_spellings(parser: argparse.ArgumentParser, parameters_only: bool = False) -> None:
    """Accept ``--name_with_underscores`` for every option ``--name-with-hyphens`` whose
    destination is ``name_with_underscores`` (the model parameters, ``--t_end``,
    ``--fine_spacing``, ``--checkpoint_every``, ``--time_limit``: the spellings of
    osmofilm 0.1), in ``parser`` and all its subcommands."""
    for action in list(parser._actions):
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                _add_old_spellings(sub, parameters_only=name in NEW_COMMANDS)
            continue
        old = f"--{action.dest}"
        new = _option(action.dest)
        if "_" not in action.dest or new not in action.option_strings:
            continue
        if action.dest not in Parameters.names() and (
            parameters_only or action.dest in _parameter_classes()
        ):  # 0.1 spelt the paper's parameters and options only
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


def _parameter_classes() -> dict:
    """``{name: the parameter class that declares it}`` over every registered model's
    parameters, the paper's first (a variant's own parameters get options too)."""
    import dataclasses

    from .model.spec import DEFAULT_MODEL, available_models, model_parameters

    out = {}
    for model in (DEFAULT_MODEL, *available_models()):
        cls = model_parameters(model)
        for f in dataclasses.fields(cls):
            out.setdefault(f.name, cls)
    return out


def _models_with(name: str) -> list[str]:
    """The registered models whose parameters include ``name``."""
    from .model.spec import available_models, model_parameters

    return [m for m in available_models() if name in model_parameters(m).names()]


def _parameter_help(name: str) -> str:
    import dataclasses

    cls = _parameter_classes()[name]
    info = next(f.metadata for f in dataclasses.fields(cls) if f.name == name)
    unit = "dimensionless" if info["unit"] == "1" else f"unit {info['unit']}"
    text = f"{info['meaning']}; symbol {info['symbol']}, {unit}"
    if name not in PARAMETER_INFO:
        text += " (model " + ", ".join(map(repr, _models_with(name))) + ")"
    return text


class _Unset(float):
    """The default of a model parameter's option: a float that says the user did not
    type the option (:func:`_typed`), so that a message can tell a typed value from a
    default, and a parameter of a ``--guess`` file can stand where none was typed."""


def _typed(args, name: str) -> bool:
    """Whether the option of model parameter ``name`` was typed (not its default)."""
    return not isinstance(getattr(args, name, None), _Unset)


def _parameter_value(name: str):
    """argparse type of a model parameter: a number, checked by Parameters."""
    # max_height > onset_height is checked once both are known (_check_heights); alone,
    # each is checked against the bounds that hold whatever the other is.
    others = {"onset_height": {"max_height": 1e300}}.get(name, {})

    def convert(text: str) -> float:
        value = _finite_float(text)
        if name == "max_height":
            if not value > 1.0:
                raise argparse.ArgumentTypeError(
                    f"must be > the onset height (--onset-height, default "
                    f"{Parameters().onset_height:g}, itself > 1: the adsorption layer), "
                    f"got {text}"
                )
            return value
        try:
            _parameter_classes()[name](**{name: value, **others})
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc).replace(f"{name} ", "", 1)) from None
        return value

    convert.__name__ = "number"
    return convert


def _add_model_option(parser: argparse.ArgumentParser, follows_guess: bool = False) -> None:
    """``--model NAME``: a registered model (osmofilm.model.spec.available_models);
    ``follows_guess``: default None, the model of the ``--guess`` file or the paper's."""
    from .model.spec import DEFAULT_MODEL, available_models

    models = available_models()
    default = f"that of --guess, else {DEFAULT_MODEL!r}" if follows_guess else repr(DEFAULT_MODEL)
    parser.add_argument(
        "--model",
        choices=tuple(models),
        default=None if follows_guess else DEFAULT_MODEL,
        help="the model: "
        + "; ".join(f"'{name}': {text}" for name, text in models.items())
        + f" (default {default})",
    )


def _check_heights(parser: argparse.ArgumentParser, args) -> None:
    """--max-height must exceed --onset-height: a usage error naming the option typed
    (and the other's value, default or typed)."""
    pair = (getattr(args, "max_height", None), getattr(args, "onset_height", None))
    if not all(isinstance(v, float) for v in pair):  # sweeps: values as text, read later
        return
    high, low = float(args.max_height), float(args.onset_height)
    if high > low:
        return
    if _typed(args, "max_height"):
        given = "" if _typed(args, "onset_height") else ", its default"
        parser.error(
            f"argument --max-height: must be > --onset-height ({low:g}{given}), got {high:g}"
        )
    parser.error(
        f"argument --onset-height: must be < --max-height ({high:g}, its default), got {low:g}"
    )


def _add_parameter_options(
    parser: argparse.ArgumentParser, defaults: dict | None, skip: tuple = ()
) -> None:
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
    classes = _parameter_classes()
    for name, cls in classes.items():
        if name in skip:
            continue
        flags = [_option(name)]
        if defaults is None:
            kind = dict(type=str, default=None, metavar="VALUES", help=_parameter_help(name))
        else:
            default = defaults.get(name, getattr(cls(), name))
            kind = dict(
                type=_parameter_value(name),
                default=_Unset(default),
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


def _nonzero(text: str) -> float:
    value = _finite_float(text)
    if value == 0:
        raise argparse.ArgumentTypeError(f"must be non-zero, got {text}")
    return value


_nonzero.__name__ = "non-zero number"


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
    _add_model_option(sc)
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
    info.add_argument(
        "--verdict",
        action="store_true",
        help="class a run with the steady solvers too (osmofilm.verdict: Newton from its "
        "last state, a few seconds); default: from its front over time",
    )
    info.set_defaults(handler=_cmd_info)


# -- files read back: every attribute osmofilm reads is checked, the file named -----
def _writable(path: Path, option: str) -> Path:
    """:func:`~osmofilm.io.results.check_writable` with the option named in its message
    (``argument -o/--output: cannot write ...``); a path through a file that is not a
    folder (``-o README.md/run.nc``) is said to be so, not 'File exists'."""
    path = Path(path)
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ValueError(
                    f"argument {option}: cannot write {path}: {parent} is a file, not a folder"
                )
            break
    try:
        return check_writable(path)
    except ValueError as exc:
        raise ValueError(f"argument {option}: {exc}") from None


def _in_file(exc: Exception, path: Path, attrs) -> ValueError:
    """``exc`` (about a value read from the file at ``path``) as a ValueError that names
    the file and, where it can be told, the attribute: ``param_<name>`` for a parameter's
    message, the ``config_*`` block that holds the setting named, else the attribute
    whose value the message quotes."""
    import json

    message = str(exc)
    if str(path) in message:
        return ValueError(message)
    word, key = message.split(" ", 1)[0], None
    if f"param_{word}" in attrs:
        key = f"param_{word}"
    for name, value in attrs.items():
        if key is not None:
            break
        if name.startswith("config_"):
            try:
                block = json.loads(value)
            except (TypeError, ValueError):
                continue
            if isinstance(block, dict) and word in block:
                key = name
    quoted = re.search(r"'([^']*)'\s*$", message)
    if key is None and quoted:
        key = next((k for k, v in attrs.items() if str(v) == quoted.group(1)), None)
    where = f"{path}: attribute {key!r}" if key else str(path)
    return ValueError(f"{where}: {message} ({written_by(attrs)})")


def _read(path: Path, state: bool = False, config: bool = True):
    """``load(path)`` with what osmofilm reads back from it checked first, so that a bad
    value is reported with the file and the attribute (not as 'could not convert string
    to float'): the parameters (``param_*``), a run's configuration (``config_*``) and,
    with ``state``, its checkpoint state."""
    from .io.checkpoint import read_state
    from .model.parameters import parameters_of

    ds = load(path)
    attrs = ds.attrs
    check_file_parameters(attrs, path)  # warns about parameters of a newer version
    for name in Parameters.names():
        key = f"param_{name}"
        if key in attrs:
            try:
                float(attrs[key])
            except (TypeError, ValueError):
                raise ValueError(
                    f"{path}: attribute {key!r} is not a number: {attrs[key]!r} "
                    f"({written_by(attrs)})"
                ) from None
    checks = []
    if all(f"param_{name}" in attrs for name in Parameters.names()):
        checks.append(lambda: parameters_of(ds))
    if config and any(k.startswith("config_") for k in attrs):
        checks.append(lambda: RunConfig.from_dataset(ds, source=path))
    if state and "checkpoint_h" in ds:
        checks.append(lambda: read_state(ds))
    for check in checks:
        try:
            check()
        except (ValueError, TypeError, KeyError) as exc:
            raise _in_file(exc, path, attrs) from None
    return ds


# -- the steady solvers: arrested states, travelling fronts, branches, boundaries ----
#: `osmofilm arrested`'s film: the README's arrest (the default drop arrests at 380.8 L).
ARRESTED_RUN = {"softness": 1e4, "growth_rate": 1.3e-6}
#: `osmofilm front`'s film: the main job's, whose front spreads at 1.94e-5 L/T.
FRONT_RUN = dict(defaults.MAIN_JOB)
#: Lengths of the default guess runs of arrested_state and travelling_front (T).
ARRESTED_T_GUESS = inspect.signature(arrested_state).parameters["t_guess"].default
FRONT_T_GUESS = inspect.signature(travelling_front).parameters["t_guess"].default


class _SolverFailed(RuntimeError):
    """A steady solver, a continuation or a guess run failed (exit code 3)."""


def _log(args):
    """The ``log`` callable of the steady solvers: their progress lines on stderr
    (none with ``--quiet``)."""
    if args.quiet:
        return None

    def log(line: str) -> None:
        print(f"  {line}", file=sys.stderr, flush=True)

    return log


def _parameters(args, guess=None, skip=()) -> Parameters:
    """The parameters the options give, of the class of the command's model (``--model``,
    else the ``guess`` file's, else the paper's): each typed option, else the ``guess``
    file's value, else the option's default (``skip``: not options of the command,
    defaults).  An option of another model's parameter is refused, naming it."""
    from .model.parameters import parameters_of
    from .model.spec import DEFAULT_MODEL, model_parameters

    model = getattr(args, "model", None)
    if model is None and guess is not None:
        model = str(guess.attrs.get("model", DEFAULT_MODEL))
    model = model or DEFAULT_MODEL
    cls = model_parameters(model)
    for name in _parameter_classes():
        if name not in cls.names() and hasattr(args, name) and _typed(args, name):
            raise ValueError(_foreign_parameter(name, model))
    known = None if guess is None else parameters_of(guess)
    values = {}
    for name in cls.names():
        if name in skip or not hasattr(args, name):
            continue
        value = getattr(args, name)
        if known is not None and not _typed(args, name) and hasattr(known, name):
            value = getattr(known, name)
        values[name] = float(value)
    return cls(**values)


def _foreign_parameter(name: str, model: str) -> str:
    """The message for a parameter option the chosen model does not have."""
    owners = ", ".join(map(repr, _models_with(name)))
    return (
        f"argument {_option(name)}: not a parameter of model {model!r} "
        f"(it is one of {owners}: add --model)"
    )


def _guess_of(args):
    """The ``--guess`` file (a run with its checkpoint state), or None."""
    if args.guess is None:
        return None
    ds = _read(args.guess, state=True)
    if "checkpoint_h" not in ds:
        raise ValueError(
            f"argument --guess: {args.guess} is not a result of 'osmofilm run' (it has no "
            f"checkpoint state; kind {ds.attrs.get('kind', 'unknown')!r})"
        )
    return ds


def _model_for(args, guess=None) -> str:
    """``--model``, else the guess file's model, else the paper's; a typed model other
    than the guess's is an error naming both."""
    from .model.spec import DEFAULT_MODEL

    recorded = None if guess is None else str(guess.attrs.get("model", DEFAULT_MODEL))
    if args.model is None:
        return recorded or DEFAULT_MODEL
    if recorded is not None and recorded != args.model:
        raise ValueError(
            f"argument --model: {args.model!r}, but the --guess file {args.guess} is a run of "
            f"model {recorded!r} (leave --model out to use it)"
        )
    return args.model


def _not_with_guess(args, names) -> None:
    """The options of the default guess run are errors with ``--guess``."""
    if args.guess is None:
        return
    for name in names:
        if getattr(args, name) is not None:
            raise ValueError(
                f"argument {_option(name)}: not with --guess (it sets up the guess run that "
                f"--guess {args.guess} replaces)"
            )


def _guess_run(args, params, t_end, times, mesh, domain, model, initial=None):
    """The solvers' own default guess run, with the progress bar (unless --quiet)."""
    trackers = [] if args.quiet else [ProgressBar()]
    try:
        return simulate(
            params,
            t_end,
            initial=initial,
            times=times,
            mesh=mesh,
            domain=domain,
            model=model,
            trackers=trackers,
        )
    except SimulationError as exc:
        raise _SolverFailed(f"the guess run failed: {exc}") from exc


def _write_result(ds, output: Path) -> int:
    """Write ``ds`` as ``run`` does (a rescue copy where ``output`` fails) and say where:
    0, or 2 if the result went to the rescue copy."""
    path, failed = save_or_rescue(ds, output)
    code = 0
    if failed is not None:
        _say(f"could not write {output} ({failed}); the result is in {path.resolve()}")
        code = 2
    print(f"wrote {path.resolve()}")
    return code


def _rate(value: float) -> str:
    return "nan" if not math.isfinite(value) else f"{value:.3g} /T"


def _steady_summary(ds, elapsed: float | None = None) -> str:
    """One line on an arrested state (a result of osmofilm.arrested_state)."""
    a = ds.attrs
    obs = observables(ds)
    text = (
        f"arrested state ({a.get('steady_method', '?')}, {a.get('steady_stability', '?')}): "
        f"front r = {float(obs.front_position[0]):.2f}, h_max = {float(obs.h_max[0]):.4g}, "
        f"V = {float(ds.volume[0]):.5g}, ridge = {float(obs.ridge_height[0]):.4g}, "
        f"leading growth rate {_rate(float(a.get('steady_leading_growth_rate', math.nan)))}, "
        f"residual {float(a.get('steady_residual', math.nan)):.2g} after "
        f"{a.get('steady_iterations', '?')} iterations"
    )
    return text if elapsed is None else f"{text}, {elapsed:.1f} s"


def _speed_si(speed: float) -> str:
    """A speed in L/T with its SI value (the default Scales) in um/h."""
    return f"{speed:.5g} L/T ({speed * Scales().velocity * 1e6 * 3600:.4g} um/h)"


def _front_summary(front, elapsed: float | None = None) -> str:
    """One line on a travelling front (osmofilm.travelling_front)."""
    a = front.dataset.attrs
    direction = "spreading" if front.speed > 0 else "receding"
    text = (
        f"travelling front ({direction}): v = {_speed_si(front.speed)}, front at x = "
        f"{front.front:.2f} of [0, {float(front.dataset.x[-1]):.0f}] (co-moving), h behind = "
        f"{float(front.dataset.h[0, 0]):.4g}, residual {front.residual:.2g} after "
        f"{front.iterations} iterations"
    )
    if front.stable is not None:
        text += (
            f", {a.get('front_stability', '?')} (leading growth rate "
            f"{_rate(front.leading_growth_rate)})"
        )
    return text if elapsed is None else f"{text}, {elapsed:.1f} s"


def _branch_summary(branch) -> str:
    """One line on a branch (osmofilm.continuation)."""
    a = branch.attrs
    name = str(a["parameter"])
    values = branch[name].values
    measured = "speed" if "speed" in branch else "front"
    series = branch[measured].values
    unit = "L/T" if measured == "speed" else "L"
    folds = [float(f) for f in values[np.asarray(branch.fold.values) == 1]]
    fold_text = "folds at " + ", ".join(f"{f:.6g}" for f in folds) if folds else "no fold"
    return (
        f"branch of the {str(a.get('branch_of', '?')).replace('_', ' ')} in {name}: "
        f"{a.get('status')}, {values.size} points from {values[0]:.6g} to {values[-1]:.6g}, "
        f"{fold_text}, {measured} {series[0]:.5g} -> {series[-1]:.5g} {unit}, "
        f"{float(a.get('elapsed', math.nan)):.1f} s"
    )


def _boundary_lines(ds) -> list[str]:
    """One line per softness of a phase boundary (osmofilm.phase_boundary)."""
    lines = []
    for i, s in enumerate(ds.softness.values):
        row = ds.isel(softness=i)
        lines.append(
            f"s = {s:g}: g_c = {float(row.growth_rate_critical):.6g}, g_arrest_max = "
            f"{float(row.growth_rate_arrest_max):.6g}, g_front = "
            f"{float(row.growth_rate_front_stops):.6g} (1/T), band {str(row.band.values)!r}, "
            f"status {str(row.status.values)!r}"
        )
    return lines


def _cmd_arrested(args) -> int:
    import time

    from .run.branches import arrested_states
    from .run.continuation import ContinuationError
    from .run.steady import SteadyStateError, arrested_state

    _writable(args.output, "-o/--output")
    guess = _guess_of(args)
    params = _parameters(args, guess)
    model = _model_for(args, guess)
    _not_with_guess(args, ("length", "geometry", "h0max", "t_guess", "mesh"))
    started = time.perf_counter()
    if guess is None:
        base = RunConfig()
        domain = Domain(args.length or base.domain.length, args.geometry or "planar")
        h0max = base.initial.h0max if args.h0max is None else args.h0max
        initial = None if h0max == base.initial.h0max else InitialDrop(h0max)
        args.t_guess = args.t_guess or ARRESTED_T_GUESS
        args.mesh = args.mesh or "moving"

        def guess_at(g):  # arrested_state's own default guess run (osmofilm.run.steady)
            t = args.t_guess
            return _guess_run(
                args,
                params.replace(growth_rate=g),
                t,
                [t / 100, t],
                args.mesh,
                domain,
                model,
                initial,
            )

    try:
        if not args.all:
            start = guess if guess is not None else guess_at(params.growth_rate)
            state = arrested_state(
                params,
                guess=start,
                tol=args.tol,
                max_iter=args.max_iter,
                method=args.method,
                model=model,
            )
            code = _write_result(_with_observables(state), args.output)
            print(_steady_summary(state, time.perf_counter() - started))
            return code
        # Every state: the branch through the seed (the state the default drop, or the
        # guess, reaches at g, or where it spreads at g / 3, g / 9, ...), as
        # osmofilm.arrested_states seeds it, with the guess runs shown.
        g = params.growth_rate
        g_min = g / 3.0 if args.growth_rate_min is None else args.growth_rate_min
        g_max = 3.0 * g if args.growth_rate_max is None else args.growth_rate_max
        for option, value, ok in (
            ("--growth-rate-min", g_min, g_min <= g),
            ("--growth-rate-max", g_max, g_max >= g),
        ):
            if not ok:
                raise ValueError(
                    f"argument {option}: the range must hold --growth-rate ({g:g}), got {value:g}"
                )
        seed_g, seed = g, None
        while seed is None:
            try:
                start = guess if guess is not None else guess_at(seed_g)
                seed = arrested_state(
                    params.replace(growth_rate=seed_g),
                    guess=start,
                    tol=args.tol,
                    max_iter=args.max_iter,
                    method="pinned",
                    model=model,
                )
            except (SteadyStateError, _SolverFailed, ValueError) as exc:
                if guess is not None or seed_g / 3.0 < g_min:
                    raise ContinuationError(
                        f"no arrested state to start from for g from {g:g} down to "
                        f"{seed_g:g} (--growth-rate-min {g_min:g}): {exc}"
                    ) from exc
                if not args.quiet:
                    _say(f"no arrested state at g = {seed_g:.6g}; trying g / 3")
                seed_g /= 3.0
        states = arrested_states(
            params,
            seeds=[seed],
            default_seed=False,
            growth_rate_min=g_min,
            growth_rate_max=g_max,
            end_margin=args.end_margin,
            tol=args.tol,
            log=_log(args),
        )
    except (SteadyStateError, ContinuationError, _SolverFailed) as exc:
        _say(f"no arrested state: {exc}")
        return 3
    if not states:
        print(
            f"no arrested state at g = {g:g} (the branch in [{g_min:g}, {g_max:g}] does not "
            "cross it): nothing written"
        )
        return 1
    code = 0
    output = Path(args.output)
    for state in states:
        index = int(state.attrs["steady_branch_index"])
        code = max(
            code,
            _write_result(
                _with_observables(state), output.with_name(f"{output.stem}-{index}{output.suffix}")
            ),
        )
        print(_steady_summary(state))
    print(
        f"{len(states)} arrested state{'s' if len(states) > 1 else ''} at g = {g:g}: "
        + ", ".join(
            f"{float(s.attrs['steady_front']):.6g} ({s.attrs['steady_stability']})" for s in states
        )
        + f", {time.perf_counter() - started:.1f} s"
    )
    return code


def _cmd_front(args) -> int:
    import time

    from .run.fronts import travelling_front
    from .run.steady import SteadyStateError

    _writable(args.output, "-o/--output")
    guess = _guess_of(args)
    params = _parameters(args, guess)
    model = _model_for(args, guess)
    if not params.growth_rate > 0:
        raise ValueError(
            "argument --growth-rate: a travelling front needs growth_rate > 0 (a passive "
            f"film does not spread), got {params.growth_rate:g}"
        )
    _not_with_guess(args, ("t_guess",))
    started = time.perf_counter()
    try:
        if guess is None:  # travelling_front's own default guess run (osmofilm.run.fronts)
            t = args.t_guess or FRONT_T_GUESS
            guess = _guess_run(args, params, t, np.linspace(0.5 * t, t, 11), "moving", None, model)
        front = travelling_front(
            params,
            guess=guess,
            speed=args.speed,
            behind=args.behind,
            ahead=args.ahead,
            fine_spacing=args.fine_spacing,
            tol=args.tol,
            max_iter=args.max_iter,
            stability=args.stability,
            model=model,
        )
    except (SteadyStateError, _SolverFailed) as exc:
        _say(f"no travelling front: {exc}")
        return 3
    except ValueError as exc:
        message = str(exc)
        if "does not spread" in message and args.speed is None:
            message += " (give --speed V to start Newton from a speed of your own)"
        raise ValueError(message) from None
    code = _write_result(_with_observables(front.dataset), args.output)
    print(_front_summary(front, time.perf_counter() - started))
    return code


def _parameter_name(text: str) -> str:
    """argparse type of ``--parameter``: a model parameter, spelt with hyphens or
    underscores (``growth-rate``, ``growth_rate``)."""
    from .model.parameters import unknown_parameter_message

    name = text.strip().lstrip("-").replace("-", "_")
    if name not in Parameters.names():
        raise argparse.ArgumentTypeError(
            unknown_parameter_message(name).replace("_", "-") + f" (got {text!r})"
        )
    return name


_parameter_name.__name__ = "parameter name"


def _numbers(text: str) -> list[float]:
    """argparse type of a list 'a,b,c' of finite numbers."""
    try:
        return [_finite_float(v) for v in text.split(",") if v.strip()]
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{exc} in the list {text!r} (use 'a,b,c')") from None


def _cmd_continuation(args) -> int:
    from .run.continuation import ContinuationError, continuation

    _writable(args.output, "-o/--output")
    start = _read(args.file)
    kind = start.attrs.get("kind")
    if kind not in ("arrested_state", "travelling_front", "branch"):
        raise ValueError(
            f"argument file: {args.file} is not a result of 'osmofilm arrested', 'osmofilm "
            f"front' or 'osmofilm continuation' (kind {kind!r})"
        )
    for option, value in [("--stop", args.stop)] + [("--values", v) for v in args.values]:
        try:
            Parameters(**{args.parameter: value})
        except ValueError as exc:
            raise ValueError(
                f"argument {option}: {str(exc).replace(f'{args.parameter} ', '', 1)}"
            ) from None
    try:
        branch = continuation(
            start,
            args.parameter,
            args.stop,
            step=args.step,
            max_step=args.max_step,
            min_step=args.min_step,
            max_steps=args.max_steps,
            scale=args.scale,
            stability_every=args.stability_every,
            stop_at_fold=args.stop_at_fold,
            values=args.values,
            tol=args.tol,
            raise_on_failure=False,
            log=_log(args),
        )
    except ContinuationError as exc:  # not even a first step
        _say(f"continuation failed: {exc}")
        return 3
    code = _write_result(branch, args.output)
    print(_branch_summary(branch))
    if branch.attrs.get("status") == "failed":
        _say(f"the branch ended early: {branch.attrs.get('message', '')}")
        code = code or 3
    return code


def _softness_values(text: str) -> np.ndarray:
    """argparse type of ``--softness`` of ``boundary``: values > 0, 'a,b,c' or an axis."""
    try:
        values = _axis("softness", text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).split(": ", 1)[1]) from None
    if values.size == 0 or not np.all(np.isfinite(values) & (values > 0)):
        raise argparse.ArgumentTypeError(f"every softness must be > 0 and finite, got {text!r}")
    return values


_softness_values.__name__ = "softness values"


def _cmd_boundary(args) -> int:
    from .run.boundaries import phase_boundary

    _writable(args.output, "-o/--output")
    low, start, high = args.growth_rate_min, args.growth_rate_start, args.growth_rate_max
    if not low <= start <= high:
        option = "--growth-rate-min" if low > start else "--growth-rate-max"
        raise ValueError(
            f"argument {option}: need --growth-rate-min <= --growth-rate-start <= "
            f"--growth-rate-max, got {low:g}, {start:g}, {high:g}"
        )
    params = _parameters(args, skip=("softness", "growth_rate"))
    ds = phase_boundary(
        args.softness,
        params,
        domain=Domain(args.length, args.geometry),
        growth_rate_start=args.growth_rate_start,
        growth_rate_min=args.growth_rate_min,
        growth_rate_max=args.growth_rate_max,
        seed_time=args.seed_time,
        end_margin=args.end_margin,
        max_steps=args.max_steps,
        front=args.front,
        film_seed=args.film_seed,
        workers=args.workers,
        log=_log(args),
        model=args.model,
    )
    code = _write_result(ds, args.output)
    for line in _boundary_lines(ds):
        print(line)
    return code


def _guess_option(parser, solver: str) -> None:
    parser.add_argument(
        "--guess",
        type=Path,
        default=None,
        metavar="FILE",
        help="start Newton from the last state of this result of 'osmofilm run' instead of "
        f"a guess run; its parameters and model are used where no option is typed "
        f"(default: the guess run of {solver})",
    )


def _newton_options(parser, tol: float, max_iter: int) -> None:
    parser.add_argument(
        "--tol",
        type=_positive,
        default=tol,
        help=f"Newton tolerance on the scaled residual (default {tol:g})",
    )
    parser.add_argument(
        "--max-iter",
        dest="max_iter",
        type=_int_at_least(1),
        default=max_iter,
        metavar="N",
        help=f"most Newton iterations (default {max_iter})",
    )


def _output_option(parser, default: str, what: str) -> None:
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path(default),
        help=f"netCDF file to write {what} to (default ./{default})",
    )


def _defaults_of(function) -> dict:
    return {
        name: p.default
        for name, p in inspect.signature(function).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


def _add_arrested(sub, parents) -> None:
    api = _defaults_of(arrested_state)
    many = _defaults_of(arrested_states)
    base = RunConfig()
    ar = sub.add_parser(
        "arrested",
        allow_abbrev=False,
        parents=parents,
        help="solve for the arrested (steady) film, or every arrested state",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="The arrested film of the parameters by Newton's method, its front an\n"
        "unknown (osmofilm.arrested_state), with its stability; from the last state of\n"
        "a guess run (the default drop to --t-guess, shown with a progress bar) or of\n"
        "--guess FILE.  The defaults are the README's arrest: --softness 1e4\n"
        "--growth-rate 1.3e-6, arrested at x = 380.8 (a few seconds).\n\n"
        "With --all: every arrested state at this g, stable and unstable\n"
        "(osmofilm.arrested_states: the branch of caps in g followed through its\n"
        "folds), one file each, OUTPUT with the state's index before the suffix\n"
        "(osmofilm-arrested-0.nc, ...; sorted by front position).\n\n"
        "Exit codes: 0 done, 1 --all found no state, 2 an error, 3 Newton failed.",
    )
    _add_parameter_options(ar, ARRESTED_RUN)
    _add_model_option(ar, follows_guess=True)
    _guess_option(ar, "osmofilm.arrested_state")
    group = ar.add_argument_group("the guess run (without --guess)")
    group.add_argument(
        "--t-guess",
        dest="t_guess",
        type=_positive,
        default=None,
        metavar="T",
        help=f"length of the guess run in units of T (default {ARRESTED_T_GUESS:g})",
    )
    group.add_argument(
        "--length",
        type=_positive,
        default=None,
        metavar="X",
        help=f"domain [0, length] of the guess run in units of L (default {base.domain.length:g})",
    )
    group.add_argument(
        "--geometry",
        choices=GEOMETRIES,
        default=None,
        help="a planar film or an axisymmetric colony (default planar)",
    )
    group.add_argument(
        "--h0max",
        type=_drop_height,
        default=None,
        metavar="H",
        help=f"apex height of the initial drop in units of h_a (default {base.initial.h0max:g}; "
        "a wider drop may arrest on another state)",
    )
    group.add_argument(
        "--mesh",
        choices=("moving", "regrid"),
        default=None,
        help=f"mesh of the guess run (default {api['mesh']})",
    )
    ar.add_argument(
        "--method",
        choices=("auto", "pinned", "fixed"),
        default=api["method"],
        help="pinned: the front an unknown on nodes that move with it; fixed: Newton on the "
        "guess's grid; auto: pinned for g > 0, fixed if it fails and for g = 0 "
        f"(default {api['method']})",
    )
    _newton_options(ar, api["tol"], api["max_iter"])
    every = ar.add_argument_group("every arrested state (--all)")
    every.add_argument(
        "--all",
        action="store_true",
        help="find every arrested state at --growth-rate, stable and unstable (needs g > 0)",
    )
    every.add_argument(
        "--growth-rate-min",
        dest="growth_rate_min",
        type=_positive,
        default=None,
        metavar="G",
        help="lowest g the branch is followed to (1/T; default g / 3)",
    )
    every.add_argument(
        "--growth-rate-max",
        dest="growth_rate_max",
        type=_positive,
        default=None,
        metavar="G",
        help="highest g the branch is followed to (1/T; default 3 g)",
    )
    every.add_argument(
        "--end-margin",
        dest="end_margin",
        type=_non_negative,
        default=many["end_margin"],
        metavar="X",
        help="states with their front this close to the domain end are left out (units of L; "
        f"default {many['end_margin']:g})",
    )
    _output_option(ar, "osmofilm-arrested.nc", "the state")
    ar.set_defaults(handler=_cmd_arrested)


def _add_front(sub, parents) -> None:
    api = _defaults_of(travelling_front)
    fr = sub.add_parser(
        "front",
        allow_abbrev=False,
        parents=parents,
        help="solve for the front that travels at constant speed",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="The planar front that spreads (or recedes) at a constant speed v, by\n"
        "Newton's method in its co-moving frame (osmofilm.travelling_front), from the\n"
        "last state of a guess run (a moving-mesh run to --t-guess, shown with a\n"
        "progress bar) or of --guess FILE.  The defaults are the main job's film\n"
        "(--softness 1e4 --growth-rate 5.3e-6: v = 1.94e-5 L/T, a few seconds).\n"
        "The file holds the profile in the co-moving frame; 'osmofilm continuation'\n"
        "follows it in a parameter.\n\n"
        "Exit codes: 0 done, 2 an error, 3 Newton or the guess run failed.",
    )
    _add_parameter_options(fr, FRONT_RUN)
    _add_model_option(fr, follows_guess=True)
    _guess_option(fr, "osmofilm.travelling_front")
    fr.add_argument(
        "--t-guess",
        dest="t_guess",
        type=_positive,
        default=None,
        metavar="T",
        help=f"length of the guess run in units of T (default {FRONT_T_GUESS:g})",
    )
    fr.add_argument(
        "--speed",
        type=_nonzero,
        default=None,
        metavar="V",
        help="initial speed of Newton in L/T (default: the guess's late front speed)",
    )
    for name, where in (("behind", "behind the front (in the film)"), ("ahead", "ahead of it")):
        fr.add_argument(
            f"--{name}",
            type=_positive,
            default=None,
            metavar="X",
            help=f"length of the co-moving domain {where} in units of L (default: see "
            "osmofilm.travelling_front)",
        )
    fr.add_argument(
        "--fine-spacing",
        dest="fine_spacing",
        type=_positive,
        default=api["fine_spacing"],
        metavar="DX",
        help=f"grid spacing at the front in units of L (default {api['fine_spacing']:g})",
    )
    fr.add_argument(
        "--stability",
        action="store_true",
        help="also compute the leading growth rate of perturbations (a few seconds more)",
    )
    _newton_options(fr, api["tol"], api["max_iter"])
    _output_option(fr, "osmofilm-front.nc", "the front")
    fr.set_defaults(handler=_cmd_front)


def _add_continuation(sub, parents) -> None:
    api = _defaults_of(continuation)
    co = sub.add_parser(
        "continuation",
        allow_abbrev=False,
        parents=parents,
        help="follow an arrested state or a front in a parameter",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Pseudo-arclength continuation (osmofilm.continuation) of the arrested\n"
        "state or travelling front in FILE (written by 'osmofilm arrested' or\n"
        "'osmofilm front'; a file of 'osmofilm continuation' continues from its last\n"
        "point) in --parameter towards --stop, through folds, with the stability\n"
        "along the way; one progress line per point on stderr.  The model is the\n"
        "start's.  For example:\n\n"
        "  osmofilm front -o front.nc\n"
        "  osmofilm continuation front.nc --parameter growth-rate --stop 8e-6\n\n"
        "Exit codes: 0 done, 2 an error, 3 the branch ended early (written anyway).",
    )
    co.add_argument(
        "file", type=Path, help="the start: a result of arrested, front or continuation"
    )
    co.add_argument(
        "--parameter",
        type=_parameter_name,
        required=True,
        metavar="NAME",
        help="the parameter to vary: " + ", ".join(n.replace("_", "-") for n in Parameters.names()),
    )
    co.add_argument(
        "--stop", type=_finite_float, required=True, metavar="X", help="its final value"
    )
    co.add_argument(
        "--values",
        type=_numbers,
        default=[],
        metavar="A,B,...",
        help="values of the parameter to land on exactly on the way",
    )
    co.add_argument(
        "--scale",
        choices=("log", "linear"),
        default=None,
        help="steps in decades (log) or in multiples of the start value (linear); default "
        "log for softness and growth-rate, linear otherwise",
    )
    for name, text in (
        ("step", "first arclength step"),
        ("max_step", "largest arclength step"),
        ("min_step", "smallest arclength step"),
    ):
        co.add_argument(
            _option(name),
            dest=name,
            type=_positive,
            default=api[name],
            metavar="DS",
            help=f"{text} (decades for --scale log; default {api[name]:g})",
        )
    co.add_argument(
        "--max-steps",
        dest="max_steps",
        type=_int_at_least(1),
        default=api["max_steps"],
        metavar="N",
        help=f"most continuation steps (default {api['max_steps']})",
    )
    co.add_argument(
        "--stability-every",
        dest="stability_every",
        type=_int_at_least(0),
        default=api["stability_every"],
        metavar="N",
        help="the stability at every N-th point, folds and the last point (0: never; "
        f"default {api['stability_every']})",
    )
    co.add_argument(
        "--stop-at-fold", dest="stop_at_fold", action="store_true", help="end at the first fold"
    )
    co.add_argument(
        "--tol",
        type=_positive,
        default=api["tol"],
        help=f"corrector tolerance on the scaled residual (default {api['tol']:g})",
    )
    _output_option(co, "osmofilm-branch.nc", "the branch")
    co.set_defaults(handler=_cmd_continuation)


def _add_boundary(sub, parents) -> None:
    api = _defaults_of(phase_boundary)
    base = RunConfig()
    bo = sub.add_parser(
        "boundary",
        allow_abbrev=False,
        parents=parents,
        help="the phase boundaries in g over softness",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Per softness the three phase boundaries in the growth rate\n"
        "(osmofilm.phase_boundary): g_c of the default drop, g_arrest_max (above it no\n"
        "stable arrested cap exists) and g_front (where a travelling front stops), with\n"
        "every fold of the branch of arrested caps; one progress line per softness on\n"
        "stderr, one result line per softness on stdout.  The default, one softness\n"
        "(1e4), takes 10-15 s.\n\n"
        "Exit codes: 0 done, 2 an error.",
    )
    bo.add_argument(
        "--softness",
        type=_softness_values,
        default=np.array([1e4]),
        metavar="VALUES",
        help="the softnesses: 'a,b,c', 'log:START:STOP:N' (powers of ten) or "
        "'lin:START:STOP:N' (default 1e4)",
    )
    _add_parameter_options(bo, {}, skip=("softness", "growth_rate"))
    _add_model_option(bo)
    growth = bo.add_argument_group("the branch in g (1/T)")
    for name, text in (
        ("growth_rate_start", "g of the seeds, the arrested states the branch starts from"),
        ("growth_rate_min", "lowest g tried for a seed"),
        ("growth_rate_max", "highest g the branch is followed to"),
    ):
        growth.add_argument(
            _option(name),
            dest=name,
            type=_positive,
            default=api[name],
            metavar="G",
            help=f"{text} (default {api[name]:g})",
        )
    growth.add_argument(
        "--seed-time",
        dest="seed_time",
        type=_positive,
        default=api["seed_time"],
        metavar="T",
        help=f"length of the seeds' guess runs in units of T (default {api['seed_time']:g})",
    )
    growth.add_argument(
        "--end-margin",
        dest="end_margin",
        type=_non_negative,
        default=api["end_margin"],
        metavar="X",
        help="the branch ends where the front comes this close to the domain end (units of L; "
        f"default {api['end_margin']:g})",
    )
    growth.add_argument(
        "--max-steps",
        dest="max_steps",
        type=_int_at_least(1),
        default=api["max_steps"],
        metavar="N",
        help=f"most continuation steps per softness (default {api['max_steps']})",
    )
    bo.add_argument(
        "--length",
        type=_positive,
        default=base.domain.length,
        metavar="X",
        help=f"domain of the seeds' guess runs in units of L (default {base.domain.length:g})",
    )
    bo.add_argument(
        "--geometry",
        choices=GEOMETRIES,
        default="planar",
        help="planar films, or round colonies (radial; the fronts stay planar); default planar",
    )
    bo.add_argument(
        "--no-front",
        dest="front",
        action="store_false",
        help="leave out g_front (saves 2.5-5 s per softness)",
    )
    bo.add_argument(
        "--no-film-seed",
        dest="film_seed",
        action="store_false",
        help="do not seed from a wide film too (saves about 3 s per softness)",
    )
    bo.add_argument(
        "--workers",
        type=_int_at_least(1),
        default=1,
        metavar="N",
        help="processes working on the softnesses at once (default 1)",
    )
    _output_option(bo, "osmofilm-boundary.nc", "the boundaries")
    bo.set_defaults(handler=_cmd_boundary)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``osmofilm`` command and its subcommands.

    Subcommands ``run``, ``resume``, ``sweep``, ``scenario``, the steady solvers'
    ``arrested``, ``front``, ``continuation`` and ``boundary``, ``plot`` and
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
    _add_arrested(sub, [quiet])
    _add_front(sub, [quiet])
    _add_continuation(sub, [quiet])
    _add_boundary(sub, [quiet])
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
    params = _parameters(args)
    # A typo in an output path must fail now, not after the run.
    _writable(args.output, "-o/--output")
    if args.checkpoint is not None:
        _writable(args.checkpoint, "--checkpoint")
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
    _writable(args.file, "file")
    _read(args.file, state=True)  # a bad attribute is named with the file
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

    from .model.spec import model_parameters

    cls = model_parameters(args.model)
    fixed, axes = {}, {}
    for name in _parameter_classes():
        text = getattr(args, name, None)
        if text is None:
            continue
        if name not in cls.names():
            raise ValueError(_foreign_parameter(name, args.model))
        values = _axis(name, text)
        if values.size == 1:
            fixed[name] = float(values[0])
        else:
            axes[name] = values
    if not axes:
        raise ValueError("give at least one parameter as an axis, e.g. --softness log:2:5:4")
    _writable(args.store / "sweep.nc", "--store")
    settings = SweepSettings(
        t_end=args.t_end,
        config=_config(args).replace(stop=StopRules(when_arrested=True)),
        model=args.model,
    )
    try:
        ds = sweep(
            cls(**fixed),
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
    _writable(args.out / scenario_file_name(args.name, args.quick, args.domain), "--out")
    ds, path = run_scenario(
        args.name,
        quick=args.quick,
        out=args.out,
        workers=args.workers,
        progress=not args.quiet,
        domain=args.domain,
        model=args.model,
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
        _writable(args.output, "-o/--output")
    kind = _read(args.file).attrs.get("kind")  # a bad attribute is named with the file
    if kind in ("branch", "phase_boundary"):
        raise ValueError(
            f"argument file: osmofilm plot does not draw a {kind.replace('_', ' ')} yet "
            f"({args.file}); 'osmofilm info {args.file}' summarises it"
        )
    print(f"wrote {plot_file(args.file, args.output, si=args.si).resolve()}")
    return 0


def _cmd_info(args) -> int:
    ds = _read(args.file, config=False)
    attrs = ds.attrs
    kind = attrs.get("kind")
    version = attrs.get("osmofilm_version")
    if kind in ("arrested_state", "travelling_front"):
        what = kind.replace("_", " ")
        method = f" ({attrs['steady_method']})" if "steady_method" in attrs else ""
        print(
            f"{args.file}: osmofilm {version} {what}{method} of model "
            f"{attrs.get('model', 'paper')!r}, {ds.sizes['x']} nodes, "
            f"{attrs.get('grid_geometry', 'planar')} geometry"
        )
        _print_class(ds, args)
        _print_parameters(ds)
        if kind == "arrested_state":
            print(_steady_summary(ds))
        print(_si_state(ds))
    elif "time" in ds.dims and "x" in ds.dims:
        print(
            f"{args.file}: osmofilm {version} run, "
            f"{ds.sizes['time']} times x {ds.sizes['x']} nodes, "
            f"{attrs.get('grid_geometry', 'planar')} geometry"
        )
        if any(k.startswith("config_") for k in attrs):
            try:
                config = RunConfig.from_dataset(ds, source=args.file)
            except (ValueError, TypeError) as exc:  # say what is wrong, and show the rest
                print(f"configuration: unreadable: {_in_file(exc, args.file, attrs)}")
            else:
                spacing = config.mesh.fine_spacing
                print(
                    f"configuration: domain [0, {config.domain.length:g}], mesh "
                    f"{config.mesh.strategy!r} (fine spacing "
                    f"{'auto' if spacing is None else format(spacing, 'g')}), "
                    f"rtol {config.solver.rtol:g}, atol {config.solver.atol:g}"
                )
        _print_parameters(ds)
        if "stored_fields" in attrs:
            print(
                f"stored profiles: {attrs['stored_fields']} (left out: "
                f"{attrs.get('omitted_fields', 'none')}); units: dimensionless, see "
                f"each variable's 'scale' (osmofilm.to_si converts to SI)"
            )
        _print_class(ds, args)
        print(_summary(ds))
        print(_si_summary(ds))
    else:
        what = attrs.get("scenario") or (
            "sweep over " + attrs["swept"]
            if "swept" in attrs
            else str(kind).replace("_", " ")
            if kind
            else "dataset"
        )
        print(
            f"{args.file}: osmofilm {version} {what}; dims "
            + ", ".join(f"{k} = {v}" for k, v in ds.sizes.items())
        )
        print("variables: " + ", ".join(ds.data_vars))
        if kind == "branch":
            print(_branch_summary(ds))
        elif kind == "phase_boundary":
            for line in _boundary_lines(ds):
                print(line)
        if any(k.startswith("param_") for k in attrs):
            _print_parameters(ds)
    return 0


def _print_parameters(ds) -> None:
    """The ``param_*`` attributes as they are and in SI (the default Scales)."""
    params = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    print("parameters: " + ", ".join(f"{k} = {_number(v)}" for k, v in params.items()))
    print(_si_parameters(params))


#: SI conversion of the model units of the parameters (:func:`parameter_units`).


def _si_parameters(params: dict) -> str:
    """The parameters with a unit in SI (the default :class:`Scales`); softness also as
    the shear modulus G' of the gel; a variant's parameters by their own units."""
    from .io.results import MODEL_SCALES, model_scale_key
    from .model.parameters import parameter_units

    scales = Scales()
    parts = []
    for name, value in params.items():
        try:
            unit = parameter_units(name)
        except ValueError:  # a newer version's (warned about)
            continue
        value = float(value)
        if name == "softness":
            parts.append(
                f"softness = {value:g} (shear modulus G' = {scales.shear_modulus(value):.4g} Pa)"
            )
            continue
        try:
            key = model_scale_key(unit)
        except ValueError:
            key = None
        if key is not None:
            _, factor, si = MODEL_SCALES[key]
            if si != "1":
                parts.append(f"{name} = {value * factor(scales):.4g} {si}")
    return (
        f"parameters in SI (L = {scales.length * 1e6:.3g} um, T = {scales.time:.3g} s, "
        f"h_a = {scales.height * 1e9:.3g} nm): " + ", ".join(parts) + "; the others are "
        "dimensionless"
    )


def _print_class(ds, args) -> None:
    """The class of a result and its spreading speed: an arrested state's and a front's
    from the solver; a run's as stored (``verdict_*``) or from its front over time
    (:func:`osmofilm.verdict`; with ``--verdict`` asking the steady solvers)."""
    from .study.analysis import spreading_speed, verdict

    attrs = ds.attrs
    kind = attrs.get("kind")
    if kind == "arrested_state":
        print(
            f"class: arrested (steady solver: {attrs.get('steady_stability', '?')}, leading "
            f"growth rate {_rate(float(attrs.get('steady_leading_growth_rate', math.nan)))}); "
            "spreading speed: 0 (a steady state)"
        )
        return
    if kind == "travelling_front":
        speed = float(attrs["front_speed"])
        regime = "spreading" if speed > 0 else "receding"
        stability = f", {attrs['front_stability']}" if "front_stability" in attrs else ""
        print(f"class: {regime} (travelling front{stability}); spreading speed: {_speed_si(speed)}")
        return
    if "verdict_regime" in attrs:
        print(
            f"class: {attrs['verdict_regime']} ({attrs.get('verdict_source', '?')}: "
            f"{attrs.get('verdict_reason', '?')}; stored in the file)"
        )
    else:
        judged = verdict(ds, steady=args.verdict)
        why = judged.reason if args.verdict else "its front over time; --verdict asks the "
        why = why + ("" if args.verdict else "steady solvers")
        print(f"class: {judged.regime} ({judged.source}: {why})")
    fit = spreading_speed(observables(ds) if "front_position" not in ds else ds)
    if not math.isfinite(fit.speed):
        print(f"spreading speed: not measured ({fit.samples} front positions in the late window)")
    else:
        print(
            f"spreading speed: {_speed_si(fit.speed)} +- {fit.error:.2g} over t = "
            f"{fit.window_start:.4g} ... {fit.window_end:.4g} ({fit.samples} times, "
            f"{'steady' if fit.steady else 'not steady'})"
        )


def _si_state(ds) -> str:
    """The front and the height of a steady solution in SI (the default Scales)."""
    obs, scales = observables(ds), Scales()
    front = float(obs.front_position[0]) * scales.length
    h_max = float(obs.h_max[0]) * scales.height
    where = " (co-moving)" if ds.attrs.get("kind") == "travelling_front" else ""
    return f"in SI: front at {front * 1e3:.4g} mm{where}, h_max = {h_max * 1e6:.4g} um"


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
    try:
        mesh = MeshSettings(args.mesh, fine_spacing=args.fine_spacing)
    except ValueError:  # the layout's own check: trigger * band must exceed 4 fine spacings
        reach = base.mesh.trigger * base.mesh.band
        parser.error(
            f"argument --fine-spacing: must be <= {reach / 4:g} (the front moves up to "
            f"{reach:g} L from the centre of the fine band, {base.mesh.band:g} L wide, before "
            f"the mesh follows it, and that must span at least 4 fine cells), got "
            f"{args.fine_spacing:g}"
        )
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
    parameters in SI (...): softness = 10000 (shear modulus G' = 2000 Pa), growth_rate = 0.00793...
    stored profiles: h psi xi phi pressure (left out: chemical_potential osmotic_flux growth); ...
    class: undecided (time stepping: its front over time; --verdict asks the steady solvers)
    spreading speed: not measured (2 front positions in the late window)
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
    if hasattr(args, "max_height"):
        _check_heights(_subparser(parser, args.command), args)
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
