"""Random RMS and attitude rates of many design points at once: one batched solve per round.

For study metrics: the design points of a :class:`~mstmm.solvers.DesignBatch`
each get their own adaptive panels (their own poles), and every round's new
(point, frequency) pairs are solved in one sweep through the batch's
``members`` argument.  Each point's result is the one
:func:`~mstmm.analyses.random.rms.random_rms` gives for it alone: its
panels are refined by its own errors only.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from ...environments import RandomSpectrum
from ...model.spec import ModelSpec
from ..frequency.frf import FRF_QUANTITIES
from ..attitude.rates import AttitudeRates, attitude_integrand, rates_result
from .rms import (DEFAULT_RTOL, POLE_MARGIN, RmsResult, kinks_hz, modal_poles,
                            psd_integrand, spectra_band)
from .quadrature import DEFAULT_MAX_EVALUATIONS, integrate_adaptive_batch
from ..selection import parse_excitation, parse_response

__all__ = ["design_attitude_rates", "design_modal_poles", "design_random_rms"]


def design_modal_poles(specs: Sequence[ModelSpec], max_hz: float
                       ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """:func:`~mstmm.analyses.random.rms.modal_poles` of each design point (constant
    joints; a small dense eigenproblem per point, done once per batch).

    >>> import mstmm
    >>> from mstmm.model import scale_joint
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> f, _ = design_modal_poles([spec, scale_joint(spec, "platform_isolators", 4.0)], 30.0)
    >>> bool(f[1][0] > f[0][0])
    True
    """
    poles = [modal_poles(spec, max_hz) for spec in specs]
    return [p[0] for p in poles], [p[1] for p in poles]


def design_random_rms(batch, specs: Sequence[ModelSpec], inputs: Mapping[str, RandomSpectrum],
                      responses: str | Sequence[str], quantity: str = "acceleration",
                      rtol: float = DEFAULT_RTOL,
                      poles: tuple[Sequence[np.ndarray], Sequence[np.ndarray]] | None = None,
                      max_evaluations: int = DEFAULT_MAX_EVALUATIONS) -> list[RmsResult]:
    """RMS of responses at every design point of a batch, adaptively, to ``rtol``.

    Parameters
    ----------
    batch : DesignBatch
        Anything with ``base_response(omega, damped, bodies, columns, members)``.
    specs : sequence of ModelSpec
        The points' models, in the batch's order (response points and poles).
    inputs, responses, quantity, rtol, max_evaluations
        As in :func:`~mstmm.analyses.random.rms.random_rms`.
    poles : (list of ndarray, list of ndarray), optional
        Per point, as :func:`design_modal_poles` returns them.

    Returns
    -------
    list of RmsResult
        One per design point.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import RandomSpectrum
    >>> from mstmm.model import scale_joint
    >>> from mstmm.solvers import DesignBatch, RiccatiSolver
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> specs = [scale_joint(spec, "platform_isolators", stiffness=s) for s in (0.5, 2.0)]
    >>> batch = DesignBatch([RiccatiSolver(s) for s in specs])
    >>> psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    >>> soft, stiff = design_random_rms(batch, specs, {"base.y": psd}, "platform.y")
    >>> bool(soft.rms[0] < stiff.rms[0])
    True
    """
    names = [responses] if isinstance(responses, str) else list(responses)
    excites = list(inputs)
    columns = [parse_excitation(e) for e in excites]
    points = [[parse_response(n, spec) for n in names] for spec in specs]
    bodies = list(dict.fromkeys(p.body for p in points[0]))
    where = np.array([bodies.index(p.body) for p in points[0]])
    selectors = np.array([[p.selector for p in row] for row in points])  # (npoint, nresp, 6)
    power = FRF_QUANTITIES.get(quantity, 0)

    def transfer(f_hz: np.ndarray, members: np.ndarray) -> np.ndarray:
        omega = 2 * np.pi * f_hz
        motion = batch.base_response(omega, True, bodies, columns, members)
        out = np.einsum("frij,fri->frj", motion[:, where], selectors[members])
        return out * ((1j * omega) ** power)[:, None, None]

    evaluate, units = psd_integrand(transfer, inputs, names, quantity)
    band, breakpoints = spectra_band(list(inputs.values()))
    pole_hz, width_hz = poles if poles is not None else design_modal_poles(
        specs, POLE_MARGIN * band[1])
    breakpoints = np.r_[breakpoints, kinks_hz(specs[0])]  # the batch has constant joints
    results = integrate_adaptive_batch(evaluate, band, pole_hz, width_hz, breakpoints, rtol=rtol,
                                  max_evaluations=max_evaluations)
    return [RmsResult(tuple(names), units, quantity, q.value, q.error_estimate, q.evaluations,
                      q.frequency_hz, q.integrand, rtol, q) for q in results]


def design_attitude_rates(batch, specs: Sequence[ModelSpec],
                          inputs: Mapping[str, RandomSpectrum], body: str, interval: float,
                          algorithm: str = "uncompensated", accelerometer: str | None = None,
                          rtol: float = DEFAULT_RTOL,
                          poles: tuple[Sequence[np.ndarray], Sequence[np.ndarray]] | None = None,
                          max_evaluations: int = DEFAULT_MAX_EVALUATIONS) -> list[AttitudeRates]:
    """:func:`~mstmm.analyses.attitude.rates.attitude_rates` of every design point of a batch.

    Arguments as in :func:`design_random_rms` and ``attitude_rates``.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import RandomSpectrum
    >>> from mstmm.model import scale_joint
    >>> from mstmm.solvers import DesignBatch, RiccatiSolver
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> specs = [scale_joint(spec, "platform_isolators", damping=d) for d in (0.5, 2.0)]
    >>> batch = DesignBatch([RiccatiSolver(s) for s in specs])
    >>> psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    >>> low, high = design_attitude_rates(batch, specs, {"base.y": psd}, "platform", 2.5e-3)
    >>> bool(abs(high.mean_error_rate).max() < abs(low.mean_error_rate).max())
    True
    """
    columns = {e: parse_excitation(e) for e in inputs}
    rows = [[parse_response(f"{accelerometer}.{a}", spec) for a in "xyz"] for spec in specs
            ] if accelerometer else None
    accel_body = rows[0][0].body if rows else body
    bodies = [body] + ([accel_body] if accel_body != body else [])
    selectors = np.array([[p.selector for p in row] for row in rows]) if rows else None
    order = list(columns.values())

    def motion(f_hz: np.ndarray, excite: str, members: np.ndarray):
        omega = 2 * np.pi * f_hz
        solved = batch.base_response(omega, True, bodies, order, members)
        column = order.index(columns[excite])
        theta = solved[:, 0, 3:, column]
        if selectors is None:
            return theta, None
        point = solved[:, bodies.index(accel_body), :, column]
        accel = np.einsum("fi,fai->fa", point, selectors[members]) * (-omega**2)[:, None]
        return theta, accel

    evaluate, groups = attitude_integrand(motion, inputs, interval, algorithm,
                                          bool(accelerometer))
    band, breakpoints = spectra_band(list(inputs.values()))
    pole_hz, width_hz = poles if poles is not None else design_modal_poles(
        specs, POLE_MARGIN * band[1])
    breakpoints = np.r_[breakpoints, kinks_hz(specs[0])]
    results = integrate_adaptive_batch(evaluate, band, pole_hz, width_hz, breakpoints, rtol=rtol,
                                  groups=groups, max_evaluations=max_evaluations)
    return [rates_result(q.value, q.error_estimate, q.evaluations, q.frequency_hz, body,
                         algorithm, interval, accelerometer) for q in results]
