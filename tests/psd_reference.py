"""Reference integrals for the random-vibration quadrature tests, on the bundled LGSIMU.

The reference is a composite 24-point Gauss–Legendre rule (numpy's leggauss) on
a mesh built here, independently of the code under test: 16 panels per octave,
the PSD breakpoints, and around every pole (from the state-space eigenvalues of
the Newton–Euler M, C, K) knots at f ± γ·{1/4, 1/2, 1, 2, 4, ...}.  Its own
convergence is checked by bisecting every panel.
"""

import numpy as np

import mstmm
from mstmm.environments import RandomSpectrum
from mstmm.model import scale_joint
from mstmm.solvers import NewtonEulerModel

PSD = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))


def lgsimu(damping=1.0):
    spec = mstmm.load(mstmm.example_path()).spec
    for joint in spec.joints:
        spec = scale_joint(spec, joint.name, damping=damping)
    return mstmm.Model(spec)


def state_space_poles(spec):
    ne = NewtonEulerModel(spec)
    n = ne.mass.shape[0]
    inv = np.linalg.inv(ne.mass)
    s = np.linalg.eigvals(np.block([[np.zeros((n, n)), np.eye(n)],
                                    [-inv @ ne.stiffness, -inv @ ne.damping]]))
    s = s[s.imag > 0]
    return s.imag / (2 * np.pi), -s.real / (2 * np.pi)


def reference_mesh(spec, lo, hi, breakpoints):
    f, gamma = state_space_poles(spec)
    knots = [lo * 2.0 ** (np.arange(0, 16 * np.log2(hi / lo)) / 16), breakpoints, [hi], f]
    for fk, gk in zip(f, gamma):
        d = gk * 2.0 ** np.arange(-2, np.log2(fk / gk))
        knots += [fk - d, fk + d]
    knots = np.concatenate(knots)
    return np.unique(knots[(knots >= lo) & (knots <= hi)])


def composite_gauss(evaluate, knots):
    x, w = np.polynomial.legendre.leggauss(24)
    centre, half = 0.5 * (knots[1:] + knots[:-1]), 0.5 * (knots[1:] - knots[:-1])
    f = (centre[:, None] + half[:, None] * x).ravel()
    g = evaluate(f)
    weights = (half[:, None] * w).ravel()
    return np.tensordot(weights, g, axes=(0, 0))


def reference(evaluate, spec, checked=slice(None)):
    """The integral on the mesh with every panel bisected, checked (on the channels
    ``checked``) against the mesh itself to 1e-12 of the largest."""
    knots = reference_mesh(spec, 20.0, 2000.0, PSD.frequency_hz)
    value = composite_gauss(evaluate, knots)
    finer = composite_gauss(evaluate, np.unique(np.r_[knots, 0.5 * (knots[1:] + knots[:-1])]))
    scale = np.max(np.abs(finer[checked]))
    assert np.all(np.abs(finer[checked] - value[checked]) <= 1e-12 * scale)
    return finer
