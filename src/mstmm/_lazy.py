"""Package attributes that load their submodule on first use (PEP 562).

`mstmm`, `mstmm.results` and `mstmm.environments` export names this way, so
that ``import mstmm`` and the CLI's help do not import every result and
environment class (and what those import) before they are needed.
"""

from __future__ import annotations

import importlib
from typing import Callable, Iterable, Mapping

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: Mapping[str, str], namespace: dict,
                 extra: Iterable[str] = ()) -> tuple[Callable, Callable]:
    """``(__getattr__, __dir__)`` for ``package`` whose ``exports`` map a public name to the
    submodule defining it (relative to ``package``); a loaded name is kept in ``namespace``.

    Examples
    --------
    >>> getattr_, dir_ = lazy_exports("mstmm", {"Frequency": "frequency"}, {})
    >>> getattr_("Frequency").__name__, "Frequency" in dir_()
    ('Frequency', True)
    """
    public = sorted({*exports, *extra})

    def __getattr__(name: str):
        if name in exports:
            value = getattr(importlib.import_module(f".{exports[name]}", package), name)
            namespace[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(public))

    return __getattr__, __dir__
