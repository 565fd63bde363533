"""Decay rates of the modes of a model with flexible beams (the FFT route's window).

Notes
-----
For a mode x of the exact undamped problem D(Ω)x = 0, normalised with
xᵀ M_eff x = 1 (M_eff = −∂D/∂Ω², the beams' exact mass included;
:func:`mstmm.analyses.modal.beam_modes.beam_mode_shapes`), a small dissipative part
i Im D(Ω) moves the root by δ(Ω²) = i xᵀ Im D x, so the decay rate is

    σ = xᵀ Im D(Ω) x / (2Ω),      Im D = Ω C (viscous joints) + Im D_beam (loss factor),

the beams' part from their damped dynamic stiffness applied to the end motions (the
exact field between them).  As for the joint-only models of :func:`.transient_plan.modal_rates`
the joints' loss factors are left out (only a first estimate of the window: the FFT route
measures the wrap-around it leaves).
"""

from __future__ import annotations

import numpy as np

from ...elements import point_map
from ...elements.beam import BeamElement
from ...model.spec import BASE, ModelSpec
from ...solvers import RiccatiSolver
from ...solvers.transient import TreeData
from ..modal.beam_modes import beam_mode_shapes
from .transient_plan import modes_in_band

__all__ = ["beam_model_decay"]


def beam_model_decay(spec: ModelSpec, band: float) -> float:
    """Slowest decay rate (1/s) of the modes below ``band`` (rad/s; at least the lowest)."""
    solver = RiccatiSolver(spec)
    omega = modes_in_band(solver, band)
    shapes = beam_mode_shapes(solver, omega)                      # (nm, nbodies, 6)
    data = TreeData.from_spec(spec, static=True)
    phi = shapes[:, data.index]                                   # processing order
    viscous = np.einsum("mki,kij,mkj->m", phi, data.c_diag, phi)
    for k, p in enumerate(data.parent):
        if p >= 0:
            viscous -= 2 * np.einsum("mi,ij,mj->m", phi[:, k], data.c_coupling[k], phi[:, p])
    dissipation = omega * viscous
    index = {name: i for i, name in enumerate(spec.bodies)}
    for beam_spec in spec.beams:
        if not beam_spec.loss_factor:
            continue
        beam = BeamElement(beam_spec)
        ends = np.zeros((len(omega), 12))
        for end, side in enumerate(beam_spec.connects):
            if side != BASE:
                lever = point_map(beam.end_points()[end] - spec.bodies[side].centroid)
                ends[:, 6 * end:6 * end + 6] = shapes[:, index[side]] @ lever.T
        damped = beam.dynamic_stiffness(omega, damped=True).imag
        dissipation = dissipation + np.einsum("mi,mij,mj->m", ends, damped, ends)
    return float(np.min(np.maximum(dissipation, 0.0) / (2 * omega)))
