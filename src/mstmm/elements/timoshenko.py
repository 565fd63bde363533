"""One bending plane of a uniform Timoshenko beam: its exact dynamic stiffness, stably.

Shear deformation and rotary inertia.  With w the deflection, ψ the section's rotation
(ψ = w′ without shear), M = EI ψ′ and Q = κGA(w′ − ψ), harmonic motion at z = Ω² is the
first-order system y′ = A(z) y, y = (w, ψ, M, Q)::

    w′ = ψ + Q/κGA,   ψ′ = M/EI,   M′ = −Q − ρI z ψ,   Q′ = −ρA z w.

Its eigenvalues are ±√p for the two roots p of EI p² + z(ρI + EI ρA/κGA) p
− ρA z (1 − ρI z/κGA) = 0: one hyperbolic (p > 0) and one oscillatory below the cutoff
z_c = κGA/ρI, both oscillatory above it.  The eigenvector of λ (λ² = p) is λ(λÊ + O) with
Ê = ((ρIz + EIp)/(ρAz), 0, EI, 0) and O = (0, 1, 0, −(ρIz + EIp)), so each root gives the
two solutions

    cosh(√p x) Ê + sinh(√p x)/√p O   and   p sinh(√p x)/√p Ê + cosh(√p x) O,

entire in p (finite at the cutoff, where p → 0), or, for |Re √p| L > 1, the bounded pair
e^{−√p x}(O − √p Ê), e^{√p (x − L)}(O + √p Ê).  With U the end displacements (w, ψ at both
ends) of the four solutions and F their end loads applied to the beam (−Q(0), −M(0), Q(L),
M(L)), D = F U⁻¹: no growing exponential anywhere, at any frequency.

Near z = 0 the four solutions tend to the same two and U becomes singular; there
D(z) − K_static = Σ_{k≥1} c_k z^k, whose coefficients are computed once per beam from D on
a circle |z| = ρ = z₁/2, z₁ the first clamped–clamped eigenvalue (a Cauchy integral: the
trapezoid rule on 64 points, whose aliasing is 2⁻⁶⁴ as D is analytic for |z| < z₁).  For
|z| < ρ the series gives D − K_static to full relative precision; at |z| ≥ ρ the four
solutions are distinct enough (|p| L² ≥ 5 even for a shear beam) for D = F U⁻¹.

Mode counting (Wittrick–Williams): J₀, the clamped–clamped eigenvalues below z, follows
from halving the member at its middle node, J₀(l) = 2 J₀(l/2) + s{node}, until the halves
are so short that they have none below z.  A rigorous bound: for w, ψ vanishing at both
ends of a segment of length l,
Poincaré's inequality and (w′)² ≤ 2(w′ − ψ)² + 2ψ² give, if κGA (l/π)² ≤ EI/2,

    V / T ≥ (π/l)² min(EI/ρI, κGA/ρA) / 2,

so a segment no longer than both π √(EI/(2κGA)) and π √(min(EI/ρI, κGA/ρA)/(2z)) has
J₀ = 0.  The halves' exact D comes from the transfer matrix exp(A l) where it grows little,
from the bounded solutions elsewhere.
The clamped–clamped characteristic function is Δ(z) = det Φ_df(L), Φ = exp(A L), whose
zeros are J₀'s eigenvalues; with the bounded solutions Y, det U = Δ det Y(0), so
log|Δ| is formed without overflow.
"""

from __future__ import annotations

from functools import cached_property, lru_cache

import numpy as np

__all__ = ["TimoshenkoPlane", "timoshenko_plane"]

_POINTS = 64
#: (M, Q) → (Q, M): the load order (force, moment) at each end.
_SWAP = np.array([[0.0, 1.0], [1.0, 0.0]])


class TimoshenkoPlane:
    """The exact dynamic stiffness of one Timoshenko bending plane, DOFs (w₁, ψ₁, w₂, ψ₂).

    Parameters
    ----------
    EI, kGA, rhoA, rhoI : float
        Bending rigidity, shear rigidity κGA, mass and rotary inertia per length.
    length : float

    Examples
    --------
    >>> import numpy as np
    >>> plane = TimoshenkoPlane(EI=100.0, kGA=1e6, rhoA=2.7, rhoI=1e-5, length=0.3)
    >>> k = plane.static
    >>> phi = 12 * 100.0 / (1e6 * 0.3**2)
    >>> round(float(k[0, 0] * (1 + phi) * 0.3**3 / (12 * 100.0)), 12)
    1.0
    >>> d = plane.matrix(np.array([1e3, 1e7]))
    >>> bool(np.allclose(d, np.swapaxes(d, 1, 2)))
    True
    """

    def __init__(self, EI: float, kGA: float, rhoA: float, rhoI: float, length: float
                 ) -> None:
        self.EI, self.kGA, self.rhoA, self.rhoI, self.L = EI, kGA, rhoA, rhoI, length

    # -- the system ----------------------------------------------------------

    def system(self, z: np.ndarray) -> np.ndarray:
        """A(z), (nf, 4, 4)."""
        z = np.asarray(z)
        a = np.zeros(z.shape + (4, 4), np.result_type(z, float))
        a[..., 0, 1], a[..., 0, 3], a[..., 1, 2], a[..., 2, 3] = 1, 1 / self.kGA, 1 / self.EI, -1
        a[..., 2, 1] = -self.rhoI * z
        a[..., 3, 0] = -self.rhoA * z
        return a

    def roots(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The two roots p of the characteristic quadratic (complex), without cancellation."""
        z = np.asarray(z, complex)
        b = z * (self.rhoI + self.EI * self.rhoA / self.kGA)
        c = -self.rhoA * z * (1 - self.rhoI * z / self.kGA)
        root = np.sqrt(b * b - 4 * self.EI * c)
        root = np.where((np.conj(b) * root).real < 0, -root, root)
        q = -(b + root) / 2
        safe = np.where(q == 0, 1.0, q)                 # z = 0: both roots 0
        return q / self.EI, np.where(q == 0, 0.0, c / safe)

    def size(self, z: np.ndarray) -> np.ndarray:
        """max |p| L²: how far z is from the static regime."""
        p1, p2 = self.roots(z)
        return np.maximum(np.abs(p1), np.abs(p2)) * self.L**2

    @cached_property
    def static(self) -> np.ndarray:
        """K(0): the classical Timoshenko stiffness, φ = 12EI/(κGA L²)."""
        L, phi = self.L, 12 * self.EI / (self.kGA * self.L**2)
        k = np.array([[12, 6 * L, -12, 6 * L],
                      [6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2],
                      [-12, -6 * L, 12, -6 * L],
                      [6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2]])
        return k * self.EI / ((1 + phi) * L**3)

    # -- D away from z = 0: the bounded solutions ----------------------------

    def _solutions(self, z: np.ndarray, length: float | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Y(0), Y(L), log scale of Y(0)'s columns): (nf, 4, 4) states of the four bounded
        solutions at the ends (of ``length``, default L); Y(0)'s columns divided by their
        (tiny) exponential scale."""
        z = np.asarray(z, complex)
        nf, L = len(z), self.L if length is None else length
        y0 = np.zeros((nf, 4, 4), complex)
        y1 = np.zeros((nf, 4, 4), complex)
        scale = np.zeros((nf, 4))
        for pair, p in enumerate(self.roots(z)):
            mu = np.sqrt(p)
            g = self.rhoI * z + self.EI * p
            e_hat = np.zeros((nf, 4), complex)
            e_hat[:, 0], e_hat[:, 2] = g / (self.rhoA * z), self.EI
            o = np.zeros((nf, 4), complex)
            o[:, 1], o[:, 3] = 1.0, -g
            grows = np.abs(mu.real) * L > 1
            c, s = np.cosh(mu * L), _sinhc(mu, L)
            k = 2 * pair
            # entire pair at 0 and at L
            y0[:, :, k], y0[:, :, k + 1] = e_hat, o
            y1[:, :, k] = c[:, None] * e_hat + s[:, None] * o
            y1[:, :, k + 1] = (p * s)[:, None] * e_hat + c[:, None] * o
            if grows.any():  # exponential pair: e^{−μx}(O − μÊ), e^{μ(x − L)}(O + μÊ)
                minus = o - mu[:, None] * e_hat
                plus = o + mu[:, None] * e_hat
                decay = np.exp(-mu * L)[:, None]
                g_ = grows[:, None]
                y0[:, :, k] = np.where(g_, minus, y0[:, :, k])
                y1[:, :, k] = np.where(g_, decay * minus, y1[:, :, k])
                # Y₊(0) = e^{−μL}(O + μÊ): kept with its phase, its log modulus noted
                phase = np.exp(-1j * mu.imag * L)[:, None]
                y0[:, :, k + 1] = np.where(g_, phase * plus, y0[:, :, k + 1])
                y1[:, :, k + 1] = np.where(g_, plus, y1[:, :, k + 1])
                scale[:, k + 1] = np.where(grows, -mu.real * L, 0.0)
        return y0, y1, scale

    def _direct(self, z: np.ndarray, length: float | None = None) -> np.ndarray:
        """D = F U⁻¹ from the bounded solutions (z away from 0)."""
        y0, y1, scale = self._solutions(z, length)
        factor = np.exp(scale)[:, None, :]       # Y(0) with its true column scales
        y0 = y0 * factor
        u = np.concatenate([y0[:, :2], y1[:, :2]], axis=1)
        f = np.concatenate([-y0[:, [3, 2]], y1[:, [3, 2]]], axis=1)
        d = np.swapaxes(np.linalg.solve(np.swapaxes(u, 1, 2), np.swapaxes(f, 1, 2)), 1, 2)
        return (d + np.swapaxes(d, 1, 2)) / 2

    # -- D near z = 0: the series ---------------------------------------------

    @cached_property
    def _series(self) -> tuple[float, np.ndarray]:
        """(ρ, a_k): D − K_static = Σ_{k≥1} a_k (z/ρ)^k, a_k (N − 1, 4, 4) real, for |z| < ρ."""
        radius = self._circle()
        z = radius * np.exp(2j * np.pi * np.arange(_POINTS) / _POINTS)
        delta = self._direct(z) - self.static
        coeff = np.fft.fft(delta, axis=0) / _POINTS    # Σ_j f(z_j) e^{−2πijk/N}/N
        return radius, coeff[1:].real

    def _circle(self) -> float:
        """ρ: half the first clamped–clamped eigenvalue z₁ (bisected on J₀ to 0.1 %), so that
        the coefficients decay as 2⁻ᵏ and the 64-point rule aliases at 2⁻⁶⁴."""
        high = self.EI / (self.rhoA * self.L**4)      # below z₁: EB's is 500 EI/(ρA L⁴)
        while self.clamped_count(np.array([high]))[0] == 0:
            high *= 4
        low = high / 4
        while high / low > 1.001:
            middle = np.sqrt(low * high)
            if self.clamped_count(np.array([middle]))[0] == 0:
                low = middle
            else:
                high = middle
        return low / 2

    def _series_part(self, z: np.ndarray) -> np.ndarray:
        radius, coeff = self._series
        t = (z / radius)[:, None, None]
        out = np.zeros(z.shape + (4, 4), complex)
        for ak in coeff[::-1]:                # Horner, then the factor t of k ≥ 1
            out = (out + ak) * t
        return out

    # -- the public matrix -----------------------------------------------------

    def matrix(self, z: np.ndarray, dynamic_part: bool = False) -> np.ndarray:
        """D(z) (or D(z) − K_static), (nf, 4, 4); complex z for complex moduli (z = Ω²/m,
        D = m D(z) by the caller).  Real for real z."""
        z = np.asarray(z)
        is_complex = np.iscomplexobj(z)
        z = z.astype(complex)
        out = np.empty(z.shape + (4, 4), complex)
        small = np.abs(z) < self._series[0]
        if small.any():
            out[small] = self._series_part(z[small])
            if not dynamic_part:
                out[small] += self.static
        if (~small).any():
            out[~small] = self._direct(z[~small])
            if dynamic_part:
                out[~small] -= self.static
        return out if is_complex else out.real

    # -- Wittrick–Williams -------------------------------------------------------

    def transfer(self, z: np.ndarray, length: float) -> np.ndarray:
        """Φ = exp(A(z) l), (nf, 4, 4), for |p| l² ≤ 16 (where it grows at most e⁴).

        exp(A l) = C(A²) + S(A²) A with C(q) = cosh(√q l), S(q) = sinh(√q l)/√q, entire in
        q; A²'s minimal polynomial is (q − p₁)(q − p₂), so f(A²) = f(p₂) I + f[p₁, p₂]
        (A² − p₂ I), the divided difference summed from the series of f (no cancellation
        as p₁ → p₂ or both → 0).
        """
        z = np.asarray(z, float)
        a = self.system(z)
        a2 = a @ a
        p1, p2 = self.roots(z)
        one = np.eye(4)
        shifted = a2 - p2[:, None, None] * one
        c = np.cosh(np.sqrt(p2) * length)
        s = _sinhc(np.sqrt(p2), length)
        dc, ds = _divided_differences(p1, p2, length)
        cosh_part = c[:, None, None] * one + dc[:, None, None] * shifted
        sinh_part = s[:, None, None] * one + ds[:, None, None] * shifted
        return (cosh_part + sinh_part @ a).real

    @staticmethod
    def from_transfer(phi: np.ndarray) -> np.ndarray:
        """D (nf, 4, 4) of a segment from its transfer matrix, d = (w, ψ), f = (M, Q)."""
        dd, df, fd, ff = phi[:, :2, :2], phi[:, :2, 2:], phi[:, 2:, :2], phi[:, 2:, 2:]
        inv = np.linalg.inv(df)
        out = np.empty(phi.shape[:-2] + (4, 4), phi.dtype)
        out[:, :2, :2] = _SWAP @ inv @ dd
        out[:, :2, 2:] = -_SWAP @ inv
        out[:, 2:, :2] = _SWAP @ (fd - ff @ inv @ dd)
        out[:, 2:, 2:] = _SWAP @ ff @ inv
        return out

    def _levels(self, z: np.ndarray) -> np.ndarray:
        """Halvings m per frequency after which a segment L/2^m has no clamped–clamped
        eigenvalue below z (the bound of the module's notes)."""
        shear_limit = np.pi * np.sqrt(self.EI / (2 * self.kGA))
        speed = min(self.EI / self.rhoI, self.kGA / self.rhoA)
        with np.errstate(divide="ignore"):
            frequency_limit = np.pi * np.sqrt(speed / (2 * np.maximum(z, 0.0)))
        longest = 0.999 * np.minimum(shear_limit, frequency_limit)
        return np.maximum(np.ceil(np.log2(self.L / longest)), 0).astype(int)

    def _segment_matrix(self, z: np.ndarray, length: float) -> np.ndarray:
        """D (nf, 4, 4) of a segment of ``length``: by its transfer matrix where that grows
        little (|p| l² < 16, e⁴), by the bounded solutions elsewhere."""
        out = np.empty(z.shape + (4, 4))
        short = self.size(z) * (length / self.L) ** 2 < 16
        if short.any():
            out[short] = self.from_transfer(self.transfer(z[short], length))
        if (~short).any():
            out[~short] = self._direct(z[~short], length).real
        return out

    def clamped_count(self, z: np.ndarray) -> np.ndarray:
        """J₀: clamped–clamped eigenvalues below each real z.

        Wittrick–Williams on a member halved at its middle node: J₀(l) = 2 J₀(l/2) +
        s{D₂₂(l/2) + D₁₁(l/2)}, s the negative eigenvalues of the node's 2x2 stiffness;
        halved until the bound gives J₀ = 0, J₀(L) = Σ_k 2^k s_k.
        """
        z = np.asarray(z, float)
        out = np.zeros(z.shape, int)
        levels = self._levels(z)
        for k in range(int(levels.max(initial=0))):
            rows = np.flatnonzero(levels > k)
            half = self._segment_matrix(z[rows], self.L / 2 ** (k + 1))
            out[rows] += 2**k * _negatives(half[:, 2:, 2:] + half[:, :2, :2])
        return out

    def pole_factor(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sign and log|Δ(z)/Δ(0)|, Δ = det Φ_df(L): entire, zero at J₀'s eigenvalues."""
        z = np.asarray(z, float)
        sign, log = np.empty(z.shape), np.empty(z.shape)
        reference = -(self.L**4 / (12 * self.EI**2)) * (1 + 12 * self.EI / (self.kGA * self.L**2))
        small = np.abs(z) < self._series[0]
        if small.any():
            phi = self.transfer(z[small], self.L)
            value = np.linalg.det(phi[:, :2, 2:]) / reference
            sign[small], log[small] = np.sign(value), np.log(np.abs(value))
        if (~small).any():
            y0, y1, scale = self._solutions(z[~small])
            true0 = y0 * np.exp(scale)[:, None, :]
            su, lu = np.linalg.slogdet(np.concatenate([true0[:, :2], y1[:, :2]], axis=1))
            sy, ly = np.linalg.slogdet(y0)            # det Y(0) = e^{Σ scale} det y0
            sign[~small] = np.sign((su / sy).real) * np.sign(reference)
            log[~small] = lu - ly - scale.sum(axis=1) - np.log(abs(reference))
        return sign, log


def _sinhc(mu: np.ndarray, x: float) -> np.ndarray:
    """sinh(μx)/μ, entire in μ², exact near μ = 0."""
    y = mu * x
    small = np.abs(y) < 1e-3
    safe = np.where(small, 1.0, y)
    series = 1 + y * y / 6 + y**4 / 120
    return x * np.where(small, series, np.sinh(safe) / safe)


@lru_cache(maxsize=512)
def timoshenko_plane(EI: float, kGA: float, rhoA: float, rhoI: float, length: float
                     ) -> TimoshenkoPlane:
    """The plane of these constants, shared: its series is computed once (the segments of
    `BeamElement.interior_map` recur for every response at the same ξ)."""
    return TimoshenkoPlane(EI, kGA, rhoA, rhoI, length)


def _divided_differences(p1: np.ndarray, p2: np.ndarray, length: float
                         ) -> tuple[np.ndarray, np.ndarray]:
    """C[p₁, p₂] and S[p₁, p₂] of C(q) = Σ qⁿ l²ⁿ/(2n)!, S(q) = Σ qⁿ l²ⁿ⁺¹/(2n + 1)!:
    Σ aₙ hₙ₋₁(p₁, p₂), hₘ the complete homogeneous polynomials (|p| l² ≤ 16: 40 terms)."""
    h = np.ones_like(p1)                  # h₀
    power2 = np.ones_like(p2)
    dc = np.zeros_like(p1)
    ds = np.zeros_like(p1)
    term_c, term_s = 1.0, length
    for n in range(1, 41):
        term_c *= length**2 / ((2 * n - 1) * (2 * n))
        term_s *= length**2 / ((2 * n) * (2 * n + 1))
        if n > 1:
            power2 = power2 * p2
            h = p1 * h + power2            # hₙ₋₁ = p₁ hₙ₋₂ + p₂ⁿ⁻¹
        dc = dc + term_c * h
        ds = ds + term_s * h
    return dc, ds


def _negatives(pivot: np.ndarray) -> np.ndarray:
    """Negative eigenvalues of symmetric 2x2 matrices (nf, 2, 2)."""
    a, b, d = pivot[:, 0, 0], pivot[:, 0, 1], pivot[:, 1, 1]
    det = a * d - b * b
    return np.where(det < 0, 1, np.where(a + d < 0, 2, 0))
