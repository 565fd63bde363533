"""Beams in the 3D model view: a line per beam, and a free end's node as a point."""

import numpy as np

import mstmm



def test_beams_are_drawn_between_their_end_points():
    from mstmm.plots.model3d import model_figure
    model = mstmm.Model.from_dict({
        "bodies": {"imu": {"mass": 0.2, "centroid": [0.1, 0, 0], "inertia": [1e-4] * 3}},
        "beams": {"arm": {"connects": ["base", "imu"], "from": [0, 0, 0], "to": [0.1, 0, 0],
                          "E": 7e10, "nu": 0.3, "density": 2700,
                          "section": {"shape": "circle", "diameter": "6 mm"}},
                  "whip": {"connects": ["imu", "free"], "from": [0.1, 0, 0],
                           "to": [0.1, 0, 0.2], "E": 7e10, "nu": 0.3, "density": 2700,
                           "section": {"shape": "circle", "diameter": "2 mm"}}}})
    figure = model_figure(model.spec)
    beams = next(t for t in figure.data if t.name == "beams")
    points = np.array([beams.x, beams.y, beams.z], dtype=float).T
    # in the scene's display unit, mm (the boxes' and mounts' unit)
    expected = [[0, 0, 0], [0.1, 0, 0], [np.nan] * 3, [0.1, 0, 0], [0.1, 0, 0.2], [np.nan] * 3]
    np.testing.assert_allclose(points, 1e3 * np.array(expected))
    assert "2 beams" in figure.layout.title.text


def test_mode_view_draws_each_beam_through_its_exact_deflected_shape():
    # a bare cantilever: the drawn beam at the extreme of mode 1 is the undeformed axis plus
    # the scale times the exact field (ModeShapes.beam_shapes at the same points)
    from mstmm.plots.modes3d import BEAM_POINTS, modes_figure
    model = mstmm.Model.from_dict({"bodies": {}, "beams": {"arm": {
        "connects": ["base", "free"], "from": [0, 0, 0], "to": [0.3, 0, 0],
        "E": 7e10, "nu": 0.33, "density": 2700, "y_axis": [0, 1, 0],
        "section": {"shape": "rectangle", "width": "12 mm", "height": "4 mm"}}}})
    xi = np.linspace(0, 1, BEAM_POINTS)
    modes = model.mode_shapes(200, beam_points=xi)
    figure = modes_figure(model.spec, modes)
    frame = next(f for f in figure.frames if f.name == "m0p0")
    beam = next(t for t in frame.data if t.name == "beams")
    drawn = np.array([beam.x, beam.y, beam.z], dtype=float).T[:-1] / 1e3
    scale = figure.layout.meta["scales"][0]
    expected = xi[:, None] * np.array([0.3, 0, 0]) + scale * modes.beam_shapes[0, 0, :, :3]
    np.testing.assert_allclose(drawn, expected, rtol=0, atol=1e-6)   # (rounded to 1e-4 mm)
    # the largest displacement, at the free end, is 10% of the model size
    np.testing.assert_allclose(np.abs(drawn[-1] - [0.3, 0, 0]).max(), 0.03, rtol=1e-9)
    assert "arm" in next(t for t in figure.data if t.name == "beams").hovertext[0]


def _cantilever():
    return mstmm.Model.from_dict({"bodies": {}, "beams": {"arm": {
        "connects": ["base", "free"], "from": [0, 0, 0], "to": [0.5, 0, 0],
        "E": "200 GPa", "nu": 0.3, "density": "7850 kg/m^3",
        "section": {"shape": "rectangle", "width": "20 mm", "height": "10 mm"}}}})


def _limits(ax):
    return np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])


def test_the_matplotlib_views_of_a_beam_alone_span_the_beam_and_are_not_flat():
    # A cantilever with a free end has no body but its free end's massless node: the limits
    # come from the beam (0 .. 500 mm along x), and no axis is flatter than a tenth of it.
    from mstmm.plots.model3d import model_static_figure
    from mstmm.plots.modes3d import BEAM_POINTS, mode_shape_figure
    model = _cantilever()
    modes = model.mode_shapes(200, beam_points=np.linspace(0, 1, BEAM_POINTS))
    for fig in (model_static_figure(model.spec), mode_shape_figure(model.spec, modes, 0)):
        ax = fig.axes[0]
        limits = _limits(ax)
        span = limits[:, 1] - limits[:, 0]
        assert limits[0, 0] <= 0.0 and limits[0, 1] >= 500.0          # mm, the whole beam
        assert np.all(span >= 0.1 * span.max()), limits
        np.testing.assert_allclose(ax.get_box_aspect() / ax.get_box_aspect().max(),
                                   span / span.max(), rtol=1e-12)    # equal scales
        drawn = [line for line in ax.get_lines() if line.get_linewidth() == 3]
        assert len(drawn) == 1
        x, y, z = drawn[0].get_data_3d()
        for values, (lo, hi) in zip((x, y, z), limits):              # the beam is inside
            assert lo <= np.min(values) and np.max(values) <= hi
    # the mode view draws the deflected beam: the tip moves by 10% of the model size
    x, y, z = drawn[0].get_data_3d()
    assert abs(z[-1]) > 10.0 or abs(y[-1]) > 10.0
