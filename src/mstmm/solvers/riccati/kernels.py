"""Which kernels a sweep runs: the compiled ones (numba), or their numpy twins.

A solver is built with ``kernels="compiled"`` (the default), ``"numpy"`` or
``"auto"``; the choice is the solver's (and each of its plans'), never a
process-wide switch.  ``"auto"`` is for a one-command process: a model of at most
`SMALL_MODEL_BODIES` bodies sweeps with `._numpy_kernels`, because importing numba
and loading its first compiled function (about 0.95 s on a 2-core machine, measured
by ``benchmarks/startup.py``) would be most of such a run; larger models compile.
The choice depends on the model's size only, so one model always gets the same
arithmetic.
"""

from __future__ import annotations

from types import ModuleType

from ...errors import SelectionError

__all__ = ["KERNELS", "SMALL_MODEL_BODIES", "kernel_module", "resolve_kernels"]

#: Accepted kernel choices.
KERNELS = ("compiled", "numpy", "auto")
#: ``kernels="auto"`` sweeps models of at most this many bodies with the numpy kernels.
SMALL_MODEL_BODIES = 12


def resolve_kernels(choice: str, bodies: int) -> str:
    """``"compiled"`` or ``"numpy"`` for a model of ``bodies`` bodies.

    >>> resolve_kernels("auto", 5), resolve_kernels("auto", 13), resolve_kernels("numpy", 500)
    ('numpy', 'compiled', 'numpy')
    """
    if choice not in KERNELS:
        raise SelectionError(f"kernels: expected one of {', '.join(KERNELS)}, got {choice!r}")
    if choice == "auto":
        return "numpy" if bodies <= SMALL_MODEL_BODIES else "compiled"
    return choice


def kernel_module(kind: str) -> ModuleType:
    """The module holding ``condense`` and ``count_pivots`` for ``kind`` (a resolved choice)."""
    if kind == "numpy":
        from . import _numpy_kernels
        return _numpy_kernels
    from . import _kernels  # numba loads here, on the first compiled sweep
    return _kernels
