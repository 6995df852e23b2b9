"""Sphinx configuration of the uavplan documentation site.

Build it with ``sphinx-build -W --keep-going -b html docs docs/_build/html`` (the ``docs``
extra installs everything it needs); the entry point is ``docs/_build/html/index.html``.
The existing Markdown (``interpretation.md``, ``results/``, the benchmarks' recorded runs) is
read by myst-parser where it lies; the gallery in ``examples/`` is run by sphinx-gallery at
build time, so a failing example fails the build.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

import uavplan

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))  # for _ext

project = "uavplan"
author = "the uavplan developers"
copyright = "the uavplan developers"
release = version = uavplan.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "sphinx_copybutton",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.ipynb", "auto_examples/*.py"]
templates_path = ["_templates"]
root_doc = "index"
default_role = "py:obj"

# --- API reference ---------------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": False}
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types
add_module_names = False
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True
# Every public name's docstring is checked when the site is built (-W makes a failure fatal):
#   GL08: it has a docstring;  SS01..SS03: a one-line summary starting with a capital and
#   ending in a period;  PR02: no parameter documented that does not exist;  PR10: "a : int",
#   with the space before the colon. The names of STRICT (below) must also document every
#   parameter (PR01), their return value (RT01) and carry an example (EX01).
numpydoc_validation_checks = {"GL08", "SS01", "SS02", "SS03", "PR02", "PR10"}
# Attributes, dataclass fields and the CLI's entry point are described by their class's
# docstring or the command line page.
numpydoc_validation_exclude = {
    # Type aliases (Literal, Union): numpydoc reads the alias object's own docstring, which
    # is typing's; autodoc shows the "#:" comment or the string after the alias.
    r"^uavplan\.result\.Status$",
    r"^uavplan\.Status$",
    r"^uavplan\.experiments\.claims\.Verdict$",
    r"^uavplan\.experiments\.table\.Cell$",
    r"\.__init__$",
    r"\.__post_init__$",
    r"\.__str__$",
    r"\.__repr__$",
}


# --- Markdown --------------------------------------------------------------------------------
# The copy button copies what to type: the ">>> " / "... " prompts and the output lines are left out.
copybutton_prompt_text = r">>> |\.\.\. |\$ "
copybutton_prompt_is_regexp = True
copybutton_only_copy_prompt_lines = True

myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 4
suppress_warnings = ["myst.header"]  # the recorded results start at H2 under the page's own H1

# --- gallery ---------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "ignore_pattern": r"__init__\.py|\.rs$",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "matplotlib_animations": True,
    "only_warn_on_example_error": False,
    "abort_on_example_error": False,
    "show_memory": False,
    "plot_gallery": os.environ.get("UAVPLAN_DOCS_GALLERY", "True"),
    "reset_modules": ("matplotlib",),
    "image_scrapers": ("matplotlib",),
    "first_notebook_cell": None,
    "capture_repr": ("_repr_html_", "__repr__"),
}

# --- HTML ------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = "uavplan"
html_theme_options = {
    "navigation_depth": 3,
    "show_toc_level": 2,
    "navbar_align": "left",
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_static_path: list[str] = []
html_show_sourcelink = False


# --- strict docstrings -----------------------------------------------------------------------
# Every public function, class and method also carries the full numpydoc form: every parameter
# documented (PR01; a dataclass's fields as Parameters or Attributes), the return value (RT01)
# and an example (EX01, run by pytest as a doctest). A name matches when it equals an entry or
# starts with an entry plus "." (properties and data are held to the checks above only).
STRICT = ("uavplan",)
STRICT_CHECKS = {"PR01", "RT01", "EX01"}


def _strict(name: str) -> bool:
    return any(name == s or name.startswith(s + ".") for s in STRICT)


def _check_strict(app, what, name, obj, options, lines):  # noqa: ARG001 -- Sphinx's signature
    import dataclasses
    import inspect

    from numpydoc.docscrape import NumpyDocString
    from numpydoc.validate import validate
    from sphinx.util import logging

    if what not in ("function", "class", "method") or not _strict(name):
        return
    if what == "method" and name.rsplit(".", 1)[-1].startswith("_"):
        return
    if not inspect.getdoc(obj):
        return  # GL08 reports it
    try:
        report = validate(name)
    except Exception as exc:  # an object numpydoc cannot import by name
        logging.getLogger(__name__).warning(f"[strict docstrings] cannot validate {name}: {exc}")
        return
    errors = [(code, text) for code, text in report["errors"] if code in STRICT_CHECKS]
    if what == "class" and dataclasses.is_dataclass(obj):
        # A result or settings class: its fields may be documented as Parameters (what a user
        # passes) or Attributes (what a planner fills in), but each of them somewhere.
        doc = NumpyDocString(inspect.getdoc(obj))
        named = {n.strip() for item in doc["Parameters"] + doc["Attributes"] for n in item.name.split(",")}
        missing = [f.name for f in dataclasses.fields(obj) if f.name not in named]
        errors = [(c, t) for c, t in errors if c != "PR01"]
        if missing:
            errors.append(("PR01", f"fields {missing} not documented as Parameters or Attributes"))
    if errors:
        details = "".join(f"\n  {code}: {text}" for code, text in errors)
        logging.getLogger(__name__).warning(f"[strict docstrings] {name}:{details}")


def setup(app):
    app.connect("autodoc-process-docstring", _check_strict)
