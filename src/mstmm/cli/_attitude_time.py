"""``mstmm attitude --time-domain``: the strapdown algorithm simulated in time beside the
frequency-domain formula (sine points, or random records with their standard errors)."""

from __future__ import annotations

import numpy as np

from ..errors import SelectionError
from ..frequency import Frequency
from ..units import DEG_PER_H
from ._output import say

__all__ = ["MAX_REALISATIONS", "TIME_DOMAIN_POINTS", "attitude_random_time",
           "attitude_sine_time", "print_time_domain"]


#: Largest sweep simulated point by point with --time-domain (else: its worst grid point).
TIME_DOMAIN_POINTS = 10
#: Most random records simulated by --time-domain --psd: about 15 ms each for a 1 s record
#: of the bundled LGSIMU (measured), so 10,000 take a few minutes; 1e9 would take months.
MAX_REALISATIONS = 10_000


def attitude_sine_time(m, sine_input, body, h, algorithm, result, method) -> dict:
    """Simulate the sweep's frequencies (or its worst point) in time, beside the formula.

    Each grid frequency f is moved to the nearest f' with f' h = p/q, q ≤ 1000, so that a
    whole number of motion periods is a whole number of updates and the simulated mean
    rate is the drift (see :func:`~mstmm.analyses.attitude.time_domain.attitude_error_sine_time`);
    the formula is evaluated at that same f'.
    """
    from fractions import Fraction

    from ..analyses.attitude.time_domain import attitude_error_sine_time
    from ..environments import SineInput
    hz = sine_input.frequency.hz
    if len(hz) <= TIME_DOMAIN_POINTS:
        picks = np.arange(len(hz))
    else:
        picks = np.array([int(np.argmax(np.linalg.norm(result.error_rate, axis=1)))])
    rows = []
    for k in picks:
        f = float(Fraction(float(hz[k]) * h).limit_denominator(1000)) / h
        if f <= 0:
            raise SelectionError(f"--time-domain: {hz[k]:g} Hz is below one cycle per 1000 "
                                 "updates; use a longer --interval or a higher frequency")
        one = SineInput(Frequency(np.array([f])), sine_input.amplitude, sine_input.kind,
                        sine_input.excite)
        theta = m.frf([f], one.excite, [f"{body}.rx", f"{body}.ry", f"{body}.rz"],
                      method=method)[0] * one.displacement[0]
        run = attitude_error_sine_time(theta, f, h, algorithms=(algorithm,), body=body)
        assert run.formula_error_rate is not None  # a sine run has its formula
        sim, formula = run.mean_error_rate[0], run.formula_error_rate[0]
        scale = max(float(np.linalg.norm(formula)), 1e-300)
        rows.append({"grid_frequency_hz": float(hz[k]), "frequency_hz": f,
                     "updates": len(run.time) - 1,
                     "simulated_error_rate_deg_per_h": (sim * DEG_PER_H).tolist(),
                     "formula_error_rate_deg_per_h": (formula * DEG_PER_H).tolist(),
                     "relative_difference": float(np.linalg.norm(sim - formula) / scale)})
    return {"algorithm": algorithm, "interval_s": h, "points": rows}


def attitude_random_time(m, inputs, body, h, algorithm, duration, realisations,
                          method) -> dict:
    """Monte Carlo records through the algorithm, beside the PSD formula, with standard errors."""
    from ..analyses.attitude.time_domain import attitude_error_random_time
    if not (np.isfinite(duration) and duration > 0):
        raise SelectionError(f"--duration {duration!r}: the record length must be > 0 s")
    updates = max(1, int(round(duration / h)))
    run = attitude_error_random_time(m, inputs, body, h, updates * h, realisations=realisations,
                                     algorithms=(algorithm,), method=method)
    # A random run sets every estimate and its formula.
    assert run.standard_error is not None and run.formula_error_rate is not None
    assert run.rotation_rms is not None and run.rotation_rms_standard_error is not None
    assert run.formula_rotation_rms is not None
    return {"algorithm": algorithm, "interval_s": h, "duration_s": updates * h,
            "realisations": run.realisations,
            "simulated_mean_error_rate_deg_per_h": (run.mean_error_rate[0] * DEG_PER_H).tolist(),
            "standard_error_deg_per_h": (run.standard_error[0] * DEG_PER_H).tolist(),
            "formula_mean_error_rate_deg_per_h": (run.formula_error_rate[0] * DEG_PER_H
                                                  ).tolist(),
            "rotation_rms_rad": run.rotation_rms.tolist(),
            "rotation_rms_standard_error_rad": run.rotation_rms_standard_error.tolist(),
            "formula_rotation_rms_rad": run.formula_rotation_rms.tolist()}


def print_time_domain(simulated: dict, sine: bool) -> None:
    def vec(values):
        return np.array2string(np.asarray(values), precision=5)
    if sine:
        for row in simulated["points"]:
            say(f"time domain at {row['frequency_hz']:.6g} Hz ({row['updates']} updates): "
                f"simulated {vec(row['simulated_error_rate_deg_per_h'])} deg/h, formula "
                f"{vec(row['formula_error_rate_deg_per_h'])} deg/h, relative difference "
                f"{row['relative_difference']:.2g}")
        return
    say(f"time domain, {simulated['realisations']} records of {simulated['duration_s']:g} s: "
        f"mean error rate {vec(simulated['simulated_mean_error_rate_deg_per_h'])} ± "
        f"{vec(simulated['standard_error_deg_per_h'])} deg/h (standard error), formula "
        f"{vec(simulated['formula_mean_error_rate_deg_per_h'])} deg/h")

