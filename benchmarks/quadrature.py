"""Random RMS on the LGSIMU: adaptive pole-aware quadrature against fixed log grids.

One run, printed table.  For the bundled LGSIMU (PSD examples/lgsimu-psd.csv, response
platform.y, base.y input) and the same model with every joint's damping divided by 50:
FRF evaluations, RMS, its true relative error and the reported bound, and wall time.

The reference is the adaptive quadrature at rtol = 1e-12 with the grading laid out in
advance (``levels=None``, a different mesh from the default); the test suite checks the
quadrature against an independent composite Gauss–Legendre rule and 30-digit mpmath.

    PYTHONPATH=src python benchmarks/quadrature.py
"""

from __future__ import annotations

import time

import numpy as np

import mstmm
from mstmm.analyses.attitude.rates import attitude_rates
from mstmm.analyses.random.rms import DEFAULT_RTOL, modal_poles, random_integrand, random_rms
from mstmm.analyses.random.quadrature import integrate_adaptive
from mstmm.environments import RandomSpectrum
from mstmm.model import scale_joint

PSD = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
RESPONSE = "platform.y"


def lgsimu(damping: float) -> mstmm.Model:
    spec = mstmm.load(mstmm.example_path()).spec
    for joint in spec.joints:
        spec = scale_joint(spec, joint.name, damping=damping)
    return mstmm.Model(spec)


def timed(func):
    start = time.perf_counter()
    out = func()
    return out, time.perf_counter() - start


def design_batch(points: int = 40) -> None:
    """A study's batch: isolator stiffness and damping scaled at random, the old metric
    (1000-point grid, one batched solve) against the batched adaptive integral."""
    from mstmm.analyses.random.design import design_random_rms
    from mstmm.analyses.random.grid import analysis_grid, integrate_on_grid
    from mstmm.solvers import DesignBatch, RiccatiSolver

    rng = np.random.default_rng(0)
    base = mstmm.load(mstmm.example_path()).spec
    specs = []
    for s, d in zip(rng.uniform(0.5, 2, points), rng.uniform(0.02, 1, points)):
        spec = scale_joint(base, "platform_isolators", stiffness=s, damping=d)
        specs.append(scale_joint(spec, "foundation_isolators", damping=d))
    batch = DesignBatch([RiccatiSolver(s) for s in specs])
    batch.design_response(np.array([60.0]), ["platform"], [1])  # warm up

    def old():
        grid = analysis_grid([PSD], 1000)
        h = batch.design_response(grid.omega, ["platform"], [1])[:, :, 0, 1, 0]
        psd = np.abs(h) ** 2 * PSD(grid.hz)  # |x/w|² G: acceleration per acceleration
        return np.sqrt(integrate_on_grid(grid.hz, psd.T)), points * len(grid)

    (grid_rms, grid_evals), t_grid = timed(old)
    new, t_new = timed(lambda: design_random_rms(batch, specs, {"base.y": PSD}, RESPONSE))
    exact = np.array([random_rms(mstmm.Model(s), {"base.y": PSD}, RESPONSE, rtol=1e-11).rms[0]
                      for s in specs])
    rms = np.array([r.rms[0] for r in new])
    print(f"design batch of {points} points (damping x 0.02 ... 1): fixed 1000-point grid "
          f"{grid_evals} evaluations, worst error {np.max(abs(grid_rms / exact - 1)):.1e}, "
          f"{t_grid:.2f} s; adaptive {sum(r.evaluations for r in new)} evaluations in "
          f"{max(r.quadrature.rounds for r in new)} rounds, worst error "
          f"{np.max(abs(rms / exact - 1)):.1e}, {t_new:.2f} s")


def main() -> None:
    print(f"{'model':<14} {'method':<22} {'evaluations':>11} {'RMS [g]':>12} "
          f"{'true rel err':>12} {'bound':>9} {'time [s]':>9}")
    for label, damping in (("LGSIMU", 1.0), ("LGSIMU/50", 1 / 50)):
        model = lgsimu(damping)
        model.frf([10.0, 100.0], "base.y", RESPONSE)  # compile and warm up
        poles = modal_poles(model.spec, 4000.0)
        zeta = poles[1] / (2 * poles[0])
        evaluate, _ = random_integrand(model, {"base.y": PSD}, [RESPONSE])
        ref = integrate_adaptive(evaluate, (20.0, 2000.0), *poles, PSD.frequency_hz, rtol=1e-12,
                            levels=None, max_evaluations=10**6)
        exact = float(np.sqrt(ref.value[0]))
        print(f"{label:<14} (modal damping ratios {zeta.min():.2g} ... {zeta.max():.2g}; "
              f"reference {ref.evaluations} evaluations)")
        rows = []
        for points in (1000, 4000, 40000, 400000):
            r, t = timed(lambda: random_rms(model, {"base.y": PSD}, RESPONSE, points=points))
            rows.append((f"fixed grid {points}", r, t))
        for rtol in (DEFAULT_RTOL, 1e-9):
            r, t = timed(lambda: random_rms(model, {"base.y": PSD}, RESPONSE, rtol=rtol))
            rows.append((f"adaptive rtol={rtol:g}", r, t))
        for name, r, t in rows:
            bound = r.rms_error_estimate[0] / exact
            print(f"{'':<14} {name:<22} {r.evaluations:>11} {r.rms[0]:>12.9f} "
                  f"{abs(r.rms[0] / exact - 1):>12.2e} "
                  f"{'-' if np.isnan(bound) else f'{bound:.1e}':>9} {t:>9.3f}")
        grid_time = rows[1][2]
        adaptive_time = rows[4][2]
        print(f"{'':<14} adaptive (default) / fixed 4000: evaluations "
              f"{rows[4][1].evaluations / rows[1][1].evaluations:.2f}, "
              f"time {adaptive_time / grid_time:.2f}")
        old, t_old = timed(lambda: mstmm.attitude_error_random(
            model, {"base.y": PSD}, "platform", 2.5e-3, "two-sample"))
        new, t_new = timed(lambda: attitude_rates(model, {"base.y": PSD}, "platform", 2.5e-3,
                                                  "two-sample"))
        fine = attitude_rates(model, {"base.y": PSD}, "platform", 2.5e-3, "two-sample",
                              rtol=1e-11)
        scale = np.abs(fine.mean_error_rate).max()
        print(f"{'':<14} attitude error rate, two-sample, h = 2.5 ms: fixed 4000 off by "
              f"{np.abs(old.mean_error_rate - fine.mean_error_rate).max() / scale:.1e} in "
              f"{t_old:.3f} s; adaptive {new.evaluations} evaluations off by "
              f"{np.abs(new.mean_error_rate - fine.mean_error_rate).max() / scale:.1e} in "
              f"{t_new:.3f} s (relative to the largest component)")


if __name__ == "__main__":
    main()
    design_batch()
