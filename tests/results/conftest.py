"""One instance of every result class, computed on a small two-body model."""

import copy

import numpy as np
import pytest

import mstmm
from mstmm.environments import HalfSine, RandomSpectrum, SineInput
from small_models import TWO_BODIES

def build_results() -> dict:
    model = mstmm.Model.from_dict(TWO_BODIES)
    psd = RandomSpectrum.from_slopes(20.0, 0.004, [(80.0, 3.0), (350.0, 0.0), (2000.0, -6.0)])
    sine = SineInput.parse("10:500:60", "1 g", log=True)
    random = model.random_response({"base.y": psd}, ["plate.y", "gyro.y"])
    transient = model.transient_response(np.arange(0, 0.05, 1e-4),
                                         {"base.y": HalfSine.from_g(20, 0.006)},
                                         ["plate.y", "gyro.y"], end_s=0.05)
    from mstmm.analyses.attitude.time_domain import attitude_error_sine_time
    theta = model.frf([40.0], "base.y", ["plate.rx", "plate.ry", "plate.rz"])[0]
    overload = model.static_overload(10, "y")
    snubbed = copy.deepcopy(TWO_BODIES)
    for mount in snubbed["joints"]["iso"]["mounts"]:
        mount.update(travel="0.3 mm", snubber={"stiffness": 6e5, "damping": 20})
    contacts = mstmm.Model.from_dict(snubbed).transient_response(
        np.arange(0, 0.03, 1e-4), {"base.y": HalfSine.from_g(20, 0.006)}, ["plate.y"],
        end_s=0.03).contacts
    assert len(contacts) > 0
    return {
        "ContactTable": contacts,
        "FrequencyResponse": model.frequency_response(np.geomspace(5, 500, 50), "base.y",
                                                      ["plate.y", "gyro.z"]),
        "SineResponse": model.sine_response(sine, ["plate.y", "plate.acc.z"]),
        "RandomResponse": random,
        "IndexVerdict": random.check(rms_limit=2.0),
        "RmsResult": model.random_rms({"base.y": psd}, "plate.y"),
        "AttitudeSineResult": model.attitude_error_sine(sine, "plate", 0.01,
                                                        accelerometer="plate.acc"),
        "AttitudeRandomResult": model.attitude_error_random({"base.y": psd}, "plate", 0.01),
        "AttitudeTimeResult": attitude_error_sine_time(theta * 1e-3, 40.0, 0.01, body="plate"),
        "ModeShapes": model.mode_shapes(500),
        "ModalTables": model.modal_tables(500),
        "TransientResponse": transient,
        "MountTable": transient.mounts,
        "ShockSpectrum": transient.srs([20.0, 50.0, 100.0, 200.0]),
        "OverloadResult": overload,
    }


@pytest.fixture(scope="session")
def every_result() -> dict:
    return build_results()
