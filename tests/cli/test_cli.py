"""The command line (osmofilm.cli): run, sweep, scenario, resume, info and plot as a user
types them; errors as one line, interrupts, help texts."""

import functools
import subprocess
import sys

import osmofilm
import osmofilm.cli
from osmofilm import load
from osmofilm.cli import main


def test_run_writes_a_file_and_says_where(tmp_path, capsys):
    out = tmp_path / "run.nc"
    code = main(
        [
            "run",
            "--t-end",
            "100",
            "--length",
            "300",
            "--fine-spacing",
            "0.5",
            "--outputs",
            "5",
            "-o",
            str(out),
            "--quiet",
        ]
    )
    assert code == 0
    text = capsys.readouterr().out
    assert str(out.resolve()) in text and "completed" in text
    ds = load(out)
    assert float(ds.time[-1]) == 100.0
    assert main(["info", str(out)]) == 0
    info = capsys.readouterr().out
    assert "softness = 10000" in info
    assert (
        "stored profiles: h psi xi phi pressure" in info and "left out: chemical_potential" in info
    )


def test_bad_parameter_value_is_an_error_naming_it(tmp_path, capsys):
    import pytest

    for option in ("--phi-eq", "--phi_eq"):  # named as the user spelt it
        with pytest.raises(SystemExit) as exit_:
            main(["run", option, "1.5", "-o", str(tmp_path / "x.nc")])
        assert exit_.value.code == 2
        err = capsys.readouterr().err
        assert f"argument {option}: must be in the open interval (0, 1)" in err
    assert not (tmp_path / "x.nc").exists()


def test_misspelt_option_gets_a_suggestion():
    proc = subprocess.run(
        [sys.executable, "-m", "osmofilm.cli", "run", "--softnes", "3"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "did you mean --softness" in proc.stderr


def test_axis_syntax():
    import numpy as np
    import pytest

    from osmofilm.cli import _axis

    assert np.allclose(_axis("softness", "log:2:4:3"), [1e2, 1e3, 1e4])
    assert np.allclose(_axis("phi_eq", "lin:0.3:0.5:3"), [0.3, 0.4, 0.5])
    assert np.allclose(_axis("softness", "1,10"), [1.0, 10.0])
    with pytest.raises(ValueError, match="--softness"):
        _axis("softness", "log:2:x:3")


def test_sweep_command_runs_and_resumes(tmp_path, capsys):
    store = tmp_path / "store"
    argv = [
        "sweep",
        "--softness",
        "1,1e4",
        "--growth-rate",
        "5.3e-6",
        "--t-end",
        "1e5",
        "--length",
        "300",
        "--store",
        str(store),
        "--quiet",
    ]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert str((store / "sweep.nc").resolve()) in out
    assert len(list(store.glob("point-*.nc"))) == 2
    assert main(argv) == 0  # resumes: nothing left to run
    assert main(["info", str(store / "sweep.nc")]) == 0
    assert "sweep over softness" in capsys.readouterr().out


def test_unknown_scenario_suggests(capsys):
    assert main(["scenario", "fig22"]) == 2
    assert "did you mean 'fig2'" in capsys.readouterr().err


def test_resume_command(tmp_path, capsys):
    ck = tmp_path / "ck.nc"
    assert (
        main(
            [
                "run",
                "--t-end",
                "50",
                "--length",
                "300",
                "--fine-spacing",
                "0.5",
                "--outputs",
                "4",
                "-o",
                str(tmp_path / "a.nc"),
                "--checkpoint",
                str(ck),
                "--quiet",
            ]
        )
        == 0
    )
    assert main(["resume", str(ck), "--t-end", "100", "--quiet"]) == 0
    assert "t = 100" in capsys.readouterr().out


def test_failed_run_writes_partial_result_and_exits_nonzero(tmp_path, capsys, monkeypatch):
    from osmofilm.solve.stepper import IDAStepper, SimulationError

    real = IDAStepper._check_physical

    def failing(self, t, y):
        if t > 20.0:
            raise SimulationError(f"forced failure at t = {t}", status="positivity", time=t)
        real(self, t, y)

    monkeypatch.setattr(IDAStepper, "_check_physical", failing)
    out = tmp_path / "fail.nc"
    code = main(
        [
            "run",
            "--t-end",
            "100",
            "--length",
            "300",
            "--fine-spacing",
            "0.5",
            "--outputs",
            "8",
            "-o",
            str(out),
            "--quiet",
        ]
    )
    assert code == 3
    assert "forced failure" in capsys.readouterr().err
    ds = load(out)
    assert ds.attrs["status"] == "positivity"
    assert 0 < float(ds.time[-1]) <= 100.0 and ds.sizes["time"] >= 2


# -- validation before any computation ---------------------------------------------------
import os  # noqa: E402
import signal  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402


@pytest.mark.parametrize(
    "argv, option, says",
    [
        (["--t-end", "0"], "--t-end", "> 0"),
        (["--t-end", "inf"], "--t-end", "finite"),
        (["--t-end=nan"], "--t-end", "finite"),
        (["--t-end", "-5"], "--t-end", "> 0"),
        (["--h0max", "0.5"], "--h0max", "> 1"),
        (["--h0max", "1"], "--h0max", "> 1"),
        (["--length", "10"], "--length", "radius"),
        (["--length", "120"], "--length", "radius"),
        (["--h0max", "60", "--length", "200"], "--length", "h0max = 60"),
        (["--outputs", "0"], "--outputs", ">= 1"),
        (["--softness", "1e4x"], "--softness", "not a number"),
        (["--softness", "-1"], "--softness", "got -1.0"),
        (["--fine-spacing", "0"], "--fine-spacing", "> 0"),
        (["--checkpoint-every", "-1"], "--checkpoint-every", ">= 0"),
    ],
)
def test_bad_run_options_are_argparse_errors(tmp_path, capsys, monkeypatch, argv, option, says):
    import osmofilm.run.driver

    def no_simulation(*args, **kwargs):
        raise AssertionError("computed before rejecting the input")

    monkeypatch.setattr(osmofilm.cli, "simulate", no_simulation)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. no RuntimeWarning from numpy on inf
        with pytest.raises(SystemExit) as exit_:
            main(["run", *argv, "-o", str(tmp_path / "x.nc"), "--quiet"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}" in err and says in err
    assert "np.float64" not in err and "Traceback" not in err
    assert not (tmp_path / "x.nc").exists()


def test_default_drop_fits_the_default_domain():
    from osmofilm.cli import STOP_DISTANCE
    from osmofilm.model.initial import drop_radius

    assert drop_radius(20.0) + 2 * STOP_DISTANCE < 2000.0
    assert drop_radius(20.0) + 2 * STOP_DISTANCE < 300.0  # the small runs of these tests


# -- help, version, python -m ------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def _help(*words):
    """``osmofilm WORDS --help`` as printed 200 columns wide (in this process: the
    entry point itself is run in a subprocess by test_version_and_python_dash_m)."""
    import contextlib
    import io

    from osmofilm.cli import main

    out = io.StringIO()
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "200"
    try:
        with contextlib.redirect_stdout(out), pytest.raises(SystemExit) as exit_:
            main([*words, "--help"])
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    assert exit_.value.code in (0, None)
    return out.getvalue()


def _option_help(text: str, option: str) -> str:
    """The help entry of ``option`` (its lines joined, whitespace collapsed)."""
    lines = text.splitlines()
    start = next(
        i
        for i, line in enumerate(lines)
        if line.strip().startswith(option + " ")
        or line.strip() == option
        or line.strip().startswith(option + ",")
    )
    block = [lines[start]]
    for line in lines[start + 1 :]:
        if line.strip().startswith("-") or not line.startswith("   ") or not line.strip():
            break
        block.append(line)
    return " ".join(" ".join(block).split())


def test_help_has_no_markup_and_explains_every_option():
    from osmofilm.model.parameters import PARAMETER_INFO

    top, run, sweep = _help(), _help("run"), _help("sweep")
    for text in (top, run, sweep, _help("resume")):
        assert "``" not in text and "`" not in text
    for name, info in PARAMETER_INFO.items():
        option = "--" + name.replace("_", "-")
        entry = _option_help(run, option)
        assert " ".join(info["meaning"].split())[:30] in entry, entry
        assert f"symbol {info['symbol']}" in entry
        assert ("dimensionless" if info["unit"] == "1" else f"unit {info['unit']}") in entry
        assert f"symbol {info['symbol']}" in _option_help(sweep, option)
    outputs = _option_help(run, "--outputs")
    assert "N/2" in outputs and "90" in outputs
    for option in ("--t-end", "--workers", "--store", "--time-limit", "--residual"):
        entry = _option_help(sweep, option)
        assert len(entry.split()) > 4, entry  # has a help text
    # The API and CLI defaults are one (the main job), and --help says so.
    assert "osmofilm.simulate()" in run and "5.3e-6" in run and "4e7" in run
    assert "1e6" not in run and "PASSIVE" not in run
    assert "--checkpoint-every" in run and "--checkpoint-every" in _help("resume")


def test_version_and_python_dash_m():
    from osmofilm import __version__

    proc = subprocess.run(
        [sys.executable, "-m", "osmofilm", "--version"], capture_output=True, text=True
    )
    assert proc.returncode == 0 and proc.stdout.strip() == f"osmofilm {__version__}"
    proc = subprocess.run([sys.executable, "-m", "osmofilm", "rnu"], capture_output=True, text=True)
    assert proc.returncode == 2 and "invalid choice" in proc.stderr


def test_run_stores_the_chosen_fields(tmp_path, capsys):
    base = [
        "run",
        "--t-end",
        "50",
        "--length",
        "300",
        "--fine-spacing",
        "0.5",
        "--outputs",
        "4",
        "--quiet",
    ]
    assert main(base + ["-o", str(tmp_path / "d.nc")]) == 0
    assert main(base + ["-o", str(tmp_path / "a.nc"), "--fields", "all"]) == 0
    assert "growth" not in load(tmp_path / "d.nc") and "growth" in load(tmp_path / "a.nc")
    assert "front_position" in load(tmp_path / "d.nc")


# -- interrupts --------------------------------------------------------------------------
def _one_message(stderr: str) -> str:
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert "Traceback" not in stderr, stderr
    assert len(lines) == 1, stderr
    return lines[0]


def _default_signals():
    """Children start with SIGINT and SIGTERM at their defaults: a process launched in
    the background of a non-interactive shell (nohup ... &, some CI runners) has SIGINT
    ignored, which children inherit, and Python then installs no KeyboardInterrupt."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


# SIGTERM in the slow suite: the same handler as SIGINT (tests/MOVED.md)
@pytest.mark.parametrize(
    "sig", [signal.SIGINT, pytest.param(signal.SIGTERM, marks=pytest.mark.slow)]
)
def test_interrupted_run_exits_130_with_one_line(tmp_path, sig):
    from osmofilm.run import driver as integrate

    out, ck = tmp_path / "out.nc", tmp_path / "ck.nc"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "osmofilm",
            "run",
            "--t-end",
            "1e8",
            "--length",
            "300",
            "--fine-spacing",
            "0.5",
            "--outputs",
            "2000",
            "-o",
            str(out),
            "--checkpoint",
            str(ck),
            "--checkpoint-every",
            "0",
            "--quiet",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_signals,
    )
    deadline = time.monotonic() + 60
    while not ck.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    proc.send_signal(sig)
    try:
        stdout, stderr = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:  # a hang (e.g. in a netCDF write): fail, leave nothing
        proc.kill()
        proc.communicate()
        raise
    assert proc.returncode == 130, stderr
    line = _one_message(stderr)
    assert line.startswith("osmofilm: interrupted") and "osmofilm resume" in line
    assert str(ck) in line or str(out) in line
    assert load(ck).attrs["checkpoint_time"] > 0  # resumable
    if not hasattr(integrate, "SimulationInterrupted"):
        pytest.skip("simulate does not raise SimulationInterrupted yet: no partial output file")
    ds = load(out)
    assert ds.attrs["status"] == "interrupted"
    assert "partial result written" in line


def test_run_without_checkpoint_says_nothing_was_saved(tmp_path, monkeypatch, capsys):
    import osmofilm.run.driver

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(osmofilm.cli, "simulate", interrupted)
    code = main(
        ["run", "--t-end", "50", "--length", "300", "-o", str(tmp_path / "x.nc"), "--quiet"]
    )
    assert code == 130
    line = _one_message(capsys.readouterr().err)
    assert "nothing was saved" in line and "--checkpoint" in line


def test_interrupt_with_a_partial_result_writes_it(tmp_path, monkeypatch, capsys, short_active_run):
    import osmofilm.run.driver

    class Interrupted(KeyboardInterrupt):
        def __init__(self, dataset):
            super().__init__("interrupted")
            self.dataset = dataset

    partial = short_active_run.copy()
    partial.attrs["status"] = "interrupted"

    def interrupted(*args, **kwargs):
        raise Interrupted(partial)

    monkeypatch.setattr(osmofilm.cli, "simulate", interrupted)
    out = tmp_path / "x.nc"
    assert main(["run", "--t-end", "50", "--length", "300", "-o", str(out), "--quiet"]) == 130
    line = _one_message(capsys.readouterr().err)
    assert f"partial result written to {out}" in line and f"osmofilm resume {out}" in line
    assert load(out).attrs["status"] == "interrupted"


def test_checkpoint_every_reaches_simulate(tmp_path, monkeypatch):
    import osmofilm.run.driver

    seen = {}
    real = osmofilm.run.driver.simulate

    def spy(*args, **kwargs):
        seen.update(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(osmofilm.cli, "simulate", spy)
    assert (
        main(
            [
                "run",
                "--t-end",
                "20",
                "--length",
                "300",
                "--fine-spacing",
                "0.5",
                "--outputs",
                "3",
                "-o",
                str(tmp_path / "x.nc"),
                "--checkpoint",
                str(tmp_path / "c.nc"),
                "--checkpoint-every",
                "7.5",
                "--quiet",
            ]
        )
        == 0
    )
    (checkpoint,) = [t for t in seen["trackers"] if isinstance(t, osmofilm.Checkpoint)]
    assert checkpoint.every == 7.5 and checkpoint.path == tmp_path / "c.nc"


def _processes_with(text: str) -> list[int]:
    pids = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if text in (entry / "cmdline").read_bytes().decode(errors="replace"):
                    pids.append(int(entry.name))
            except OSError:
                pass
    return pids


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc to find workers")
def test_interrupted_sweep_stops_its_workers_and_says_how_to_resume(tmp_path):
    store = tmp_path / "store-interrupt"
    # Long enough (8 points to t = 1e9) that it cannot finish before the signal, even
    # when the workers are slow to show up on a loaded machine.
    argv = [
        sys.executable,
        "-m",
        "osmofilm",
        "sweep",
        "--softness",
        "1,10,100,1e3,1e4,1e5,1e6,1e7",
        "--growth-rate",
        "5.3e-6",
        "--t-end",
        "1e9",
        "--length",
        "300",
        "--store",
        str(store),
        "--workers",
        "2",
        "--quiet",
    ]
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_default_signals
    )
    deadline = time.monotonic() + 30
    while len(_processes_with(str(store))) < 3 and time.monotonic() < deadline:
        time.sleep(0.1)  # the parent and its two workers
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    try:
        stdout, stderr = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise
    assert proc.returncode == 130, stderr
    line = _one_message(stderr)
    assert "sweep interrupted" in line and "0 of 8 points" in line
    assert f"--store {store}" in line and "same command" in line
    time.sleep(0.5)
    assert _processes_with(str(store)) == []  # no orphaned workers
    assert not list(store.glob("point-*.nc"))  # abandoned points are not recorded


def test_sigterm_handler_is_restored_after_main(tmp_path):
    before = signal.getsignal(signal.SIGTERM)
    assert main(["info", str(tmp_path / "missing.nc")]) == 2
    assert signal.getsignal(signal.SIGTERM) is before


def test_scenarios_never_write_into_the_committed_data_by_default():
    import inspect

    from osmofilm import defaults
    from osmofilm.cli import build_parser
    from osmofilm.study.scenarios import run_scenario

    args = build_parser().parse_args(["scenario", "fig2"])
    assert args.out == Path(defaults.SCENARIO_OUT) != Path("data")
    assert inspect.signature(run_scenario).parameters["out"].default == defaults.SCENARIO_OUT
    assert build_parser().parse_args(["scenario", "fig2", "--out", "data"]).out == Path("data")


# -- one spelling: words joined by hyphens; osmofilm 0.1's underscores still work --------
def _subparsers():
    import argparse

    from osmofilm.cli import build_parser

    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


#: The underscore spellings that osmofilm 0.1 documented (its README and --help).
OLD_SPELLINGS = {
    "run": {
        "--growth_rate",
        "--phi_eq",
        "--wetting_parameter",
        "--viscosity_ratio",
        "--osmotic_mobility",
        "--relaxation_time",
        "--tension_ratio",
        "--max_height",
        "--onset_height",
        "--t_end",
        "--fine_spacing",
        "--checkpoint_every",
    },
    "resume": {"--t_end", "--checkpoint_every"},
    "sweep": {"--growth_rate", "--phi_eq", "--max_height", "--t_end", "--fine_spacing"}
    | {"--time_limit"},
}


def _value_for(action) -> str:
    """A value the option takes other than its default (1 % off it, or 7 for none)."""
    return "7" if action.default is None else repr(1.01 * action.default)


def test_help_and_usage_show_only_hyphenated_options():
    import re

    for words in [(), *((name,) for name in _subparsers())]:
        text = _help(*words)
        options = set(re.findall(r"(?<![\w-])--[\w-]+", text))
        assert options, text
        assert not [o for o in options if "_" in o], (words, options)
    run = _help("run")
    for option in ("--growth-rate", "--phi-eq", "--t-end", "--fine-spacing", "--checkpoint-every"):
        assert _option_help(run, option).split()[0] == option
    assert "--time-limit" in _help("sweep") and "--t-end" in _help("resume")


def test_old_underscore_spellings_parse_to_the_same_values_with_a_note(capsys):
    import argparse

    from osmofilm.cli import build_parser

    seen = {}
    for command, sub in _subparsers().items():
        base = ["file.nc"] if command in ("resume", "plot", "info") else []
        base = ["fig2"] if command == "scenario" else base
        for old in [a for a in sub._actions if a.help == argparse.SUPPRESS]:
            (old_option,) = old.option_strings
            new_option = old_option.replace("_", "-")
            (new,) = [a for a in sub._actions if new_option in a.option_strings]
            assert new.help != argparse.SUPPRESS and new.dest == old.dest
            value = _value_for(new)
            parser = build_parser()
            via_new = parser.parse_args([command, *base, new_option, value])
            assert capsys.readouterr().err == ""
            via_old = parser.parse_args([command, *base, old_option, value])
            assert vars(via_old) == vars(via_new)
            err = capsys.readouterr().err
            assert err.count("\n") == 1, err  # one line
            assert f"{old_option} is now spelt {new_option}" in err and "deprecated" in err
            assert getattr(via_old, old.dest) != getattr(
                parser.parse_args([command, *base]), old.dest
            )  # the value given, not the default
            seen.setdefault(command, set()).add(old_option)
    for command, spellings in OLD_SPELLINGS.items():
        assert spellings <= seen[command], (command, spellings - seen[command])
    assert "plot" not in seen and "info" not in seen  # nothing to keep there


def test_old_spelling_works_in_a_run_and_with_equals(tmp_path, capsys):
    out = tmp_path / "run.nc"
    argv = ["run", "--length", "300", "--outputs", "3", "-o", str(out), "--quiet"]
    assert main([*argv, "--t_end=20", "--growth_rate", "1e-6"]) == 0
    err = capsys.readouterr().err
    assert "--t_end is now spelt --t-end" in err
    assert "--growth_rate is now spelt --growth-rate" in err
    ds = load(out)
    assert float(ds.time[-1]) == 20.0 and ds.attrs["param_growth_rate"] == 1e-6


def test_a_misspelt_old_spelling_is_pointed_to_the_new_one(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--growth_rat", "1e-6"])
    assert "did you mean --growth-rate?" in capsys.readouterr().err


class _Resolved(Exception):
    """Raised by a stand-in for Run: the run a call resolved to, before any computing."""


def _resolved_run(monkeypatch, call):
    """(params, config) that ``call()`` hands to the driver's Run (nothing is integrated)."""
    import osmofilm.run.driver as driver

    def stand_in(params, config, trackers, model="paper"):
        raise _Resolved(params, config)

    monkeypatch.setattr(driver, "Run", stand_in)
    try:
        call()
    except _Resolved as resolved:
        return resolved.args
    raise AssertionError("the call never reached the driver's Run")


def test_simulate_and_osmofilm_run_resolve_to_one_main_job(tmp_path, monkeypatch):
    """One meaning of "default": simulate() with no arguments and `osmofilm run` with no
    options build the same run, the main job (compared as resolved, not run)."""
    import inspect

    import osmofilm
    import osmofilm.cli
    from osmofilm import defaults

    main_job = osmofilm.Parameters(**defaults.MAIN_JOB)
    assert inspect.signature(osmofilm.simulate).parameters["t_end"].default == 4e7
    assert defaults.MAIN_JOB_T_END == 4e7 and main_job.growth_rate == 5.3e-6
    assert osmofilm.Parameters().growth_rate == 0.0  # the paper's Table S1: passive

    api_params, api_config = _resolved_run(monkeypatch, osmofilm.simulate)
    assert api_params == main_job and api_config.times[-1] == 4e7

    monkeypatch.chdir(tmp_path)
    cli_params, cli_config = _resolved_run(
        monkeypatch, lambda: osmofilm.cli.main(["run", "--quiet", "-o", str(tmp_path / "x.nc")])
    )
    assert cli_params == api_params
    assert cli_config == api_config  # domain, mesh, solver, stop, outputs, drop, times
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize(
    "argv, option, nodes",
    [
        (["run", "--fine-spacing", "1e-9"], "--fine-spacing", "6e+10 nodes"),
        (["run", "--length", "1e12"], "--length", "1.3e+11 nodes"),
        (["sweep", "--softness", "1,2", "--fine-spacing", "1e-9"], "--fine-spacing", "6e+10"),
    ],
    ids=["run-spacing", "run-length", "sweep-spacing"],
)
def test_a_grid_too_large_is_refused_naming_the_option(argv, option, nodes, capsys, monkeypatch):
    monkeypatch.setattr(osmofilm.cli, "simulate", lambda *a, **k: pytest.fail("ran"))
    monkeypatch.setattr(osmofilm.cli, "sweep", lambda *a, **k: pytest.fail("ran"))
    with pytest.raises(SystemExit) as exit:
        main(argv + ["--quiet"])
    assert exit.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}:" in err and nodes in err and "limit of 200,000" in err
    assert "Traceback" not in err and f"use {option} " in err
    # the API refuses it too, before anything is allocated
    with pytest.raises(ValueError, match="nodes, more than the limit"):
        osmofilm.simulate(mesh=osmofilm.MeshSettings(fine_spacing=1e-9))


def test_info_reads_a_file_of_a_newer_version_and_an_incomplete_one(tmp_path, capsys):
    import json

    path = tmp_path / "run.nc"
    argv = ["--t-end", "10", "--length", "300", "--fine-spacing", "0.5", "--outputs", "2"]
    assert main(["run", *argv, "--quiet", "-o", str(path)]) == 0
    ds = load(path)
    ds.attrs["osmofilm_version"] = "9.0"
    ds.attrs["config_mesh"] = json.dumps({**json.loads(ds.attrs["config_mesh"]), "spin": 3})
    newer = osmofilm.save(ds, tmp_path / "newer.nc")
    del ds.attrs["config_mesh"]
    incomplete = osmofilm.save(ds, tmp_path / "incomplete.nc")
    capsys.readouterr()
    assert main(["info", str(newer)]) == 0
    out, err = capsys.readouterr()
    assert "configuration: domain [0, 300]" in out
    assert _one_message(err).startswith("osmofilm: warning:") and "'spin'" in err
    assert main(["info", str(incomplete)]) == 0
    out, err = capsys.readouterr()
    assert "configuration: unreadable" in out and "'config_mesh'" in out and "parameters:" in out
    # resume says it in one line, exit code 2
    assert main(["resume", str(incomplete), "--quiet"]) == 2
    line = _one_message(capsys.readouterr().err)
    assert line.startswith("osmofilm: error:") and "'config_mesh'" in line


def test_retry_failed_reaches_the_sweep(tmp_path, monkeypatch):
    seen = {}

    def spy(*args, **kwargs):
        seen.update(kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(osmofilm.cli, "sweep", spy)
    argv = ["sweep", "--softness", "1,2", "--store", str(tmp_path), "--quiet"]
    assert main(argv) == 130 and seen["retry_failed"] is False
    assert main(argv + ["--retry-failed"]) == 130 and seen["retry_failed"] is True


@pytest.mark.parametrize("text", ["-1e4", "-1.5e-3", "-1", "-.5"])
def test_a_negative_number_is_read_as_the_option_s_value(text, capsys):
    """``--softness -1e4`` (the natural spelling) reaches the value's own check, which names
    the option, instead of argparse's "expected one argument"."""
    from osmofilm.cli import build_parser

    with pytest.raises(SystemExit) as exit:
        build_parser().parse_args(["run", "--softness", text])
    assert exit.value.code == 2
    err = capsys.readouterr().err
    assert "argument --softness: must be > 0" in err and "expected one argument" not in err
    # a sweep's axes are text, parsed later: the value reaches them as typed
    assert build_parser().parse_args(["sweep", "--softness", "-1e4"]).softness == "-1e4"
