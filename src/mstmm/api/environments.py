"""The `Model` methods that run vibration, shock and overload environments.

Each is a thin call of the analysis function of the same name (also public
as a free function), with the facade's unit conventions at the edge: base
accelerations in g for translations, rad/s² for rotations.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from ..results import OverloadResult, TransientResponse
from ..units import STANDARD_GRAVITY

if TYPE_CHECKING:
    from ..model.spec import ModelSpec

__all__ = ["EnvironmentAnalyses"]


class EnvironmentAnalyses:
    """Mixin of `Model`: needs ``self.spec`` and the solver accessors of `Model`."""

    if TYPE_CHECKING:  # what `Model` provides
        spec: ModelSpec

        def frf(self, freq_hz: Any, excite: str = ..., response: str | Sequence[str] = ...,
                method: str = ..., quantity: str = ..., per: str | None = ...,
                squeeze: bool | None = ...) -> np.ndarray: ...

    # -- vibration environments (each also a free function of the same name) ----------

    def sine_response(self, sine, responses, quantity: str = "acceleration",
                      method: str = "mstmm"):
        """:func:`mstmm.sine_response` of this model."""
        from ..analyses.frequency.sine import sine_response
        return sine_response(self, sine, responses, quantity, method)

    def random_response(self, inputs, responses, quantity: str = "acceleration",
                        method: str = "mstmm", points: int | None = None, cross_psd=None):
        """:func:`mstmm.random_response` of this model."""
        from ..analyses.random.response import random_response
        return random_response(self, inputs, responses, quantity, method, points, cross_psd)

    def attitude_error_sine(self, sine, body: str, interval: float,
                            algorithm: str = "uncompensated", accelerometer: str | None = None,
                            method: str = "mstmm"):
        """:func:`mstmm.attitude_error_sine` of this model."""
        from ..analyses.attitude.frequency_domain import attitude_error_sine
        return attitude_error_sine(self, sine, body, interval, algorithm, accelerometer, method)

    def attitude_error_random(self, inputs, body: str, interval: float,
                              algorithm: str = "uncompensated",
                              accelerometer: str | None = None, method: str = "mstmm",
                              points: int | None = None):
        """:func:`mstmm.attitude_error_random` of this model."""
        from ..analyses.attitude.frequency_domain import attitude_error_random
        return attitude_error_random(self, inputs, body, interval, algorithm, accelerometer,
                                     method, points)

    def random_rms(self, inputs, responses, quantity: str = "acceleration",
                   method: str = "mstmm", rtol: float | None = None, points: int | None = None,
                   cross_psd=None):
        """:func:`mstmm.random_rms` of this model: RMS only, to a guaranteed relative error
        (adaptive quadrature), without the output PSDs of :meth:`random_response`."""
        from ..analyses.random.rms import DEFAULT_RTOL, random_rms
        return random_rms(self, inputs, responses, quantity, method,
                          DEFAULT_RTOL if rtol is None else rtol, points, cross_psd)

    def transient_response(self, time_s: Any, base_acceleration: Mapping[str, Any],
                  responses: str | Sequence[str], quantity: str = "acceleration",
                  tolerance: float = 1e-4, **options) -> TransientResponse:
        """Response histories to base acceleration, starting from rest.

        Parameters
        ----------
        time_s : Time, array_like or None
            Uniform output axis, s; the result has exactly this axis (unless
            ``end_s`` is given).  Sampled inputs are given on it.  None: the
            analysis fits the axis to the pulses and chooses the end, as
            ``mstmm shock`` does.
        base_acceleration : mapping
            ``{"base.y": a}``.  ``a`` is an array on ``time_s`` or a callable of
            time in s: translations in g, rotations in rad/s².  A pulse, record
            channel or sustained acceleration of :mod:`mstmm.environments`
            (already in SI, built from g) is passed as is.
        responses : str or sequence of str
            ``BODY[.POINT].DOF`` as in :meth:`frf`.
        quantity : str
            ``acceleration`` (absolute, translations in g; default), ``velocity``,
            ``displacement`` or ``relative_...``.
        tolerance : float
            Target relative error of the peaks, 1e-4 by default (down to 1e-7).
        **options
            ``method``, ``step_s``, ``end_s`` (a time, or ``"auto"``: until the
            response has decayed), ``levels``, ``mounts`` of
            :func:`~mstmm.analyses.time.transient.transient_response`.

        Returns
        -------
        TransientResponse
            With ``plot()``, ``to_csv()``, ``to_json()`` and ``srs()``.  For a model with
            snubbers (mounts with ``snubber``) the stepping includes the contact, and
            ``contacts`` lists every engagement (``sway_summary()`` says it in one line).

        Examples
        --------
        >>> import numpy as np, mstmm
        >>> model = mstmm.Model.from_dict({
        ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
        ...                      "stiffness": [4e4] * 6, "damping": [20] * 6}}})
        >>> t = np.arange(0, 0.02, 1e-4)
        >>> a = np.where(t < 0.01, np.sin(np.pi * t / 0.01), 0.0)     # 1 g half-sine
        >>> result = model.transient_response(t, {"base.y": a}, "m.y", end_s=0.1)
        >>> result.units, bool(1.0 < result.peak[0] < 2.0)
        (('g',), True)

        A stop 0.1 mm away (the free response reaches 0.4 mm) catches the mass:

        >>> stopped = mstmm.Model.from_dict({
        ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        ...     "joints": {"k": {"connects": ["m", "base"], "at": [0, 0, 0],
        ...                      "stiffness": [4e4] * 6, "damping": [20] * 6,
        ...                      "travel": "0.1 mm", "snubber": {"stiffness": 4e5}}}})
        >>> caught = stopped.transient_response(t, {"base.y": a}, "m.y", end_s=0.1)
        >>> caught.contacts.axes[0], bool(caught.peak[0] > result.peak[0])
        ('joints.k.mounts[0].y', True)
        """
        from ..analyses.time.transient import transient_response
        si = {name: _acceleration_si(name, value, time_s)
              for name, value in base_acceleration.items()}
        names = [responses] if isinstance(responses, str) else list(responses)
        return transient_response(self.spec, time_s, si, names, quantity, tolerance, **options)

    def static_overload(self, accel_g: float, axis: str = "y",
                        responses: str | Sequence[str] = ()) -> OverloadResult:
        """Static displacement of every body and deflection of every mount under n g.

        Parameters
        ----------
        accel_g : float
            Sustained base acceleration along +axis, g (rad/s² for a rotation axis).
        axis : str
            ``x`` ... ``rz`` (or ``base.y``).
        responses : str or sequence of str
            More points: ``BODY[.POINT].DOF``, or ``beams.NAME[xi].DOF`` inside a beam
            (its exact static deflection under its own inertia); in
            ``OverloadResult.response_values``.

        Raises
        ------
        ModelError
            If the static stiffness leaves a mechanism (a free rigid-body mode).

        Examples
        --------
        >>> import mstmm
        >>> model = mstmm.Model.from_dict({
        ...     "bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
        ...                      "stiffness": [1e5] * 6}}})
        >>> round(float(model.static_overload(15, "y").displacement[0, 1]) * 1e3, 6)   # -m a / k, mm
        -2.941995
        """
        from ..analyses.time.overload import static_overload
        from ..analyses.selection import names_rotation
        from ..errors import TransientError
        if isinstance(accel_g, bool) or not isinstance(accel_g, (int, float, np.floating)) \
                or not np.isfinite(accel_g):
            raise TransientError(f"accel: expected a finite number of g, got {accel_g!r}")
        scale = 1.0 if names_rotation(f"base.{axis.split('.')[-1]}") else STANDARD_GRAVITY
        names = [responses] if isinstance(responses, str) else list(responses)
        return static_overload(self.spec, float(accel_g) * scale, axis, names)

    #: The same methods under the short names of mstmm 0.1's examples.
    transient = transient_response
    overload = static_overload


def _acceleration_si(name: str, value: Any, time_s: Any):
    """A base acceleration given in g (translations) as SI; mstmm's input objects as they are.

    A record channel on the output axis itself becomes its samples (linear between
    them): as a callable, its every sample would be a breakpoint one step apart.
    """
    from ..analyses.selection import names_rotation, parse_excitation
    from ..environments import Pulse, RecordChannel, SustainedAcceleration
    from ..time_axis import Time
    parse_excitation(name)                        # a clear error for a bad DOF name
    if isinstance(value, RecordChannel) and isinstance(time_s, Time) and value.time == time_s:
        return np.asarray(value.values, dtype=float)
    if isinstance(value, (Pulse, RecordChannel, SustainedAcceleration)):
        return value
    scale = 1.0 if names_rotation(name) else STANDARD_GRAVITY
    if callable(value):
        def scaled(t):
            return scale * np.asarray(value(t), dtype=float)
        if hasattr(value, "breakpoints"):
            scaled.breakpoints = value.breakpoints  # type: ignore[attr-defined]  # the kinks
        if hasattr(value, "limits"):
            def limits(t):
                return tuple(scale * np.asarray(v, dtype=float) for v in value.limits(t))
            scaled.limits = limits  # type: ignore[attr-defined]  # left/right at jumps
        return scaled
    return scale * np.asarray(value, dtype=float)

