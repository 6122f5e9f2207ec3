"""Packaging: the public API, no module shadowed by a function, no import cycle, the
layering of the stages."""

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


#: The pipeline stages, lowest first: a module may import its own stage and those
#: below, never one above (docs/api/index.md).
STAGES = ["base", "model", "solve", "io", "run", "study", "cli"]


def _stage(module: str) -> int:
    top = module.split(".")[0]
    return STAGES.index(top if top in STAGES else "base")


#: Imports each module alone, the package root not executed (its __init__ re-exports
#: every stage, so it would load everything first), and prints what came with it.
_PROBE = """
import importlib, importlib.util, json, sys, traceback, types

spec = importlib.util.find_spec("osmofilm")
out = {}
for name in sys.argv[1:]:
    for loaded in [m for m in sys.modules if m == "osmofilm" or m.startswith("osmofilm.")]:
        del sys.modules[loaded]
    root = types.ModuleType("osmofilm")
    root.__path__ = list(spec.submodule_search_locations)
    sys.modules["osmofilm"] = root
    try:
        importlib.import_module("osmofilm." + name)
    except Exception:
        out[name] = {"error": traceback.format_exc(limit=3)}
        continue
    out[name] = {"loaded": sorted(m[len("osmofilm."):] for m in sys.modules
                                  if m.startswith("osmofilm."))}
print(json.dumps(out))
"""


def test_each_module_imports_alone_and_loads_no_higher_stage():
    """No import cycle whatever module comes first, and the layering holds: importing
    e.g. osmofilm.model.terms loads nothing of solve, io, run or study."""
    import json
    import pkgutil

    modules = sorted(
        m.name.removeprefix("osmofilm.")
        for m in pkgutil.walk_packages(osmofilm.__path__, "osmofilm.")
        if not m.ispkg and not m.name.endswith("__main__")
    )
    # The stages as the package has them: a new subpackage must join STAGES.
    assert {m.split(".")[0] for m in modules if "." in m} == set(STAGES) - {"base", "cli"}
    # One fresh interpreter for all (third-party imports stay cached between modules;
    # the package's own modules are removed and imported anew for each).
    out = subprocess.run(
        [sys.executable, "-c", _PROBE, *modules], capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr[-2000:]
    result = json.loads(out.stdout)
    errors = {m: r["error"] for m, r in result.items() if "error" in r}
    assert not errors, errors
    upward = {m: [n for n in r["loaded"] if _stage(n) > _stage(m)] for m, r in result.items()}
    assert not {m: ups for m, ups in upward.items() if ups}, upward
    # The probe sees imports: the top of the pipeline loads every stage.
    assert {_stage(n) for n in result["cli"]["loaded"]} == set(range(len(STAGES)))


def test_version_lives_in_its_own_module():
    from osmofilm.version import __version__

    assert osmofilm.__version__ == __version__


def test_ci_runs_exactly_the_readme_test_commands():
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    lines = [
        line
        for line in (root / ".ci" / "run").read_text().splitlines()
        if line and not line.startswith("#")
    ]
    # after the set-up (set -e, cd, rm -rf .venv): the install with the default suite,
    # then the slow suite
    ci = lines[lines.index("rm -rf .venv") + 1 :]
    readme_commands = {
        line.strip()
        for line in (root / "README.md").read_text().splitlines()
        if line.startswith("    ")
    }
    assert len(ci) == 2 and ci[1].endswith("-m pytest -m slow"), ci
    for command in ci:
        assert command in readme_commands, (
            f".ci/run runs {command!r}, which the README does not give"
        )
    # The docs module list and the package's modules agree (every module has an API page).
    # (user pages in docs/api/, the internals in docs/api/internals/)
    pages = {p.stem for p in (root / "docs" / "api").rglob("*.rst")}
    src = root / "src" / "osmofilm"
    modules = {".".join(p.relative_to(src).with_suffix("").parts) for p in src.rglob("*.py")}
    modules = {m.removesuffix(".__init__") for m in modules} - {"__init__", "__main__", "version"}
    assert pages == modules, f"API pages missing: {modules - pages}, stale: {pages - modules}"
