"""Small validation helpers shared by the model-file readers (key paths in every message)."""

from __future__ import annotations

import difflib
from typing import Any, Mapping

import numpy as np

from ..errors import ModelError
from ..units import to_si

__all__ = ["check_keys", "check_name", "describe", "expect_table", "fmt", "suggest", "vector"]


def vector(value: Any, path: str, dimension: str) -> np.ndarray:
    """A point [x, y, z] in SI units."""
    if not isinstance(value, list) or len(value) != 3:
        raise ModelError(f"expected a point [x, y, z], got {describe(value)}", path)
    return np.array([to_si(v, dimension, f"{path}[{i}]") for i, v in enumerate(value)])


def expect_table(value: Any, path: str, what: str) -> None:
    if not isinstance(value, Mapping):
        raise ModelError(f"expected {what}, got {describe(value)}", path or "(top level)")


def check_keys(data: Mapping[str, Any], path: str, allowed: set[str],
               required: tuple[str, ...] = ()) -> None:
    for key in data:
        if key not in allowed:
            raise ModelError(f"unknown key {key!r}{suggest(key, allowed)}; allowed keys: "
                             f"{', '.join(sorted(allowed))}", f"{path}.{key}" if path else key)
    for key in required:
        if key not in data:
            raise ModelError(f"missing key {key!r}; it is required here", path or "(top level)")


def check_name(name: str, path: str) -> None:
    if not name or "." in name or name.strip() != name:
        raise ModelError(f"invalid name {name!r}: names must be non-empty, without dots or "
                         "surrounding spaces (they are used in response names BODY.POINT.DOF)",
                         path)
    if not name.isprintable():
        raise ModelError(f"invalid name {name!r}: it contains a control character (newline, "
                         "tab, ...); names appear in CSV headers and messages, so use printable "
                         "characters only", path)


def suggest(word: str, options) -> str:
    close = difflib.get_close_matches(word, list(options), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def describe(value: Any) -> str:
    if isinstance(value, list):
        return f"a list of {len(value)} value{'s' if len(value) != 1 else ''}"
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 60 else text[:57] + '...'}"


def fmt(values) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in values) + "]"
