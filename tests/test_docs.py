"""The documentation site builds without a warning, its examples executed.

This is the build `python -m sphinx -W -b html docs docs/_build/html` of the
README, run on a copy of the sources (the gallery writes its pages into the
source tree) with the examples in their short mode.  It needs the `docs` extra,
which CI installs.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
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


def test_the_documentation_builds_with_warnings_as_errors(tmp_path):
    for module in ("sphinx", "sphinx_gallery", "myst_parser", "furo", "matplotlib"):
        pytest.importorskip(module, reason="the docs extra is not installed")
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

    # The pages the issue asks for exist and carry their content.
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
