"""The beams of the 3D mode view: their exact deflected shapes, scales and hover texts."""

from __future__ import annotations

import numpy as np

from ..analyses.modal.beam_modes import beam_deflections
from ..model.spec import ModelSpec
from ..results.modal import BEAM_FAMILIES, ModalTables
from ..results.modes import ModeShapes
from ._geometry import MODE_SCALE_FRACTION, Geometry, mode_scale
from .model3d import _lines

__all__ = ["BEAM_POINTS", "beam_curves", "beam_texts", "beam_trace", "mode_scales"]

#: Points drawn along each beam (the exact deflected shape through them).
BEAM_POINTS = 21


def beam_curves(spec: ModelSpec, modes: ModeShapes) -> tuple[np.ndarray, np.ndarray]:
    """Undeformed beam axes (nbeams, npoints, 3) and their mode displacements
    (nmodes, nbeams, npoints, 3): the exact field of each beam at each mode."""
    xi = np.linspace(0.0, 1.0, BEAM_POINTS)
    axes = np.array([b.start + xi[:, None] * (b.end - b.start) for b in spec.beams]
                    ).reshape(len(spec.beams), BEAM_POINTS, 3)
    if not spec.beams:
        return axes, np.zeros((len(modes.shapes), 0, BEAM_POINTS, 3))
    moved = beam_deflections(spec, 2 * np.pi * np.asarray(modes.frequencies_hz),
                             modes.shapes, xi)
    return axes, moved[..., :3]


def mode_scales(geometry: Geometry, modes: ModeShapes, beams: np.ndarray) -> np.ndarray:
    """Per mode: the largest displacement of a box corner, mount point or beam point
    :data:`MODE_SCALE_FRACTION` of the model size."""
    scales = np.array([mode_scale(geometry, shape) for shape in modes.shapes])
    if beams.size:
        largest = np.linalg.norm(beams, axis=-1).reshape(len(scales), -1).max(axis=1)
        bodies = np.where(scales > 0, MODE_SCALE_FRACTION * geometry.size
                          / np.where(scales > 0, scales, 1.0), 0.0)
        largest = np.maximum(largest, bodies)
        scales = np.where(largest > 0, MODE_SCALE_FRACTION * geometry.size
                          / np.where(largest > 0, largest, 1.0), 0.0)
    return scales


def beam_texts(tables: ModalTables, k: int) -> list[str]:
    """Hover text of each beam: its kinetic and strain energy shares, by family."""
    out = []
    for b, name in enumerate(tables.beams):
        kinetic, strain = tables._beam_shares("kinetic")[k, b], \
            tables._beam_shares("strain")[k, b]
        split = ", ".join(f"{f} {100 * v:.0f}%" for f, v in zip(BEAM_FAMILIES, strain)
                          if abs(v) >= 0.005)
        out.append(f"<b>{name}</b><br>mode {k + 1}: {tables.frequencies_hz[k]:.4g} Hz<br>"
                   f"kinetic energy {100 * kinetic.sum():.1f}%<br>strain energy "
                   f"{100 * strain.sum():.1f}% ({split or 'none'})")
    return out


def beam_trace(lines: np.ndarray, factor: float, hover: list[str] | None):
    """The beams as one polyline trace (display units), hover text per beam."""
    import plotly.graph_objects as go
    flat = np.round(_lines(lines) * factor, 4)
    trace = go.Scatter3d(x=flat[:, 0], y=flat[:, 1], z=flat[:, 2], mode="lines",
                         name="beams", line={"color": "#1f6fb4", "width": 8})
    if hover is not None:
        trace.hovertext = np.repeat(hover, lines.shape[1] + 1).tolist()
        trace.hoverinfo = "text"
    return trace
