"""Animated mode shapes on the 3D model view, and a static PNG of each shape.

Each body moves rigidly with its centroid motion (u, θ) from the mode shape (and each
beam bends along the exact field of the mode, drawn through 21 points of its axis):
a point p of body b goes to p + s cos(φ)(u_b + θ_b × (p − c_b)) over the
phase φ of one cycle (small-rotation kinematics, as in the linear model).
The scale s of each mode makes its largest displacement of a box corner or
mount point 10% of the model size (the diagonal of its bounding box), so
every mode is visible whatever its normalisation; the true amplitude of a
mass-normalised shape has no physical size anyway.

The HTML is one plotly figure with plotly.js embedded once: a slider picks
the mode (shown at its extreme), *play* loops the chosen mode, *pause*
stops.  Hovering a body gives its kinetic-energy share, hovering a mount its
strain-energy share; the title gives the frequency, the dominant DOF, the
decoupling and the largest effective mass fraction (from
:func:`mstmm.analyses.modal.tables.modal_tables`).
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from ..analyses.modal.tables import modal_tables
from ..analyses.modal.modes import ModeShapes
from ..errors import SelectionError
from ..io import atomic_write_bytes, atomic_write_text
from ..model.spec import DOFS, ModelSpec
from ..results.modal import ModalTables
from ._beam_lines import BEAM_POINTS, beam_curves, beam_texts, beam_trace, mode_scales
from ._geometry import (BOX_EDGES, Geometry, display_unit, model_geometry,
                        mount_ends, stiffness_text)
from .model3d import (MOVING_TRACES, _lines, model_axes, scene_arrays, scene_layout,
                      scene_traces)

__all__ = ["BEAM_POINTS", "mode_shape_figure", "mode_shape_pngs", "modes_figure", "modes_html",
           "write_modes_html"]

#: Animation frames per cycle (the cycle is symmetric, so half of them are stored).
PHASES = 16

# Plays the slider's mode while "play" is on: a timer shows the next frame of its cycle,
# each frame an independent "immediate" animation, so a slider move or a slow frame never
# stalls the loop.  plotly fills in {plot_id}.
_PLAY_SCRIPT = """
(function () {
  var gd = document.getElementById('{plot_id}');
  var frames = gd.layout.meta.mode_frames, current = 0, phase = 0, timer = null;
  var options = {frame: {duration: 0, redraw: true}, transition: {duration: 0},
                 mode: 'immediate'};
  function next() {
    var cycle = frames[current];
    phase = (phase + 1) %% cycle.length;
    Plotly.animate(gd, [cycle[phase]], options).catch(function () {});
  }
  function play() { if (timer === null) { timer = setInterval(next, %(duration)d); } }
  function pause() { if (timer !== null) { clearInterval(timer); timer = null; } }
  // The frame on screen, for tests and scripts: <div data-mstmm-frame="m0p3">.
  gd.on('plotly_animatingframe', function (event) {
    gd.setAttribute('data-mstmm-frame', event.name);
  });
  gd.on('plotly_sliderchange', function (event) {
    var index = event.slider.steps.indexOf(event.step);
    if (index >= 0) { current = index; phase = 0; }
  });
  gd.on('plotly_buttonclicked', function (event) {
    if (event.button.label.indexOf('play') >= 0) { play(); } else { pause(); }
  });
  if (%(autoplay)s) { play(); }
})();
"""


def _motions(geometry: Geometry, modes: ModeShapes, phases: int, scales: np.ndarray
             ) -> np.ndarray:
    """Scaled motion (nmodes, nunique, nbodies, 6) at the stored phases."""
    unique = phases // 2 + 1  # cos φ at φ = 2πj/phases, j = 0..phases/2; the rest repeat
    factor = np.cos(2 * np.pi * np.arange(unique) / phases)
    return scales[:, None, None, None] * factor[None, :, None, None] * modes.shapes[:, None]


def _positions(geometry: Geometry, motion: np.ndarray):
    """Corners, springs and named points moved by ``motion`` (..., nbodies, 6)."""
    centroids = geometry.centroids()
    u, theta = motion[..., None, :3], motion[..., None, 3:]
    corners = geometry.corners + u + np.cross(theta, geometry.corners - centroids[:, None])
    springs = mount_ends(geometry, motion)
    index = [geometry.bodies.index(b) for b, _, _ in geometry.points]
    at = np.array([p for _, _, p in geometry.points]).reshape(-1, 3)
    moving = motion[..., index, :]
    points = at + moving[..., :3] + np.cross(moving[..., 3:], at - centroids[index])
    return corners, springs, points


def _texts(geometry: Geometry, tables: ModalTables, k: int) -> tuple[list, list, str]:
    f = tables.frequencies_hz[k]
    head = (f"mode {k + 1}: {f:.4g} Hz, dominant {tables.dominant[k]} "
            f"({100 * tables.decoupling[k]:.0f}%)")
    body = []
    for b, name in enumerate(geometry.bodies):
        share = tables.kinetic_energy[k, b]
        split = ", ".join(f"{d} {100 * v:.0f}%" for d, v in zip(DOFS, share) if abs(v) >= 0.005)
        body.append(f"<b>{name}</b><br>{head}<br>kinetic energy {100 * share.sum():.1f}%"
                    f"<br>({split or 'none'})")
    strain = tables.strain_energy_by_element[k]
    mounts = [f"<b>{m.label}</b><br>{head}<br>strain energy {100 * strain[j]:.1f}%<br>"
              f"{stiffness_text(m.stiffness)}" for j, m in enumerate(geometry.mounts)]
    fraction = tables.effective_mass_fraction[k]
    d = int(np.argmax(fraction))
    workers = np.r_[strain, tables.strain_energy_by_beam[k]]
    names = [m.label for m in geometry.mounts] + list(tables.beams)
    worker = int(np.argmax(workers))
    title = (f"Mode {k + 1}: {f:.4g} Hz, dominant {tables.dominant[k]} "
             f"({100 * tables.decoupling[k]:.0f}% of the kinetic energy; direction "
             f"{tables.dominant_direction[k]} {100 * tables.direction_decoupling[k]:.0f}%)"
             f"<br><sub>most strain energy: {names[worker]} "
             f"{100 * workers[worker]:.0f}%; largest effective mass: base {DOFS[d]} "
             f"{100 * fraction[d]:.1f}% of the total</sub>")
    return body, mounts, title


def _check(spec: ModelSpec, modes: ModeShapes, tables: ModalTables | None) -> ModalTables:
    if not len(modes.frequencies_hz):
        raise SelectionError("modes: no mode to draw; raise max_hz in mode_shapes(max_hz)")
    if tables is None:
        return modal_tables(spec, modes)
    if len(tables.frequencies_hz) != len(modes.frequencies_hz) or not np.allclose(
            tables.frequencies_hz, modes.frequencies_hz, rtol=1e-12, atol=0):
        raise SelectionError("tables: its frequencies differ from the modes'; build it with "
                             "modal_tables(spec, modes) from the same modes")
    return tables


def modes_figure(spec: ModelSpec, modes: ModeShapes, tables: ModalTables | None = None,
                 phases: int = PHASES):
    """Plotly figure animating every mode of ``modes`` on the 3D model view.

    Parameters
    ----------
    spec : ModelSpec
    modes : ModeShapes
        From :meth:`mstmm.Model.mode_shapes`.
    tables : ModalTables, optional
        Its energy shares fill the hover texts; computed if omitted.
    phases : int
        Frames per cycle (even).

    Returns
    -------
    plotly.graph_objects.Figure
        ``layout.meta["mode_frames"][k]`` lists the frame names of one cycle
        of mode k; the play loop of :func:`modes_html` needs it.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> fig = modes_figure(model.spec, model.mode_shapes(30))
    >>> len(fig.layout.sliders[0].steps), len(fig.layout.meta["mode_frames"][0])
    (3, 16)
    """
    import plotly.graph_objects as go
    tables = _check(spec, modes, tables)
    if phases < 2 or phases % 2:
        raise SelectionError(f"phases: expected an even number >= 2, got {phases}")
    geometry = model_geometry(spec)
    _, factor = display_unit(geometry)
    beam_axes, beam_moves = beam_curves(spec, modes)
    scales = mode_scales(geometry, modes, beam_moves)
    motion = _motions(geometry, modes, phases, scales)
    corners, springs, points = _positions(geometry, motion)
    unique = motion.shape[1]
    # beams: polylines through the exact deflected shape, (nmodes, nunique, nbeams, npts, 3)
    phase = np.cos(2 * np.pi * np.arange(unique) / phases)
    beam_lines = beam_axes + (scales[:, None, None, None, None] * phase[None, :, None, None, None]
                              * beam_moves[:, None])
    beam_index = 7 if spec.beams else None   # after the scene's six and "undeformed"
    cycle = list(range(unique)) + list(range(unique - 2, 0, -1))
    frames, mode_frames, steps = [], [], []
    for k in range(len(modes.frequencies_hz)):
        body_text, mount_text, title = _texts(geometry, tables, k)
        for j in range(unique):
            data = _frame_traces(geometry, corners[k, j], springs[k, j], points[k, j])
            layout = None
            if beam_index is not None:
                data.append(beam_trace(beam_lines[k, j], factor,
                                        beam_texts(tables, k) if j == 0 else None))
            if j == 0:
                data[0].hovertext = np.repeat(body_text, 8).tolist()
                data[2].hovertext = np.repeat(mount_text, 5).tolist()
                data[3].hovertext = mount_text
                layout = go.Layout(title={"text": title})
            moving = list(MOVING_TRACES) + ([beam_index] if beam_index is not None else [])
            frames.append(go.Frame(name=f"m{k}p{j}", data=data, traces=moving,
                                   layout=layout))
        mode_frames.append([f"m{k}p{j}" for j in cycle])
        steps.append({"label": f"{k + 1}: {modes.frequencies_hz[k]:.4g} Hz", "method": "animate",
                      "args": [[f"m{k}p0"], {"mode": "immediate", "transition": {"duration": 0},
                                             "frame": {"duration": 0, "redraw": True}}]})
    body_text, mount_text, title = _texts(geometry, tables, 0)
    traces = scene_traces(geometry, corners[0, 0], springs[0, 0], points[0, 0],
                          body_hover=body_text, mount_hover=mount_text)
    edges = np.full((len(geometry.bodies), len(BOX_EDGES), 3, 3), np.nan)
    edges[:, :, :2] = geometry.corners[:, BOX_EDGES]
    edges = edges.reshape(-1, 3) * factor
    if spec.beams:   # the undeformed beams: straight, as in the model view
        edges = np.vstack([edges, _lines(beam_axes[:, [0, -1]]) * factor])
    traces.append(go.Scatter3d(x=edges[:, 0], y=edges[:, 1], z=edges[:, 2], mode="lines",
                               line={"color": "#aaaaaa", "width": 1.5}, hoverinfo="skip",
                               name="undeformed"))
    if beam_index is not None:
        traces.append(beam_trace(beam_lines[0, 0], factor, beam_texts(tables, 0)))
    layout = scene_layout(geometry, title)
    layout["title"]["y"] = 0.97
    layout["scene"]["domain"] = {"y": [0.12, 1.0]}
    layout["meta"] = {"mode_frames": mode_frames, "scales": scales.tolist()}
    layout["sliders"] = [{"active": 0, "steps": steps, "x": 0.2, "len": 0.78, "y": 0.02,
                          "yanchor": "bottom", "currentvalue": {"prefix": "mode "},
                          "pad": {"t": 10, "b": 0}}]
    layout["updatemenus"] = [{"type": "buttons", "direction": "left", "x": 0.02, "y": 0.02,
                              "xanchor": "left", "yanchor": "bottom", "showactive": False,
                              "buttons": [{"label": "▶ play", "method": "skip", "args": []},
                                          {"label": "❚❚ pause", "method": "animate",
                                           "args": [[None], {"mode": "immediate",
                                                             "frame": {"duration": 0}}]}]}]
    layout["legend"] = {"x": 0.0, "y": 0.98, "xanchor": "left", "yanchor": "top",
                        "bgcolor": "rgba(255,255,255,0.7)"}
    layout["margin"] = {"l": 0, "r": 0, "t": 80, "b": 0}
    return go.Figure(traces, layout=layout, frames=frames)


def _frame_traces(geometry, corners, springs, points):
    import plotly.graph_objects as go
    arrays = scene_arrays(geometry, corners, springs, points)
    rounded = [{axis: np.round(v, 4) for axis, v in a.items()} for a in arrays]
    return [go.Mesh3d(**rounded[0])] + [go.Scatter3d(**a) for a in rounded[1:]]


def modes_html(spec: ModelSpec, modes: ModeShapes, tables: ModalTables | None = None, *,
               full_html: bool = True, include_plotlyjs: bool | str = True,
               autoplay: bool = False, frame_ms: int = 60) -> str:
    """HTML of :func:`modes_figure` with its play loop: a page filling the window, or a
    780 px ``<div>`` when not ``full_html``.

    ``include_plotlyjs=False`` leaves plotly.js out, for a page that embeds
    it once for several figures; ``autoplay`` starts looping mode 1.
    """
    script = _PLAY_SCRIPT % {"duration": int(frame_ms), "autoplay": json.dumps(bool(autoplay))}
    return modes_figure(spec, modes, tables).to_html(
        include_plotlyjs=include_plotlyjs, full_html=full_html, auto_play=False,
        default_height="100%" if full_html else "780px",
        post_script=script, config={"displaylogo": False})


def write_modes_html(spec: ModelSpec, modes: ModeShapes, path: str | Path,
                     tables: ModalTables | None = None, autoplay: bool = False) -> Path:
    """Write the mode animation as one standalone HTML file (plotly.js embedded, offline).

    Examples
    --------
    >>> import mstmm, tempfile, pathlib
    >>> model = mstmm.load(mstmm.example_path())
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = write_modes_html(model.spec, model.mode_shapes(30),
    ...                            pathlib.Path(folder) / "modes.html")
    ...     "plotly_sliderchange" in out.read_text()
    True
    """
    atomic_write_text(path, modes_html(spec, modes, tables, autoplay=autoplay))
    return Path(path)


# -- matplotlib ------------------------------------------------------------------------


def mode_shape_figure(spec: ModelSpec, modes: ModeShapes, index: int,
                      tables: ModalTables | None = None):
    """One mode shape at its extreme over the undeformed model, as a matplotlib Figure.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> fig = mode_shape_figure(model.spec, model.mode_shapes(30), 0)
    >>> fig.axes[0].get_zlabel()
    'z [mm]'
    """
    from matplotlib.figure import Figure
    tables = _check(spec, modes, tables)
    if not 0 <= index < len(modes.frequencies_hz):
        raise SelectionError(f"index: mode {index} does not exist; use 0 to "
                             f"{len(modes.frequencies_hz) - 1}")
    geometry = model_geometry(spec)
    beam_axes, beam_moves = beam_curves(spec, modes)
    scale = float(mode_scales(geometry, modes, beam_moves)[index])
    corners, springs, points = _positions(geometry, scale * modes.shapes[index])
    fig = Figure(figsize=(8, 7.5), layout="constrained")
    grid = fig.add_gridspec(2, 1, height_ratios=[12, 1])
    ax = fig.add_subplot(grid[0], projection="3d")
    note = fig.add_subplot(grid[1])
    note.axis("off")
    deflected = beam_axes + scale * beam_moves[index]   # (nbeams, npoints, 3), m
    model_axes(geometry, ax, ghost=True)
    model_axes(geometry, ax, corners, springs, points, extent=deflected)
    if spec.beams:   # straight (undeformed, dashed) and through the exact deflected shape
        _, factor = display_unit(geometry)
        for b in range(len(spec.beams)):
            ghost = beam_axes[b, [0, -1]] * factor
            ax.plot(*ghost.T, color="#aaaaaa", linestyle="--", linewidth=1)
            line = deflected[b] * factor
            ax.plot(*line.T, color="#1f6fb4", linewidth=3,
                    label="beams" if b == 0 else None)
    fig.legend(*ax.get_legend_handles_labels(), loc="outside right upper", fontsize=7,
               frameon=False)
    _, _, title = _texts(geometry, tables, index)
    head, sub = title.replace("</sub>", "").split("<br><sub>")
    fig.suptitle(head, fontsize=9)
    # Bodies and beams together: a beam's own motion holds kinetic energy too.
    names = list(geometry.bodies) + list(tables.beams)
    body = np.r_[tables.kinetic_energy_by_body[index],
                 tables.kinetic_energy_by_beam[index] if tables.beams else []]
    order = np.argsort(-body)[:3]
    note.text(0.0, 1.0, f"{sub}\nkinetic energy: "
             + ", ".join(f"{names[b]} {100 * body[b]:.0f}%" for b in order)
             + "\ndisplacements scaled so the largest is 10% of the model size "
             "(dashed: undeformed)", fontsize=7, va="top", transform=note.transAxes)
    return fig


def mode_shape_pngs(spec: ModelSpec, modes: ModeShapes, directory: str | Path,
                    tables: ModalTables | None = None, prefix: str = "mode",
                    dpi: int = 150) -> list[Path]:
    """Write ``{prefix}-{k}.png`` (k from 1) for every mode, atomically; returns the paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    tables = _check(spec, modes, tables)
    out = []
    for k in range(len(modes.frequencies_hz)):
        fig = mode_shape_figure(spec, modes, k, tables)
        FigureCanvasAgg(fig)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=dpi)
        path = Path(directory) / f"{prefix}-{k + 1}.png"
        atomic_write_bytes(path, buffer.getvalue())
        out.append(path)
    return out
