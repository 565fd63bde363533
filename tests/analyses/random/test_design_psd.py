"""Batched adaptive RMS over design points against one adaptive integral per point."""

import numpy as np
import pytest

import mstmm
from mstmm.analyses.random.design import design_modal_poles, design_random_rms
from mstmm.analyses.random.rms import modal_poles, random_rms
from mstmm.errors import MstmmError
from mstmm.model import scale_joint
from mstmm.solvers import DesignBatch, RiccatiSolver
from psd_reference import PSD


@pytest.fixture(scope="module")
def designs():
    spec = mstmm.load(mstmm.example_path()).spec
    specs = [scale_joint(scale_joint(spec, "platform_isolators", stiffness=s, damping=d),
                         "foundation_isolators", damping=d)
             for s, d in ((0.5, 1.0), (1.0, 0.05), (2.0, 0.3))]
    return specs, DesignBatch([RiccatiSolver(s) for s in specs])


def test_each_point_gets_what_random_rms_gives_it_alone(designs):
    specs, batch = designs
    responses = ["platform.y", "platform.accelerometer_z.x"]
    calls = []

    class Counting:
        def base_response(self, *args):
            calls.append(len(args[0]))
            return batch.base_response(*args)

    together = design_random_rms(Counting(), specs, {"base.y": PSD}, responses)
    assert len(calls) == max(r.quadrature.rounds for r in together)
    assert sum(calls) == sum(r.evaluations for r in together)
    for spec, result in zip(specs, together):
        alone = random_rms(mstmm.Model(spec), {"base.y": PSD}, responses)
        # Same panels (refined by the point's own errors), same FRFs up to roundoff.
        assert result.evaluations == alone.evaluations
        np.testing.assert_allclose(result.mean_square, alone.mean_square, rtol=1e-12)
        assert np.all(result.mean_square_error_estimate <= 1e-6 * result.mean_square)
        assert result.units == alone.units == ("g", "g")


def test_design_poles_are_each_points_poles(designs):
    specs, _ = designs
    f, width = design_modal_poles(specs, 4000.0)
    for spec, fk, wk in zip(specs, f, width):
        f0, w0 = modal_poles(spec, 4000.0)
        np.testing.assert_array_equal(fk, f0)
        np.testing.assert_array_equal(wk, w0)


def test_bad_quantity_is_named(designs):
    specs, batch = designs
    with pytest.raises(MstmmError, match="quantity"):
        design_random_rms(batch, specs, {"base.y": PSD}, "platform.y", quantity="jerk")


def test_batched_attitude_rates_are_each_points_own(designs):
    from mstmm.analyses.attitude.rates import attitude_rates
    from mstmm.analyses.random.design import design_attitude_rates
    specs, batch = designs
    inputs = {"base.y": PSD, "base.z": PSD.scaled_to(2.0)}
    together = design_attitude_rates(batch, specs, inputs, "platform", 2.5e-3, "two-sample",
                                     accelerometer="platform.accelerometer_z")
    for spec, result in zip(specs, together):
        alone = attitude_rates(mstmm.Model(spec), inputs, "platform", 2.5e-3, "two-sample",
                               accelerometer="platform.accelerometer_z")
        assert result.evaluations == alone.evaluations
        for name in ("mean_coning_rate", "mean_error_rate", "mean_sculling_rate",
                     "mean_velocity_error_rate"):
            scale = np.abs(getattr(alone, name)).max()
            np.testing.assert_allclose(getattr(result, name), getattr(alone, name), rtol=0,
                                       atol=1e-12 * scale)
