"""Benchmark: reading quantity strings with mstmm.units.to_si against pint's own parser.

    python benchmarks/unit_parsing.py

to_si tokenises the string itself and hands pint only the unit expression (cached), which is
also what makes it safe against "10**10**10 kg".  The reference is what mstmm did before:
``pint.UnitRegistry().Quantity(text).to_base_units()``.  Both are timed in this run on the
strings of the bundled example; the ratio divides the two times.  Not a test: CI never runs it.
"""

from __future__ import annotations

import re
import statistics
import time

import mstmm
from mstmm.units import to_si, unit_registry

_DIMENSION = {"kg": "mass", "mm": "length", "kg*cm^2": "inertia", "N/m": "stiffness",
              "N*m/rad": "rotational_stiffness", "N*s/m": "damping",
              "N*m*s/rad": "rotational_damping"}


def main() -> None:
    text = mstmm.example_path().read_text()
    strings = re.findall(r'"(-?[0-9.e+-]+ [A-Za-z*/^0-9]+)"', text)
    pairs = [(s, _DIMENSION[s.split(" ", 1)[1]]) for s in strings]
    ureg = unit_registry()

    def ours():
        for s, d in pairs:
            to_si(s, d)

    def pint_quantity():
        for s, _ in pairs:
            _ = ureg.Quantity(s).to_base_units().magnitude

    ours(), pint_quantity()  # warm both caches
    times = {}
    for name, func in (("to_si", ours), ("pint Quantity", pint_quantity)):
        runs = []
        for _ in range(5):
            start = time.perf_counter()
            func()
            runs.append(time.perf_counter() - start)
        times[name] = statistics.median(runs)
    n = len(pairs)
    for name, t in times.items():
        print(f"{name:14s} {t / n * 1e6:8.1f} us per string ({n} strings, median of 5)")
    print(f"pint / to_si time ratio: {times['pint Quantity'] / times['to_si']:.1f}")


if __name__ == "__main__":
    main()
