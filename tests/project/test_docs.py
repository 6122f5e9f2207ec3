"""The documentation site builds without a warning, its examples executed, and
works offline (the build and its pages in the slow suite; the configuration checks in
the default one).

This is the build `python -m sphinx -W -b html docs docs/_build/html` of the
README, run once for this module on a copy of the sources (the gallery writes its
pages into the source tree) with the examples in their short mode.  It needs the
`docs` extra, which CI installs; without it the tests of the built site are
skipped, and the checks of the configuration alone still run.
"""

from __future__ import annotations

import argparse
import os
import re
import runpy
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from types import SimpleNamespace
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[2]
# Everything the pages include or show: the docs, the gallery scripts, the
# top-level pages (REPRODUCTION, BENCHMARKS, CHANGELOG) and the figures in data/.
SOURCES = ["docs", "examples", "REPRODUCTION.md", "BENCHMARKS.md", "CHANGELOG.md"]


def _copy_sources(dest: Path) -> Path:
    for name in SOURCES:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(
                src,
                dest / name,
                ignore=shutil.ignore_patterns("_build", "auto_examples", "__pycache__"),
            )
        else:
            shutil.copy2(src, dest / name)
    (dest / "data").mkdir()
    for png in (ROOT / "data").glob("*.png"):
        shutil.copy2(png, dest / "data" / png.name)
    return dest / "docs"


#: The modules of the `docs` extra (sphinx-mathjax-offline's is spelt with hyphens).
DOCS_MODULES = (
    "sphinx",
    "sphinx_gallery",
    "myst_parser",
    "furo",
    "matplotlib",
    "sphinxarg",
    "sphinx-mathjax-offline",
)


#: The -W build executes the gallery (about 40 s), whose scripts the default suite runs
#: already (tests/project/test_examples.py): the built site's tests run in the slow suite,
#: all on one xdist worker (``--dist loadgroup``), so that the site is built once.
def site_build(test):
    return pytest.mark.slow(pytest.mark.xdist_group("docs-site")(test))


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The built site (its html folder); the build must succeed with -W."""
    for module in DOCS_MODULES:
        pytest.importorskip(module, reason="the docs extra is not installed")
    tmp_path = tmp_path_factory.mktemp("docs")
    docs = _copy_sources(tmp_path / "src")
    out = tmp_path / "html"
    env = dict(os.environ, OSMOFILM_EXAMPLES_QUICK="1", MPLBACKEND="Agg", OSMOFILM_DOCS_GALLERY="1")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            str(docs),
            str(out),
            "-d",
            str(tmp_path / "doctrees"),
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, f"sphinx-build failed:\n{proc.stderr[-6000:]}"
    return out


@site_build
def test_the_documentation_builds_with_warnings_as_errors(site):
    out = site
    # The pages a user looks for exist and carry their content.
    model = (out / "model.html").read_text()
    assert "Parameters (Table S1)" in model and "boundary conditions" in model.lower()
    api = (out / "api" / "run.driver.html").read_text()
    assert 'id="osmofilm.run.driver.simulate"' in api
    examples = sorted(p.stem for p in (ROOT / "examples").glob("plot_*.py"))
    assert examples, "no examples/plot_*.py"
    for name in examples:
        page = out / "auto_examples" / f"{name}.html"
        assert page.exists(), f"the gallery has no page for {name}"
        assert "<img" in page.read_text(), f"{name}'s page shows no figure"
    for page in ("reproduction.html", "benchmarks.html", "changelog.html"):
        assert (out / page).exists()


# -- the API reference: the user API, and the internals apart ------------------------------
@site_build
def test_the_api_reference_keeps_internals_off_the_user_pages(site):
    api = site / "api"
    user = {p.name: p.read_text() for p in api.glob("*.html") if p.name != "genindex.html"}
    # What a user found on the API pages: the driver's Run, the moving mesh's
    # BandController, the DAE's index constants, raw dicts like PARAMETER_INFO.
    for target in (
        "osmofilm.run.driver.Run",
        "osmofilm.solve.mesh.BandController",
        "osmofilm.solve.layout.EQ_H",
        "osmofilm.model.parameters.PARAMETER_INFO",
        "osmofilm.study.scenarios.SCENARIOS",
    ):
        assert not [n for n, text in user.items() if f'id="{target}"' in text], target
    internals = api / "internals"
    assert 'id="osmofilm.run.driver.Run"' in (internals / "run.driver.html").read_text()
    assert 'id="osmofilm.solve.mesh.BandController"' in (internals / "solve.mesh.html").read_text()
    assert "not the stable API" in (internals / "index.html").read_text()
    index = user["index.html"]
    assert 'href="internals/index.html"' in index and "not the stable API" in index
    # The package's exports are on user pages.
    assert 'id="osmofilm.solve.stepper.SolverSettings"' in user["run.config.html"]
    assert 'id="osmofilm.run.driver.simulate"' in user["run.driver.html"]


# -- the command-line reference ----------------------------------------------------------
def _subcommands() -> dict[str, argparse.ArgumentParser]:
    from osmofilm.cli import build_parser

    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


@site_build
def test_the_cli_page_shows_every_subcommand_and_option_as_parsed(site):
    page = (site / "cli.html").read_text()
    index = (site / "index.html").read_text()
    assert 'href="cli.html"' in index  # in the table of contents
    commands = _subcommands()
    assert set(commands) >= {"run", "resume", "sweep", "scenario", "plot", "info"}
    for name, parser in commands.items():
        assert f'id="osmofilm-{name}"' in page, f"no section for osmofilm {name}"
        for action in parser._actions:
            if action.help == argparse.SUPPRESS:  # an old spelling: not documented
                assert f"<kbd>{action.option_strings[0]}" not in page
            elif action.option_strings and not isinstance(action, argparse._HelpAction):
                assert f"<kbd>{', '.join(action.option_strings)}</kbd>" in page, action
    # The help texts and choices come along (a parameter's meaning, symbol and unit).
    assert "symbol g, unit 1/T" in page and "regrid" in page
    # Option names keep their two hyphens in the prose too (no en dash).
    assert "--growth-rate 5.3e-6" in page and "\u2013growth-rate" not in page


# -- nothing from the network ------------------------------------------------------------
class _Resources(HTMLParser):
    """The resources a page loads: script, stylesheet and icon links, images, frames."""

    TAGS = {"script": "src", "link": "href", "img": "src", "iframe": "src", "source": "src"}

    def __init__(self):
        super().__init__()
        self.urls: list[str] = []

    def handle_starttag(self, tag, attrs):
        attr = self.TAGS.get(tag)
        value = dict(attrs).get(attr) if attr else None
        if value:
            self.urls.append(value)


def _resources(page: Path) -> list[str]:
    parser = _Resources()
    parser.feed(page.read_text())
    return parser.urls


@site_build
def test_the_built_pages_load_nothing_from_the_network(site):
    pages = sorted(site.rglob("*.html"))
    assert len(pages) > 20
    external, missing = [], []
    for page in pages:
        for url in _resources(page):
            parts = urlsplit(url)
            if parts.scheme == "data":
                continue
            if parts.scheme or url.startswith("//"):
                external.append(f"{page.relative_to(site)}: {url}")
            elif parts.path and not (page.parent / unquote(parts.path)).exists():
                missing.append(f"{page.relative_to(site)}: {url}")
    assert not external, "pages load from the network:\n" + "\n".join(external[:20])
    assert not missing, "pages refer to files the site lacks:\n" + "\n".join(missing[:20])
    for css in site.glob("_static/**/*.css"):
        text = css.read_text(errors="replace")
        assert "url(http" not in text and "@import url(//" not in text, css


@site_build
def test_the_equations_render_with_the_bundled_mathjax(site):
    model = site / "model.html"
    scripts = [u for u in _resources(model) if "mathjax" in u.lower()]
    assert scripts == ["_static/mathjax/tex-chtml.js"], scripts
    assert (site / "_static/mathjax/tex-chtml.js").stat().st_size > 100_000
    # The fonts MathJax's CommonHTML output asks for, beside the script.
    assert list((site / "_static/mathjax/output/chtml/fonts/woff-v2").glob("*.woff"))
    # The TeX is in the page for MathJax to typeset: the math of the model page.
    assert r"\(" in model.read_text() or r"\[" in model.read_text()
    api = site / "api" / "model.physics.html"
    for url in _resources(api):
        if "mathjax" in url.lower():
            assert url == "../_static/mathjax/tex-chtml.js"


# -- the configuration alone (no build: in every run of the suite) ------------------------
def test_the_configuration_bundles_mathjax_and_documents_the_cli(monkeypatch):
    monkeypatch.setenv("OSMOFILM_DOCS_GALLERY", "1")
    conf = runpy.run_path(str(ROOT / "docs" / "conf.py"))
    extensions = conf["extensions"]
    assert "sphinx.ext.mathjax" in extensions
    assert "sphinx-mathjax-offline" in extensions  # MathJax from _static, not a CDN
    assert not str(conf.get("mathjax_path", "")).startswith(("http:", "https:", "//"))
    # The gallery's timing page would load jQuery and DataTables from CDNs.
    assert conf["sphinx_gallery_conf"]["write_computation_times"] is False
    assert "sphinxarg.ext" in extensions
    assert "cli" in (ROOT / "docs" / "index.md").read_text().split("```{toctree}")[1]
    cli = (ROOT / "docs" / "cli.md").read_text()
    assert ":module: osmofilm.cli" in cli and ":func: build_parser" in cli
    # Both are in the docs extra, which CI installs.
    import tomllib

    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]["docs"]
    names = {d.split(">")[0].split("=")[0].strip() for d in extra}
    assert {"sphinx-argparse", "sphinx-mathjax-offline"} <= names


def test_the_offline_extension_points_mathjax_at_its_own_copy():
    offline = pytest.importorskip("sphinx-mathjax-offline", reason="no docs extra")
    events = []
    app = SimpleNamespace(
        config=SimpleNamespace(mathjax_path="https://cdn.example/mathjax.js"),
        connect=lambda event, handler: events.append(event),
    )
    offline.setup(app)
    path = app.config.mathjax_path
    assert not urlsplit(path).scheme and not path.startswith("/"), path
    # The path is relative to _static, where the extension copies its MathJax.
    assert (Path(offline.__file__).parent / "static" / path).is_file()
    assert "build-finished" in events


def test_the_api_page_lists_the_user_api_as_osmofilm_all_has_it():
    """The sections before "From their modules" list exactly ``osmofilm.__all__``'s
    functions and classes; the names after it are not in ``__all__`` (issue #34)."""
    import types

    import osmofilm

    text = (ROOT / "docs" / "api" / "index.md").read_text()
    user, rest = text.split("## From their modules", 1)
    listed = [name.split(".")[-1] for name in re.findall(r"^\s+~osmofilm\.([\w.]+)$", user, re.M)]
    public = {
        name
        for name in osmofilm.__all__
        if not name.startswith("_") and not isinstance(getattr(osmofilm, name), types.ModuleType)
    }
    assert sorted(listed) == sorted(public)
    others = re.findall(r"^\s+~osmofilm\.([\w.]+)$", rest.split("## The modules")[0], re.M)
    assert others and not {name.split(".")[-1] for name in others} & set(osmofilm.__all__)


def test_the_quickstart_names_every_scenario():
    from osmofilm.study.scenarios import SCENARIOS

    text = (ROOT / "docs" / "quickstart.md").read_text()
    part = text[text.index("osmofilm scenario NAME") :][:800]
    assert [
        name for name in SCENARIOS if re.search(rf"\b{re.escape(name)}\b(?!-)", part) is None
    ] == []


@site_build
def test_the_model_page_states_the_radial_equations_and_styles_its_equations(site):
    """Issue #34: the radial equations under the evolution equations (not only under
    "Discretisation"), the biomass above Psi* explained, and the site's stylesheet (no
    scroll bars on equations that fit, the gallery's output wrapped) on its pages."""
    model = (site / "model.html").read_text()
    round_colonies = model.index('id="round-colonies-axisymmetric-geometry"')
    assert round_colonies < model.index('id="discretisation"')
    section = model[round_colonies : model.index('id="why-films-grow-above-the-growth-cap"')]
    assert r"\partial_t \Psi &amp;= -\frac{1}{r} \partial_r" in section
    assert "biomass_overshoot.py" in model
    assert 'href="_static/osmofilm.css' in model and 'class="math-wrapper' in model
    css = (site / "_static" / "osmofilm.css").read_text()
    assert re.search(r"\.math-wrapper\s*\{\s*overflow-y:\s*hidden", css)
    assert re.search(r"\.sphx-glr-script-out pre\s*\{\s*white-space:\s*pre-wrap", css)
    example = (site / "auto_examples" / "plot_06_circular_colony.html").read_text()
    assert "sphx-glr-script-out" in example and "osmofilm.css" in example
