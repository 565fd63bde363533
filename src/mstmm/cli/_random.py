"""What ``random`` and ``attitude --psd`` share: the input spectra and their correlation, and
the vibration-reduction index verdict, formed only where the user asks for it."""

from __future__ import annotations

import math

from ..analyses.selection import names_rotation
from ..errors import SelectionError
from ._options import parse_limit
from ._output import say

__all__ = ["DEFAULT_BAND_START_HZ", "DEFAULT_MIN_DROP", "cross_spectra", "index_verdicts",
           "input_spectra", "print_verdicts", "verdicts_json"]

#: The band start and PSD fall of the index when --limit is given without them (the paper's).
DEFAULT_BAND_START_HZ = 200.0
DEFAULT_MIN_DROP = 6.0


def input_spectra(psd: list[str], excite: list[str]) -> dict:
    """{base DOF: RandomSpectrum} from the --psd and --excite options, in order."""
    from ..environments import spectrum_from
    if len(psd) != len(excite):
        raise SelectionError(f"give one --excite per --psd, in order (got {len(excite)} "
                             f"--excite and {len(psd)} --psd)")
    repeated = sorted({e for e in excite if excite.count(e) > 1})
    if repeated:
        raise SelectionError(f"--excite {repeated[0]} is given twice; give each base DOF once "
                             "(with one --psd)")
    return {e: spectrum_from(p) for e, p in zip(excite, psd)}


def cross_spectra(texts: list[str], inputs: dict) -> dict | None:
    """{(a, b): G_ab} from --cross-psd 'A,B=FILE' options (see `environments.cross_spectrum`)."""
    from ..environments.cross_spectrum import Coherence, cross_spectrum
    out = {}
    for text in texts:
        pair, _, path = text.partition("=")
        names = [n.strip() for n in pair.split(",")]
        if not path or len(names) != 2 or names[0] == names[1]:
            raise SelectionError(f"--cross-psd {text!r}: write 'base.y,base.z=FILE'")
        missing = [n for n in names if n not in inputs]
        if missing:
            raise SelectionError(f"--cross-psd {text!r}: {missing[0]} has no --psd; give each "
                                 "correlated input its own --excite and --psd")
        key = tuple(names)
        if key in out or key[::-1] in out:
            raise SelectionError(f"--cross-psd {text!r}: that pair is given twice")
        out[key] = cross_spectrum(inputs[names[0]], inputs[names[1]], Coherence.read(path))
    return out or None


def cross_psd_paths(texts: list[str]) -> list[str]:
    """The FILE of each --cross-psd 'A,B=FILE' (inputs that no output may overwrite)."""
    return [t.partition("=")[2] for t in texts if t.partition("=")[2]]


def check_index_options(limit: str | None, band_start: float | None,
                        min_drop: float | None, quantity: str) -> bool:
    """Whether an index verdict is asked for (any of --limit, --band-start, --min-drop),
    after refusing values that would give a verdict without meaning."""
    if band_start is not None and not (0 < band_start < math.inf):
        raise SelectionError(f"--band-start {band_start!r}: give the start of the band where "
                             "the output PSD must fall as a finite frequency > 0 Hz, e.g. 200")
    if min_drop is not None and not math.isfinite(min_drop):
        raise SelectionError(f"--min-drop {min_drop!r}: give the required fall of the output "
                             "PSD as a finite number of dB/octave, e.g. 6")
    if limit is not None and quantity == "force":
        raise SelectionError("--limit is not available with --quantity force; judge "
                             "deflections with --quantity displacement --limit '1 mm'")
    return limit is not None or band_start is not None or min_drop is not None


def index_verdicts(result, limit: str | None, band_start: float | None,
                   min_drop: float | None) -> dict:
    """{response: IndexVerdict}: the RMS judged against --limit only when it is given, the
    PSD fall (--min-drop, default 6 dB/oct above --band-start, default 200 Hz) with it."""
    out = {}
    for i, name in enumerate(result.responses):
        value = (parse_limit(limit, result.quantity, names_rotation(name), name)
                 if limit is not None else None)
        out[name] = result.check(value, DEFAULT_BAND_START_HZ if band_start is None
                                 else band_start,
                                 DEFAULT_MIN_DROP if min_drop is None else min_drop, response=i)
    return out


def verdicts_json(verdicts: dict) -> dict:
    """The JSON keys ``index`` (per response, the first also at top level) and ``passed``."""
    index = {name: v.to_dict() for name, v in verdicts.items()}
    if verdicts:
        index.update(next(iter(verdicts.values())).to_dict())
    states = [v.passed for v in verdicts.values()]
    passed = (None if not states or None in states and False not in states
              else all(states))
    return {"index": index, "passed": passed}


def print_verdicts(verdicts: dict) -> None:
    for verdict in verdicts.values():
        say(str(verdict), style={True: "green", False: "red"}.get(verdict.passed, "yellow"))
    if not verdicts:
        say("no index verdict (none asked for): give --limit with a unit matching the "
            "quantity to judge the RMS, e.g. --limit '2 g' (the paper's criterion) or "
            "--limit '1 mm' for displacement, with the PSD fall --min-drop (default "
            f"{DEFAULT_MIN_DROP:g} dB/oct) above --band-start (default "
            f"{DEFAULT_BAND_START_HZ:g} Hz)")
