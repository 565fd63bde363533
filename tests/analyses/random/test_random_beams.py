"""Random response of a model with beams: the adaptive RMS against a dense-grid integral.

The FRFs themselves are checked against an independent FE model
(tests/solvers/test_beam_imu.py); here the quadrature is: sqrt(∫ |H|² G df) on a fine
log grid (trapezoid in ln f, 200,000 points: error below 1e-7 for peaks 1 % wide).
"""

import numpy as np
import pytest

import mstmm
from mstmm.environments.presets import spectrum_from

MODEL = {
    "bodies": {"imu": {"mass": "150 g", "centroid": [0.1, 0.0, 0.01],
                       "inertia": [9e-5, 7e-5, 8e-5]}},
    "beams": {"bracket": {"connects": ["base", "imu"], "from": [0, 0, 0],
                          "to": ["90 mm", 0, 0], "E": "70 GPa", "nu": 0.33,
                          "density": "2700 kg/m^3", "loss_factor": 0.02,
                          "section": {"shape": "rectangle", "width": "12 mm",
                                      "height": "4 mm"}}}}


@pytest.mark.thorough   # 13 s
def test_adaptive_rms_matches_a_dense_grid():
    model = mstmm.Model.from_dict(MODEL, kernels="numpy")
    psd = spectrum_from("gevs-qualification")
    responses = ["imu.z", "beams.bracket[0.5].z"]
    result = model.random_rms({"base.z": psd}, responses)
    f = np.geomspace(psd.frequency_hz[0], psd.frequency_hz[-1], 200_001)
    h = model.frf(f, "base.z", responses, quantity="acceleration", squeeze=False)
    g = psd(f)
    integrand = np.abs(h) ** 2 * g[:, None] * f[:, None]          # d f = f d ln f
    lnf = np.log(f)
    dense = np.sqrt(np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(lnf)[:, None],
                           axis=0))
    assert np.allclose(np.sqrt(result.mean_square), dense, rtol=2e-6, atol=0)
    assert np.all(result.mean_square_error_estimate <= 1e-6 * result.mean_square)
