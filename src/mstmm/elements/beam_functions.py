"""Exact dynamic-stiffness functions of a uniform beam, stable at every frequency.

Each entry of the dynamic stiffness of one family (axial/torsion, or one Euler–Bernoulli
bending plane) is a ratio N(β)/Δ(β) of combinations of cos, sin, cosh and sinh of the
frequency parameter β.  Two regimes:

* β ≥ `SWITCH` (3): numerator and denominator are divided by cosh β (bending), so every
  term is bounded (tanh, sech, cos, sin): no overflow at any frequency;
* β < `SWITCH`: the exact Taylor series of N and Δ, with coefficients computed once in
  rational arithmetic, so that the leading terms that cancel analytically (1 − cos β
  cosh β ≈ β⁴/6; the difference to the static stiffness, O(β⁴)) cancel exactly.  The
  low-frequency entries and D(Ω) − K_static keep full relative precision down to Ω = 0.

The families are written in dimensionless form (displacements over L, forces times L):
the caller scales them (`mstmm.elements.beam`).
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import factorial

import numpy as np

__all__ = ["AXIAL", "BENDING", "SWITCH", "bending_clamped_count", "axial_clamped_count",
           "evaluate", "pole_factor"]

#: β below which the series is used.
SWITCH = 3.0
_DEGREE = 72

#: Static dimensionless stiffness of a bending plane (w/L, θ = w') per (row, column).
_BENDING_STATIC = {(0, 0): 12, (0, 1): 6, (0, 2): -12, (0, 3): 6, (1, 1): 4, (1, 2): -6,
                   (1, 3): 2}
#: The same entries as terms {(power of β, basis): coefficient} over Δ = 1 − cos β cosh β.
_BENDING_TERMS = {(0, 0): {(3, "A"): 1}, (0, 1): {(2, "B"): 1}, (0, 2): {(3, "P"): -1},
                  (0, 3): {(2, "E"): 1}, (1, 1): {(1, "G"): 1}, (1, 2): {(2, "E"): -1},
                  (1, 3): {(1, "H"): 1}}
#: Axial (and torsion): β cot β and −β csc β over Δ = sin β.
_AXIAL_STATIC = {(0, 0): 1, (0, 1): -1}
_AXIAL_TERMS = {(0, 0): {(1, "c"): 1}, (0, 1): {(1, "1"): -1}}


def _trig(kind: str) -> list[Fraction]:
    """Exact Taylor coefficients of cos, sin, cosh, sinh up to `_DEGREE`."""
    out = [Fraction(0)] * (_DEGREE + 1)
    for n in range(_DEGREE + 1):
        even = n % 2 == 0
        if kind in ("cos", "cosh") and even:
            out[n] = Fraction((-1) ** (n // 2) if kind == "cos" else 1, factorial(n))
        elif kind in ("sin", "sinh") and not even:
            out[n] = Fraction((-1) ** ((n - 1) // 2) if kind == "sin" else 1, factorial(n))
    return out


def _mul(a: list[Fraction], b: list[Fraction]) -> list[Fraction]:
    out = [Fraction(0)] * (_DEGREE + 1)
    for i, x in enumerate(a):
        if x:
            for j in range(_DEGREE + 1 - i):
                if b[j]:
                    out[i + j] += x * b[j]
    return out


def _add(*terms: tuple[int, list[Fraction]]) -> list[Fraction]:
    out = [Fraction(0)] * (_DEGREE + 1)
    for sign, series in terms:
        for i, x in enumerate(series):
            out[i] += sign * x
    return out


@lru_cache(maxsize=None)
def _basis_series(name: str) -> tuple[Fraction, ...]:
    c, s, ch, sh = _trig("cos"), _trig("sin"), _trig("cosh"), _trig("sinh")
    one = [Fraction(1)] + [Fraction(0)] * _DEGREE
    table = {
        "A": lambda: _add((1, _mul(c, sh)), (1, _mul(s, ch))),
        "B": lambda: _mul(s, sh),
        "P": lambda: _add((1, s), (1, sh)),
        "E": lambda: _add((1, ch), (-1, c)),
        "G": lambda: _add((1, _mul(s, ch)), (-1, _mul(c, sh))),
        "H": lambda: _add((1, sh), (-1, s)),
        "F": lambda: _add((1, one), (-1, _mul(c, ch))),
        "c": lambda: c, "s": lambda: s, "1": lambda: one,
    }
    return tuple(table[name]())


def _basis_closed(name: str, beta: np.ndarray) -> np.ndarray:
    """Bending bases divided by cosh β (bounded); axial bases as they are."""
    if name in ("c", "s", "1"):
        return {"c": np.cos(beta), "s": np.sin(beta), "1": np.ones_like(beta)}[name]
    e2 = np.exp(-2 * beta)
    t = (1 - e2) / (1 + e2)                       # tanh β
    h = 2 * np.exp(-beta) / (1 + e2)              # sech β
    c, s = np.cos(beta), np.sin(beta)
    return {"A": c * t + s, "B": s * t, "P": s * h + t, "E": 1 - c * h, "G": s - c * t,
            "H": t - s * h, "F": h - c}[name]


class _Family:
    """The denominator and static values of one family."""

    def __init__(self, denominator: str, static: dict, terms: dict) -> None:
        self.denominator = denominator
        self.static = static
        self.terms = terms


BENDING = _Family("F", _BENDING_STATIC, _BENDING_TERMS)
AXIAL = _Family("s", _AXIAL_STATIC, _AXIAL_TERMS)


@lru_cache(maxsize=None)
def _series(family_key: str, entry: tuple[int, int], dynamic_part: bool
            ) -> tuple[int, "_Polynomial", int, "_Polynomial"]:
    """(order, coefficients) of the numerator and of the denominator, leading zeros cut."""
    family = BENDING if family_key == "F" else AXIAL
    numerator = [Fraction(0)] * (_DEGREE + 1)
    for (power, basis), coeff in family.terms[entry].items():
        series = _basis_series(basis)
        for i in range(_DEGREE + 1 - power):
            numerator[i + power] += coeff * series[i]
    denominator = list(_basis_series(family.denominator))
    if dynamic_part:  # N − K_static Δ: the part that vanishes at Ω = 0
        static = family.static[entry]
        numerator = [n - static * d for n, d in zip(numerator, denominator)]

    n_order, n_coeff = _trimmed(numerator)
    d_order, d_coeff = _trimmed(denominator)
    return n_order, n_coeff, d_order, d_coeff


class _Polynomial:
    """Σ c_j (β^s)^j: a series whose nonzero terms are s apart (bending entries are
    functions of β⁴, axial ones of β²), so Horner's rule runs over the nonzero terms only."""

    def __init__(self, coefficients: list[Fraction]) -> None:
        powers = [i for i, x in enumerate(coefficients) if x != 0] or [0]
        self.stride = int(np.gcd.reduce(powers)) or 1
        kept = coefficients[:powers[-1] + 1:self.stride]
        self.coefficients = np.array([float(x) for x in kept][::-1])

    def __call__(self, b: np.ndarray) -> np.ndarray:
        return np.polyval(self.coefficients, b ** self.stride if self.stride > 1 else b)


def _trimmed(series: list[Fraction]) -> tuple[int, _Polynomial]:
    """The order of the first nonzero term, and the series divided by that power."""
    order = next((i for i, x in enumerate(series) if x != 0), len(series))
    return order, _Polynomial(series[order:])


def evaluate(family: _Family, entry: tuple[int, int], beta: np.ndarray,
             dynamic_part: bool = False) -> np.ndarray:
    """One dimensionless entry at every β (array); ``dynamic_part``: minus its static value.

    β may be complex (a loss factor) with Re β > 0: the series and the scaled forms hold
    as they are (the bending entries are functions of β⁴, any root gives them).
    """
    beta = np.asarray(beta)
    beta = beta.astype(complex if np.iscomplexobj(beta) else float)
    out = np.empty_like(beta)
    small = np.abs(beta) < SWITCH
    if small.any():
        b = beta[small]
        n_order, n_coeff, d_order, d_coeff = _series(family.denominator, entry, dynamic_part)
        out[small] = b ** (n_order - d_order) * n_coeff(b) / d_coeff(b)
    large = ~small
    if large.any():
        b = beta[large]
        value = sum(coeff * b**power * _basis_closed(basis, b)
                    for (power, basis), coeff in family.terms[entry].items())
        value = value / _basis_closed(family.denominator, b)
        if dynamic_part:
            value = value - family.static[entry]
        out[large] = value
    return out


def pole_factor(family: _Family, beta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sign and log| Δ(β)/β^k | (k = 4 bending, 1 axial): entire, 1/6 or 1 at β = 0, zero
    exactly at the clamped–clamped frequencies, where D(Ω) has its poles."""
    beta = np.asarray(beta, dtype=float)
    sign, log = np.empty_like(beta), np.empty_like(beta)
    small = beta < SWITCH
    order = 4 if family is BENDING else 1
    if small.any():
        b = beta[small]
        _, _, d_order, d_coeff = _series(family.denominator, (0, 0), False)
        value = d_coeff(b) * b ** (d_order - order)
        sign[small], log[small] = np.sign(value), np.log(np.abs(value))
    large = ~small
    if large.any():
        b = beta[large]
        scaled = _basis_closed(family.denominator, b)
        # bending: Δ = cosh β · (sech β − cos β), log cosh β = β + log((1 + e^{−2β})/2)
        log_scale = (b + np.log1p(np.exp(-2 * b)) - np.log(2.0)) if family is BENDING else 0.0
        with np.errstate(divide="ignore"):
            log[large] = log_scale + np.log(np.abs(scaled)) - order * np.log(b)
        sign[large] = np.sign(scaled)
    return sign, log


def axial_clamped_count(beta: np.ndarray) -> np.ndarray:
    """Clamped–clamped axial (or torsion) frequencies below β: roots nπ < β."""
    return np.floor(np.asarray(beta, dtype=float) / np.pi).astype(int) - (
        np.mod(beta, np.pi) == 0) * (np.asarray(beta) > 0)


def bending_clamped_count(beta: np.ndarray) -> np.ndarray:
    """Clamped–clamped bending frequencies below β (roots of cos β cosh β = 1, β > 0).

    The Wittrick–Williams closed form j − (1 − (−1)^j sgn Δ)/2, j = ⌊β/π⌋, with the sign
    of Δ = 1 − cos β cosh β taken from its scaled form.
    """
    beta = np.asarray(beta, dtype=float)
    j = np.floor(beta / np.pi).astype(int)
    sign, _ = pole_factor(BENDING, beta)
    return j - ((1 - (-1) ** j * sign) / 2).astype(int)
