"""The report's damping study acts on the isolators (issue 17 trial): by default the isolator
group nearest the gyros' body on its path to the base, and through the damping ratio where the
mounts declare one."""

import numpy as np
from numpy.testing import assert_allclose

import mstmm
from mstmm.environments import RandomSpectrum
from mstmm.report.compute import ReportSettings, _damping_section, default_isolator_joint

TWO_STAGE = {
    "bodies": {"plate": {"mass": 3.0, "centroid": [0, 0, 0.02], "inertia": [0.01, 0.012, 0.02]},
               "sensor": {"mass": 1.0, "centroid": [0.012, -0.007, 0.05],
                          "inertia": [1e-3, 1.2e-3, 1.4e-3]}},
    "joints": {
        "mounts": {"connects": ["base", "plate"],
                   "mounts": [{"at": [x, y, 0], "stiffness": [5e4, 5e4, 1e5],
                               "damping_ratio": 0.05}
                              for x, y in ((.06, .05), (-.06, .05), (.06, -.05), (-.06, -.05))]},
        "sensor_mount": {"connects": ["plate", "sensor"], "at": [0, 0, 0.04],
                         "stiffness": [2e6, 2e6, 2e6, 2e3, 2e3, 2e3],
                         "damping": [40, 40, 40, 0.01, 0.01, 0.01]}}}


def test_the_default_study_joint_is_the_nearest_isolator_group_not_the_sensor_spring():
    model = mstmm.Model.from_dict(TWO_STAGE)
    assert default_isolator_joint(model, "sensor") == "mounts"
    assert default_isolator_joint(model, "plate") == "mounts"
    # the bundled example: its gyros sit on the platform isolators
    example = mstmm.load(mstmm.example_path())
    assert default_isolator_joint(example, "platform") == "platform_isolators"


def test_a_damping_study_on_mounts_declared_by_their_ratio_scales_the_ratio():
    model = mstmm.Model.from_dict(TWO_STAGE)
    psd = RandomSpectrum.from_slopes(20.0, 0.02, [(80.0, 3.0), (500.0, 0.0), (2000.0, -6.0)])
    settings = ReportSettings(excite="base.z", body="sensor", damping_scales=(0.5, 1.0, 2.0))
    section = _damping_section(model, settings, psd, "sensor", "mounts")
    means = np.asarray(section.columns[2])
    # independent: the models with the scaled ratio written in, analysed directly
    for scale, mean in zip((0.5, 1.0, 2.0), means):
        data = {**TWO_STAGE, "joints": {**TWO_STAGE["joints"], "mounts": {
            **TWO_STAGE["joints"]["mounts"],
            "mounts": [{**m, "damping_ratio": 0.05 * scale}
                       for m in TWO_STAGE["joints"]["mounts"]["mounts"]]}}}
        direct = mstmm.Model.from_dict(data).attitude_error_random(
            {"base.z": psd}, "sensor", settings.interval_s, settings.algorithm)
        assert mean > 1e-6      # an asymmetric model: the coning is not zero by symmetry
        assert_allclose(mean, np.linalg.norm(direct.mean_error_rate) * mstmm.units.DEG_PER_H,
                        rtol=1e-6)
