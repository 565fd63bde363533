"""Animated mode shapes: frame positions from the shapes by small-rotation kinematics, the
scale rule, the symmetric cycle, hover texts from the modal tables, and the PNGs."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal.tables import modal_tables
from mstmm.analyses.modal.modes import ModeShapes
from mstmm.plots._geometry import MODE_SCALE_FRACTION, model_geometry
from mstmm.plots.modes3d import (mode_shape_figure, mode_shape_pngs, modes_figure, modes_html,
                                 write_modes_html)


@pytest.fixture(scope="module")
def example():
    return mstmm.load(mstmm.example_path())


@pytest.fixture(scope="module")
def modes(example):
    return example.mode_shapes(60)


@pytest.fixture(scope="module")
def figure(example, modes):
    return modes_figure(example.spec, modes, phases=8)


def frame(fig, name):
    return next(f for f in fig.frames if f.name == name)


def test_frames_move_the_boxes_rigidly_with_the_shape(example, modes, figure):
    geometry = model_geometry(example.spec)
    scales = figure.layout.meta["scales"]
    for k in (0, 3):
        vertices = frame(figure, f"m{k}p0").data[0]
        moved = np.c_[vertices.x, vertices.y, vertices.z].reshape(-1, 8, 3) / 1e3  # mm -> m
        displacement = moved - geometry.corners
        for b, name in enumerate(example.spec.bodies):
            c = example.spec.bodies[name].centroid
            u, theta = modes.shapes[k, b, :3], modes.shapes[k, b, 3:]
            expected = scales[k] * (u + np.cross(theta, geometry.corners[b] - c))
            # Frames are rounded to 1e-4 mm.
            assert_allclose(displacement[b], expected, rtol=0, atol=6e-8)
        largest = np.linalg.norm(displacement, axis=-1).max()
        assert largest <= MODE_SCALE_FRACTION * geometry.size * (1 + 1e-6)


def test_the_cycle_is_symmetric_and_half_way_is_the_opposite_extreme(example, figure):
    geometry = model_geometry(example.spec)
    cycle = figure.layout.meta["mode_frames"][2]
    assert cycle == ["m2p0", "m2p1", "m2p2", "m2p3", "m2p4", "m2p3", "m2p2", "m2p1"]
    start, half = (np.c_[frame(figure, f"m2p{j}").data[0].x, frame(figure, f"m2p{j}").data[0].y,
                         frame(figure, f"m2p{j}").data[0].z] / 1e3 - geometry.corners.reshape(-1, 3)
                   for j in (0, 4))
    assert_allclose(half, -start, rtol=0, atol=2e-7)
    assert len(figure.frames) == len(figure.layout.meta["mode_frames"]) * 5


def test_hover_texts_and_title_carry_the_modal_tables(example, modes, figure):
    tables = modal_tables(example.spec, modes)
    k = 1
    first = frame(figure, f"m{k}p0")
    body_text = first.data[0].hovertext
    platform = list(example.spec.bodies).index("platform")
    share = tables.kinetic_energy_by_body[k, platform]
    assert f"kinetic energy {100 * share:.1f}%" in body_text[8 * platform]
    mounts = first.data[3].hovertext
    strain = tables.strain_energy_by_element[k]
    assert all(f"strain energy {100 * s:.1f}%" in t for s, t in zip(strain, mounts))
    title = first.layout.title.text
    assert f"Mode {k + 1}: {modes.frequencies_hz[k]:.4g} Hz" in title
    assert f"dominant {tables.dominant[k]}" in title
    # Later phases keep the hover texts of phase 0 (only positions are sent).
    assert frame(figure, f"m{k}p1").data[0].hovertext is None


def test_slider_and_buttons(modes, figure):
    steps = figure.layout.sliders[0].steps
    assert len(steps) == len(modes.frequencies_hz)
    assert steps[0].label == f"1: {modes.frequencies_hz[0]:.4g} Hz"
    assert list(steps[3].args[0]) == ["m3p0"]
    labels = [b.label for b in figure.layout.updatemenus[0].buttons]
    assert labels == ["▶ play", "❚❚ pause"]


def test_html_embeds_the_play_loop(tmp_path, example, modes):
    div = modes_html(example.spec, modes, full_html=False, include_plotlyjs=False)
    assert "plotly_sliderchange" in div and "<html" not in div
    assert "{plot_id}" not in div  # plotly filled in the div id
    page = write_modes_html(example.spec, modes, tmp_path / "modes.html")
    assert page.stat().st_size > 3e6  # plotly.js embedded


def test_bad_arguments(example, modes):
    with pytest.raises(mstmm.SelectionError, match="phases: expected an even number"):
        modes_figure(example.spec, modes, phases=7)
    empty = ModeShapes(np.zeros(0), np.zeros((0, 5, 6)), modes.bodies)
    with pytest.raises(mstmm.SelectionError, match="no mode to draw"):
        modes_figure(example.spec, empty)
    other = modal_tables(example.spec, example.mode_shapes(30))
    with pytest.raises(mstmm.SelectionError, match="tables: its frequencies differ"):
        modes_figure(example.spec, modes, tables=other)
    with pytest.raises(mstmm.SelectionError, match="index: mode 99 does not exist"):
        mode_shape_figure(example.spec, modes, 99)


def test_pngs(tmp_path, example, modes):
    import matplotlib.pyplot as plt
    before = plt.get_fignums()
    paths = mode_shape_pngs(example.spec, modes, tmp_path / "shapes")
    assert [p.name for p in paths] == [f"mode-{k + 1}.png" for k in range(len(paths))]
    assert len(paths) == len(modes.frequencies_hz)
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in paths)
    fig = mode_shape_figure(example.spec, modes, 2)
    assert fig._suptitle.get_text().startswith(f"Mode 3: {modes.frequencies_hz[2]:.4g} Hz")
    assert plt.get_fignums() == before
