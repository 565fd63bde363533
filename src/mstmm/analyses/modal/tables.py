"""Modal tables: which body moves, which isolator works, which modes a base input excites.

From mass-normalised mode shapes (:class:`~mstmm.analyses.modal.modes.ModeShapes`,
centroid motion in global axes) this computes, per mode, the share of the
kinetic energy in every body and DOF, the share of the strain energy in
every mount, the modal participation factors and effective masses per base
direction (Nastran's MEFFMASS), and a decoupling measure.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ...elements import point_map
from ...errors import SelectionError, SolverError
from ...model.spec import ModelSpec
from ...results.modal import ModalTables
from ...solvers import NewtonEulerModel
from .beam_energy import beam_modal_terms
from .modes import ModeShapes

__all__ = ["element_labels", "modal_tables"]


def element_labels(spec: ModelSpec) -> tuple[str, ...]:
    """One label per mount, in the model's joint then mount order.

    ``joints.J`` for a joint with one mount (a spring-damper), else
    ``joints.J.mounts[i]``.

    Examples
    --------
    >>> import mstmm
    >>> element_labels(mstmm.load(mstmm.example_path()).spec)[2:4]
    ('joints.gyro_z_hinge', 'joints.platform_isolators.mounts[0]')
    """
    return tuple(f"joints.{j.name}" if len(j.mounts) == 1 else f"joints.{j.name}.mounts[{i}]"
                 for j in spec.joints for i in range(len(j.mounts)))


def modal_tables(spec: ModelSpec, modes: ModeShapes) -> ModalTables:
    """Energy shares, participation factors and effective masses of every mode.

    Parameters
    ----------
    spec : ModelSpec
        The model the modes belong to.
    modes : ModeShapes
        From :meth:`mstmm.Model.mode_shapes`: centroid motions (x, y, z, rx,
        ry, rz) in global axes, mass-normalised (φᵀ M φ = 1).

    Returns
    -------
    ModalTables

    Raises
    ------
    SelectionError
        If the shapes were computed for other bodies.
    SolverError
        If a mode stores no strain energy (a rigid-body mode).

    Notes
    -----
    With M = diag(M_b), M_b = [[m I, 0], [0, J_C]], the kinetic energy at
    unit modal velocity amplitude is ½ φᵀ M φ = ½ Σ_b Σ_i φ_bi (M_b φ_b)_i:
    the term (b, i) is body b's share in DOF i (m φ_i² for a translation,
    θ_i (J θ)_i for a rotation).  The strain energy at unit amplitude is
    ½ φᵀ K φ = ½ Σ_j δ_jᵀ k_j δ_j with δ = B φ the mount relative motions
    (``NewtonEulerModel.incidence``; the sign of a row does not matter) and
    k_j the real mount stiffness at the mode's frequency, so tabulated
    (rubber) isolators are taken at ω_k.  ``rayleigh_ratio`` = φᵀKφ /
    (ω² φᵀMφ) is 1 for an exact mode.

    Under base motion w at the global origin, x = x_rel + R w with R the rigid
    motion of the centroids, and M ẍ_rel + K x_rel = −M R ẅ.  Mode k is
    driven by Γ_k ẅ with Γ_k = φ_kᵀ M R; its effective mass in base direction
    d is Γ_kd².  For a complete set, Σ_k φ_k φ_kᵀ = M⁻¹, so
    Σ_k Γ_kᵀ Γ_k = Rᵀ M R: the total mass for translations and the inertia
    about the origin for rotations; each fraction Γ_kd² / (Rᵀ M R)_dd sums
    to 1 over all 6n modes.  With frequency-dependent (tabulated) mounts the
    modes solve K(ω)φ = ω²Mφ with a different K for each mode, are not
    M-orthogonal, and the sums are close to, not exactly, 1.

    Beams (`.beam_energy`): the shapes are normalised with M_eff = −∂D/∂Ω², so
    φᵀ M_eff φ = 1 holds the beams' kinetic terms uᵀ M_eff u (2T/Ω² of their exact
    fields) besides the bodies'; the strain sum holds uᵀ(D + Ω² M_eff)u (2V) of each
    beam besides the mounts'; Γ adds −(D u_r)ᵀ u / Ω² per beam (∫ρ r·w of its field) and
    Rᵀ M R the beams' rigid mass (ρAL and its inertia about the origin).  The modes are
    the limits of FE modes, which are orthogonal in the FE mass: the effective masses
    sum to Rᵀ M R over the (infinitely many) modes, the tail falling like 1/N for a
    bending beam.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"mass": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"spring": {"connects": ["base", "mass"], "at": [0, 0, 0],
    ...                           "stiffness": [1e4, 2e4, 3e4, 4e4, 5e4, 6e4]}}})
    >>> tables = modal_tables(model.spec, model.mode_shapes(100))
    >>> tables.dominant
    ('mass.x', 'mass.y', 'mass.z', 'mass.rx', 'mass.ry', 'mass.rz')
    >>> tables.effective_mass_fraction.round(12).diagonal().tolist()
    [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    """
    if tuple(modes.bodies) != tuple(spec.bodies):
        raise SelectionError(f"modes.bodies {list(modes.bodies)} differ from the model's bodies "
                             f"{list(spec.bodies)}: compute the shapes with this model's "
                             "mode_shapes()")
    phi = np.asarray(modes.shapes, dtype=float)
    nmodes = len(phi)
    omega = 2 * np.pi * np.asarray(modes.frequencies_hz, dtype=float)
    mass = np.array([b.mass_matrix for b in spec.bodies.values()])
    inertial = np.einsum("bij,kbj->kbi", mass, phi)
    kinetic = phi * inertial
    # The mounts' part: Newton–Euler's incidence of the model without its beams (the free
    # ends' massless nodes stay bodies); the beams' terms from their exact fields.
    mounts_only = dataclasses.replace(spec, beams=()) if spec.beams else spec
    newton_euler = NewtonEulerModel(mounts_only) if spec.joints else None
    if newton_euler is not None:
        flat = phi.reshape(nmodes, -1)
        delta = (newton_euler.incidence @ flat.T).T
        stiffness = np.concatenate([m.dynamic_stiffness(omega).real
                                    for m in newton_euler.mounts], axis=1)
        strain = (stiffness * delta**2).reshape(nmodes, -1, 6)
    else:
        strain = np.zeros((nmodes, 0, 6))
    beams = beam_modal_terms(spec, omega, phi) if spec.beams else None
    generalised_mass = kinetic.sum(axis=(1, 2))
    generalised_stiffness = strain.sum(axis=(1, 2))
    if beams is not None:
        generalised_mass = generalised_mass + beams.kinetic.sum(axis=(1, 2))
        generalised_stiffness = generalised_stiffness + beams.strain.sum(axis=(1, 2))
    rigid_free = np.flatnonzero(generalised_stiffness <= 0)
    if rigid_free.size:
        raise SolverError(f"mode {rigid_free[0] + 1} ({modes.frequencies_hz[rigid_free[0]]:.3g} "
                          "Hz) strains no mount: the model moves freely in some direction; "
                          "add a joint that restrains it")

    rigid = np.array([point_map(b.centroid) for b in spec.bodies.values()])
    mass_rigid = np.einsum("bij,bjd->bid", mass, rigid)
    participation = np.einsum("kbi,bid->kd", phi, mass_rigid)
    rigid_mass = np.einsum("bie,bid->ed", rigid, mass_rigid)
    if beams is not None:
        participation = participation + beams.participation
        rigid_mass = rigid_mass + beams.rigid_mass
    with np.errstate(divide="ignore", invalid="ignore"):
        rayleigh = generalised_stiffness / (omega**2 * generalised_mass)
    from .damping import modal_damping
    zeta, damped, how = modal_damping(spec, modes.frequencies_hz, phi)
    return ModalTables(
        frequencies_hz=np.asarray(modes.frequencies_hz, dtype=float).copy(),
        bodies=tuple(spec.bodies), elements=element_labels(spec),
        kinetic_energy=kinetic / generalised_mass[:, None, None],
        strain_energy=strain / generalised_stiffness[:, None, None],
        participation=participation, rigid_mass=rigid_mass, rayleigh_ratio=rayleigh,
        damping_ratio=zeta, damped_frequencies_hz=damped, damping_method=how,
        beams=tuple(f"beams.{b.name}" for b in spec.beams),
        beam_kinetic_energy=None if beams is None
        else beams.kinetic / generalised_mass[:, None, None],
        beam_strain_energy=None if beams is None
        else beams.strain / generalised_stiffness[:, None, None])
