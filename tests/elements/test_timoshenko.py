"""One Timoshenko bending plane against a high-precision transfer matrix and closed forms.

The references (`tests/timoshenko_reference.py`) take exp(A L) in mpmath at 60 digits and
derive D, the clamped–clamped determinant and the counts from it directly: none of the
bounded solutions, the Cauchy series or the segment counts of the code under test.
"""

import mpmath as mp
import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.optimize import brentq

import timoshenko_reference as ref
from mstmm.elements.beam import BeamElement
from mstmm.elements.timoshenko import TimoshenkoPlane
from mstmm.model.beams import BeamSpec

E, G, RHO = 70e9, 26e9, 2700.0
NU = E / (2 * G) - 1
KAPPA = 10 * (1 + NU) / (12 + 11 * NU)      # Cowper's rectangle


def _plane(width, height, length):
    area, inertia = width * height, width * height**3 / 12
    return (E * inertia, KAPPA * G * area, RHO * area, RHO * inertia, length)


SLENDER = _plane(12e-3, 5e-3, 0.08)      # L/h = 16
DEEP = _plane(12e-3, 12e-3, 0.03)        # L/h = 2.5
THIN = _plane(12e-3, 1e-3, 0.3)          # L/h = 300


def _cutoff(args):
    EI, kGA, rhoA, rhoI, L = args
    return kGA / rhoI


def _z_at_size(plane, size):
    """z where max |p| L² = size (a frequency scale that means the same for any beam)."""
    return np.exp(brentq(lambda t: np.log(plane.size(np.array([np.exp(t)]))[0] / size),
                         -60, 80))


def _digits(plane, z):
    """Working digits for the reference: 30 plus three times those of e^{|√p| L}, which
    exp(A L)'s scaling and squaring and then D's Φ_ff Φ_df⁻¹ Φ_dd cancel (measured: twice
    is not always enough)."""
    growth = max(abs(np.sqrt(p[0])) for p in plane.roots(np.array([z]))) * plane.L
    return 30 + int(3 * growth / np.log(10))


@pytest.mark.parametrize("args", [SLENDER, DEEP, THIN], ids=["L/h=16", "L/h=2.5", "L/h=300"])
def test_dynamic_stiffness_against_the_high_precision_transfer_matrix(args):
    plane = TimoshenkoPlane(*args)
    # from 1e-6 of the static regime to far above the shear cutoff
    sizes = [1e-6, 0.01, 0.5, 3.0, 5.0, 30.0, 300.0, 3000.0]
    zs = np.array([_z_at_size(plane, s) for s in sizes] + [0.97 * _cutoff(args),
                                                          _cutoff(args), 2.5 * _cutoff(args)])
    d, delta = plane.matrix(zs), plane.matrix(zs, dynamic_part=True)
    for z, dz, deltaz in zip(zs, d, delta):
        dps = _digits(plane, z)
        expected = ref.dynamic_stiffness(*args, z, dps=dps).real
        expected_delta = ref.dynamic_stiffness(*args, z, dps=dps, minus_static=True).real
        # (the scale is the largest entry; the phases |√p| L, up to 1800 rad here, carry
        # their own rounding ε|√p|L)
        waves = max(abs(np.sqrt(p[0])) for p in plane.roots(np.array([z]))) * plane.L
        tolerance = 1e-15 * (30 + waves)
        assert_allclose(dz, expected, rtol=0, atol=tolerance * np.abs(expected).max())
        # D − K_static to full relative precision, also where it is 1e-6 of K
        assert_allclose(deltaz, expected_delta, rtol=0,
                        atol=tolerance * np.abs(expected_delta).max())
    assert_allclose(plane.matrix(np.zeros(1))[0], plane.static, rtol=0, atol=0)
    static = np.array(ref.dynamic_stiffness_static(*args[:2], args[4]).tolist(), float)
    assert_allclose(plane.static, static, rtol=1e-14, atol=1e-14 * np.abs(static).max())


def test_complex_moduli_are_the_moduli_scaled():
    # D(Ω; E(1 + iη), G(1 + iη)) = (1 + iη) D(Ω²/(1 + iη)): the element's route, against the
    # reference with complex EI and κGA at real Ω²
    EI, kGA, rhoA, rhoI, L = SLENDER
    m = 1 + 0.05j
    plane = TimoshenkoPlane(*SLENDER)
    for size in (0.3, 40.0, 2000.0):
        z = _z_at_size(plane, size)
        got = m * plane.matrix(np.array([z / m]))[0]
        expected = ref.dynamic_stiffness(EI * m, kGA * m, rhoA, rhoI, L, z)
        assert_allclose(got, expected, rtol=0, atol=2e-13 * np.abs(expected).max())


@pytest.mark.parametrize("args", [SLENDER, DEEP], ids=["L/h=16", "L/h=2.5"])
def test_simply_supported_frequencies_are_the_closed_form(args):
    # With w = 0 at both ends and no end moments, D's rotation block is singular exactly at
    # the simply-supported frequencies: for k = nπ/L, (κGA k² − ρA z)(EI k² + κGA − ρI z)
    # = (κGA k)², both branches (bending and the shear spectrum above the cutoff)
    EI, kGA, rhoA, rhoI, L = args
    plane = TimoshenkoPlane(*args)

    def rotation_block(z):
        d = plane.matrix(np.array([z]))[0]
        return np.linalg.det(d[np.ix_([1, 3], [1, 3])]) / np.abs(d).max() ** 2

    for n in (1, 2, 3, 5):
        k = n * np.pi / L
        a, b, c = rhoA * rhoI, -(rhoA * (EI * k**2 + kGA) + rhoI * kGA * k**2), kGA * k**2 * EI * k**2
        for z in np.roots([a, b, c]):
            root = brentq(rotation_block, z * (1 - 1e-7), z * (1 + 1e-7), xtol=1e-300,
                          rtol=1e-15)
            assert abs(root / z - 1) < 1e-12


@pytest.mark.parametrize("args, top", [
    (SLENDER, 0.05),
    pytest.param(DEEP, 1.6, marks=pytest.mark.thorough),     # 12 s each
    pytest.param(THIN, 2e-6, marks=pytest.mark.thorough)], ids=["L/h=16", "L/h=2.5", "L/h=300"])
def test_clamped_count_steps_at_the_reference_roots(args, top):
    # J₀ against the sign changes of the reference Δ(z) = det Φ_df(L) on a grid fine enough
    # to hold at most one root per step (J₀ steps by 0 or 1), across the shear cutoff for
    # the deep beam
    plane = TimoshenkoPlane(*args)
    zs = np.linspace(1.0, top * _cutoff(args), 600)
    sign = np.array([mp.sign(ref.clamped_determinant(*args, z)) for z in zs])
    changes = np.r_[0, np.cumsum(sign[1:] != sign[:-1])]
    count = plane.clamped_count(zs)
    assert set(np.diff(count)) <= {0, 1} and count[-1] >= 4
    assert_array_equal(count, changes)


def test_pole_factor_is_the_clamped_determinant_normalised():
    plane = TimoshenkoPlane(*DEEP)
    zs = np.linspace(1.0, 1.6 * _cutoff(DEEP), 120)
    sign, log = plane.pole_factor(zs)
    reference0 = ref.clamped_determinant(*DEEP, 0.0)
    values = [ref.clamped_determinant(*DEEP, z) / reference0 for z in zs]
    assert_array_equal(sign, [float(mp.sign(v)) for v in values])
    assert_allclose(log, [float(mp.log(abs(v))) for v in values], rtol=0, atol=1e-11)


def test_slender_limit_is_euler_bernoulli():
    # κGA → ∞ and ρI → 0: the Euler–Bernoulli element (its DOFs, signs and scaling), to
    # the order of the shear and rotary parameters: 1e-10 times 12 statically (φ), times
    # (βL)² ≈ 170 and the entries' sensitivity at the top frequency (measured 1.2e-7)
    EI, _, rhoA, _, L = SLENDER
    spec = BeamSpec("b", ("base", "tip"), np.zeros(3), np.array([L, 0, 0]), E=E, G=G,
                    density=RHO, area=rhoA / RHO, Iy=EI / E, Iz=EI / E, J=1e-10,
                    axes=np.eye(3))
    eb = BeamElement(spec)
    plane = TimoshenkoPlane(EI, 1e10 * EI / L**2, rhoA, 1e-10 * rhoA * L**2, L)
    omega = np.array([10.0, 3e3, 3e4, 2e5])
    local = eb.dynamic_stiffness(omega)[:, np.ix_([1, 5, 7, 11], [1, 5, 7, 11])[0],
                                       np.ix_([1, 5, 7, 11], [1, 5, 7, 11])[1]]
    got = plane.matrix(omega**2)
    scale = np.abs(local).max(axis=(1, 2))[:, None, None]
    assert np.all(np.abs(got - local) <= 3e-7 * scale)
