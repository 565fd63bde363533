"""Modal tables: energy shares, effective masses and decoupling of every mode.

Built by :func:`mstmm.analyses.modal.tables.modal_tables`; this module only
stores, derives shares from and writes the arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import SelectionError
from ..io import write_csv
from ..model.spec import DOFS
from ._base import Result, plot_with

#: The local families of a beam's energy shares (as `mstmm.analyses.modal.beam_energy`).
BEAM_FAMILIES = ("axial", "torsion", "bending_xy", "bending_xz")

__all__ = ["BEAM_FAMILIES", "ModalTables"]

_ROTATION = np.array([False, False, False, True, True, True])


@dataclass(frozen=True)
class ModalTables(Result):
    """Where each undamped mode keeps its energy, and how much mass a base input excites.

    Shapes are the centroid motions of the bodies in global axes, mass
    normalised (φᵀ M φ = 1) with the largest entry positive (the sign rule
    of ``mstmm.analyses.modal.modes.normalise_sign`` and of the MSTMM inverse iteration); every quantity
    below is quadratic in φ, so neither the normalisation nor the sign
    changes it (except the sign of ``participation``).

    Attributes
    ----------
    frequencies_hz : ndarray, shape (nmodes,)
    bodies : tuple of str
    elements : tuple of str
        One label per mount: ``joints.J`` for a joint with one mount,
        ``joints.J.mounts[i]`` for each mount of an isolator group.
    kinetic_energy : ndarray, shape (nmodes, nbodies, 6)
        Share of the mode's kinetic energy per body and DOF: m φ_t² for a
        translation, θ_i (J θ)_i for a rotation (J about the centroid, global
        axes); each mode sums to 1.  A rotational entry can be slightly
        negative when J has large products of inertia.
    strain_energy : ndarray, shape (nmodes, nelements, 6)
        Share of the mode's strain energy per mount and local DOF, k δ_i²
        with δ the mount's relative motion; each mode sums to 1.
    participation : ndarray, shape (nmodes, 6)
        Γ = φᵀ M R, R the rigid motion of every centroid per unit base
        motion at the global origin (kg^½, rotations kg^½ m).
    rigid_mass : ndarray, shape (6, 6)
        Rᵀ M R: the total mass and the inertia about the global origin.
    rayleigh_ratio : ndarray, shape (nmodes,)
        φᵀ K φ / (ω² φᵀ M φ): 1 for an exact mode; a check on the shapes.
    damping_ratio, damped_frequencies_hz : ndarray, shape (nmodes,), optional
        Modal damping ratio ζ and damped natural frequency (complex modes) of each mode
        (:func:`mstmm.analyses.modal.damping.modal_damping`); None when not computed.
    damping_method : str
        How they were found: ``damped pencil`` (exact) or ``rayleigh quotient``.
    beams : tuple of str
        ``beams.NAME`` of every flexible beam, in model order (empty without beams).
    beam_kinetic_energy, beam_strain_energy : ndarray, shape (nmodes, nbeams, 4), optional
        Each beam's share of the mode's kinetic and strain energy, per local family
        (:data:`BEAM_FAMILIES`: axial, torsion, bending in the local xy and xz planes),
        from its exact field (`mstmm.analyses.modal.beam_energy`).  With beams, the bodies'
        and the beams' kinetic shares together sum to 1, and so do the mounts' and the
        beams' strain shares; ``kinetic_energy_by_direction`` holds the bodies' part only
        (a beam's energy splits exactly by local family, not by global direction).
    """

    frequencies_hz: np.ndarray
    bodies: tuple[str, ...]
    elements: tuple[str, ...]
    kinetic_energy: np.ndarray
    strain_energy: np.ndarray
    participation: np.ndarray
    rigid_mass: np.ndarray
    rayleigh_ratio: np.ndarray
    damping_ratio: np.ndarray | None = None
    damped_frequencies_hz: np.ndarray | None = None
    damping_method: str = ""
    beams: tuple[str, ...] = ()
    beam_kinetic_energy: np.ndarray | None = None
    beam_strain_energy: np.ndarray | None = None

    def _beam_shares(self, which: str) -> np.ndarray:
        values = getattr(self, f"beam_{which}_energy")
        return (np.zeros((len(self.frequencies_hz), 0, len(BEAM_FAMILIES)))
                if values is None else values)

    @property
    def kinetic_energy_by_beam(self) -> np.ndarray:
        """(nmodes, nbeams) kinetic-energy share of each beam (its families summed)."""
        return self._beam_shares("kinetic").sum(axis=2)

    @property
    def strain_energy_by_beam(self) -> np.ndarray:
        """(nmodes, nbeams) strain-energy share of each beam (its families summed)."""
        return self._beam_shares("strain").sum(axis=2)

    def _kinetic_labels(self) -> list[str]:
        return [f"{b}.{d}" for b in self.bodies for d in DOFS] + [
            f"{b}.{f}" for b in self.beams for f in BEAM_FAMILIES]

    def _kinetic_flat(self) -> np.ndarray:
        n = len(self.frequencies_hz)
        return np.hstack([self.kinetic_energy.reshape(n, -1),
                          self._beam_shares("kinetic").reshape(n, -1)])

    @property
    def kinetic_energy_by_body(self) -> np.ndarray:
        """(nmodes, nbodies) kinetic-energy share of each body."""
        return self.kinetic_energy.sum(axis=2)

    @property
    def kinetic_energy_by_direction(self) -> np.ndarray:
        """(nmodes, 6) kinetic-energy share of each global direction, all bodies together."""
        return self.kinetic_energy.sum(axis=1)

    @property
    def strain_energy_by_element(self) -> np.ndarray:
        """(nmodes, nelements) strain-energy share of each mount."""
        return self.strain_energy.sum(axis=2)

    @property
    def joints(self) -> tuple[str, ...]:
        """``joints.J`` of every joint, in model order."""
        return tuple(dict.fromkeys(e.split(".mounts[")[0] for e in self.elements))

    @property
    def strain_energy_by_joint(self) -> np.ndarray:
        """(nmodes, njoints) strain-energy share of each joint, its mounts summed."""
        owner = np.array([self.joints.index(e.split(".mounts[")[0]) for e in self.elements],
                         dtype=int)
        out = np.zeros((len(self.frequencies_hz), len(self.joints)))
        np.add.at(out.T, owner, self.strain_energy_by_element.T)
        return out

    @property
    def effective_mass(self) -> np.ndarray:
        """(nmodes, 6) modal effective mass Γ_d² (kg, rotations kg m²)."""
        return self.participation**2

    @property
    def effective_mass_fraction(self) -> np.ndarray:
        """(nmodes, 6) effective mass over the rigid-body mass or inertia of that direction."""
        return self.effective_mass / np.diag(self.rigid_mass)

    @property
    def cumulative_effective_mass_fraction(self) -> np.ndarray:
        """(nmodes, 6) running sum of :attr:`effective_mass_fraction` over the modes."""
        return np.cumsum(self.effective_mass_fraction, axis=0)

    @property
    def dominant(self) -> tuple[str, ...]:
        """``BODY.DOF`` holding the largest kinetic-energy share of each mode (with beams,
        possibly ``beams.NAME.FAMILY``)."""
        labels = self._kinetic_labels()
        return tuple(labels[i] for i in self._kinetic_flat().argmax(axis=1))

    @property
    def decoupling(self) -> np.ndarray:
        """(nmodes,) share of the kinetic energy in the dominant DOF (1 = fully decoupled)."""
        return self._kinetic_flat().max(axis=1)

    @property
    def dominant_direction(self) -> tuple[str, ...]:
        """Global direction (x ... rz) with the largest kinetic-energy share, all bodies summed."""
        return tuple(DOFS[i] for i in self.kinetic_energy_by_direction.argmax(axis=1))

    @property
    def direction_decoupling(self) -> np.ndarray:
        """(nmodes,) kinetic-energy share of the dominant direction, all bodies summed.

        The multibody form of an isolator's energy decoupling ratio: 1 when
        every body moves in that direction only (a rotation counted about
        each body's own centroid).
        """
        return self.kinetic_energy_by_direction.max(axis=1)

    def to_dict(self) -> dict:
        """JSON-ready dictionary: one entry per mode, plus the reference masses."""
        fraction, cumulative = self.effective_mass_fraction, \
            self.cumulative_effective_mass_fraction
        by_body, by_direction = self.kinetic_energy_by_body, self.kinetic_energy_by_direction
        strain, by_joint = self.strain_energy_by_element, self.strain_energy_by_joint
        modes = []
        for k, f in enumerate(self.frequencies_hz):
            modes.append({
                "mode": k + 1, "frequency_hz": float(f), "dominant": self.dominant[k],
                "decoupling": float(self.decoupling[k]),
                "dominant_direction": self.dominant_direction[k],
                "direction_decoupling": float(self.direction_decoupling[k]),
                "effective_mass_fraction": dict(zip(DOFS, fraction[k].tolist())),
                "cumulative_effective_mass_fraction": dict(zip(DOFS, cumulative[k].tolist())),
                "participation": dict(zip(DOFS, self.participation[k].tolist())),
                "kinetic_energy_share": dict(zip(self.bodies, by_body[k].tolist())),
                "kinetic_energy_share_by_direction": dict(zip(DOFS, by_direction[k].tolist())),
                "strain_energy_share": dict(zip(self.elements, strain[k].tolist())),
                "strain_energy_share_by_joint": dict(zip(self.joints, by_joint[k].tolist())),
            })
            if self.beams:
                kin, strn = self._beam_shares("kinetic")[k], self._beam_shares("strain")[k]
                modes[-1]["kinetic_energy_share"] = {
                    **dict(zip(self.bodies, by_body[k].tolist())),
                    **dict(zip(self.beams, kin.sum(1).tolist()))}
                modes[-1]["strain_energy_share"] = {
                    **dict(zip(self.elements, strain[k].tolist())),
                    **dict(zip(self.beams, strn.sum(1).tolist()))}
                modes[-1]["beam_kinetic_energy_share"] = {
                    b: dict(zip(BEAM_FAMILIES, kin[i].tolist())) for i, b in enumerate(self.beams)}
                modes[-1]["beam_strain_energy_share"] = {
                    b: dict(zip(BEAM_FAMILIES, strn[i].tolist())) for i, b in enumerate(self.beams)}
            if self.damping_ratio is not None and self.damped_frequencies_hz is not None:
                modes[-1]["damping_ratio"] = float(self.damping_ratio[k])
                damped = float(self.damped_frequencies_hz[k])
                modes[-1]["damped_frequency_hz"] = damped if np.isfinite(damped) else None
        return {"shapes_refer_to": "body centroids, global axes; mass-normalised "
                                   "(phi^T M phi = 1), largest entry positive",
                "rigid_mass": {"mass_kg": float(self.rigid_mass[0, 0]),
                               "inertia_about_origin_kg_m2": self.rigid_mass[3:, 3:].tolist()},
                "damping_method": self.damping_method or None,
                **({"beams": list(self.beams),
                    "beam_families": list(BEAM_FAMILIES)} if self.beams else {}),
                "modes": modes}

    def to_csv(self, path: str | Path) -> None:
        """One row per mode; units in brackets in every header.

        Columns: mode, frequency, the two decoupling measures, the effective mass fractions
        and their cumulative sums, the effective masses, the kinetic-energy
        shares per body, per direction and per body DOF, and the
        strain-energy shares per mount.
        """
        header = ["mode [1]", "frequency [Hz]", "decoupling [1]", "direction_decoupling [1]"]
        header += [f"effective_mass_fraction.{d} [1]" for d in DOFS]
        header += [f"cumulative_effective_mass_fraction.{d} [1]" for d in DOFS]
        header += [f"effective_mass.{d} [{'kg*m^2' if r else 'kg'}]"
                   for d, r in zip(DOFS, _ROTATION)]
        header += [f"kinetic_energy_share.{b} [1]" for b in self.bodies]
        header += [f"kinetic_energy_share.{d} [1]" for d in DOFS]
        header += [f"kinetic_energy_share.{b}.{d} [1]" for b in self.bodies for d in DOFS]
        header += [f"strain_energy_share.{e} [1]" for e in self.elements]
        header += [f"strain_energy_share.{j} [1]" for j in self.joints
                   if f"{j}" not in self.elements]
        for kind in ("kinetic", "strain"):   # with beams only: per beam, then per family
            header += [f"{kind}_energy_share.{b} [1]" for b in self.beams]
            header += [f"{kind}_energy_share.{b}.{f} [1]" for b in self.beams
                       for f in BEAM_FAMILIES]
        n = len(self.frequencies_hz)
        columns = [np.arange(1, n + 1), self.frequencies_hz, self.decoupling,
                   self.direction_decoupling,
                   self.effective_mass_fraction, self.cumulative_effective_mass_fraction,
                   self.effective_mass, self.kinetic_energy_by_body,
                   self.kinetic_energy_by_direction, self.kinetic_energy.reshape(n, -1),
                   self.strain_energy_by_element,
                   self.strain_energy_by_joint[:, [j not in self.elements for j in self.joints]]]
        for kind in ("kinetic", "strain"):
            columns += [self._beam_shares(kind).sum(axis=2),
                        self._beam_shares(kind).reshape(n, -1)]
        if self.damping_ratio is not None and self.damped_frequencies_hz is not None:
            header[2:2] = ["damping_ratio [1]", "damped_frequency [Hz]"]
            columns[2:2] = [self.damping_ratio, self.damped_frequencies_hz]
        write_csv(path, header, [np.reshape(c, (n, -1)) for c in columns])

    def plot(self, ax=None):
        """Effective mass fractions and their cumulative sums; returns the figure."""
        return plot_with("modal.plot_effective_mass", self, ax=ax)

    def to_table(self, kind: str = "summary", top: int = 3
                 ) -> tuple[list[str], list[list[str]]]:
        """Header and rows of strings for a console table.

        Parameters
        ----------
        kind : {"summary", "effective_mass", "kinetic_energy", "strain_energy"}
            ``summary``: frequency, dominant DOF, decoupling, dominant
            direction with its share, and the ``top``
            largest body and mount energy shares; ``effective_mass``: the
            fraction per base direction with its cumulative sum in
            parentheses; ``kinetic_energy``: the share per body and per
            direction; ``strain_energy``: the share per mount, then per
            isolator group (its mounts summed).
        top : int
            Entries listed per mode in the summary.
        """
        percent = np.vectorize(lambda v: f"{100 * v:.1f}")
        n = len(self.frequencies_hz)
        lead = [[str(k + 1), f"{f:.4g}"] for k, f in enumerate(self.frequencies_hz)]
        head = ["mode", "frequency [Hz]"]
        if kind == "summary":
            def best(values, names):
                order = np.argsort(-values, kind="stable")[:top]
                return ", ".join(f"{names[i]} {100 * values[i]:.0f}%" for i in order)
            rows = [lead[k] + [self.dominant[k], f"{100 * self.decoupling[k]:.1f}",
                               f"{self.dominant_direction[k]} "
                               f"{100 * self.direction_decoupling[k]:.1f}",
                               best(np.r_[self.kinetic_energy_by_body[k],
                                          self.kinetic_energy_by_beam[k]],
                                    (*self.bodies, *self.beams)),
                               best(np.r_[self.strain_energy_by_element[k],
                                          self.strain_energy_by_beam[k]],
                                    (*self.elements, *self.beams))]
                    for k in range(n)]
            return head + ["dominant", "decoupling [%]", "direction [%]", "kinetic energy",
                           "strain energy"], rows
        if kind == "effective_mass":
            fraction = percent(self.effective_mass_fraction)
            cumulative = percent(self.cumulative_effective_mass_fraction)
            rows = [lead[k] + [f"{fraction[k, d]} ({cumulative[k, d]})" for d in range(6)]
                    for k in range(n)]
            return head + [f"{d} [%] (cum.)" for d in DOFS], rows
        if kind == "kinetic_energy":
            values = percent(np.hstack([self.kinetic_energy_by_body,
                                        self.kinetic_energy_by_beam,
                                        self.kinetic_energy_by_direction]))
            return head + [f"{name} [%]" for name in (*self.bodies, *self.beams, *DOFS)], \
                [lead[k] + list(values[k]) for k in range(n)]
        if kind == "strain_energy":
            groups = [j not in self.elements for j in self.joints]
            values = percent(np.hstack([self.strain_energy_by_element,
                                        self.strain_energy_by_joint[:, groups],
                                        self.strain_energy_by_beam]))
            names = [*self.elements, *(j for j, g in zip(self.joints, groups) if g),
                     *self.beams]
            return head + [f"{e} [%]" for e in names], \
                [lead[k] + list(values[k]) for k in range(n)]
        raise SelectionError(f"to_table: unknown kind {kind!r}; use one of summary, "
                             "effective_mass, kinetic_energy, strain_energy")
