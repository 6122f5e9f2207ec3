"""The public API's docstrings: each carries an example, and every example runs.

The examples are doctests of the installed package (``doctest.testmod``), so a
docstring that no longer matches the code fails here, not in a user's hands.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import re

import pytest

import osmofilm

# Every public function and class of every module carries an example: those of the
# user API (USER_MODULES: the modules with a page in docs/api/, what `import osmofilm`
# gives), and those of the machinery behind it (INTERNAL_MODULES: pages in
# docs/api/internals/ only, not the stable API), which trackers, checkpoint files and
# the command line expose.  defaults defines constants only.
USER_MODULES = [
    "model.parameters",
    "model.grid",
    "model.initial",
    "model.physics",
    "model.spec",
    "model.variants.paper",
    "model.variants.wetting_23",
    "model.variants.surfactant",
    "run.config",
    "run.driver",
    "run.trackers",
    "run.steady",
    "run.branches",
    "run.boundaries",
    "run.fronts",
    "run.continuation",
    "study.analysis",
    "study.sweeps.driver",
    "study.sweeps.settings",
    "study.scenarios",
    "study.domains",
    "study.plot",
    "io.results",
]
INTERNAL_MODULES = [
    "model.pointwise",
    "run.front",
    "run.meshes",
    "run.history",
    "solve.layout",
    "solve.geometry",
    "solve.packing",
    "solve.dae",
    "solve.kernels",
    "solve.mesh",
    "solve.stepper",
    "solve.regrid",
    "solve.linear",
    "solve.pinned",
    "solve.continuation",
    "solve.fold",
    "io.checkpoint",
    "study.sweeps.store",
    "study.sweeps.point",
    "study.sweeps.pool",
    "study.sweeps.cluster",
    "study.sweeps.progress",
    "study.sweeps.combine",
    "study.sweeps.synthetic",
    "study.figures.style",
    "study.figures.fig2",
    "study.figures.fig3",
    "study.figures.fig4",
    "study.figures.fig4_boundary",
    "study.figures.fig4_regions",
    "study.figures.fig4_cases",
    "study.figures.fig4_radial",
    "study.figures.figS3",
    "study.figures.fig5",
    "study.figures.fig6",
    "study.figures.run",
    "study.figures.sweep",
    "hints",
    "cli",
]
DOCUMENTED_MODULES = USER_MODULES + INTERNAL_MODULES
ALL_MODULES = DOCUMENTED_MODULES + ["defaults"]


def _defined_here(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if getattr(obj, "__module__", None) == module.__name__:
            yield f"{module.__name__}.{name}", obj


def public_api():
    """(qualified name, object) of every public function and class of the package."""
    seen = {}
    for name in DOCUMENTED_MODULES:
        seen.update(_defined_here(importlib.import_module(f"osmofilm.{name}")))
    for name in osmofilm.__all__:
        obj = getattr(osmofilm, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            seen.setdefault(f"{obj.__module__}.{name}", obj)
    return sorted(seen.items())


def test_the_public_api_is_what_the_reference_documents():
    names = [n for n, _ in public_api()]
    assert (
        "osmofilm.run.driver.simulate" in names and "osmofilm.solve.stepper.SolverSettings" in names
    )
    assert "osmofilm.solve.dae.FilmDAE" in names and "osmofilm.cli.main" in names
    assert len(names) > 100
    # A new module joins the lists above (and so the checks below).
    import pkgutil

    modules = {
        m.name.removeprefix("osmofilm.")
        for m in pkgutil.walk_packages(osmofilm.__path__, "osmofilm.")
        if not m.ispkg
    }
    modules -= {"__main__", "version"}
    assert modules == set(ALL_MODULES), f"not checked: {modules - set(ALL_MODULES)}"


@pytest.mark.parametrize("name,obj", public_api(), ids=[n for n, _ in public_api()])
def test_every_public_function_and_class_has_an_example(name, obj):
    doc = inspect.getdoc(obj) or ""
    assert "Examples\n--------" in doc, f"{name}: no 'Examples' section in its docstring"
    assert ">>> " in doc.split("Examples\n--------", 1)[1], (
        f"{name}: its Examples section has no >>> line"
    )


@pytest.mark.parametrize("module", ALL_MODULES)
def test_docstring_examples_run(module, tmp_path, monkeypatch, doctest_namespace):
    # Examples that write files write them to the working directory: keep it clean.
    monkeypatch.chdir(tmp_path)
    mod = importlib.import_module(f"osmofilm.{module}")
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    result = doctest.testmod(
        mod, extraglobs=dict(doctest_namespace), optionflags=flags, report=True, verbose=False
    )
    assert result.failed == 0, (
        f"{result.failed} of {result.attempted} examples in osmofilm.{module} failed"
    )
    if module in DOCUMENTED_MODULES:
        assert result.attempted > 0


def test_the_module_lists_are_the_reference_s_two_parts():
    """USER_MODULES have a page among the user pages of docs/api/, INTERNAL_MODULES only
    among the internals (docs/api/internals/, where a user module may keep the names
    that are not user API on a page of the same name)."""
    from pathlib import Path

    api = Path(__file__).resolve().parents[2] / "docs" / "api"

    def modules(folder):
        stems = {p.stem for p in folder.glob("*.rst")}
        return {
            s for s in stems if not hasattr(importlib.import_module(f"osmofilm.{s}"), "__path__")
        }

    user, internal = modules(api), modules(api / "internals")
    assert set(USER_MODULES) == user
    assert set(INTERNAL_MODULES) == internal - user - {"defaults"}
    # The package's own names are user API, on the user pages: on their module's page
    # (not among its :exclude-members:), or borrowed by a user page.
    pages = {p.stem: p.read_text() for p in api.glob("*.rst")}
    for name in osmofilm.__all__:
        obj = getattr(osmofilm, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        module = obj.__module__.removeprefix("osmofilm.")
        page = pages.get(module, "")
        excluded = re.search(rf":exclude-members:.*\b{name}\b", page)
        borrowed = any(f":: {obj.__module__}.{name}\n" in text for text in pages.values())
        assert (page and not excluded) or borrowed, f"osmofilm.{name} is on no user page"
