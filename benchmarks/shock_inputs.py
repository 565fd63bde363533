"""Benchmark: the SRS kernel against pyyeti.srs, and the time-domain attitude simulation.

    python benchmarks/shock_inputs.py

Every ratio divides two times measured in this run (medians of interleaved repeats, after a
warm-up call that compiles the numba kernels).  Not a test: CI never runs it.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import mstmm
from mstmm.analyses.attitude.time_domain import attitude_error_random_time, attitude_error_sine_time
from mstmm.environments.srs import octave_frequencies, shock_response_spectrum


def interleaved(funcs, repeats=5):
    for f in funcs:
        f()                                   # warm-up (numba compile, caches)
    times = [[] for _ in funcs]
    for _ in range(repeats):
        for i, f in enumerate(funcs):
            t0 = time.perf_counter()
            f()
            times[i].append(time.perf_counter() - t0)
    return [statistics.median(t) for t in times]


def main() -> None:
    import pyyeti.srs
    rng = np.random.default_rng(0)
    sr = 51200.0
    signal = rng.standard_normal(100_000)
    f = octave_frequencies(10, 10000, 12)      # 120 frequencies, >= 5 points per cycle
    ours, theirs = interleaved([
        lambda: shock_response_spectrum(signal, 1 / sr, f, points_per_cycle=0),
        lambda: pyyeti.srs.srs(signal, sr, f, 10, time="total", rolloff=None, parallel="no")])
    a = shock_response_spectrum(signal, 1 / sr, f, points_per_cycle=0)[2]
    b = pyyeti.srs.srs(signal, sr, f, 10, time="total", rolloff=None, parallel="no")
    print(f"SRS, 1e5 samples x 120 frequencies: mstmm {ours * 1e3:.1f} ms, pyyeti.srs "
          f"(lfilter) {theirs * 1e3:.1f} ms, ratio {theirs / ours:.2f}; max rel. difference "
          f"{np.max(np.abs(a / b - 1)):.1e}")
    sub, = interleaved([lambda: shock_response_spectrum(signal, 1 / sr, f)], repeats=3)
    print(f"SRS with the default 20 points per cycle (sub-steps above 2.56 kHz): "
          f"{sub * 1e3:.1f} ms")
    theta = np.array([1e-4, 0.7e-4 * np.exp(1.1j), 0.3e-4 * np.exp(-0.4j)])
    sine, = interleaved([lambda: attitude_error_sine_time(theta, 137.0, 1e-3,
                                                          min_updates=10_000)], repeats=3)
    print(f"attitude in time, sine, 10^4 updates, both algorithms: {sine * 1e3:.1f} ms")
    model = mstmm.load(mstmm.example_path())
    psd = mstmm.PRESETS["navmat-p9492"].spectrum
    rand, = interleaved([lambda: attitude_error_random_time(
        model, {"base.y": psd}, "platform", 1 / 500, 2.0, realisations=16, seed=1)],
        repeats=1)
    print(f"attitude in time, random, 16 realisations of 2 s (1000 updates each, FRF on 4000 "
          f"lines, formulas included): {rand:.2f} s")


if __name__ == "__main__":
    main()
