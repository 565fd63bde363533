"""Model methods for decoupling design: modal damping and isolator-group stiffness."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

if TYPE_CHECKING:
    from ..model import ModelSpec
    from ..results import ModeShapes

__all__ = ["DesignAnalyses"]


class DesignAnalyses:
    """Mixed into `mstmm.Model`: needs ``spec``, ``natural_frequencies`` and ``mode_shapes``."""

    spec: "ModelSpec"

    def natural_frequencies(self, max_hz: float, method: str = "mstmm") -> Any:
        raise NotImplementedError

    def mode_shapes(self, max_hz: float, method: str = "mstmm",
                    beam_points: "int | Sequence[float]" = 5) -> "ModeShapes":
        raise NotImplementedError

    def modal_damping(self, max_hz: float, method: str = "mstmm") -> dict:
        """Damping ratios and damped frequencies of the modes below ``max_hz``.

        ``{"frequencies_hz", "damping_ratio", "damped_frequencies_hz", "method"}``: exact
        from the damped pencil for viscous models of at most 600 DOF, else the Rayleigh
        quotient (``method`` says which; :func:`mstmm.analyses.modal.damping.modal_damping`).
        """
        from ..analyses.modal.damping import dense_pencil_applies, modal_damping
        if dense_pencil_applies(self.spec):
            hz, shapes = self.natural_frequencies(max_hz, method), None
        else:
            modes = self.mode_shapes(max_hz, "mstmm" if method == "mstmm-plain" else method)
            hz, shapes = modes.frequencies_hz, modes.shapes
        zeta, damped, how = modal_damping(self.spec, hz, shapes)
        return {"frequencies_hz": hz, "damping_ratio": zeta, "damped_frequencies_hz": damped,
                "method": how}

    def isolator_stiffness(self, joints: Sequence[str] | None = None) -> dict:
        """Each joint's static 6x6 stiffness about the centre of mass it carries, its
        elastic centre and their offset, ``{joint: GroupStiffness}``
        (:func:`mstmm.model.stiffness.isolator_stiffness`)."""
        from ..model.stiffness import isolator_stiffness
        return isolator_stiffness(self.spec, None if joints is None else list(joints))

