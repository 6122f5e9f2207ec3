"""Command line interface: ``osmofilm run | info``.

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
    run.add_argument("-o", "--output", type=Path, default=Path("osmofilm-run.nc"),
                     help="netCDF file to write (default ./osmofilm-run.nc)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")

    info = sub.add_parser("info", help="summarise an osmofilm netCDF file")
    info.add_argument("file", type=Path)
    return parser


def _summary(ds) -> str:
    from .observables import observables

    obs = observables(ds.isel(time=[-1]))
    r = float(obs.front_position[-1])
    return (f"{ds.attrs.get('status', '?')}: t = {float(ds.time[-1]):.4g}, "
            f"front r = {r:.2f}, V = {float(ds.volume[-1]):.5g}, "
            f"h_max = {float(obs.h_max[-1]):.4g}, ridge = {float(obs.ridge_height[-1]):.4g}, "
            f"{ds.attrs.get('stats_steps', '?')} steps, "
            f"{float(ds.attrs.get('stats_wall_time_s', float('nan'))):.1f} s")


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
                      grid=grid, initial=initial, rtol=args.rtol, atol=args.atol, progress=bar)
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


def _cmd_info(args) -> int:
    from .results import load

    ds = load(args.file)
    print(f"{args.file}: osmofilm {ds.attrs.get('osmofilm_version')} result, "
          f"{ds.sizes['time']} times x {ds.sizes['x']} nodes")
    params = {k[6:]: v for k, v in ds.attrs.items() if k.startswith("param_")}
    print("parameters: " + ", ".join(f"{k} = {v:g}" for k, v in params.items()))
    print(_summary(ds))
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return {"run": _cmd_run, "info": _cmd_info}[args.command](args)
    except (ValueError, FileNotFoundError) as exc:
        print(f"osmofilm: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
