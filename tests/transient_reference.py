"""Exact reference for transient tests: the Newton–Euler state space, discretised exactly.

For base acceleration linear between samples (first-order hold), the relative
state z = [x; ẋ] of M ẍ + C ẋ + K x = −M R ẅ obeys ż = A z + B ẅ, and one step
of length h is exact with the matrix exponential of the augmented system
[[A, B, 0], [0, 0, I], [0, 0, 0]] h (state z, input u, slope du/dt).
Independent of mstmm's tree solver: it uses only the Newton–Euler matrices.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from mstmm.solvers import NewtonEulerModel


class ExactStateSpace:
    def __init__(self, spec, columns):
        ne = NewtonEulerModel(spec)
        self.ne = ne
        m, k, c = ne.mass, ne.stiffness, ne.damping
        self.n = n = len(m)
        self.rigid = ne.rigid_motion[:, columns]
        minv = np.linalg.inv(m)
        self.a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
        self.b = np.vstack([np.zeros((n, len(columns))), -self.rigid])
        self.minv_k, self.minv_c = minv @ k, minv @ c
        self.ncol = len(columns)

    def run(self, h, accel):
        """States at the samples of ``accel`` (nsamples, ncol), linear between them.

        Returns (x, v, a) relative, each (nsamples, 6 nbodies), and the base's
        (w, wd) at the samples, integrated exactly.
        """
        n, m = self.n, self.ncol
        big = np.zeros((2 * n + 2 * m, 2 * n + 2 * m))
        big[:2 * n, :2 * n] = self.a
        big[:2 * n, 2 * n:2 * n + m] = self.b
        big[2 * n:2 * n + m, 2 * n + m:] = np.eye(m)
        e = scipy.linalg.expm(big * h)
        phi, g0, g1 = e[:2 * n, :2 * n], e[:2 * n, 2 * n:2 * n + m], e[:2 * n, 2 * n + m:]
        z = np.zeros((len(accel), 2 * n))
        for i in range(1, len(accel)):
            z[i] = phi @ z[i - 1] + g0 @ accel[i - 1] + g1 @ ((accel[i] - accel[i - 1]) / h)
        x, v = z[:, :n], z[:, n:]
        a = -(x @ self.minv_k.T) - v @ self.minv_c.T - accel @ self.rigid.T
        wd = np.concatenate([np.zeros((1, m)), np.cumsum(h * (accel[1:] + accel[:-1]) / 2, 0)])
        dw = h * wd[:-1] + h * h * (accel[:-1] / 3 + accel[1:] / 6)
        w = np.concatenate([np.zeros((1, m)), np.cumsum(dw, 0)])
        return x, v, a, w, wd
