"""The package's imports point one way, bottom-up (issue 11).

Every module of ``src/mstmm`` is parsed (not imported) and each import,
including those inside functions, is checked against the declared layer
order: a module may import its own layer or lower ones, never a higher one.
No imports form a cycle, those inside functions included (issue 17: a cycle
hidden behind a function-level import is still a cycle).  Modules stay under
about 400 lines unless their first docstring says why, and never pass 450.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "src" / "mstmm"

#: Layer of each top-level part of the package, bottom-up (see docs/architecture.md).
LAYERS = {
    "units": 0, "errors": 0, "io": 0, "frequency": 0, "time_axis": 0, "_lazy": 0, "_optional": 0,
    "model": 1,
    "elements": 2,
    "topology": 3, "topology_cuts": 3,
    "solvers": 4, "environments": 4,
    "results": 5,
    "analyses": 6,
    "studies": 7,
    "plots": 8,
    "api": 9,
    "report": 10,
    "cli": 11,
}
MAX_LINES = 400
HARD_MAX_LINES = 450


def _modules():
    for path in sorted(ROOT.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts == ("__init__",):
            continue  # the package's front door re-exports from every layer
        yield path, parts


def _imports(path: Path, parts: tuple[str, ...]):
    """(imported mstmm module parts, line, top level?) of one module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    if parts[-1] == "__init__":
        package = parts[:-1]
    top_level = {id(node) for node in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(package[:len(package) - (node.level - 1)] if node.level > 1
                            else package)
                target = base + (node.module.split(".") if node.module else [])
            elif node.module and node.module.split(".")[0] == "mstmm":
                target = node.module.split(".")[1:]
            else:
                continue
            names = [target + [a.name] for a in node.names] if not node.module else [target]
            for name in names:
                yield name, node.lineno, id(node) in top_level
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "mstmm":
                    yield alias.name.split(".")[1:], node.lineno, id(node) in top_level


def _layer(parts) -> int | None:
    return LAYERS.get(parts[0]) if parts else None


def test_every_part_of_the_package_has_a_layer():
    tops = {parts[0] for _, parts in _modules()}
    assert tops <= set(LAYERS), f"give these a layer: {sorted(tops - set(LAYERS))}"


def test_no_import_points_upward():
    upward = []
    for path, parts in _modules():
        own = _layer(parts)
        for target, line, _ in _imports(path, parts):
            theirs = _layer(target)
            if theirs is not None and theirs > own:
                upward.append(f"{'/'.join(parts)}.py:{line} imports {'.'.join(target)} "
                              f"(layer {theirs} > {own})")
    assert not upward, "\n".join(upward)


def test_no_import_cycle_function_level_imports_included():
    modules = {parts: path for path, parts in _modules()}

    def resolve(target):
        for n in range(len(target), 0, -1):
            key = tuple(target[:n])
            if key in modules:
                return key
            if key + ("__init__",) in modules:
                return key + ("__init__",)
        return None

    graph = {parts: {resolve(t) for t, _, _ in _imports(path, parts)} - {None, parts}
             for parts, path in modules.items()}
    # A package __init__ re-exporting its own submodules is not a cycle with them.
    for parts in graph:
        if parts[-1] == "__init__":
            graph[parts] = {t for t in graph[parts] if t[:len(parts) - 1] != parts[:-1]}
    state, cycle = {}, []

    def visit(node, stack):
        state[node] = 1
        for nxt in graph.get(node, ()):
            if state.get(nxt) == 1:
                cycle.append(" -> ".join(".".join(p) for p in stack + [node, nxt]))
            elif nxt not in state:
                visit(nxt, stack + [node])
        state[node] = 2

    for node in graph:
        if node not in state:
            visit(node, [])
    assert not cycle, "\n".join(cycle[:5])


@pytest.mark.parametrize("path", [p for p, _ in _modules()], ids=lambda p: p.name)
def test_modules_stay_small_or_say_why(path):
    lines = path.read_text(encoding="utf-8").count("\n")
    assert lines <= HARD_MAX_LINES, f"{path.relative_to(ROOT)} has {lines} lines: split it"
    if lines <= MAX_LINES:
        return
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    assert "longer than" in doc.lower() and "because" in doc.lower(), (
        f"{path.relative_to(ROOT)} has {lines} lines; split it along its seam or say in its "
        "docstring why it is longer than 400 lines, because ...")


def test_the_cli_and_facade_load_no_heavy_dependency_until_used():
    # `mstmm --help` and `import mstmm` stay near a bare numpy/scipy start-up
    # (benchmarks/startup.py): numba alone costs about 0.45 s to import and 0.5 s
    # more at its first compiled call.
    import subprocess
    import sys
    heavy = ("numba", "dask", "distributed", "matplotlib", "plotly", "xarray", "pint",
             "scipy.sparse.linalg", "mstmm.solvers")
    code = ("import sys, mstmm, mstmm.cli, mstmm.api, mstmm.environments, mstmm.results; "
            f"print(','.join(m for m in {heavy!r} if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip() == ""


def test_test_files_have_unique_names():
    # pytest imports test modules by basename (rootdir mode, no packages): two
    # tests/**/test_x.py stop the whole run at collection, as on a clean clone once
    names: dict[str, list[str]] = {}
    for path in sorted(Path(__file__).resolve().parent.rglob("test_*.py")):
        names.setdefault(path.name, []).append(str(path))
    assert not {name: paths for name, paths in names.items() if len(paths) > 1}
