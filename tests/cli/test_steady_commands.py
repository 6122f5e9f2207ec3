"""The command line of the steady solvers (arrested, front, continuation, boundary) and
what `info` says of every kind of file: as a user types them, files read with plain
xarray, one-line messages that name the option or the file's attribute."""

import re

import netCDF4
import numpy as np
import pytest
import xarray as xr

import osmofilm
from osmofilm.cli import main

#: The files of one solve are shared by the tests of this module, in one xdist worker.
pytestmark = pytest.mark.xdist_group("cli-steady")


def _wrote(out: str) -> str:
    (path,) = re.findall(r"^wrote (.+)$", out, flags=re.M)
    return path


@pytest.fixture(scope="module")
def arrested_file(tmp_path_factory):
    """`osmofilm arrested` with its defaults (s = 1e4, g = 1.3e-6), with its output."""
    out = tmp_path_factory.mktemp("arrested") / "state.nc"
    import contextlib
    import io

    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["arrested", "-o", str(out)])
    return out, code, stdout.getvalue(), stderr.getvalue()


@pytest.fixture(scope="module")
def front_file(tmp_path_factory):
    """`osmofilm front --quiet` with its defaults (the main job's film)."""
    out = tmp_path_factory.mktemp("front") / "front.nc"
    import contextlib
    import io

    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout):
        code = main(["front", "--quiet", "-o", str(out)])
    return out, code, stdout.getvalue()


def test_arrested_writes_the_state_plain_xarray_reads(arrested_file):
    out, code, stdout, stderr = arrested_file
    assert code == 0
    assert _wrote(stdout) == str(out.resolve())
    (summary,) = [line for line in stdout.splitlines() if line.startswith("arrested state")]
    # The README's arrest: the default drop at s = 1e4, g = 1.3e-6 arrests at 380.8 L.
    assert summary.startswith("arrested state (pinned, stable): front r = 380.80, h_max = ")
    assert "leading growth rate -" in summary and "iterations" in summary
    assert "t = 1e+08/1e+08" in stderr  # the guess run's progress bar
    with xr.open_dataset(out) as ds:  # plain xarray, no osmofilm
        assert {"h", "psi", "xi", "front_position", "volume"} <= set(ds.data_vars)
        assert ds.h.dims[1] == "x" and ds.attrs["kind"] == "arrested_state"
        assert ds.attrs["steady_stability"] == "stable" and ds.attrs["model"] == "paper"
        assert float(ds.front_position[0]) == pytest.approx(380.8, abs=0.05)


def test_info_of_an_arrested_state_gives_its_class_and_si_parameters(arrested_file, capsys):
    out = arrested_file[0]
    assert main(["info", str(out)]) == 0
    text = capsys.readouterr().out
    assert "arrested state (pinned) of model 'paper'" in text
    assert "class: arrested (steady solver: stable, leading growth rate -" in text
    assert "spreading speed: 0 (a steady state)" in text
    # g = 1.3e-6 / T with T = 0.668 ms; s = 1e4 is a gel of G' = 2e7 Pa / s.
    assert "growth_rate = 0.001946 s-1" in text and "shear modulus G' = 2000 Pa" in text
    assert "max_height = 1.2e-05 m" in text and "relaxation_time = 0.005078 s" in text
    assert "in SI: front at 0.7124 mm" in text


def test_front_and_its_continuation(front_file, tmp_path, capsys):
    out, code, stdout = front_file
    assert code == 0 and _wrote(stdout) == str(out.resolve())
    (summary,) = [line for line in stdout.splitlines() if line.startswith("travelling")]
    # The main job's front: v = 1.9388e-5 L/T (osmofilm.travelling_front's docs).
    assert summary.startswith("travelling front (spreading): v = 1.9388e-05 L/T (")
    with xr.open_dataset(out) as ds:
        assert ds.attrs["kind"] == "travelling_front"
        assert float(ds.attrs["front_speed"]) == pytest.approx(1.9388e-5, rel=1e-4)
        assert {"h", "psi", "xi"} <= set(ds.data_vars)
    assert main(["info", str(out)]) == 0
    info = capsys.readouterr().out
    assert "class: spreading (travelling front); spreading speed: 1.9388e-05 L/T (" in info
    # 1.9388e-5 L/T times L/T = 2.8 mm/s is 54.3 nm/s = 195.4 um/h.
    assert "(195.4 um/h)" in info

    branch = tmp_path / "branch.nc"
    argv = ["continuation", str(out), "--parameter", "growth-rate", "--stop", "8e-6"]
    assert main([*argv, "--stability-every", "0", "-o", str(branch)]) == 0
    captured = capsys.readouterr()
    assert _wrote(captured.out) == str(branch.resolve())
    assert "point 1:" in captured.err  # one progress line per point
    (line,) = [x for x in captured.out.splitlines() if x.startswith("branch of")]
    assert line.startswith("branch of the travelling front in growth_rate: reached, ")
    assert "from 5.3e-06 to 8e-06, no fold, speed 1.9388e-05 -> " in line
    with xr.open_dataset(branch) as ds:
        assert ds.speed.dims == ("point",) and ds.attrs["kind"] == "branch"
        assert float(ds.growth_rate[-1]) == pytest.approx(8e-6)
        assert np.all(np.diff(ds.speed.values) > 0)  # a faster front at a higher g
    assert main(["info", str(branch)]) == 0
    assert "branch of the travelling front in growth_rate: reached" in capsys.readouterr().out
    assert main(["plot", str(branch)]) == 2  # not drawn (yet), said in one line
    err = capsys.readouterr().err
    assert err == (
        f"osmofilm: error: argument file: osmofilm plot does not draw a branch yet ({branch}); "
        f"'osmofilm info {branch}' summarises it\n"
    )


@pytest.mark.slow
def test_front_model_option_reaches_the_solver(tmp_path, capsys):
    out = tmp_path / "w.nc"
    assert main(["front", "--model", "wetting-23", "--quiet", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "travelling front (spreading): v = " in text
    with xr.open_dataset(out) as ds:
        assert ds.attrs["model"] == "wetting-23"
        # not the paper's model's front
        assert float(ds.attrs["front_speed"]) != pytest.approx(1.9388e-5, rel=1e-3)


@pytest.mark.slow
def test_every_arrested_state_one_file_each(tmp_path, capsys):
    out = tmp_path / "states.nc"
    argv = ["arrested", "--all", "--growth-rate", "1.4e-6", "--quiet", "-o", str(out)]
    assert main(argv) == 0
    text = capsys.readouterr().out
    # osmofilm.arrested_states' docs: a stable cap at 447.06 L and an unstable one at 629.7 L.
    assert re.search(
        r"^2 arrested states at g = 1.4e-06: 447.06\d* \(stable\), 629.6\d* \(unstable\)",
        text,
        re.M,
    )
    for index, stability in ((0, "stable"), (1, "unstable")):
        path = tmp_path / f"states-{index}.nc"
        assert f"wrote {path.resolve()}" in text
        with xr.open_dataset(path) as ds:
            assert ds.attrs["steady_stability"] == stability
            assert int(ds.attrs["steady_branch_index"]) == index


@pytest.mark.slow
def test_boundary_writes_the_boundaries_per_softness(tmp_path, capsys):
    out = tmp_path / "boundary.nc"
    argv = ["boundary", "--no-front", "--no-film-seed", "-o", str(out)]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert _wrote(captured.out) == str(out.resolve())
    # g_c at s = 1e4 is the fold of the branch of caps at 1.41596e-6 (arrested_states' docs).
    assert "s = 10000: g_c = 1.41596e-06, g_arrest_max = 1.41596e-06, g_front = nan" in captured.out
    assert "s = 10000: g_c = " in captured.err  # the progress line of the softness
    with xr.open_dataset(out) as ds:
        assert ds.growth_rate_critical.dims == ("softness",)
        assert ds.attrs["model"] == "paper"
        assert float(ds.growth_rate_critical[0]) == pytest.approx(1.41596e-6, rel=1e-5)


@pytest.mark.parametrize(
    "argv, says",
    [
        (["front", "--growth-rate", "0"], "argument --growth-rate: a travelling front needs"),
        (["boundary", "--growth-rate-min", "1e-5"], "argument --growth-rate-min: need"),
        (["boundary", "--growth-rate-max", "1e-7"], "argument --growth-rate-max: need"),
        (
            ["arrested", "--all", "--growth-rate-max", "1e-7"],
            "argument --growth-rate-max: the range must hold --growth-rate (1.3e-06)",
        ),
        (
            ["arrested", "--guess", "{run}", "--length", "500"],
            "argument --length: not with --guess",
        ),
        (["front", "--guess", "{run}", "--t-guess", "1e5"], "argument --t-guess: not with --guess"),
        (["arrested", "--guess", "{front}"], "argument --guess: {front} is not a result of"),
        (
            ["continuation", "{run}", "--parameter", "softness", "--stop", "1e5"],
            "argument file: {run} is not a result of 'osmofilm arrested'",
        ),
        (
            ["continuation", "{front}", "--parameter", "softness", "--stop", "-1"],
            "argument --stop: must be > 0",
        ),
        (
            ["continuation", "{front}", "--parameter", "phi-eq", "--stop", "0.3", "--values", "2"],
            "argument --values: must be in the open interval (0, 1)",
        ),
        (["arrested", "-o", "{notes}/state.nc"], "argument -o/--output: cannot write"),
    ],
)
def test_bad_input_is_one_line_naming_the_option(
    argv, says, tmp_path, capsys, short_active_run, front_file
):
    run = tmp_path / "run.nc"
    osmofilm.save(short_active_run, run)
    notes = tmp_path / "notes.md"
    notes.write_text("not a folder\n")
    names = {"run": str(run), "front": str(front_file[0]), "notes": str(notes)}
    code = main([a.format(**names) for a in argv])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1, err
    assert err.startswith("osmofilm: error: " + says.format(**names)), err


@pytest.mark.parametrize(
    "argv, says",
    [
        (["front", "--speed", "0"], "argument --speed: must be non-zero, got 0"),
        (["boundary", "--softness", "0,1"], "argument --softness: every softness must be > 0"),
        (["boundary", "--softness", "log:1:x:3"], "argument --softness: cannot read 'log:1:x:3'"),
        (
            ["continuation", "f.nc", "--parameter", "softnes", "--stop", "1"],
            "argument --parameter:",
        ),
        (["arrested", "--max-iter", "0"], "argument --max-iter: must be >= 1, got 0"),
        (["front", "--phi-eq", "-0.5"], "argument --phi-eq: must be in the open interval (0, 1)"),
    ],
)
def test_bad_values_are_usage_errors_naming_the_option(argv, says, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert says in last, last


def test_a_misspelt_parameter_name_gets_the_closest_one(capsys):
    with pytest.raises(SystemExit):
        main(["continuation", "f.nc", "--parameter", "softnes", "--stop", "1"])
    assert "softness" in capsys.readouterr().err.strip().splitlines()[-1].split(":", 2)[2]


# -- the defects of the messages ------------------------------------------------------
@pytest.mark.parametrize(
    "argv, says",
    [
        # a bound of the other option, not the parser's placeholder 1.000000001
        (["--max-height", "-1"], "argument --max-height: must be > the onset height"),
        (
            ["--max-height", "1.5"],
            "argument --max-height: must be > --onset-height (2, its default)",
        ),
        (["--onset-height", "500"], "argument --onset-height: must be < --max-height (120, its"),
        (
            ["--max-height", "3", "--onset-height", "5"],
            "argument --max-height: must be > --onset-height (5), got 3",
        ),
    ],
)
@pytest.mark.parametrize("command", ["run", "arrested", "front"])
def test_the_height_messages_name_the_option(command, argv, says, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main([command, *argv, "-o", str(tmp_path / "x.nc")])
    assert exit_.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert says in last, last
    assert "1.000000001" not in last and "inf" not in last
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize("command", ["run", "sweep"])
def test_a_fine_spacing_too_coarse_for_the_band_names_the_option(command, tmp_path, capsys):
    argv = [command, "--fine-spacing", "1000"]
    argv += ["--softness", "1,2", "--store", str(tmp_path)] if command == "sweep" else []
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    # in terms of the option (the band is 30 L, the mesh follows at 15 L: 4 cells of 3.75)
    assert "argument --fine-spacing: must be <= 3.75 (the front moves up to 15 L" in last, last
    assert last.endswith("got 1000") and "trigger" not in last


def test_an_output_path_through_a_file_says_so(tmp_path, capsys):
    notes = tmp_path / "README.md"
    notes.write_text("a file\n")
    for argv in (["run", "-o", f"{notes}/run.nc"], ["run", "--checkpoint", f"{notes}/c.nc"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        option = "-o/--output" if "-o" in argv else "--checkpoint"
        assert err == (
            f"osmofilm: error: argument {option}: cannot write {argv[-1]}: {notes} is a file, "
            "not a folder\n"
        )
        assert "File exists" not in err


@pytest.mark.parametrize(
    "attribute, value, command, says",
    [
        ("param_softness", "{not json", "info", "attribute 'param_softness' is not a number"),
        ("param_softness", "-5", "plot", "attribute 'param_softness': softness must be > 0"),
        ("config_solver", '{"rtol": "x"}', "resume", "attribute 'config_solver': rtol must be"),
        ("config_mesh", "{not json", "resume", "attribute 'config_mesh' is not a JSON object"),
        ("checkpoint_centre", "abc", "resume", "attribute 'checkpoint_centre': could not convert"),
    ],
)
def test_a_bad_attribute_is_named_with_its_file(
    attribute, value, command, says, tmp_path, capsys, short_active_run
):
    path = tmp_path / "run.nc"
    osmofilm.save(short_active_run, path)
    with netCDF4.Dataset(path, "a") as nc:
        nc.setncattr(attribute, value)
    code = main([command, str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith(f"osmofilm: error: {path}: {says}"), err
    assert "written by osmofilm" in err


def test_info_of_a_run_gives_class_speed_and_si_parameters(tmp_path, capsys):
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    times = np.linspace(2e3, 2e4, 10)
    run = osmofilm.simulate(params, 2e4, times=times, domain=osmofilm.Domain(300.0))
    path = tmp_path / "run.nc"
    osmofilm.save(run, path)
    assert main(["info", str(path)]) == 0
    text = capsys.readouterr().out
    assert "class: undecided (time stepping: its front over time;" in text
    fit = osmofilm.spreading_speed(run)
    assert np.isfinite(fit.speed) and fit.samples >= 4
    assert f"spreading speed: {fit.speed:.5g} L/T (" in text
    # the same speed in SI: L/T = 2.8 mm/s
    um_per_h = fit.speed * osmofilm.Scales().velocity * 1e6 * 3600
    assert f"({um_per_h:.4g} um/h) +- " in text
    assert "growth_rate = 0.007932 s-1" in text and "onset_height = 2e-07 m" in text


def test_a_variant_s_parameters_are_options_of_its_model(tmp_path, capsys):
    """--model surfactant takes the variant's own parameters (validated by its class, in
    the file with its units, in SI in info); with another model they are refused, naming
    the option."""
    import xarray as xr

    out = tmp_path / "surf.nc"
    args = ["run", "--model", "surfactant", "--production-rate", "2e-5", "--t-end", "1e3"]
    assert main(args + ["-o", str(out), "--quiet"]) == 0
    with xr.open_dataset(out) as ds:
        assert ds.attrs["model"] == "surfactant" and ds.attrs["param_production_rate"] == 2e-5
        assert "surfactant" in ds
    capsys.readouterr()
    assert main(["info", str(out)]) == 0
    assert "production_rate = 0.02993 s-1" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["run", "--model", "surfactant", "--tension-drop", "1.5", "--t-end", "1e3"])
    assert "argument --tension-drop: must be in the interval [0, 1), got 1.5" in (
        capsys.readouterr().err
    )
    assert main(["run", "--production-rate", "2e-5", "--t-end", "1e3", "--quiet"]) != 0
    assert (
        "argument --production-rate: not a parameter of model 'paper' (it is one of "
        "'surfactant': add --model)" in capsys.readouterr().err
    )
