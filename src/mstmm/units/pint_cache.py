"""pint behind one door, with its answers kept on disk.

Building pint's registry costs about 0.4 s per process, more than the rest of
``mstmm modes`` on a small model, so each unit expression's answer (SI factor,
dimensionality, power of radian) is kept in a small JSON file.  The file's name
is a key of everything an answer depends on: pint's version, the hash of pint's
default definitions file, and the hash of this module's own source (the
conversion code).  ``MSTMM_UNIT_CACHE`` moves it (a file path) or turns it off
(``off``, ``0`` or the empty string); by default it lives in the user's cache
directory (platformdirs).  A cache that cannot be read or written is ignored:
it is an optimisation only.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, cast

from .constants import DIMENSIONS

if TYPE_CHECKING:
    import pint

__all__ = ["CACHE_ENV", "cache_path", "target_dimensionality", "unit_answer", "unit_registry"]

#: Environment variable that moves (a path) or disables (``off``) the unit cache.
CACHE_ENV = "MSTMM_UNIT_CACHE"
_OFF = ("", "0", "off", "false", "no")

@lru_cache(maxsize=1)
def unit_registry() -> pint.UnitRegistry:
    """Return the shared pint registry (pint's own definitions: ``g`` is the gram there)."""
    import pint  # imported here: a command that reads no units (``--help``) never pays for it
    return pint.UnitRegistry()


@lru_cache(maxsize=4096)
def unit_answer(expression: str) -> tuple[float, str, float]:
    """SI factor, dimensionality string and power of radian of a unit expression (pint sees
    the units only).

    Answers are also kept on disk (see the module note and :func:`cache_path`).
    """
    cache = _disk_cache()
    if expression in cache:
        factor, dimensionality, radians = cache[expression]
        return float(factor), str(dimensionality), float(radians)
    answer = _unit_from_pint(expression)
    cache[expression] = list(answer)
    _save_disk_cache(cache)
    return answer


def cache_path() -> Path | None:
    """Where the unit cache lives, or None when ``MSTMM_UNIT_CACHE`` turns it off."""
    chosen = os.environ.get(CACHE_ENV)
    if chosen is not None:
        return None if chosen.strip().lower() in _OFF else Path(chosen).expanduser()
    import platformdirs
    return Path(platformdirs.user_cache_dir("mstmm")) / f"units-{_cache_key()}.json"


@lru_cache(maxsize=1)
def _cache_key() -> str:
    """pint's version, its definitions and this module's code, in one short hash."""
    import importlib.metadata
    import importlib.util
    digest = hashlib.sha256(importlib.metadata.version("pint").encode())
    spec = importlib.util.find_spec("pint")
    if spec and spec.origin:
        definitions = Path(spec.origin).parent / "default_en.txt"
        if definitions.is_file():
            digest.update(definitions.read_bytes())
    digest.update(Path(__file__).read_bytes())
    return digest.hexdigest()[:16]


@lru_cache(maxsize=1)
def _disk_cache() -> dict:
    path = cache_path()
    if path is None:
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return {k: v for k, v in data.items()
                if isinstance(v, list) and len(v) == 3 and isinstance(v[1], str)}
    except (OSError, ValueError, AttributeError):
        return {}


def _save_disk_cache(cache: dict) -> None:
    import tempfile
    path = cache_path()
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            json.dump(cache, handle)
        os.replace(tmp, path)
    except OSError:  # a read-only home: the cache is an optimisation only
        pass


def _unit_from_pint(expression: str) -> tuple[float, str, float]:
    import pint
    try:
        return _pint_unit(expression)
    except pint.PintError as exc:  # pint's own errors, as the ValueError the caller reports
        raise ValueError(str(exc)) from None


def _pint_unit(expression: str) -> tuple[float, str, float]:
    ureg = unit_registry()
    unit = ureg.parse_units(expression)
    base = ureg.Quantity(1.0, unit).to_base_units()
    # pint types a unit's exponent as any number; those of a parsed unit are real.
    radians = float(cast(float, dict(base.unit_items()).get("radian", 0)))
    return float(base.magnitude), str(base.dimensionality), radians


@lru_cache(maxsize=64)
def target_dimensionality(dimension: str) -> str:
    """pint's dimensionality string of a ``DIMENSIONS`` entry (kept in the disk cache too)."""
    key = f"dimension:{DIMENSIONS[dimension][0]}"
    cache = _disk_cache()
    if key not in cache:
        cache[key] = [1.0, str(unit_registry().get_dimensionality(DIMENSIONS[dimension][0])),
                      0.0]
        _save_disk_cache(cache)
    return cache[key][1]
