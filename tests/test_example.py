"""The bundled LGSIMU example meets the targets it states."""

import numpy as np
import scipy.linalg

import mstmm


def test_example_file_is_labelled_illustrative():
    text = mstmm.example_path().read_text()
    assert "ILLUSTRATIVE" in text and "25, 46 and 85 Hz" in text


def test_modes_dominating_the_platform_y_response_are_25_46_85_hz():
    """Independent of the tuning script: residues from eigh of the Newton–Euler matrices."""
    model = mstmm.load(mstmm.example_path())
    ne = model.newton_euler
    eigenvalues, vectors = scipy.linalg.eigh(ne.stiffness, ne.mass)
    hz = np.sqrt(eigenvalues) / (2 * np.pi)
    rigid_y = np.zeros(ne.mass.shape[0])
    rigid_y[1::6] = 1.0  # base y translation: every body follows in y, none rotates
    platform_y = 6 * list(model.spec.bodies).index("platform") + 1
    residue = np.abs(vectors[platform_y] * (vectors.T @ ne.mass @ rigid_y))
    below = hz < 200
    top = np.sort(hz[below][np.argsort(residue[below])[-3:]])
    np.testing.assert_allclose(top, [25, 46, 85], rtol=0.01)
    # and MSTMM finds them among all its modes
    found = model.natural_frequencies(200)
    for f in (25, 46, 85):
        assert np.min(np.abs(found - f)) < 0.01 * f


def test_example_is_asymmetric_so_y_excitation_rotates_the_platform():
    model = mstmm.load(mstmm.example_path())
    f = np.geomspace(5, 200, 100)
    h = model.frf(f, "base.y", ["platform.y", "platform.rx", "platform.rz"])
    assert np.abs(h[:, 1:]).max() > 0.1 * np.abs(h[:, 0]).max()  # rad/m vs m/m


def test_gyro_hinge_modes_are_above_200_hz():
    model = mstmm.load(mstmm.example_path())
    shapes = model.mode_shapes(200)
    assert len(shapes.frequencies_hz) == 12  # the platform and foundation rigid modes only
