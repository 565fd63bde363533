"""Frequency tables: log-log stiffness interpolation, per column (issue 10 item 8)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import ModelError
from mstmm.model import Table


def _model(values, frequency_hz=(10, 100, 1000)):
    return {"bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1e-2] * 3}},
            "joints": {"iso": {"connects": ["base", "m"], "mounts": [
                {"at": [0.05 * np.cos(a), 0.05 * np.sin(a), 0],
                 "stiffness": {"frequency_hz": list(frequency_hz), "values": values}}
                for a in (0, 2.1, 4.2)]}}}


def test_table_interpolates_log_log_between_hand_values():
    # k(f) = k1 (k2/k1)^t, t = ln(f/f1)/ln(f2/f1); held constant outside the table.
    table = Table([10.0, 100.0, 1000.0], [[1e5, 2e5, 3e5, 0, 0, 0], [4e5, 2e5, 6e5, 0, 0, 0],
                                          [4e5, 8e5, 6e5, 0, 0, 0]])
    f = np.array([1.0, 10.0, 10 ** 1.5, 10 ** 1.25, 100.0, 10 ** 2.5, 1000.0, 5000.0])
    out = table(f, log_values=True)
    expected_x = [1e5, 1e5, 2e5, 1e5 * 4 ** 0.25, 4e5, 4e5, 4e5, 4e5]
    expected_y = [2e5, 2e5, 2e5, 2e5, 2e5, 4e5, 8e5, 8e5]
    expected_z = [3e5, 3e5, 3e5 * 2 ** 0.5, 3e5 * 2 ** 0.25, 6e5, 6e5, 6e5, 6e5]
    assert_allclose(out[:, 0], expected_x, rtol=1e-14)
    assert_allclose(out[:, 1], expected_y, rtol=1e-14)
    assert_allclose(out[:, 2], expected_z, rtol=1e-14)
    assert np.all(out[:, 3:] == 0)  # 3-value rows: no rotational stiffness, still zero


def test_a_zero_row_is_refused_by_name_not_zeroing_the_column():
    values = [[1e5, 2e5, 1e5], [1.2e5, 2.4e5, 1.2e5], [1.5e5, 0, 1.5e5]]
    with pytest.raises(ModelError, match=r"joints\.iso\.mounts\[0\]\.stiffness\.values\[2\]\[1\]: "
                                         r"stiffness 0 is not positive while other rows"):
        mstmm.Model.from_dict(_model(values))


def test_a_column_zero_in_every_row_is_a_dof_without_stiffness():
    values = [[1e5, 2e5, 1e5, 0, 5, 0], [1.2e5, 2.4e5, 1.2e5, 0, 6, 0],
              [1.5e5, 3e5, 1.5e5, 0, 7, 0]]
    spec = mstmm.Model.from_dict(_model(values)).spec
    k = spec.joints[0].mounts[0].dynamic_stiffness(2 * np.pi * np.array([10 ** 1.5])).real
    assert_allclose(k[0], [np.sqrt(1.2e5 * 1e5), np.sqrt(2.4e5 * 2e5), np.sqrt(1.2e5 * 1e5),
                           0, np.sqrt(30), 0], rtol=1e-14)


def test_tabulated_model_gives_the_hand_interpolated_stiffness():
    values = [[1e5, 2e5, 1e5], [1.2e5, 2.4e5, 1.2e5], [1.5e5, 3e5, 1.5e5]]
    spec = mstmm.Model.from_dict(_model(values)).spec
    k = spec.joints[0].mounts[0].dynamic_stiffness(2 * np.pi * np.array([300.0])).real
    t = np.log(3.0) / np.log(10.0)
    assert_allclose(k[0, :3], np.array([1.2e5, 2.4e5, 1.2e5]) * 1.25 ** t, rtol=1e-14)


def test_a_programmatic_table_with_a_mixed_column_raises():
    table = Table([1.0, 10.0], [[1e5] * 6, [0.0] + [1e5] * 5])
    with pytest.raises(ModelError, match="column 0 of a stiffness table has non-positive rows"):
        table(np.array([3.0]), log_values=True)
