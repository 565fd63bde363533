"""``:test:`tests/x/test_y.py::test_name``` links a claim to the test that checks it.

The role checks, at every build, that the file exists and defines the test (a function,
or ``Class::method``); a stale link is a warning, so the ``-W`` build fails when a test is
renamed or removed.  Each referenced test file gets a highlighted page of its own in the
site (``_tests/...``), with one anchor per line, so the links work offline.
"""

from __future__ import annotations

import ast
from pathlib import Path

from docutils import nodes
from pygments import highlight
from pygments.formatters import HtmlFormatter
from pygments.lexers import PythonLexer
from sphinx.util import logging

logger = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]       # the repository
PAGES = "_tests"


def _definitions(path: Path) -> dict[str, int]:
    """``name`` / ``Class::name`` -> line of every function and class in a test file."""
    found: dict[str, int] = {}
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            found[node.name] = node.lineno
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    found[f"{node.name}::{item.name}"] = item.lineno
    return found


def _page(relpath: str) -> str:
    return f"{PAGES}/{relpath.removeprefix('tests/').removesuffix('.py')}"


def link_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    env = inliner.document.settings.env
    target = text.strip()
    relpath, _, test = target.partition("::")
    path = ROOT / relpath
    node = nodes.literal(target, target.rpartition("/")[2])
    if not relpath.startswith("tests/") or not path.is_file():
        logger.warning(f"test link {target!r}: no file {relpath}", location=(env.docname, lineno))
        return [node], []
    line = 1
    if test:
        definitions = _definitions(path)
        if test not in definitions:
            logger.warning(f"test link {target!r}: {relpath} defines no {test}",
                           location=(env.docname, lineno))
            return [node], []
        line = definitions[test]
    files = getattr(env, "mstmm_test_files", set())
    files.add(relpath)
    env.mstmm_test_files = files
    uri = env.app.builder.get_relative_uri(env.docname, _page(relpath))
    reference = nodes.reference(rawtext, "", refuri=f"{uri}#L-{line}",
                                reftitle=f"{target} (line {line})")
    reference += node
    return [reference], []


def collect_pages(app):
    if app.builder.format != "html":
        return
    formatter = HtmlFormatter(linenos="inline", lineanchors="L", anchorlinenos=True,
                              nobackground=True)
    for relpath in sorted(getattr(app.env, "mstmm_test_files", ())):
        code = (ROOT / relpath).read_text(encoding="utf-8")
        body = (f"<h1>{relpath}</h1><p>The test source as of this build.</p>"
                f'<div class="highlight-python notranslate mstmm-test-source">'
                f'{highlight(code, PythonLexer(), formatter)}</div>')
        yield _page(relpath), {"title": relpath, "body": body}, "page.html"


def merge(app, env, docnames, other):
    env.mstmm_test_files = (getattr(env, "mstmm_test_files", set())
                            | getattr(other, "mstmm_test_files", set()))


def setup(app):
    app.add_role("test", link_role)
    app.connect("html-collect-pages", collect_pages)
    app.connect("env-merge-info", merge)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
