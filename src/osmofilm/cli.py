"""Command line interface: osmofilm run | resume | sweep | scenario | plot | info.

This is the only module that knows about ``sys.argv``.
"""

from __future__ import annotations

import argparse
import difflib
import math
import signal
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from . import defaults
from .io.results import load, save
from .model.initial import drop_radius, parabolic_drop
from .model.parameters import PARAMETER_INFO, Parameters
from .run.driver import SimulationError, default_times, resume, simulate
from .solve.regrid import RegridPolicy
from .solve.stepper import SolverSettings
from .study.analysis import observables
from .study.plot import plot_file
from .study.scenarios import SCENARIOS, run_scenario
from .study.sweeps import SweepSettings, sweep
from .version import __version__

DESCRIPTION = (
    "Biofilm spreading on soft, osmotically active substrates "
    "(thin-film model of Pietz, John & Thiele; SUNDIALS IDA)."
)

#: Exit code of a run or sweep ended by SIGINT/SIGTERM (128 + SIGINT, as shells use).
EXIT_INTERRUPTED = 130
#: simulate() stops when the front is this close to the domain end (its default).
STOP_DISTANCE = defaults.STOP_DISTANCE

#: The README's main job, an active film on a soft substrate (Fig. 3b of the paper).
DEFAULT_RUN = dict(defaults.MAIN_JOB)
DEFAULT_T_END = defaults.MAIN_JOB_T_END


class _Parser(argparse.ArgumentParser):
    """argparse with a 'did you mean' hint for misspelt options."""

    def error(self, message: str):
        if "unrecognized arguments" in message:
            words = message.split(":", 1)[1].split()
            options = _all_options(self)
            hints = []
            for word in words:
                if word.startswith("--"):
                    close = difflib.get_close_matches(word.split("=")[0], options, n=1)
                    if close:
                        hints.append(f"{word}: did you mean {close[0]}?")
            if hints:
                message += " (" + "; ".join(hints) + ")"
        super().error(message)


def _all_options(parser: argparse.ArgumentParser) -> list[str]:
    """Option strings of ``parser`` and of all its subcommands."""
    options = []
    for action in parser._actions:
        options.extend(action.option_strings)
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                options.extend(_all_options(sub))
    return options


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


def _add_parameter_options(parser: argparse.ArgumentParser, defaults: dict) -> None:
    group = parser.add_argument_group(
        "model parameters (dimensionless model of Table S1: lengths in L, heights in h_a, "
        "times in T)"
    )
    base = Parameters()
    for name in Parameters.names():
        flags = [f"--{name}"]
        if "_" in name:
            flags.append(f"--{name.replace('_', '-')}")
        default = defaults.get(name, getattr(base, name))
        group.add_argument(
            *flags,
            dest=name,
            type=_parameter_value(name),
            default=default,
            metavar="X",
            help=f"{_parameter_help(name)} (default {default:g})",
        )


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


def _drop_radius(h0max: float) -> float:

    return drop_radius(h0max)


def _version() -> str:

    return __version__


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``osmofilm`` command and its subcommands.

    Subcommands ``run``, ``resume``, ``sweep``, ``scenario``, ``plot`` and
    ``info`` (see ``osmofilm <command> --help``).  Option values are checked as
    they are parsed (model parameters by :class:`~osmofilm.model.parameters.Parameters`,
    positive times and spacings, ...); a bad value or a misspelt option (with a
    "did you mean" hint) makes ``parse_args`` print the usage and raise
    ``SystemExit(2)``.  The ``run`` defaults are the README's main job (an
    active film, softness 1e4, growth_rate 5.3e-6, to t_end = 4e7), not those
    of :func:`osmofilm.simulate <osmofilm.run.driver.simulate>`.

    Returns
    -------
    argparse.ArgumentParser
        The parser; ``parse_args`` gives a namespace with ``command`` and the
        options of that subcommand (parameters by their Python names, times in
        units of T, lengths in L, heights in h_a, paths as ``pathlib.Path``).

    Examples
    --------
    >>> from osmofilm.cli import build_parser
    >>> args = build_parser().parse_args(["run", "--softness", "1e3"])
    >>> args.command, args.softness, args.growth_rate, args.t_end, args.mesh
    ('run', 1000.0, 5.3e-06, 40000000.0, 'regrid')
    >>> build_parser().parse_args(["sweep", "--softness", "log:2:5:4"]).softness  # parsed later
    'log:2:5:4'
    >>> try:
    ...     build_parser().parse_args(["run", "--softness", "-1"])  # usage on stderr
    ... except SystemExit as exit:
    ...     print("exit code", exit.code)
    exit code 2
    """
    parser = _Parser(prog="osmofilm", description=DESCRIPTION, allow_abbrev=False)
    parser.add_argument("--version", action="version", version=f"osmofilm {_version()}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser(
        "run",
        allow_abbrev=False,
        help="simulate one film and write a netCDF file",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Simulate one biofilm from the parabolic drop of height h0max and\n"
        "write the result to netCDF.\n\n"
        "The defaults differ from the Python API: this command runs the README's\n"
        "main job, an ACTIVE film (softness 1e4, growth_rate 5.3e-6) to t_end 4e7,\n"
        "while osmofilm.simulate() defaults to a PASSIVE film (Parameters():\n"
        "growth_rate 0) and t_end 1e6.\n\n"
        "Ctrl-C or SIGTERM ends the run cleanly (exit code 130), writing what was\n"
        "reached; with --checkpoint, 'osmofilm resume FILE' continues it.",
    )
    _add_parameter_options(run, DEFAULT_RUN)
    run.add_argument(
        "--t-end",
        "--t_end",
        dest="t_end",
        type=_positive,
        default=DEFAULT_T_END,
        metavar="T",
        help="final time in units of T (default 4e7; osmofilm.simulate's default is 1e6)",
    )
    run.add_argument(
        "--length",
        type=_positive,
        default=defaults.DOMAIN_LENGTH,
        metavar="X",
        help="domain [0, length] in units of L; must leave room for the drop to "
        "spread (default 2000)",
    )
    run.add_argument(
        "--h0max",
        type=_drop_height,
        default=defaults.ACTIVE_H0MAX,
        metavar="H",
        help="apex height of the initial drop in units of h_a, > 1 (default 20, "
        f"a drop of radius {_drop_radius(20.0):.1f} L)",
    )
    run.add_argument(
        "--fine-spacing",
        "--fine_spacing",
        dest="fine_spacing",
        type=_positive,
        default=defaults.FINE_SPACING,
        metavar="DX",
        help=f"grid spacing at the contact line in units of L (default {defaults.FINE_SPACING})",
    )
    run.add_argument(
        "--rtol", type=_positive, default=1e-6, help="relative tolerance of IDA (default 1e-6)"
    )
    run.add_argument(
        "--atol",
        type=_positive,
        default=1e-8,
        help="absolute tolerance of IDA on h, Psi, xi (default 1e-8)",
    )
    run.add_argument(
        "--outputs",
        type=_int_at_least(1),
        default=60,
        metavar="N",
        help="N log-spaced output times, merged with N/2 evenly spaced ones "
        "(about 1.5 N times in the file: 90 for the default 60)",
    )
    run.add_argument(
        "--residual",
        choices=("auto", "numpy", "numba"),
        default="auto",
        help="residual implementation: compiled with numba (the 'fast' extra) "
        "or numpy; default auto (numba if installed)",
    )
    run.add_argument(
        "--mesh",
        choices=("regrid", "moving"),
        default="regrid",
        help="how the fine band follows the front: a new grid when the front "
        "has left it (regrid), or nodes that move with it (moving; "
        "several times fewer steps); default regrid",
    )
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
    run.add_argument(
        "--checkpoint-every",
        "--checkpoint_every",
        dest="checkpoint_every",
        type=_non_negative,
        default=60.0,
        metavar="SECONDS",
        help="wall-clock seconds between checkpoints (default 60; 0: at every "
        "output time); needs --checkpoint",
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar")

    res = sub.add_parser(
        "resume",
        allow_abbrev=False,
        help="continue a checkpointed run",
        description="Continue a run written with --checkpoint (or any "
        "result file of 'osmofilm run'); the file is updated in "
        "place.  Ctrl-C or SIGTERM saves the state reached "
        "(exit code 130).",
    )
    res.add_argument("file", type=Path)
    res.add_argument(
        "--t-end",
        "--t_end",
        dest="t_end",
        type=_positive,
        default=None,
        metavar="T",
        help="run to this time (units of T) instead of the original one",
    )
    res.add_argument(
        "--checkpoint-every",
        "--checkpoint_every",
        dest="checkpoint_every",
        type=_non_negative,
        default=60.0,
        metavar="SECONDS",
        help="wall-clock seconds between checkpoints (default 60)",
    )
    res.add_argument("--quiet", action="store_true", help="no progress bar")

    sw = sub.add_parser(
        "sweep",
        allow_abbrev=False,
        help="run a parameter sweep",
        description="One simulation per point of the grid of the given axes. "
        "An axis is a parameter given a list 'a,b,c' or "
        "'log:START:STOP:N' (powers of ten) or 'lin:START:STOP:N'; "
        "a single value fixes a parameter.  Finished points are "
        "kept in --store, so an interrupted sweep (Ctrl-C, SIGTERM: "
        "exit code 130) resumes when the same command is run again.",
    )
    group = sw.add_argument_group(
        "model parameters (values or axes; see 'osmofilm run --help' for defaults)"
    )
    for name in Parameters.names():
        flags = [f"--{name}"] + ([f"--{name.replace('_', '-')}"] if "_" in name else [])
        group.add_argument(
            *flags, dest=name, type=str, default=None, metavar="VALUES", help=_parameter_help(name)
        )
    sw.add_argument(
        "--t-end",
        "--t_end",
        dest="t_end",
        type=_positive,
        default=3e7,
        metavar="T",
        help="final time of every point in units of T (default 3e7; arrested points stop earlier)",
    )
    sw.add_argument(
        "--fine-spacing",
        "--fine_spacing",
        dest="fine_spacing",
        type=_positive,
        default=0.5,
        metavar="DX",
        help="grid spacing at the contact line in units of L (default 0.5)",
    )
    sw.add_argument(
        "--length",
        type=_positive,
        default=defaults.DOMAIN_LENGTH,
        metavar="X",
        help="domain [0, length] in units of L (default 2000)",
    )
    sw.add_argument(
        "--residual",
        choices=("auto", "numpy", "numba"),
        default="auto",
        help="residual implementation of every point (default auto: numba if "
        "installed); part of the point key",
    )
    sw.add_argument(
        "--mesh",
        choices=("regrid", "moving"),
        default="regrid",
        help="how the fine band follows the front (see 'osmofilm run --help'); "
        "part of the point key",
    )
    sw.add_argument(
        "--jacobian",
        choices=("band", "sparse"),
        default="band",
        help="IDA Jacobian: banded difference quotients or the analytic sparse one (default band)",
    )
    sw.add_argument(
        "--workers",
        type=_int_at_least(1),
        default=2,
        metavar="N",
        help="worker processes, one point each (default 2)",
    )
    sw.add_argument(
        "--time-limit",
        "--time_limit",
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
    sw.add_argument("--quiet", action="store_true", help="no progress bar")

    sc = sub.add_parser(
        "scenario",
        allow_abbrev=False,
        help="reproduce a figure of the paper",
        description="Run one of the paper's figures as a named study.",
    )
    sc.add_argument("name", help="one of: " + ", ".join(_scenario_names()))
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
    sc.add_argument("--no-plot", dest="plot", action="store_false", help="do not draw the figure")
    sc.add_argument("--quiet", action="store_true", help="no progress bar")

    pl = sub.add_parser("plot", allow_abbrev=False, help="draw the figure of a result file")
    pl.add_argument("file", type=Path)
    pl.add_argument("-o", "--output", type=Path, default=None, help="PNG to write")

    info = sub.add_parser("info", allow_abbrev=False, help="summarise an osmofilm netCDF file")
    info.add_argument("file", type=Path)
    return parser


def _scenario_names():

    return list(SCENARIOS)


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
            f"--{name}: cannot read {text!r}; use 'a,b,c', 'log:START:STOP:N' or 'lin:START:STOP:N'"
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


def _say(message: str) -> None:
    print(f"osmofilm: {message}", file=sys.stderr, flush=True)


def _interrupted_run(
    exc: BaseException, output: Path | None, checkpoint: Path | None, fields: str = "default"
) -> int:
    """Save what an interrupted run carries and say in one line how to go on."""

    ds = getattr(exc, "dataset", None)
    if ds is not None and output is not None:
        try:
            path = save(ds, output, fields=fields)
        except BaseException as err:  # a second Ctrl-C or a full disk: say so, briefly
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
    # The first grid is the one simulate would build: the regrid policy's band.
    policy = RegridPolicy(fine_spacing=args.fine_spacing)
    grid = policy.grid_for(args.length, drop_radius(args.h0max))
    initial = parabolic_drop(grid, params, h0max=args.h0max)
    code = 0
    try:
        ds = simulate(
            params,
            args.t_end,
            times=default_times(args.t_end, args.outputs),
            grid=grid,
            initial=initial,
            rtol=args.rtol,
            atol=args.atol,
            regrid=policy,
            mesh=args.mesh,
            residual=args.residual,
            checkpoint=args.checkpoint,
            checkpoint_every=args.checkpoint_every,
            progress=not args.quiet,
        )
    except KeyboardInterrupt as exc:
        return _interrupted_run(exc, args.output, args.checkpoint, args.fields)
    except SimulationError as exc:
        ds, code = exc.dataset, 3
        _say(f"simulation failed: {exc}")
    path = save(ds, args.output, fields=args.fields)
    print(f"wrote {path.resolve()}")
    print(_summary(ds))
    return code


def _cmd_resume(args) -> int:

    code = 0
    try:
        ds = resume(
            args.file,
            t_end=args.t_end,
            checkpoint_every=args.checkpoint_every,
            progress=not args.quiet,
        )
    except KeyboardInterrupt as exc:
        # resume checkpoints into the file itself; SimulationInterrupted has written it.
        output = args.file if getattr(exc, "dataset", None) is not None else None
        return _interrupted_run(exc, output, args.file)
    except SimulationError as exc:
        ds, code = exc.dataset, 3
        _say(f"simulation failed: {exc}")
    print(f"wrote {Path(args.file).resolve()}")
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
    settings = SweepSettings(
        t_end=args.t_end,
        fine_spacing=args.fine_spacing,
        length=args.length,
        solver=SolverSettings(residual=args.residual, jacobian=args.jacobian),
        regrid=RegridPolicy(fine_spacing=args.fine_spacing),
        mesh=args.mesh,
    )
    try:
        ds = sweep(
            Parameters(**fixed),
            store=args.store,
            settings=settings,
            workers=args.workers,
            time_limit=args.time_limit,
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


def _cmd_scenario(args) -> int:

    ds, path = run_scenario(
        args.name, quick=args.quick, out=args.out, workers=args.workers, progress=not args.quiet
    )
    print(f"wrote {path.resolve()}")
    if args.plot:
        try:
            print(f"wrote {plot_file(path).resolve()}")
        except ImportError as exc:
            print(f"osmofilm: no figure: {exc}", file=sys.stderr)
    return 0


def _cmd_plot(args) -> int:

    print(f"wrote {plot_file(args.file, args.output).resolve()}")
    return 0


def _cmd_info(args) -> int:

    ds = load(args.file)
    params = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    if "time" in ds.dims and "x" in ds.dims:
        print(
            f"{args.file}: osmofilm {ds.attrs.get('osmofilm_version')} run, "
            f"{ds.sizes['time']} times x {ds.sizes['x']} nodes"
        )
        print("parameters: " + ", ".join(f"{k} = {v:g}" for k, v in params.items()))
        if "stored_fields" in ds.attrs:
            print(
                f"stored profiles: {ds.attrs['stored_fields']} (left out: "
                f"{ds.attrs.get('omitted_fields', 'none')}); units: dimensionless, see "
                f"each variable's 'scale' (osmofilm.to_si converts to SI)"
            )
        print(_summary(ds))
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
        reported on stderr (ValueError, FileNotFoundError, ImportError);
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
    run.nc: osmofilm ... run, 6 times x 365 nodes
    parameters: softness = 10000, growth_rate = 5.3e-06, ...
    stored profiles: h psi xi phi pressure (left out: chemical_potential osmotic_flux growth); ...
    completed: t = 1000, ...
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
    commands = {
        "run": _cmd_run,
        "resume": _cmd_resume,
        "sweep": _cmd_sweep,
        "scenario": _cmd_scenario,
        "plot": _cmd_plot,
        "info": _cmd_info,
    }
    with _sigterm_interrupts():
        try:
            return commands[args.command](args)
        except KeyboardInterrupt:  # outside a run (e.g. while loading or writing)
            _say("interrupted")
            return EXIT_INTERRUPTED
        except (ValueError, FileNotFoundError, ImportError) as exc:
            _say(f"error: {exc}")
            return 2


def _subparser(parser: argparse.ArgumentParser, name: str) -> argparse.ArgumentParser:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices[name]
    raise KeyError(name)


if __name__ == "__main__":
    sys.exit(main())
