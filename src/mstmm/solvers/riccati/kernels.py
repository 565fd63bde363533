"""Which kernels a sweep runs: the compiled ones (numba), or their numpy twins for small
models in a short process.

By default every sweep is compiled.  A one-command process on a model of a
few bodies spends most of its time importing numba and loading its first
compiled function (about 0.95 s on a 2-core machine, measured by
``benchmarks/startup.py``), so the CLI's single-analysis commands call
:func:`use_numpy_kernels` first: models with at most that many bodies then
sweep with `._numpy_kernels`, and numba is never imported.  The choice
depends on the model's size only, so one model always gets the same
arithmetic within a process.
"""

from __future__ import annotations

from types import ModuleType

__all__ = ["kernels_for", "numpy_kernels_for", "use_numpy_kernels"]

_NUMPY_UP_TO_BODIES = 0


def use_numpy_kernels(up_to_bodies: int) -> None:
    """Sweep models of at most ``up_to_bodies`` bodies with the numpy kernels (0: never)."""
    global _NUMPY_UP_TO_BODIES
    _NUMPY_UP_TO_BODIES = int(up_to_bodies)


def numpy_kernels_for(bodies: int) -> bool:
    """Whether a model (or tree) of ``bodies`` bodies sweeps with the numpy kernels."""
    return bodies <= _NUMPY_UP_TO_BODIES


def kernels_for(bodies: int) -> ModuleType:
    """The module holding ``condense`` and ``count_pivots`` for a tree of ``bodies``."""
    if numpy_kernels_for(bodies):
        from . import _numpy_kernels
        return _numpy_kernels
    from . import _kernels  # numba loads here, on the first compiled sweep
    return _kernels
