"""No check in the tests is computed and thrown away (issue 18 §8).

ruff's flake8-bugbear rules (B015, B018; run by .ci/run) catch a comparison or a constant
left as a statement, but not ``assert_allclose(a, b) and x == y``: a boolean expression
holding a call, whose second half never runs when the first returns None.  Every
``and``/``or`` statement and every bare comparison is refused here.
"""

import ast
from pathlib import Path

TESTS = Path(__file__).resolve().parent


def _unasserted(path: Path) -> list[int]:
    """Lines of ``path`` holding a boolean expression or a comparison as a statement."""
    return sorted(node.lineno for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
                  if isinstance(node, ast.Expr)
                  and isinstance(node.value, (ast.BoolOp, ast.Compare)))


def test_no_boolean_or_comparison_is_left_as_a_statement():
    found = [f"{path.relative_to(TESTS.parent)}:{line}" for path in sorted(TESTS.rglob("*.py"))
             for line in _unasserted(path)]
    assert found == []


def test_the_check_finds_the_pattern(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("def test():\n    f(1) and g(2)\n    x == 1\n    assert y and z\n"
                      "    h(3) or k\n")
    assert _unasserted(sample) == [2, 3, 5]
