"""Timoshenko beams in a model: natural frequencies and mode counts against references.

A cantilever bracket (aluminium, 12 x 5 mm, 80 mm: length over depth 16, where shear and
rotary inertia lower the first three bending modes by 0.3 %, 2.1 % and 4.8 %), inclined in space, with and
without a tip mass.  Its bending frequencies come from the cantilever's frequency equation
solved in mpmath at 60 digits (`tests/timoshenko_reference.py`), and from a converged
finite-element model; axial and torsion from their closed forms.  The search in mstmm
rests on the Wittrick–Williams count with the Timoshenko J₀.
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

import timoshenko_reference as ref
from mstmm.analyses.modal.search import find_natural_frequencies
from mstmm.model import Body
from mstmm.model.schema import parse_model
from mstmm.solvers.riccati.solver import RiccatiSolver

E, G, RHO = 70e9, 26e9, 2700.0
NU = E / (2 * G) - 1
KAPPA = 10 * (1 + NU) / (12 + 11 * NU)
WIDTH, HEIGHT, LENGTH = 12e-3, 5e-3, 0.08
AREA = WIDTH * HEIGHT
IY, IZ = WIDTH * HEIGHT**3 / 12, HEIGHT * WIDTH**3 / 12
DIRECTION = np.array([0.6, -0.48, 0.64])
START = np.array([0.02, 0.01, -0.03])
OMEGA_MAX = 2 * np.pi * 50e3


def _model(tip_mass=0.0, tip_torsion=0.0, theory="timoshenko"):
    end = START + LENGTH * DIRECTION
    beam = {"connects": ["base", "tip" if tip_mass else "free"], "from": START.tolist(),
            "to": end.tolist(), "E": E, "G": G, "density": RHO, "theory": theory,
            "section": {"shape": "rectangle", "width": WIDTH, "height": HEIGHT},
            "y_axis": [0.2, 1.0, 0.1]}
    bodies = {}
    if tip_mass:
        x = DIRECTION / np.linalg.norm(DIRECTION)
        bodies["tip"] = {"mass": tip_mass, "centroid": end.tolist(), "inertia": [1, 1, 1]}
    spec = parse_model({"bodies": bodies, "beams": {"bracket": beam}})
    if tip_mass:
        # a rotary inertia about the beam's axis only, so that bending sees a point mass
        # (no real body: set past the file's physical checks)
        tip = Body("tip", tip_mass, end, tip_torsion * np.outer(x, x))
        spec = dataclasses.replace(spec, bodies={"tip": tip})
    return spec


def _closed_form_roots(f, upper, step=0.01):
    grid = np.arange(step, upper, step)
    values = np.array([f(b) for b in grid])
    change = np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))
    return np.array([brentq(f, grid[i], grid[i + 1], xtol=1e-15) for i in change
                     if abs(values[i]) < 1e3 and abs(values[i + 1]) < 1e3])


def _expected(spec, tip_mass, tip_torsion):
    beam, = spec.beams
    kga = beam.shear_coefficient * G * AREA
    bending = [np.sqrt(ref.cantilever_roots(E * inertia, kga, RHO * AREA, RHO * inertia,
                                            LENGTH, OMEGA_MAX**2, tip_mass, grid=160))
               for inertia in (IY, IZ)]
    ip = IY + IZ
    axial_speed, torsion_speed = np.sqrt(E / RHO), np.sqrt(G * beam.J / (RHO * ip))
    out = [*bending]
    for speed, ratio in ((axial_speed, tip_mass / (RHO * AREA * LENGTH)),
                         (torsion_speed, tip_torsion / (RHO * ip * LENGTH))):
        upper = OMEGA_MAX * LENGTH / speed + 1
        beta = (_closed_form_roots(lambda b, r=ratio: b * np.sin(b) - np.cos(b) / r, upper)
                if ratio else (2 * np.arange(1, int(upper / np.pi) + 2) - 1) * np.pi / 2)
        out.append(beta * speed / LENGTH)
    expected = np.sort(np.concatenate(out))
    return expected[expected < OMEGA_MAX]


@pytest.mark.parametrize("tip_mass, tip_torsion", [(0.0, 0.0), (0.013, 2e-7)],
                         ids=["free", "tip mass"])
def test_cantilever_frequencies_and_counts(tip_mass, tip_torsion):
    spec = _model(tip_mass, tip_torsion)
    solver = RiccatiSolver(spec, kernels="numpy")
    expected = _expected(spec, tip_mass, tip_torsion)
    found = find_natural_frequencies(solver, OMEGA_MAX)
    assert len(found) == len(expected) >= 12
    assert_allclose(found, expected, rtol=1e-10)
    between = np.r_[0.5 * (expected[1:] + expected[:-1]), OMEGA_MAX]
    assert_allclose(solver.mode_count(between), np.arange(1, len(expected) + 1))


def test_against_a_converged_finite_element_model():
    # the flexible plane's six modes below 50 kHz: linear elements with reduced shear
    # integration, 256 to 2048 of them, extrapolated in h², h⁴, h⁶; the FE's own error is
    # its rounding at 2048 elements (3e-9 on the first mode, 1e-10 above; the estimate
    # printed by the reference is the last two extrapolations' difference)
    spec = _model()
    beam, = spec.beams
    kga = beam.shear_coefficient * G * AREA
    fe, spread = ref.fe_cantilever_eigenvalues(E * IY, kga, RHO * AREA, RHO * IY, LENGTH, 6)
    found = find_natural_frequencies(RiccatiSolver(spec, kernels="numpy"), np.sqrt(fe[-1]) * 1.001)
    flexible = found[np.argmin(np.abs(found[:, None] - np.sqrt(fe)[None, :]), axis=0)]
    assert_allclose(flexible**2, fe, rtol=5e-9)
    assert np.all(spread < 1e-9 * fe)


def test_shear_lowers_the_frequencies_against_euler_bernoulli():
    # the same bracket in both theories (the flexible plane's modes, 0.3 %, 2.1 % and 4.8 %
    # lower: the docs quote these): Timoshenko is lower in every bending mode, by a share
    # that grows with the mode's wavenumber
    timo = find_natural_frequencies(RiccatiSolver(_model(), kernels="numpy"), OMEGA_MAX)
    eb = find_natural_frequencies(RiccatiSolver(_model(theory="euler-bernoulli"),
                                                kernels="numpy"), OMEGA_MAX)
    flexible_eb, flexible_t = eb[[0, 2, 5]], timo[[0, 2, 5]]
    assert_allclose(1 - flexible_t / flexible_eb, [0.0031, 0.0212, 0.0481], atol=5e-4)
