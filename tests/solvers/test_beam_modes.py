"""Beams in the Riccati sweep: natural frequencies and mode counts against closed forms.

Every family of a uniform beam has a classical frequency equation; the roots here come
from scipy's brentq on those equations (written out below, in scaled form where cosh
grows), never from mstmm.  The modes are found by the package's own search, whose
brackets rest on the Wittrick–Williams count (the pivots plus each beam's J₀); the
counts are compared at frequencies between the closed-form roots.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

from mstmm.analyses.modal.search import find_natural_frequencies
from mstmm.model import Body
from mstmm.model.beams import BeamSpec
from mstmm.model.schema import parse_model
from mstmm.model.spec import ModelSpec
from mstmm.solvers.riccati.solver import RiccatiSolver

E, G, RHO, AREA, IY, IZ, J = 70e9, 26e9, 2700.0, 6e-5, 4.5e-11, 7.2e-10, 1.6e-10
IP = IY + IZ
LENGTH = 0.35
DIRECTION = np.array([0.6, -0.48, 0.64])  # unit vector
START = np.array([0.02, 0.01, -0.03])


def _axes(direction):
    x = direction / np.linalg.norm(direction)
    y = np.cross([0.2, 1.0, 0.1], x)
    y /= np.linalg.norm(y)
    return np.array([x, y, np.cross(x, y)])


AXES = _axes(DIRECTION)


def _beam(name, connects, start, end, free=(False, False)):
    return BeamSpec(name, connects, np.asarray(start), np.asarray(end), E=E, G=G,
                    density=RHO, area=AREA, Iy=IY, Iz=IZ, J=J, axes=AXES, free=free)


def _node(name, point):
    return Body(name, 0.0, point, np.zeros((3, 3)))


def _bending_omega(beta, inertia, length=LENGTH):
    return beta**2 / length**2 * np.sqrt(E * inertia / (RHO * AREA))


def _axial_omega(beta, length=LENGTH):
    return beta / length * np.sqrt(E / RHO)


def _torsion_omega(beta, length=LENGTH):
    return beta / length * np.sqrt(G * J / (RHO * IP))


def _roots(f, upper, step=0.01):
    """Every root of f in (0, upper) by a scan for sign changes, refined by brentq."""
    grid = np.arange(step, upper, step)
    values = np.array([f(b) for b in grid])
    change = np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))
    return np.array([brentq(f, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15) for i in change
                     if abs(values[i]) < 1e3 and abs(values[i + 1]) < 1e3])  # not poles


def _beta_limits(omega_max, length=LENGTH):
    """Largest β of each family below omega_max: bending (Iy, Iz), axial, torsion."""
    bend = [np.sqrt(omega_max * length**2 / np.sqrt(E * i / (RHO * AREA))) for i in (IY, IZ)]
    return (*bend, omega_max * length / np.sqrt(E / RHO),
            omega_max * length / np.sqrt(G * J / (RHO * IP)))


def _all_families(bending, axial, torsion, omega_max, length=LENGTH):
    """Every closed-form frequency below omega_max from the families' equations
    (functions of β, roots found by `_roots`)."""
    by, bz, ba, bt = _beta_limits(omega_max, length)
    return np.r_[_bending_omega(_roots(bending, by + 1), IY, length),
                 _bending_omega(_roots(bending, bz + 1), IZ, length),
                 _axial_omega(_roots(axial, ba + 1), length),
                 _torsion_omega(_roots(torsion, bt + 1), length)]


#: Above this β of a bending plane a system frequency can lie within 2 sech β ≈ 2e-7 of
#: a member's clamped–clamped frequency (a pole of D): the regular part of D there is a
#: difference of entries of size 1/Δ, which costs digits.  Measured on the cantilever up
#: to β = 83: at most 1.5e-9 relative (1e-11 or better below β = 16).
NEAR_POLE_BETA = 16.0


def _check(solver, expected, omega_max):
    found = find_natural_frequencies(solver, omega_max)
    expected = np.sort(expected[expected < omega_max])
    assert len(found) == len(expected)
    near_pole = expected > _bending_omega(NEAR_POLE_BETA, IY)
    assert_allclose(found[~near_pole], expected[~near_pole], rtol=1e-9)
    assert_allclose(found[near_pole], expected[near_pole], rtol=3e-9)
    # counts between the roots, and just above the top one
    between = np.r_[0.5 * (expected[1:] + expected[:-1]), omega_max]
    assert_allclose(solver.mode_count(between), np.arange(1, len(expected) + 1))
    return found


def _cantilever_frequencies(omega_max):
    # bending 1 + cos β cosh β = 0 (over cosh β); axial and torsion with a free end cos β = 0
    return _all_families(lambda b: 1 / np.cosh(b) + np.cos(b), np.cos, np.cos, omega_max)


def cantilever_spec():
    end = START + LENGTH * DIRECTION
    return ModelSpec({"b:to": _node("b:to", end)}, (),
                     beams=(_beam("b", ("base", "b:to"), START, end, (False, True)),))


@pytest.mark.parametrize("kernels", ["numpy", "compiled"])
def test_euler_bernoulli_cantilever(kernels):
    solver = RiccatiSolver(cantilever_spec(), kernels=kernels)
    beta = _roots(lambda b: 1 / np.cosh(b) + np.cos(b), 10.0)
    assert_allclose(beta[:3], [1.8751040687, 4.6940911330, 7.8547574382], rtol=0, atol=6e-11)
    omega_max = 2 * np.pi * 12000
    found = _check(solver, _cantilever_frequencies(omega_max), omega_max)
    # the first three βL, as the issue lists them, in both bending planes
    for beta in (1.8751040687, 4.6940911330, 7.8547574382):
        for inertia in (IY, IZ):
            assert np.min(np.abs(found / _bending_omega(beta, inertia) - 1)) < 1e-9


def test_clamped_clamped_through_three_beams_in_series():
    # base - b1 - node - b2 - node - b3 - base: two hinge beams' worth of condensation
    cuts = np.array([0.0, 0.3, 0.75, 1.0]) * LENGTH
    points = [START + c * DIRECTION for c in cuts]
    beams = (_beam("b1", ("base", "b1:to"), points[0], points[1], (False, True)),
             _beam("b2", ("b1:to", "b2:to"), points[1], points[2], (False, True)),
             _beam("b3", ("b2:to", "base"), points[2], points[3]))
    spec = ModelSpec({"b1:to": _node("b1:to", points[1]), "b2:to": _node("b2:to", points[2])},
                     (), beams=beams)
    solver = RiccatiSolver(spec, kernels="numpy")
    beta = _roots(lambda b: 1 / np.cosh(b) - np.cos(b), 10.0)
    assert_allclose(beta[:2], [4.7300407449, 7.8532046241], rtol=0, atol=6e-11)
    # bending cos β cosh β = 1 (over cosh β), axial and torsion sin β = 0; up to 60 kHz, so
    # that the segments' own clamped–clamped frequencies (their J₀ and poles) are passed
    omega_max = 2 * np.pi * 60000
    _check(solver, _all_families(lambda b: 1 / np.cosh(b) - np.cos(b), np.sin, np.sin,
                                 omega_max), omega_max)


def test_clamped_clamped_parsed_from_a_model_file():
    end = START + LENGTH * DIRECTION
    middle = START + 0.4 * LENGTH * DIRECTION
    common = dict(E=f"{E / 1e9} GPa", G=G, density=RHO, area=AREA, Iy=IY, Iz=IZ, J=J,
                  y_axis=AXES[1].tolist())
    spec = parse_model({"bodies": {}, "beams": {
        "left": {"connects": ["base", "free"], "from": START.tolist(),
                 "to": middle.tolist(), **common},
        "right": {"connects": ["left:to", "base"], "from": middle.tolist(),
                  "to": end.tolist(), **common}}})
    beta = _roots(lambda b: 1 / np.cosh(b) - np.cos(b), 20.0)
    expected = np.r_[_bending_omega(beta, IY), _bending_omega(beta, IZ)]
    _check(RiccatiSolver(spec, kernels="numpy"), expected, _bending_omega(14.0, IY))


def tip_mass_spec(ratio, torsion_ratio):
    end = START + LENGTH * DIRECTION
    mass = ratio * RHO * AREA * LENGTH
    # a point mass with a rotary inertia about the beam's axis only: every family keeps
    # its classical equation (bending sees no rotary inertia at the tip)
    inertia = torsion_ratio * RHO * IP * LENGTH * np.outer(AXES[0], AXES[0])
    return ModelSpec({"tip": Body("tip", mass, end + 0.0, inertia)}, (),
                     beams=(_beam("b", ("base", "tip"), START, end),))


def test_cantilever_with_a_tip_mass_of_one_beam_mass():
    mu, mu_t = 1.0, 0.5
    solver = RiccatiSolver(tip_mass_spec(mu, mu_t), kernels="numpy")
    # 1 + cos β cosh β + μβ(cos β sinh β − sin β cosh β) = 0, divided by cosh β
    def bending(b):
        return 1 / np.cosh(b) + np.cos(b) + mu * b * (np.cos(b) * np.tanh(b) - np.sin(b))
    beta = _roots(bending, 6.0)
    assert abs(beta[0] ** 2 - 1.5572978612) < 6e-11 and abs(beta[1] ** 2 - 16.25009) < 6e-6
    # axial and torsion with a tip mass: β tan β = 1/μ, written as β sin β − cos β / μ
    omega_max = 2 * np.pi * 15000
    by, bz, ba, bt = _beta_limits(omega_max)
    expected = np.r_[_bending_omega(_roots(bending, by + 1), IY),
                     _bending_omega(_roots(bending, bz + 1), IZ),
                     _axial_omega(_roots(lambda b: b * np.sin(b) - np.cos(b) / mu, ba + 1)),
                     _torsion_omega(_roots(lambda b: b * np.sin(b) - np.cos(b) / mu_t, bt + 1))]
    _check(solver, expected, omega_max)


def test_axial_and_torsion_closed_forms_with_and_without_the_tip_mass():
    for mu in (0.0, 0.25, 3.0):
        solver = RiccatiSolver(tip_mass_spec(mu, mu), kernels="numpy") if mu else \
            RiccatiSolver(cantilever_spec(), kernels="numpy")
        if mu:
            beta = _roots(lambda b, mu=mu: b * np.sin(b) - np.cos(b) / mu, 12.0)
        else:
            beta = (2 * np.arange(1, 5) - 1) * np.pi / 2
        found = find_natural_frequencies(solver, _axial_omega(12.0) * 1.0001)
        for omega in np.r_[_axial_omega(beta), _torsion_omega(beta)]:
            assert np.min(np.abs(found / omega - 1)) < 1e-9


def test_mode_count_passes_the_poles_of_the_beam():
    # just below and above each clamped–clamped frequency of the one beam: the pivots'
    # count jumps, J₀ jumps back, the total is the cantilever's count
    # (at higher orders a cantilever frequency lies within 2 sech β of the clamped one:
    # 7e-9 relative at the fifth, so a window of 1e-7 holds a mode and a pole)
    solver = RiccatiSolver(cantilever_spec(), kernels="numpy")
    expected = _cantilever_frequencies(2 * np.pi * 20000)
    for b in _roots(lambda b: 1 / np.cosh(b) - np.cos(b), 11.5):
        for inertia in (IY, IZ):
            omega = _bending_omega(b, inertia) * np.array([1 - 1e-7, 1 + 1e-7])
            assert_allclose(solver.mode_count(omega), [np.sum(expected < w) for w in omega])
