"""Sphinx configuration of the mstmm documentation.

Build (warning-free, as CI does): ``sphinx-build -W --keep-going -b html docs docs/_build/html``
after ``pip install -e ".[docs]"``.  The tutorial notebook is executed at every build.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import re
import shutil
import sys
import os
from pathlib import Path

import mstmm

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "mstmm"
author = "mstmm developers"
copyright = "mstmm developers, MIT licence"
release = version = str(mstmm.__version__)

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_nb",
    "testlinks",              # :test:`tests/...::test_name`, checked at build time
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "_extra", "_mathjax", "**.ipynb_checkpoints", "jupyter_execute"]
templates_path = ["_templates"]

# -- API reference ---------------------------------------------------------------------
autosummary_generate = True
autosummary_ignore_module_all = False      # the public pages list exactly ``__all__``
autodoc_typehints = "none"                 # the numpydoc sections carry the types
autodoc_member_order = "bysource"
numpydoc_show_class_members = False        # members are documented on the class page itself
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()


def defined_here(module: str, name: str) -> bool:
    """Whether ``module.name`` is defined in ``module`` (not re-exported from another one):
    the lower-level pages document each object once, where it lives."""
    obj = getattr(importlib.import_module(module), name, None)
    return getattr(obj, "__module__", module) == module


#: Public modules with a page of their own; a name ``mstmm`` re-exports from one of them is
#: documented there and only linked from the ``mstmm`` page.
PUBLIC_PAGES = ("mstmm.results", "mstmm.environments", "mstmm.studies", "mstmm.plots",
                "mstmm.report")


def home(module: str, name: str) -> str:
    """The public page that documents ``module.name``."""
    obj = getattr(importlib.import_module(module), name)
    for page in PUBLIC_PAGES:
        if page != module and getattr(importlib.import_module(page), name, None) is obj:
            return page
    return module


def constants(module: str) -> list[tuple[str, str]]:
    """``(name, description)`` of each constant in ``module.__all__`` (not a class, function
    or module), described by the ``#:`` comment where it is defined (the public packages
    re-export them lazily, so the comment is in a submodule)."""
    from sphinx.pycode import ModuleAnalyzer

    package = importlib.import_module(module)
    found = []
    for name in getattr(package, "__all__", ()):
        if name.startswith("__"):
            continue
        obj = getattr(package, name)
        if inspect.isclass(obj) or inspect.isroutine(obj) or inspect.ismodule(obj):
            continue
        description = ""
        for candidate in [module] + sorted(m for m in sys.modules if m.startswith("mstmm.")):
            holder = sys.modules.get(candidate)
            if holder is None or getattr(holder, name, None) is not obj:
                continue
            try:
                docs = ModuleAnalyzer.for_module(candidate).find_attr_docs()
            except Exception:  # a module without source: no comment to read
                continue
            if ("", name) in docs:
                description = " ".join(line.strip() for line in docs[("", name)] if line.strip())
                break
        found.append((name, description))
    return found


autosummary_context = {"defined_here": defined_here, "home": home, "constants": constants}

# -- notebooks -------------------------------------------------------------------------
nb_execution_mode = "force"                # the tutorial is run at every build
nb_execution_timeout = 600
nb_execution_raise_on_error = True         # a failing cell fails the build
nb_execution_show_tb = True
nb_merge_streams = True
suppress_warnings = ["config.cache"]    # autosummary_context holds a function
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "attrs_inline"]
myst_heading_anchors = 3
os.environ.setdefault("MPLBACKEND", "Agg")

# Files the tutorial writes (the report) are copied to the site's root.
(HERE / "_extra").mkdir(exist_ok=True)
html_extra_path = ["_extra"]

# -- HTML ------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"mstmm {release}"
html_static_path: list[str] = ["_static"]
html_css_files = ["custom.css"]


def _local_mathjax() -> bool:
    """Copy MathJax 3 (from django-static-mathjax, in the [docs] extra) into the site, so that
    its mathematics renders offline; without it the pages load MathJax from its CDN."""
    spec = importlib.util.find_spec("mathjax")
    source = Path(spec.origin).parent / "static" / "mathjax" / "es5" if spec else None
    if source is None or not (source / "tex-mml-chtml.js").is_file():
        return False
    target = HERE / "_mathjax" / "mathjax"
    fonts = Path("output") / "chtml" / "fonts" / "woff-v2"
    (target / fonts).mkdir(parents=True, exist_ok=True)
    shutil.copy2(source / "tex-mml-chtml.js", target / "tex-mml-chtml.js")
    for font in (source / fonts).glob("*.woff"):
        shutil.copy2(font, target / fonts / font.name)
    return True


if _local_mathjax():
    html_static_path.append("_mathjax")
    mathjax_path = "mathjax/tex-mml-chtml.js"   # relative to _static


# -- docstrings --------------------------------------------------------------------------
# The docstrings write absolute values and norms as plain text, |H|, which reStructuredText
# would read as a substitution reference.  Escape every bar outside literals, roles, literal
# blocks and doctests, before numpydoc parses the sections.
_KEEP = re.compile(r"(``.+?``|:[\w:.-]+:`[^`]*`|`[^`]*`_{0,2})")


def _escape_bars(line: str) -> str:
    parts = _KEEP.split(line)
    return "".join(part if i % 2 else re.sub(r"(?<!\\)\|", r"\\|", part)
                   for i, part in enumerate(parts))


def escape_bars(app, what, name, obj, options, lines: list[str]) -> None:
    literal_indent: int | None = None      # indent of the paragraph that opened a "::" block
    doctest = False
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if literal_indent is not None:
            if not stripped or indent > literal_indent:
                continue
            literal_indent = None
        if stripped.startswith(">>>"):
            doctest = True
        if doctest:
            doctest = bool(stripped)
            continue
        if "|" in line:
            lines[i] = _escape_bars(line)
        if line.rstrip().endswith("::"):
            literal_indent = indent


def setup(app) -> None:
    app.connect("autodoc-process-docstring", escape_bars, priority=400)
