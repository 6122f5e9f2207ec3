"""Packaging: the public API, no module shadowed by a function, no import cycle."""

import importlib
import subprocess
import sys
import types

import osmofilm


def test_every_public_name_exists_and_no_function_shadows_a_module():
    for name in osmofilm.__all__:
        assert hasattr(osmofilm, name), name
    assert osmofilm.study.sweeps.load_sweep is osmofilm.load_sweep
    assert osmofilm.study.analysis.spreading_speed is osmofilm.spreading_speed
    for module in ("model", "solve", "io", "run", "study"):
        assert isinstance(getattr(osmofilm, module), types.ModuleType), module
    pkg = importlib.import_module("osmofilm")
    for name, value in vars(pkg).items():
        if callable(value) and not isinstance(value, type):
            try:
                importlib.import_module(f"osmofilm.{name}")
            except ModuleNotFoundError:
                continue
            raise AssertionError(f"osmofilm.{name} is a function shadowing a module")


def test_every_module_imports_in_a_fresh_interpreter():
    """No import cycle: every module imports, in dependency order, in a fresh process."""
    modules = [
        "version",
        "defaults",
        "model.parameters",
        "model.grid",
        "model.terms",
        "model.physics",
        "solve.dae",
        "solve.kernels",
        "solve.mesh",
        "solve.stepper",
        "io.results",
        "run.history",
        "io.checkpoint",
        "run.trackers",
        "run.driver",
        "run.steady",
        "study.analysis",
        "study.sweeps.settings",
        "study.sweeps.store",
        "study.sweeps.point",
        "study.sweeps.pool",
        "study.sweeps.cluster",
        "study.sweeps.progress",
        "study.sweeps.combine",
        "study.sweeps.driver",
        "study.sweeps.synthetic",
        "study.sweeps",
        "study.figures.style",
        "study.figures.fig2",
        "study.figures.fig3",
        "study.figures.fig4",
        "study.figures.figS3",
        "study.figures.fig5",
        "study.figures.fig6",
        "study.figures.run",
        "study.figures.sweep",
        "study.scenarios",
        "study.plot",
        "cli",
    ]
    code = "; ".join(f"import osmofilm.{m}" for m in modules)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-1000:]


def test_version_lives_in_its_own_module():
    from osmofilm.version import __version__

    assert osmofilm.__version__ == __version__


def test_ci_runs_exactly_the_readme_test_command():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    ci = [
        line
        for line in (root / ".ci" / "run").read_text().splitlines()
        if line and not line.startswith("#")
    ][-1]
    readme_commands = [
        line.strip()
        for line in (root / "README.md").read_text().splitlines()
        if line.startswith("    python3 -m venv")
    ]
    assert ci in readme_commands, f".ci/run runs {ci!r}, which the README does not give"
    # The docs module list and the package's modules agree (every module has an API page).
    pages = {p.stem for p in (root / "docs" / "api").glob("*.rst")}
    src = root / "src" / "osmofilm"
    modules = {".".join(p.relative_to(src).with_suffix("").parts) for p in src.rglob("*.py")}
    modules = {m.removesuffix(".__init__") for m in modules} - {"__init__", "__main__", "version"}
    assert pages == modules, f"API pages missing: {modules - pages}, stale: {pages - modules}"
