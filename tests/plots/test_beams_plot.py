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
    expected = [[0, 0, 0], [0.1, 0, 0], [np.nan] * 3, [0.1, 0, 0], [0.1, 0, 0.2], [np.nan] * 3]
    np.testing.assert_allclose(points, expected)
    assert "2 beams" in figure.layout.title.text
