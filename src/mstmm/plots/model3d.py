"""3D view of a model: inertia-equivalent boxes, mounts, springs, named points, the base.

Two renderings of the same geometry (:mod:`mstmm.plots._geometry`): an
interactive plotly figure (standalone HTML that opens offline) and a static
matplotlib PNG for print.

* Every body is the homogeneous box with its mass and principal moments of
  inertia, along its principal axes, at its centroid
  (:func:`~mstmm.plots._geometry.inertia_box`; a flat or rod-like body is
  clipped to a side of at least 5% of its largest and says so in its hover).
* Every mount is a marker at its point; a spring line runs from one body's
  centroid to the point and on to the other body's centroid (or to the base
  plate), with the stiffness in the hover text.
* The base is a grey plate in the plane of the base mounts.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..io import atomic_write_bytes, atomic_write_text
from ..model.spec import ModelSpec
from ._geometry import (BOX_EDGES, BOX_FACES, BOX_TRIANGLES, Geometry, display_unit,
                        model_geometry, mount_ends, stiffness_text)

__all__ = ["model_axes", "model_figure", "model_html", "model_png", "model_static_figure",
           "write_model_html"]

#: Colours of the bodies, cycled (matplotlib's tab10, which plotly also knows).
COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf")
#: Indices of the traces that move in a mode animation, in :func:`scene_traces` order.
MOVING_TRACES = (0, 1, 2, 3, 4, 5)


def _lines(segments: np.ndarray) -> np.ndarray:
    """(nseg, npts, 3) polylines as one (nseg*(npts+1), 3) array with NaN separators."""
    pad = np.full(segments.shape[:-2] + (segments.shape[-2] + 1, 3), np.nan)
    pad[..., :-1, :] = segments
    return pad.reshape(-1, 3)


def scene_arrays(geometry: Geometry, corners: np.ndarray, springs: np.ndarray,
                 points: np.ndarray) -> list[dict]:
    """Coordinates of the moving traces, in display units, for :func:`scene_traces`.

    Parameters
    ----------
    corners : ndarray, shape (nbodies, 8, 3)
    springs : ndarray, shape (nmounts, 4, 3)
        From :func:`~mstmm.plots._geometry.mount_ends`.
    points : ndarray, shape (npoints, 3)
        Named points.
    """
    _, factor = display_unit(geometry)
    vertices = corners.reshape(-1, 3) * factor
    edges = _lines(corners[:, BOX_EDGES]) * factor
    lines = _lines(springs) * factor
    markers = 0.5 * (springs[:, 1] + springs[:, 2]) * factor
    labels = corners.mean(axis=1) * factor
    named = points.reshape(-1, 3) * factor

    def xyz(a):
        return {"x": a[:, 0], "y": a[:, 1], "z": a[:, 2]}
    return [xyz(vertices), xyz(edges), xyz(lines), xyz(markers), xyz(named), xyz(labels)]


def scene_traces(geometry: Geometry, corners: np.ndarray | None = None,
                 springs: np.ndarray | None = None, points: np.ndarray | None = None,
                 body_hover: list[str] | None = None, mount_hover: list[str] | None = None
                 ) -> list:
    """Plotly traces of the scene: bodies, edges, springs, mounts, points, labels, base.

    The first six follow :data:`MOVING_TRACES`; positions default to the
    undeformed model, hover texts to the model data.
    """
    import plotly.graph_objects as go
    unit, factor = display_unit(geometry)
    corners = geometry.corners if corners is None else corners
    springs = mount_ends(geometry) if springs is None else springs
    points = (np.array([p for _, _, p in geometry.points]).reshape(-1, 3)
              if points is None else points)
    arrays = scene_arrays(geometry, corners, springs, points)
    nb = len(geometry.bodies)
    body_hover = body_hover or [_body_text(geometry, b, unit) for b in range(nb)]
    mount_hover = mount_hover or [_mount_text(m, unit, factor) for m in geometry.mounts]
    faces = (BOX_TRIANGLES[None] + 8 * np.arange(nb)[:, None, None]).reshape(-1, 3)
    colour = [COLOURS[b % len(COLOURS)] for b in range(nb)]
    hover_lines = np.repeat(mount_hover, 5).tolist()
    joints = list(dict.fromkeys(m.joint for m in geometry.mounts))
    mount_colour = [COLOURS[(joints.index(m.joint) + nb) % len(COLOURS)]
                    for m in geometry.mounts]
    plate = geometry.plate * factor
    return [
        go.Mesh3d(**arrays[0], i=faces[:, 0], j=faces[:, 1], k=faces[:, 2],
                  facecolor=np.repeat(colour, 12), opacity=0.3, flatshading=True,
                  hovertext=np.repeat(body_hover, 8).tolist(), hoverinfo="text",
                  name="bodies (inertia-equivalent boxes)", showlegend=True),
        go.Scatter3d(**arrays[1], mode="lines", line={"color": "#333333", "width": 2},
                     hoverinfo="skip", name="box edges", showlegend=False),
        go.Scatter3d(**arrays[2], mode="lines", line={"color": "#555555", "width": 3,
                                                      "dash": "dot"},
                     hovertext=hover_lines, hoverinfo="text", name="springs"),
        go.Scatter3d(**arrays[3], mode="markers",
                     marker={"size": 5, "color": mount_colour, "symbol": "diamond",
                             "line": {"color": "#000000", "width": 1}},
                     hovertext=mount_hover, hoverinfo="text", name="joints and mounts"),
        go.Scatter3d(**arrays[4], mode="markers+text",
                     text=[f"{b}.{p}" for b, p, _ in geometry.points],
                     textposition="top center", textfont={"size": 10},
                     marker={"size": 3, "color": "#000000"}, hoverinfo="text",
                     hovertext=[f"{b}.{p}" for b, p, _ in geometry.points],
                     name="named points"),
        go.Scatter3d(**arrays[5], mode="text", text=[f"<b>{b}</b>" for b in geometry.bodies],
                     textfont={"size": 13, "color": "#000000"}, hoverinfo="skip",
                     name="body names", showlegend=False),
        go.Mesh3d(x=plate[:, 0], y=plate[:, 1], z=plate[:, 2], i=[0, 0], j=[1, 2], k=[2, 3],
                  color="#999999", opacity=0.35, hoverinfo="text", hovertext="base",
                  name="base", showlegend=True),
    ]


def _body_text(geometry: Geometry, b: int, unit: str) -> str:
    box, factor = geometry.boxes[b], display_unit(geometry)[1]
    note = "<br>(clipped: flat or rod-like inertia)" if box.clipped else ""
    return (f"<b>{geometry.bodies[b]}</b><br>principal moments ["
            + ", ".join(f"{v:.3g}" for v in box.moments) + "] kg·m²<br>box "
            + " × ".join(f"{v * factor:.3g}" for v in box.sides) + f" {unit}{note}")


def _mount_text(mount, unit: str, factor: float) -> str:
    at = ", ".join(f"{v * factor:.4g}" for v in mount.at)
    return (f"<b>{mount.label}</b><br>{mount.connects[0]} – {mount.connects[1]}<br>"
            f"at [{at}] {unit}<br>{stiffness_text(mount.stiffness)}")


def scene_layout(geometry: Geometry, title: str, eye_distance: float = 2.3) -> dict:
    """Layout: equal axes with units, the base normal up, legend clear of the drawing."""
    unit, _ = display_unit(geometry)
    up = dict(zip("xyz", geometry.normal.tolist()))
    direction = np.array([1.0, 1.0, 1.0]) - 0.45 * geometry.normal
    eye = eye_distance * direction / np.linalg.norm(direction)
    axis = {"showbackground": True, "backgroundcolor": "#f6f6f6", "gridcolor": "#dddddd"}
    return {"title": {"text": title, "x": 0.02, "xanchor": "left"},
            "scene": {"aspectmode": "data",
                      "xaxis": {**axis, "title": {"text": f"x [{unit}]"}},
                      "yaxis": {**axis, "title": {"text": f"y [{unit}]"}},
                      "zaxis": {**axis, "title": {"text": f"z [{unit}]"}},
                      "camera": {"up": up, "eye": dict(zip("xyz", eye.tolist()))}},
            "legend": {"x": 0.0, "y": 0.0, "xanchor": "left", "yanchor": "bottom",
                       "bgcolor": "rgba(255,255,255,0.7)"},
            "margin": {"l": 0, "r": 0, "t": 60, "b": 0}}


def model_figure(spec: ModelSpec):
    """Interactive plotly 3D view of a model.

    Parameters
    ----------
    spec : ModelSpec

    Returns
    -------
    plotly.graph_objects.Figure

    Examples
    --------
    >>> import mstmm
    >>> fig = model_figure(mstmm.load(mstmm.example_path()).spec)
    >>> [trace.name for trace in fig.data][2:4]
    ['springs', 'joints and mounts']
    """
    import plotly.graph_objects as go
    geometry = model_geometry(spec)
    nodes = {end for b in spec.beams for end, free in zip(b.connects, b.free) if free}
    counts = [(len(spec.bodies) - len(nodes), "body", "bodies"),
              (len(spec.joints), "joint", "joints"), (len(spec.beams), "beam", "beams")]
    title = (spec.title or "model") + ": " + ", ".join(
        f"{n} {one if n == 1 else many}" for n, one, many in counts if n or many != "beams")
    traces = list(scene_traces(geometry))
    if spec.beams:  # each beam as a thick line between its end points
        _, factor = display_unit(geometry)
        ends = np.array([[b.start, b.end] for b in spec.beams])
        lines = _lines(ends) * factor
        traces.append(go.Scatter3d(x=lines[:, 0], y=lines[:, 1], z=lines[:, 2], mode="lines",
                                   name="beams", line={"color": "#1f6fb4", "width": 8},
                                   hovertext=[b.name for b in spec.beams for _ in range(3)],
                                   hoverinfo="text"))
    return go.Figure(traces, layout=scene_layout(geometry, title))


def model_html(spec: ModelSpec, *, full_html: bool = True,
               include_plotlyjs: bool | str = True) -> str:
    """HTML of :func:`model_figure`: a page filling the window, or a 720 px ``<div>``.

    ``include_plotlyjs=False`` leaves plotly.js out, for a page that embeds
    it once for several figures.
    """
    return model_figure(spec).to_html(include_plotlyjs=include_plotlyjs, full_html=full_html,
                                      default_height="100%" if full_html else "720px",
                                      config={"displaylogo": False})


def write_model_html(spec: ModelSpec, path: str | Path) -> Path:
    """Write :func:`model_figure` as one standalone HTML file (plotly.js embedded, offline).

    Examples
    --------
    >>> import mstmm, tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = write_model_html(mstmm.load(mstmm.example_path()).spec,
    ...                            pathlib.Path(folder) / "model.html")
    ...     "<script src=" in out.read_text()
    False
    """
    atomic_write_text(path, model_html(spec))
    return Path(path)


# -- matplotlib ------------------------------------------------------------------------


def model_axes(geometry: Geometry, ax, corners: np.ndarray | None = None,
               springs: np.ndarray | None = None, points: np.ndarray | None = None,
               ghost: bool = False, extent: np.ndarray | None = None) -> None:
    """Draw the scene on a matplotlib 3D axis (``ghost``: grey wireframe, for the
    undeformed model under a mode shape).

    The axis limits hold the boxes, the plate, the beams and ``extent`` (more points, m,
    (..., 3): a mode's deflected beams), with equal scales along x, y and z."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    unit, factor = display_unit(geometry)
    corners = (geometry.corners if corners is None else corners) * factor
    springs = (mount_ends(geometry) if springs is None else springs) * factor
    nb = len(geometry.bodies)
    if ghost:
        ax.add_collection3d(Line3DCollection(corners[:, BOX_EDGES].reshape(-1, 2, 3),
                                             colors="#999999", linewidths=0.6,
                                             linestyles="dashed", zorder=2))
        return
    colours = [COLOURS[b % len(COLOURS)] for b in range(nb)]
    # Layers instead of depth sorting, so that labels are never hidden behind a box.
    ax.computed_zorder = False
    ax.add_collection3d(Poly3DCollection(geometry.plate[None] * factor, facecolors="#bbbbbb",
                                         alpha=0.35, edgecolors="#888888", zorder=0))
    ax.add_collection3d(Poly3DCollection(corners[:, BOX_FACES].reshape(-1, 4, 3),
                                         facecolors=np.repeat(colours, 6), alpha=0.3,
                                         edgecolors="#333333", linewidths=0.5, zorder=1))
    segments = np.stack([springs[:, :-1], springs[:, 1:]], axis=2).reshape(-1, 2, 3)
    if len(segments):   # (a model of beams alone has no mount)
        ax.add_collection3d(Line3DCollection(segments, colors="#555555", linewidths=0.8,
                                             linestyles="dotted", zorder=2))
    markers = 0.5 * (springs[:, 1] + springs[:, 2])
    ax.scatter(*markers.T, marker="D", s=14, color="#000000", depthshade=False,
               label="joints and mounts", zorder=3)
    for b, name in enumerate(geometry.bodies):
        ax.plot([], [], "s", color=colours[b], alpha=0.6, label=name)
        centre = corners[b].mean(axis=0)
        ax.text(*centre, name, fontsize=7, ha="center", zorder=5,
                bbox={"facecolor": "white", "alpha": 0.6, "linewidth": 0, "pad": 1})
    if geometry.points:
        named = (np.array([p for _, _, p in geometry.points]) if points is None
                 else points) * factor
        ax.scatter(*named.T, s=6, color="#000000", depthshade=False, zorder=4)
        for (_body, point, _), at in zip(geometry.points, named):
            ax.text(*at, f" {point}", fontsize=6, zorder=4)
    cloud = np.vstack([corners.reshape(-1, 3), geometry.plate * factor,
                       geometry.beams.reshape(-1, 3) * factor,
                       np.zeros((0, 3)) if extent is None else
                       np.reshape(extent, (-1, 3)) * factor])
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    # No axis flatter than a tenth of the longest: a beam alone (no box) spans one axis.
    pad = np.maximum(0.1 * (hi - lo).max() - (hi - lo), 0.0) / 2
    lo, hi = lo - pad, hi + pad
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]))
    ax.set_box_aspect(hi - lo)
    ax.set_xlabel(f"x [{unit}]", fontsize=8)
    ax.set_ylabel(f"y [{unit}]", fontsize=8)
    ax.set_zlabel(f"z [{unit}]", fontsize=8)
    ax.tick_params(labelsize=7)
    vertical = "xyz"[int(np.argmax(np.abs(geometry.normal)))]
    ax.view_init(elev=22, azim=-58, vertical_axis=vertical)


def model_static_figure(spec: ModelSpec):
    """The 3D view as a matplotlib Figure (no pyplot state).

    Examples
    --------
    >>> import mstmm
    >>> model_static_figure(mstmm.load(mstmm.example_path()).spec).axes[0].get_xlabel()
    'x [mm]'
    """
    from matplotlib.figure import Figure
    geometry = model_geometry(spec)
    fig = Figure(figsize=(8, 6.5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    model_axes(geometry, ax)
    _, factor = display_unit(geometry)
    for b, line in enumerate(geometry.beams * factor):
        ax.plot(*line.T, color="#1f6fb4", linewidth=3, label="beams" if b == 0 else None)
    fig.legend(*ax.get_legend_handles_labels(), loc="outside right upper", fontsize=7,
               frameon=False)
    fig.suptitle((spec.title or "model") + " (bodies as inertia-equivalent boxes)",
                 fontsize=10)
    return fig


def model_png(spec: ModelSpec, path: str | Path, dpi: int = 150) -> Path:
    """Write :func:`model_static_figure` as a PNG (atomic)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    fig = model_static_figure(spec)
    FigureCanvasAgg(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    atomic_write_bytes(path, buffer.getvalue())
    return Path(path)
