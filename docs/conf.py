"""Sphinx configuration of the osmofilm documentation.

Build with ``python -m sphinx -W -b html docs docs/_build/html`` (after
``pip install '.[docs]'``); no network access is needed to build or to read it
(MathJax is copied into the site).  The gallery executes
``examples/plot_*.py``; set ``OSMOFILM_EXAMPLES_QUICK=1`` for short runs (what
the test suite does) and ``OSMOFILM_DOCS_GALLERY=0`` to leave the gallery out.
"""

import os

import osmofilm

project = "osmofilm"
author = "osmofilm developers"
copyright = "2026, osmofilm developers"
release = osmofilm.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    # MathJax from the build's _static/mathjax, not a CDN: equations render offline.
    "sphinx-mathjax-offline",
    "sphinx.ext.viewcode",
    "sphinx.ext.intersphinx",
    # The command-line reference (docs/cli.md) is generated from osmofilm.cli.build_parser.
    "sphinxarg.ext",
]

# The gallery is on unless switched off (docstring-only builds while editing).
GALLERY = os.environ.get("OSMOFILM_DOCS_GALLERY", "1") != "0"
if GALLERY:
    extensions.append("sphinx_gallery.gen_gallery")
    sphinx_gallery_conf = {
        "examples_dirs": "../examples",
        "gallery_dirs": "auto_examples",
        "filename_pattern": r"/plot_",
        # A failing example fails the build.
        "abort_on_example_error": True,
        "only_warn_on_example_error": False,
        "download_all_examples": False,
        "remove_config_comments": True,
        "within_subsection_order": "FileNameSortKey",
        "matplotlib_animations": False,
        "image_scrapers": ("matplotlib",),
        "capture_repr": ("_repr_html_", "__repr__"),
        "show_memory": False,
        "reset_modules": ("matplotlib",),
        "run_stale_examples": True,
        # Its timing page loads jQuery and DataTables from CDNs: the site must work offline.
        "write_computation_times": False,
    }

# The gallery's timing pages, left from builds before it stopped writing them.
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "sg_execution_times.rst"]
exclude_patterns += ["auto_examples/sg_execution_times.rst"]
if not GALLERY:
    # The gallery's pages do not exist then; the index still lists them.
    exclude_patterns += ["auto_examples/**"]
    suppress_warnings = ["toc.excluded", "toc.not_readable", "ref.doc"]

# Quotes and ellipses, but "--" stays two hyphens: option names (--t-end) in the
# command-line reference and the docstrings are not en dashes.
smartquotes_action = "qe"

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "signature"  # the docstrings carry types, units and shapes
autodoc_typehints_format = "short"
# Members where they are defined, not where __all__ re-exports them (one target each).
autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False

# Intersphinx inventories need the network; offline builds use none unless a
# local inventory is supplied (the build must not need network access).
intersphinx_mapping = {}
intersphinx_disabled_reftypes = ["*"]

html_theme = "furo"
html_title = f"osmofilm {release}"
# osmofilm.css: no scroll bars on display equations that fit, and the gallery's
# output wrapped rather than scrolled.
html_static_path = ["_static"]
html_css_files = ["osmofilm.css"]
autosummary_generate = False


def _resolve_reexports(app, env, node, contnode):
    """Link ``osmofilm.simulate`` & co. (names re-exported by the package) to the
    object where it is defined and documented, ``osmofilm.run.driver.simulate``."""
    target = node.get("reftarget", "")
    if node.get("refdomain") != "py" or not target.startswith("osmofilm."):
        return None
    head, _, rest = target[len("osmofilm.") :].partition(".")
    obj = getattr(osmofilm, head, None)
    module = getattr(obj, "__module__", None)
    if obj is None or module in (None, "osmofilm") or not module.startswith("osmofilm."):
        return None
    real = f"{module}.{head}" + (f".{rest}" if rest else "")
    return env.get_domain("py").resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], real, node, contnode
    )


def setup(app):
    app.connect("missing-reference", _resolve_reexports)
