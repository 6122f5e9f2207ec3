"""Command line interface: ``osmofilm run | resume | sweep | scenario | plot | info``.

This is the only module that knows about ``sys.argv``.
"""

from __future__ import annotations

import argparse
import difflib
import sys
import time
from pathlib import Path

import numpy as np

from .parameters import Parameters

#: The README's main job: an active film on a soft substrate (Fig. 3b of the paper).
DEFAULT_RUN = {"softness": 1e4, "growth_rate": 5.3e-6}
DEFAULT_T_END = 4e7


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


class ProgressBar:
    """A one-line text progress bar on stderr, in log time (the runs span decades)."""

    def __init__(self, label: str, width: int = 30, stream=None):
        self.label, self.width = label, width
        self.stream = stream or sys.stderr
        self.start = time.perf_counter()
        # On a terminal the bar redraws in place; in a log it prints every 10 %.
        self.interactive = bool(getattr(self.stream, "isatty", lambda: False)())
        self.last_tenth = -1

    def __call__(self, t: float, t_end: float, steps: int) -> None:
        frac = min(max(np.log1p(t) / np.log1p(t_end), 0.0), 1.0) if t_end > 0 else 1.0
        tenth = int(frac * 10)
        if not self.interactive and tenth == self.last_tenth:
            return
        self.last_tenth = tenth
        filled = int(round(self.width * frac))
        bar = "#" * filled + "." * (self.width - filled)
        line = (f"{self.label} [{bar}] t = {t:.3e} / {t_end:.3e}  "
                f"steps {steps}  {time.perf_counter() - self.start:.0f} s")
        self.stream.write(f"\r{line}" if self.interactive else f"{line}\n")
        self.stream.flush()

    def close(self) -> None:
        if not self.interactive:
            return
        self.stream.write("\n")
        self.stream.flush()


def _add_parameter_options(parser: argparse.ArgumentParser, defaults: dict) -> None:
    group = parser.add_argument_group("model parameters (dimensionless, Table S1)")
    base = Parameters()
    for name in Parameters.names():
        flags = [f"--{name}"]
        if "_" in name:
            flags.append(f"--{name.replace('_', '-')}")
        default = defaults.get(name, getattr(base, name))
        group.add_argument(*flags, dest=name, type=float, default=default,
                           help=f"(default {default:g})")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="osmofilm", description=__doc__.splitlines()[0], allow_abbrev=False)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", allow_abbrev=False, help="simulate one film and write a netCDF file",
                         description="Simulate one biofilm (default: s = 1e4, g = 5.3e-6 from "
                                     "the h0max = 20 drop) and write the result to netCDF.")
    _add_parameter_options(run, DEFAULT_RUN)
    run.add_argument("--t-end", "--t_end", dest="t_end", type=float, default=DEFAULT_T_END,
                     help=f"final time in units of T (default {DEFAULT_T_END:g})")
    run.add_argument("--length", type=float, default=2000.0,
                     help="domain [0, length] in units of L (default 2000)")
    run.add_argument("--h0max", type=float, default=20.0, help="initial drop height (default 20)")
    run.add_argument("--fine-spacing", "--fine_spacing", dest="fine_spacing", type=float,
                     default=0.25, help="grid spacing at the contact line (default 0.25)")
    run.add_argument("--rtol", type=float, default=1e-6, help="relative tolerance (default 1e-6)")
    run.add_argument("--atol", type=float, default=1e-8, help="absolute tolerance (default 1e-8)")
    run.add_argument("--outputs", type=int, default=60, help="number of output times (default 60)")
    run.add_argument("--residual", choices=("auto", "numpy", "numba"), default="auto",
                     help="residual implementation: compiled with numba (the 'fast' extra) "
                          "or numpy; default auto (numba if installed)")
    run.add_argument("-o", "--output", type=Path, default=Path("osmofilm-run.nc"),
                     help="netCDF file to write (default ./osmofilm-run.nc)")
    run.add_argument("--checkpoint", type=Path, default=None,
                     help="also checkpoint to this file (continue with `osmofilm resume`)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")

    res = sub.add_parser("resume", allow_abbrev=False, help="continue a checkpointed run",
                         description="Continue a run written with --checkpoint; the file "
                                     "is updated in place.")
    res.add_argument("file", type=Path)
    res.add_argument("--t-end", "--t_end", dest="t_end", type=float, default=None,
                     help="run to this time instead of the original one")
    res.add_argument("--quiet", action="store_true", help="no progress bar")

    sw = sub.add_parser("sweep", allow_abbrev=False, help="run a parameter sweep",
                        description="One simulation per point of the grid of the given axes. "
                                    "An axis is a parameter given a list 'a,b,c' or "
                                    "'log:START:STOP:N' (powers of ten) or 'lin:START:STOP:N'; "
                                    "a single value fixes a parameter.  Finished points are "
                                    "kept in --store, so an interrupted sweep resumes.")
    group = sw.add_argument_group("parameters (values or axes)")
    for name in Parameters.names():
        flags = [f"--{name}"] + ([f"--{name.replace('_', '-')}"] if "_" in name else [])
        group.add_argument(*flags, dest=name, type=str, default=None)
    sw.add_argument("--t-end", "--t_end", dest="t_end", type=float, default=3e7)
    sw.add_argument("--fine-spacing", "--fine_spacing", dest="fine_spacing", type=float,
                    default=0.5)
    sw.add_argument("--length", type=float, default=2000.0)
    sw.add_argument("--workers", type=int, default=2)
    sw.add_argument("--time-limit", "--time_limit", dest="time_limit", type=float, default=None,
                    help="wall seconds per point")
    sw.add_argument("--store", type=Path, default=Path("osmofilm-sweep"),
                    help="folder for the per-point results (default ./osmofilm-sweep)")
    sw.add_argument("--quiet", action="store_true")

    sc = sub.add_parser("scenario", allow_abbrev=False, help="reproduce a figure of the paper",
                        description="Run one of the paper's figures as a named study.")
    sc.add_argument("name", help="one of: " + ", ".join(_scenario_names()))
    level = sc.add_mutually_exclusive_group()
    level.add_argument("--quick", dest="quick", action="store_true", default=True,
                       help="reduced resolution, minutes (default)")
    level.add_argument("--full", dest="quick", action="store_false",
                       help="the paper's ranges and resolution (long)")
    sc.add_argument("--out", type=Path, default=Path("data"), help="output folder (default data)")
    sc.add_argument("--workers", type=int, default=2)
    sc.add_argument("--no-plot", dest="plot", action="store_false",
                    help="do not draw the figure")
    sc.add_argument("--quiet", action="store_true")

    pl = sub.add_parser("plot", allow_abbrev=False, help="draw the figure of a result file")
    pl.add_argument("file", type=Path)
    pl.add_argument("-o", "--output", type=Path, default=None, help="PNG to write")

    info = sub.add_parser("info", help="summarise an osmofilm netCDF file")
    info.add_argument("file", type=Path)
    return parser


def _scenario_names():
    from .scenarios import SCENARIOS

    return list(SCENARIOS)


def _axis(name: str, text: str) -> np.ndarray:
    """Parse an axis: 'a,b,c', 'log:START:STOP:N' or 'lin:START:STOP:N'."""
    try:
        if text.startswith(("log:", "lin:")):
            kind, a, b, n = text.split(":")
            n = int(n)
            return np.logspace(float(a), float(b), n) if kind == "log" else np.linspace(
                float(a), float(b), n)
        return np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise ValueError(f"--{name}: cannot read {text!r}; use 'a,b,c', "
                         f"'log:START:STOP:N' or 'lin:START:STOP:N'") from None


def _summary(ds) -> str:
    from .observables import observables

    obs = observables(ds.isel(time=[-1]))
    r = float(obs.front_position[-1])
    return (f"{ds.attrs.get('status', '?')}: t = {float(ds.time[-1]):.4g}, "
            f"front r = {r:.2f}, V = {float(ds.volume[-1]):.5g}, "
            f"h_max = {float(obs.h_max[-1]):.4g}, ridge = {float(obs.ridge_height[-1]):.4g}, "
            f"{ds.attrs.get('stats_steps', '?')} steps, "
            f"{float(ds.attrs.get('stats_wall_time_s', float('nan'))):.1f} s "
            f"({ds.attrs.get('solver_residual_backend', 'numpy')} residual)")


def _cmd_run(args) -> int:
    from .grid import refined_grid
    from .initial import drop_radius, parabolic_drop
    from .integrate import SimulationError, default_times, simulate
    from .results import save

    params = Parameters(**{name: getattr(args, name) for name in Parameters.names()})
    if args.outputs < 1:
        raise ValueError(f"--outputs must be >= 1, got {args.outputs}")
    grid = refined_grid(args.length, centres=[drop_radius(args.h0max)],
                        fine_spacing=args.fine_spacing)
    initial = parabolic_drop(grid, params, h0max=args.h0max)
    bar = None if args.quiet else ProgressBar("osmofilm run")
    code = 0
    try:
        ds = simulate(params, args.t_end, times=default_times(args.t_end, args.outputs),
                      grid=grid, initial=initial, rtol=args.rtol, atol=args.atol,
                      fine_spacing=args.fine_spacing, residual=args.residual,
                      checkpoint=args.checkpoint, progress=bar)
    except SimulationError as exc:
        ds, code = exc.dataset, 3
        if bar:
            bar.close()
            bar = None
        print(f"osmofilm: simulation failed: {exc}", file=sys.stderr)
    if bar:
        bar.close()
    path = save(ds, args.output)
    print(f"wrote {path.resolve()}")
    print(_summary(ds))
    return code


def _cmd_resume(args) -> int:
    from .integrate import SimulationError, resume

    bar = None if args.quiet else ProgressBar("osmofilm resume")
    code = 0
    try:
        ds = resume(args.file, t_end=args.t_end, progress=bar)
    except SimulationError as exc:
        ds, code = exc.dataset, 3
        print(f"\nosmofilm: simulation failed: {exc}", file=sys.stderr)
    if bar:
        bar.close()
    print(f"wrote {Path(args.file).resolve()}")
    print(_summary(ds))
    return code


def _cmd_sweep(args) -> int:
    from .sweep import SweepSettings, sweep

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
    settings = SweepSettings(t_end=args.t_end, fine_spacing=args.fine_spacing, length=args.length)
    ds = sweep(Parameters(**fixed), store=args.store, settings=settings, workers=args.workers,
               time_limit=args.time_limit, progress=not args.quiet, **axes)
    path = (args.store / "sweep.nc").resolve()
    print(f"wrote {path}")
    counts = {r: int((ds.regime == r).sum()) for r in ("spreading", "arrested", "undecided",
                                                      "failed")}
    print(", ".join(f"{v} {k}" for k, v in counts.items()))
    return 1 if counts["failed"] else 0


def _cmd_scenario(args) -> int:
    from .scenarios import run_scenario

    ds, path = run_scenario(args.name, quick=args.quick, out=args.out, workers=args.workers,
                            progress=not args.quiet)
    print(f"wrote {path.resolve()}")
    if args.plot:
        try:
            from .plot import plot_file

            print(f"wrote {plot_file(path).resolve()}")
        except ImportError as exc:
            print(f"osmofilm: no figure: {exc}", file=sys.stderr)
    return 0


def _cmd_plot(args) -> int:
    from .plot import plot_file

    print(f"wrote {plot_file(args.file, args.output).resolve()}")
    return 0


def _cmd_info(args) -> int:
    from .results import load

    ds = load(args.file)
    params = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    if "time" in ds.dims and "x" in ds.dims:
        print(f"{args.file}: osmofilm {ds.attrs.get('osmofilm_version')} run, "
              f"{ds.sizes['time']} times x {ds.sizes['x']} nodes")
        print("parameters: " + ", ".join(f"{k} = {v:g}" for k, v in params.items()))
        print(_summary(ds))
    else:
        kind = ds.attrs.get("scenario") or ("sweep over " + ds.attrs["swept"]
                                            if "swept" in ds.attrs else "dataset")
        print(f"{args.file}: osmofilm {ds.attrs.get('osmofilm_version')} {kind}; dims "
              + ", ".join(f"{k} = {v}" for k, v in ds.sizes.items()))
        print("variables: " + ", ".join(ds.data_vars))
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return {"run": _cmd_run, "resume": _cmd_resume, "sweep": _cmd_sweep,
                "scenario": _cmd_scenario, "plot": _cmd_plot, "info": _cmd_info}[args.command](args)
    except (ValueError, FileNotFoundError, ImportError) as exc:
        print(f"osmofilm: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
