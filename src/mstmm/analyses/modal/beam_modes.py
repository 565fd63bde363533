"""Mode shapes of models with beams: inverse iteration on the exact dynamic stiffness.

With exact beam members the eigenproblem D(Ω)x = 0 is nonlinear in Ω², and the mass that
normalises a shape is the derivative of the dynamic stiffness (Wittrick–Williams):

    M_eff(Ω) = −∂D/∂(Ω²) = blockdiag(M_bodies) + Σ_beams Gᵀ (−∂D_beam/∂(Ω²)) G,

G mapping the body centroids' motions to the beam's end motions.  For a beam this is the
kinetic-energy form of its exact field (it tends to the consistent mass matrix as Ω → 0),
so a shape normalised by it has unit generalised mass, beams included; xᵀ M_eff x is what
the FE model's mass-normalised eigenvector gives as it converges.  The derivative is taken
by central differences of ΔD = D − K_static in Ω², extrapolated (steps h, h/2, h/4), the
step shrinking next to a member's clamped–clamped pole until two extrapolations agree to
1e-10 (`beam_mass`).

Shapes are found by inverse iteration with the Riccati load solver at Ω(1 + 1e-8); modes
closer than ``cluster_rtol`` are taken together (block iteration, Rayleigh–Ritz with
M_eff at their mean).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...elements import point_map
from ...elements.beam import BeamElement
from ...errors import SelectionError
from ...model.spec import BASE, ModelSpec
from ...results.modes import ModeShapes

__all__ = ["beam_deflections", "beam_end_motions", "beam_mass", "beam_mode_result",
           "beam_mode_shapes", "beam_points",
           "effective_mass"]

_STEP = 1e-3


def beam_mass(beam: BeamElement, omega: np.ndarray) -> np.ndarray:
    """(n, 12, 12) −∂D/∂(Ω²) (global) at each ``omega`` > 0.

    Central differences of ΔD in λ = Ω² at relative steps h, h/2, h/4, each pair
    extrapolated (error O(h⁴)); where the two extrapolations differ by more than 1e-10
    (a pole of D, a clamped–clamped frequency of the member, lies within about 100 h λ)
    the step shrinks sixteenfold, down to 1e-7.
    """
    lam = np.asarray(omega, dtype=float) ** 2
    out = np.zeros((len(lam), 12, 12))
    step = np.full(len(lam), _STEP)
    todo = np.arange(len(lam))
    while todo.size:
        steps = step[todo][:, None] / np.array([1.0, 2.0, 4.0])           # (m, 3)
        points = lam[todo][:, None, None] * (1 + np.array([1.0, -1.0])[:, None] * steps[:, None])
        d = beam.dynamic_part(np.sqrt(points.ravel())).reshape(len(todo), 2, 3, 12, 12)
        slopes = (d[:, 0] - d[:, 1]) / (2 * steps * lam[todo][:, None])[..., None, None]
        coarse = slopes[:, 1] + (slopes[:, 1] - slopes[:, 0]) / 3
        fine = slopes[:, 2] + (slopes[:, 2] - slopes[:, 1]) / 3
        size = np.abs(fine).max(axis=(1, 2))
        good = (np.abs(fine - coarse).max(axis=(1, 2)) <= 1e-10 * size) | (step[todo] < 1e-7)
        out[todo[good]] = -(fine[good] + (fine[good] - coarse[good]) / 15)
        step[todo[~good]] /= 16
        todo = todo[~good]
    return 0.5 * (out + np.swapaxes(out, 1, 2))


def _beam_mass(beam: BeamElement, omega: float) -> np.ndarray:
    """−∂D/∂(Ω²) (12x12, global) at one ``omega`` > 0."""
    return beam_mass(beam, np.array([omega]))[0]


def effective_mass(spec: ModelSpec, omega: float) -> np.ndarray:
    """(6n, 6n) M_eff(Ω) over the bodies (file order, free-end nodes included)."""
    names = list(spec.bodies)
    n = len(names)
    out = np.zeros((6 * n, 6 * n))
    for i, body in enumerate(spec.bodies.values()):
        out[6 * i:6 * i + 6, 6 * i:6 * i + 6] = body.mass_matrix
    for beam_spec in spec.beams:
        beam = BeamElement(beam_spec)
        m = _beam_mass(beam, omega)
        g = np.zeros((12, 6 * n))
        for end, (side, point) in enumerate(zip(beam_spec.connects, beam.end_points())):
            if side == BASE:
                continue
            k = names.index(side)
            g[6 * end:6 * end + 6, 6 * k:6 * k + 6] = point_map(
                point - spec.bodies[side].centroid)
        out += g.T @ m @ g
    return 0.5 * (out + out.T)


def beam_end_motions(spec: ModelSpec, beam: BeamElement, shapes: np.ndarray) -> np.ndarray:
    """(nmodes, 12) global end motions (``from`` then ``to``) of ``beam`` from the centroid
    ``shapes`` (nmodes, nbodies, 6) of every body of ``spec``; a base end does not move."""
    names = list(spec.bodies)
    out = np.zeros((len(shapes), 12), dtype=shapes.dtype)
    for end, (side, point) in enumerate(zip(beam.spec.connects, beam.end_points())):
        if side == BASE:
            continue
        lever = point_map(point - spec.bodies[side].centroid)
        out[:, 6 * end:6 * end + 6] = shapes[:, names.index(side)] @ lever.T
    return out


def beam_deflections(spec: ModelSpec, omega: np.ndarray, shapes: np.ndarray,
                     xi: np.ndarray) -> np.ndarray:
    """(nmodes, nbeams, npoints, 6) motion along every beam at the fractions ``xi`` of its
    length (global x, y, z, rx, ry, rz of the beam's axis there), the beam's exact field
    at each mode's frequency driven by its end motions (`BeamElement.interior_map`).

    ``omega`` (nmodes,) in rad/s, ``shapes`` (nmodes, nbodies, 6) the centroid motions.
    """
    omega = np.asarray(omega, dtype=float)
    xi = np.asarray(xi, dtype=float)
    out = np.zeros((len(omega), len(spec.beams), len(xi), 6))
    for b, beam_spec in enumerate(spec.beams):
        beam = BeamElement(beam_spec)
        ends = beam_end_motions(spec, beam, shapes)
        for j, x in enumerate(xi):
            field = beam.interior_map(float(x), omega, damped=False).real   # (nmodes, 6, 12)
            out[:, b, j] = np.einsum("nij,nj->ni", field, ends)
    return out


def beam_mode_result(spec: ModelSpec, omega: np.ndarray, shapes: np.ndarray,
                     xi: np.ndarray) -> ModeShapes:
    """The `ModeShapes` of a model with beams: no body mass to carry (the shapes are
    normalised with M_eff), the shape along every beam at ``xi``."""
    return ModeShapes(omega / (2 * np.pi), shapes, tuple(spec.bodies), None,
                      beams=tuple(f"beams.{b.name}" for b in spec.beams), beam_xi=xi,
                      beam_shapes=beam_deflections(spec, omega, shapes, xi))


def beam_mode_shapes(solver, omega: np.ndarray, cluster_rtol: float = 1e-5,
                     iterations: int = 3) -> np.ndarray:
    """(nmodes, nbodies, 6) shapes at the natural frequencies ``omega`` (rad/s, sorted),
    each with xᵀ M_eff(ω) x = 1 (an orthonormal basis within a cluster), largest entry
    positive."""
    spec = solver.spec
    nbodies = len(spec.bodies)
    shapes = np.zeros((len(omega), nbodies, 6))
    rng = np.random.default_rng(20130854583)
    start = 0
    while start < len(omega):
        stop = start + 1
        while stop < len(omega) and omega[stop] - omega[stop - 1] <= cluster_rtol * omega[stop]:
            stop += 1
        k = stop - start
        sigma = float(omega[start:stop].mean()) * (1 + 1e-8)
        mass = effective_mass(spec, sigma)
        basis = rng.standard_normal((6 * nbodies, k))
        for _ in range(iterations + 1):
            basis = _orthonormal(basis, mass)
            basis = _inverse(solver, sigma, mass, basis)
        # normalised with M_eff at the mode itself, not at the shift: next to a member's
        # clamped–clamped pole M_eff changes by 1e-6 between them (a cantilever's 2nd mode)
        mass = effective_mass(spec, float(omega[start:stop].mean()))
        basis = _orthonormal(basis, mass)
        if k > 1:
            image = _inverse(solver, sigma, mass, basis)
            projected = basis.T @ mass @ image
            _, ritz = np.linalg.eigh(0.5 * (projected + projected.T))
            basis = basis @ ritz
        for j in range(k):
            vector = basis[:, j]
            shapes[start + j] = (vector * np.sign(vector[np.argmax(np.abs(vector))])
                                 ).reshape(nbodies, 6)
        start = stop
    return shapes


def _orthonormal(basis: np.ndarray, mass: np.ndarray) -> np.ndarray:
    gram = basis.T @ mass @ basis
    factor = np.linalg.cholesky(0.5 * (gram + gram.T))
    return np.linalg.solve(factor, basis.T).T


def _inverse(solver, sigma: float, mass: np.ndarray, basis: np.ndarray) -> np.ndarray:
    nbodies = basis.shape[0] // 6
    loads = (mass @ basis).reshape(1, nbodies, 6, -1)
    out = solver.load_response(np.array([sigma]), loads, damped=False, reroot=False)[0].real
    return out.reshape(6 * nbodies, -1)


def beam_points(points: Any) -> np.ndarray:
    """The fractions ξ of ``Model.mode_shapes(beam_points=...)``: a count or the values."""
    if isinstance(points, (int, np.integer)) and not isinstance(points, bool):
        if points < 2:
            raise SelectionError(f"beam_points: give at least 2 points (both ends), got "
                                 f"{points}")
        return np.linspace(0.0, 1.0, int(points))
    try:
        xi = np.asarray(points, dtype=float).ravel()
    except (TypeError, ValueError):
        xi = np.array([np.nan])
    if not xi.size or not np.all((xi >= 0) & (xi <= 1)):
        raise SelectionError(f"beam_points: expected a number of points or fractions of the "
                             f"length from 0 (the 'from' end) to 1, got {points!r}")
    return xi
