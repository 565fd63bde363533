"""The exact beam dynamic stiffness against independent FE models and closed forms."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from mpmath import mp, mpf
from scipy.optimize import brentq

from beam_fe import beam_model, condensed, element_matrices, extrapolated, rigid_map
from mstmm.elements.beam import BeamElement
from mstmm.elements import beam_functions as bf
from mstmm.model.beams import BeamSpec

# An aluminium bar with unequal bending stiffnesses, skew in space.
PROPS = dict(E=70e9, G=26e9, density=2700.0, area=6e-5, Iy=4.5e-11, Iz=7.2e-10, J=1.6e-10)
START = np.array([0.01, -0.02, 0.03])
END = START + np.array([0.12, 0.05, -0.04])


def _axes():
    x = (END - START) / np.linalg.norm(END - START)
    y = np.cross([0.3, 0.2, 1.0], x)
    y /= np.linalg.norm(y)
    return np.array([x, y, np.cross(x, y)])


SPEC = BeamSpec("b", ("p", "q"), START, END, axes=_axes(), **PROPS)
FE_ARGS = (START, END, _axes(), PROPS["E"], PROPS["G"], PROPS["density"], PROPS["area"],
           PROPS["Iy"], PROPS["Iz"], PROPS["J"])


def test_static_limit_is_the_frame_stiffness_written_out():
    # One FE element's stiffness is exact statically (cubic Hermite = static solution).
    k, _ = beam_model(*FE_ARGS[:3], 1, *FE_ARGS[3:])
    d = BeamElement(SPEC).dynamic_stiffness(np.array([0.0, 1e-9]))
    assert_allclose(d[0], k, rtol=0, atol=1e-13 * np.abs(k).max())
    assert_allclose(d[1], k, rtol=0, atol=1e-13 * np.abs(k).max())


@pytest.mark.parametrize("hz, meshes", [(40.0, (24, 48, 96)), (700.0, (24, 48, 96)),
                                        (3100.0, (24, 48, 96)), (9000.0, (48, 96, 192))])
def test_dynamic_stiffness_matches_a_converged_fe_model(hz, meshes):
    omega = 2 * np.pi * hz
    # FE in the local axes (better conditioned), turned to global axes here
    length, local = np.linalg.norm(END - START), np.kron(np.eye(4), SPEC.axes)
    reference = extrapolated([
        local.T @ condensed(*beam_model([0, 0, 0], [length, 0, 0], np.eye(3), n,
                                        *FE_ARGS[3:]), omega) @ local for n in meshes])
    d = BeamElement(SPEC).dynamic_stiffness(np.array([omega]))[0]
    # The extrapolated FE error is O(h^6); finer meshes do not help: the FE condensation
    # loses digits to its conditioning (≈ n⁴), 1e-8 to 3e-7 of the largest entry at 384
    # elements.  Measured with these meshes: 1e-11 to 3e-9.
    assert_allclose(d, reference, rtol=0, atol=5e-9 * np.abs(reference).max())
    assert_allclose(d, d.T, rtol=0, atol=1e-15 * np.abs(d).max())


def test_low_frequency_expansion_is_the_consistent_mass():
    # D(Ω) = K − Ω² M_consistent + O(Ω⁴) for Hermite/linear shape functions (they are
    # the static deflection shapes), so ΔD/(−Ω²) → M with relative error O(β⁴).
    _, m = beam_model(*FE_ARGS[:3], 1, *FE_ARGS[3:])
    element = BeamElement(SPEC)
    for omega in (1e-3, 1e-2, 0.1):  # β⁴ ≤ 2e-7 in the weak plane at 0.1 rad/s
        dd = element.dynamic_part(np.array([omega]))[0]
        assert_allclose(dd / (-omega**2), m, rtol=0, atol=1e-9 * np.abs(m).max())


def test_rigid_forces_are_d_times_the_rigid_motion():
    element = BeamElement(SPEC)
    omega = np.array([1e-4, 2.0, 500.0, 4000.0, 2e4])
    for end in (0, 1):
        points = (START, END)
        rigid = np.vstack([rigid_map(points[0] - points[end]),
                           rigid_map(points[1] - points[end])])
        r = element.rigid_forces(omega, end)
        direct = element.dynamic_stiffness(omega) @ rigid
        # at high frequency no cancellation: the product itself is accurate
        assert_allclose(r[2:], direct[2:], rtol=0, atol=1e-9 * np.abs(direct[2:]).max())
        # at low frequency: −Ω² M_consistent times the rigid motion, which the product
        # D @ rigid cannot resolve (it cancels to rounding)
        _, m = beam_model(*FE_ARGS[:3], 1, *FE_ARGS[3:])
        assert_allclose(r[0] / (-omega[0]**2), m @ rigid, rtol=0, atol=1e-10 * np.abs(m).max())


def test_no_overflow_at_very_high_frequency():
    d = BeamElement(SPEC).dynamic_stiffness(2 * np.pi * np.array([1e6, 1e8]))
    assert np.isfinite(d).all()
    # the torsional and axial entries stay the closed forms (E A/L) β cot β
    beta = 2 * np.pi * 1e6 * SPEC.length * np.sqrt(PROPS["density"] / PROPS["E"])
    local = SPEC.axes
    t = np.kron(np.eye(4), local)
    dl = t @ d[0] @ t.T
    ea = PROPS["E"] * PROPS["area"] / SPEC.length
    assert_allclose(dl[0, 0], ea * beta / np.tan(beta), rtol=1e-9)
    assert_allclose(dl[0, 6], -ea * beta / np.sin(beta), rtol=1e-9)


def _sign_changes(f, grid):
    values = f(grid)
    return np.cumsum(np.r_[0, (np.sign(values[1:]) != np.sign(values[:-1]))])


def test_clamped_counts_match_the_frequency_equations():
    grid = np.linspace(0.05, 60.0, 600_001)  # (below, cos β − sech β is rounding noise)
    # cos β cosh β = 1  <=>  cos β − sech β = 0 (bounded), counted by sign changes
    counted = _sign_changes(lambda b: np.cos(b) - 1 / np.cosh(b), grid)
    sample = np.linspace(0.1, 59.0, 397)
    idx = np.searchsorted(grid, sample)
    assert_allclose(bf.bending_clamped_count(sample), counted[idx])
    assert_allclose(bf.axial_clamped_count(sample), np.floor(sample / np.pi))
    # the first roots
    for k, guess in enumerate((4.7300407449, 7.8532046241), start=1):
        root = brentq(lambda b: np.cos(b) - 1 / np.cosh(b), guess - 0.1, guess + 0.1,
                      xtol=1e-15)
        assert bf.bending_clamped_count(np.array([root - 1e-9]))[0] == k - 1
        assert bf.bending_clamped_count(np.array([root + 1e-9]))[0] == k


def _reference_entry(family, entry, beta, dynamic_part):
    """The entry from its unscaled closed form in 120-digit arithmetic (mpmath)."""
    mp.dps = 120  # β = 1e-6: Δ ≈ β⁴/6 and D − K ≈ β⁴ cancel 48 digits
    b = mpf(beta)
    c, s, ch, sh = mp.cos(b), mp.sin(b), mp.cosh(b), mp.sinh(b)
    basis = {"A": c * sh + s * ch, "B": s * sh, "P": s + sh, "E": ch - c,
             "G": s * ch - c * sh, "H": sh - s, "F": 1 - c * ch, "c": c, "s": s, "1": mpf(1)}
    value = sum(coeff * b**power * basis[name]
                for (power, name), coeff in family.terms[entry].items())
    value /= basis[family.denominator]
    return float(value - family.static[entry] if dynamic_part else value)


@pytest.mark.parametrize("beta", [1e-6, 1e-3, 0.3, 1.0, 2.0, 2.999, 3.001, 5.0, 20.0,
                                  100.0, 700.0])
def test_entries_match_high_precision_closed_forms(beta):
    # both regimes (series below SWITCH, scaled closed forms above) and both parts
    for family in (bf.BENDING, bf.AXIAL):
        for entry in family.static:
            for part in (False, True):
                got = bf.evaluate(family, entry, np.array([beta]), part)[0]
                assert_allclose(got, _reference_entry(family, entry, beta, part), rtol=1e-13)


def test_element_matrices_helper_is_symmetric():
    k, m = element_matrices(0.1, *FE_ARGS[3:])
    assert_allclose(k, k.T)
    assert_allclose(m, m.T)


@pytest.mark.parametrize("hz", [0.5, 700.0, 3100.0])
def test_loss_factor_is_a_complex_modulus(hz):
    # FE with K (1 + iη): the same moduli; undamped solves ignore η
    eta = 0.03
    spec = BeamSpec("b", ("p", "q"), START, END, axes=_axes(), loss_factor=eta, **PROPS)
    omega = 2 * np.pi * hz
    length, local = np.linalg.norm(END - START), np.kron(np.eye(4), SPEC.axes)

    def fe(n):
        k, m = beam_model([0, 0, 0], [length, 0, 0], np.eye(3), n, *FE_ARGS[3:])
        return local.T @ condensed(k * (1 + 1j * eta), m, omega) @ local
    reference = extrapolated([fe(n) for n in (24, 48, 96)])
    element = BeamElement(spec)
    d = element.dynamic_stiffness(np.array([omega]), damped=True)[0]
    assert_allclose(d, reference, rtol=0, atol=5e-9 * np.abs(reference).max())
    assert_allclose(element.dynamic_stiffness(np.array([omega]))[0],
                    BeamElement(SPEC).dynamic_stiffness(np.array([omega]))[0], rtol=1e-15)
    # the rigid motions' forces stay the product D @ rigid (from ΔD alone, complex too)
    rigid = np.vstack([np.eye(6), rigid_map(END - START)])
    r = element.rigid_forces(np.array([omega]), 0, damped=True)[0]
    assert_allclose(r, d @ rigid, rtol=0, atol=1e-9 * np.abs(d @ rigid).max() + 1e-9 * (
        0 if hz > 1 else np.abs(d).max()))


def test_the_kept_evaluation_gives_d_as_evaluated_and_is_not_pickled():
    """D from the kept ΔD (K_static (1 + iη) + ΔD) equals D evaluated directly, and a
    pickled element (a study worker's copy) does not carry the kept arrays."""
    import pickle

    omega = np.geomspace(1.0, 1e5, 200)
    for loss in (0.0, 0.02):
        beam = BeamElement(BeamSpec("b", ("p", "q"), START, END, axes=_axes(),
                                    loss_factor=loss, **PROPS))
        kept = beam._local(omega, True, damped=True)
        direct = beam._evaluate(omega, True, dynamic_part=False)
        d = beam._local(omega, False, damped=True)
        scale = np.abs(direct).max(axis=(1, 2), keepdims=True)
        assert np.max(np.abs(d - direct) / scale) < 1e-14      # measured 1e-15: rounding
        assert beam._local(omega, True, damped=True) is kept     # one evaluation kept
        assert pickle.loads(pickle.dumps(beam))._last is None
