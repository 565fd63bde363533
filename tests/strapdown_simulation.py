"""Time-domain strapdown simulation, independent of mstmm's attitude formulas.

The body's small rotation θ(t) and the accelerometer's specific force f(t)
are sums of sinusoids (complex amplitudes per frequency).  The truth
integrates q̇ = ½ q ⊗ ω and v̇ = C(q) f with scipy's DOP853; the algorithms
under test use the exact gyro and accelerometer increments over their
update intervals, as a real strapdown computer does.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation


class Motion:
    """θ(t) = Σ Re(Θ_k e^{iΩ_k t}), f(t) = Σ Re(F_k e^{iΩ_k t})."""

    def __init__(self, omega, theta, force=None):
        self.omega = np.atleast_1d(np.asarray(omega, float))
        self.theta = np.atleast_2d(np.asarray(theta, complex))
        self.force = None if force is None else np.atleast_2d(np.asarray(force, complex))

    def _sum(self, amplitudes, t, factor=1.0):
        phase = np.exp(1j * np.outer(np.atleast_1d(t), self.omega))
        return np.real(phase @ (amplitudes * factor))

    def angle(self, t):          # ∫ω dt from the start, up to a constant
        return self._sum(self.theta, t)

    def rate(self, t):
        return self._sum(self.theta, t, (1j * self.omega)[:, None])

    def velocity(self, t):       # ∫f dt up to a constant
        return self._sum(self.force, t, 1 / (1j * self.omega)[:, None])

    def specific_force(self, t):
        return self._sum(self.force, t)


def _quat_mul(a, b):
    """Hamilton product of (..., 4) quaternions stored (w, x, y, z)."""
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2],
                    axis=-1)


def _to_scipy(q):
    return Rotation.from_quat(np.r_[q[1:], q[0]])


def true_state(motion: Motion, duration: float):
    """Attitude (scipy Rotation) and velocity at ``duration`` by accurate ODE integration."""
    with_velocity = motion.force is not None

    def rhs(t, y):
        q = y[:4]
        w = motion.rate(t)[0]
        dq = 0.5 * _quat_mul(q, np.r_[0.0, w])
        if not with_velocity:
            return dq
        dv = _to_scipy(q / np.linalg.norm(q)).apply(motion.specific_force(t)[0])
        return np.r_[dq, dv]

    y0 = np.r_[1.0, 0, 0, 0, np.zeros(3)] if with_velocity else np.r_[1.0, 0, 0, 0]
    sol = solve_ivp(rhs, (0, duration), y0, method="DOP853", rtol=1e-12, atol=1e-16)
    q = sol.y[:4, -1]
    return _to_scipy(q / np.linalg.norm(q)), (sol.y[4:, -1] if with_velocity else None)


def algorithm_state(motion: Motion, interval: float, duration: float, algorithm: str):
    """Attitude and velocity computed by a strapdown algorithm at update interval h.

    ``uncompensated``: φ = Δθ, Δv = Δυ + ½ Δθ × Δυ.
    ``two-sample``: φ = Δθ1 + Δθ2 + ⅔ Δθ1 × Δθ2,
    Δv = Δυ + ½ Δθ × Δυ + ⅔ (Δθ1 × Δυ2 + Δυ1 × Δθ2).
    """
    n = int(round(duration / interval))
    t = np.arange(n + 1) * interval
    mid = t[:-1] + interval / 2
    angle, angle_mid = motion.angle(t), motion.angle(mid)
    d1, d2 = angle_mid - angle[:-1], angle[1:] - angle_mid
    dtheta = d1 + d2
    phi = dtheta + (2 / 3) * np.cross(d1, d2) if algorithm == "two-sample" else dtheta
    # Attitude at each interval start: ordered product of the increments.
    attitude = [Rotation.identity()]
    increments = Rotation.from_rotvec(phi)
    for k in range(n):
        attitude.append(attitude[-1] * increments[k])
    velocity = None
    if motion.force is not None:
        vel, vel_mid = motion.velocity(t), motion.velocity(mid)
        u1, u2 = vel_mid - vel[:-1], vel[1:] - vel_mid
        du = u1 + u2
        dv = du + 0.5 * np.cross(dtheta, du)
        if algorithm == "two-sample":
            dv = dv + (2 / 3) * (np.cross(d1, u2) + np.cross(u1, d2))
        velocity = np.zeros(3)
        for k in range(n):
            velocity = velocity + attitude[k].apply(dv[k])
    return attitude[-1], velocity


def measured_error_rates(motion: Motion, interval: float, duration: float, algorithm: str):
    """(attitude error rate rad/s, velocity error rate m/s²): computed minus true, per time."""
    q_true, v_true = true_state(motion, duration)
    q_alg, v_alg = algorithm_state(motion, interval, duration, algorithm)
    attitude_rate = (q_true.inv() * q_alg).as_rotvec() / duration
    velocity_rate = None if v_true is None else (v_alg - v_true) / duration
    return attitude_rate, velocity_rate
