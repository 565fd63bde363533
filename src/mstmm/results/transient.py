"""Results of transient (shock) and static overload analyses."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io import write_csv
from ..model.spec import dof_is_rotation
from ..time_axis import Time
from ._base import Result, dataset, plot_with
from .contact import ContactTable

__all__ = ["MountTable", "OverloadResult", "TransientResponse"]


@dataclass(frozen=True)
class MountTable(Result):
    """Peak deflection of every mount against its travel (sway space).

    Attributes
    ----------
    names : tuple of str
        ``joints.J.mounts[i]``.
    peak_deflection : ndarray, shape (nmounts, 3)
        Peak |deflection| per axis x, y, z, m (first body of the joint's
        ``connects`` relative to the second, at the mount point): global axes, or the
        mount's own axes for an oriented mount (``oriented``).
    peak_time_s : ndarray, shape (nmounts, 3) or None
        When each peak occurs (None for a static load).
    travel : tuple of (ndarray (3,) or None)
        Free travel per axis, m, where the model declares it.
    oriented : tuple of bool
        Per mount, whether its x, y, z are its own local axes (a mount with ``axes`` or
        ``axis``: deflections, travel and margins along them) rather than global;
        ``to_dict`` says so as ``"axes": "local"`` or ``"global"``.  Empty: all global.
    peak_positive, peak_negative : ndarray, shape (nmounts, 3), optional
        The largest deflection on the positive side and the largest on the negative
        side (as a positive number), m; 0 where the deflection never goes that way.
        None: only ``peak_deflection`` is known.
    travel_negative : tuple of (ndarray (3,) or None)
        The travel on the negative side where the model gives two sides
        (``travel = {positive, negative}``); empty or None entries: as ``travel``.
    """

    names: tuple[str, ...]
    peak_deflection: np.ndarray
    peak_time_s: np.ndarray | None
    travel: tuple[np.ndarray | None, ...]
    oriented: tuple[bool, ...] = ()
    peak_positive: np.ndarray | None = None
    peak_negative: np.ndarray | None = None
    travel_negative: tuple[np.ndarray | None, ...] = ()

    def _negative_travel(self, k: int) -> np.ndarray | None:
        if self.travel_negative and self.travel_negative[k] is not None:
            return self.travel_negative[k]
        return self.travel[k]

    def margin(self, k: int) -> np.ndarray | None:
        """Travel minus peak deflection per axis (m) of mount ``k``, on the side that has
        less (each side against its own travel); None without travel."""
        t = self.travel[k]
        if t is None:
            return None
        if self.peak_positive is None or self.peak_negative is None:
            return t - self.peak_deflection[k]
        negative = self._negative_travel(k)
        assert negative is not None
        return np.minimum(t - self.peak_positive[k], negative - self.peak_negative[k])

    def passed(self, k: int) -> bool | None:
        margin = self.margin(k)
        return None if margin is None else bool(np.all(margin >= 0))

    @property
    def first_to_bottom_out(self) -> str | None:
        """The mount with the smallest margin ratio (travel − peak) / travel, if any travel."""
        ratios = []
        for k, (t, name) in enumerate(zip(self.travel, self.names)):
            margin, negative = self.margin(k), self._negative_travel(k)
            if t is not None and margin is not None and negative is not None:
                ratios.append((float(np.min(margin / np.minimum(t, negative))), name))
        return min(ratios)[1] if ratios else None

    def to_csv(self, path: str | Path) -> None:
        """One row per mount (numbered as ``mount``): peak deflection, travel and margin per
        axis in mm (NaN where no travel is declared), and when each peak occurs."""
        header = ["mount"] + [f"peak_deflection_{a}_mm" for a in "xyz"] + [
            f"travel_{a}_mm" for a in "xyz"] + [f"margin_{a}_mm" for a in "xyz"]
        travel = np.array([np.full(3, np.nan) if t is None else t for t in self.travel])
        columns = [np.arange(len(self.names)), 1e3 * self.peak_deflection, 1e3 * travel,
                   1e3 * (travel - self.peak_deflection)]
        if self.peak_time_s is not None:
            header += [f"peak_time_{a}_s" for a in "xyz"]
            columns.append(self.peak_time_s)
        write_csv(path, header, columns)

    def plot(self, ax=None):
        """Peak deflection of every mount per axis against its travel; returns the figure."""
        return plot_with("mounts.plot_mount_deflections", self, ax=ax)

    def to_dict(self) -> dict:
        out = {}
        for k, name in enumerate(self.names):
            margin, travel = self.margin(k), self.travel[k]
            out[name] = {"peak_deflection_m": self.peak_deflection[k].tolist(),
                         "travel_m": None if travel is None else travel.tolist(),
                         "margin": None if margin is None else margin.tolist(),
                         "passed": self.passed(k),
                         "axes": "local" if self.oriented and self.oriented[k] else "global"}
            if self.peak_time_s is not None:
                out[name]["peak_time_s"] = self.peak_time_s[k].tolist()
            if self.peak_positive is not None and self.peak_negative is not None:
                out[name]["peak_positive_m"] = self.peak_positive[k].tolist()
                out[name]["peak_negative_m"] = self.peak_negative[k].tolist()
            negative = self._negative_travel(k)
            if negative is not travel and negative is not None:
                out[name]["travel_negative_m"] = negative.tolist()
        return out


@dataclass(frozen=True)
class TransientResponse(Result):
    """Time histories of responses to base acceleration, with peaks and mount deflections.

    Attributes
    ----------
    time : Time
        Output axis (the user's step, to the end time).
    responses : tuple of str
    quantity : str
        ``acceleration``, ``velocity`` or ``displacement`` (absolute) or
        ``relative_*`` (relative to the base's rigid motion).
    units : tuple of str
        Per response: translations' acceleration in g, otherwise SI.
    history : ndarray, shape (nt, nresp)
        In ``units``.
    peak, peak_time_s : ndarray, shape (nresp,)
        Signed extreme value (refined between samples) and when it occurs.
    error_estimate : ndarray, shape (nresp,)
        Estimated absolute error of ``peak``, in ``units``.
    inputs : tuple of str
        Excited base DOFs (``base.y``).
    input_history : ndarray, shape (nt, ninputs)
        Base acceleration on the output axis (m/s² and rad/s²).
    mounts : MountTable
    method : str
        ``step`` (Newmark on the tree, Richardson-extrapolated) or ``fft``.
    step_s : float
        Finest solver step (``step``) or sample step (``fft``).
    note : str
        What the analysis did that the user should know ("" when nothing), e.g. a
        pulse sampled because no output step fits its times.
    input_functions : tuple
        Per input, the callable it was given as (a pulse, a record channel), or None
        for samples; :meth:`srs` takes the input's SRS from it, exactly.
    contacts : ContactTable, optional
        The snubber contact events (None: the model has no snubbers, or the FFT
        route, which keeps the stops open).
    """

    time: Time
    responses: tuple[str, ...]
    quantity: str
    units: tuple[str, ...]
    history: np.ndarray
    peak: np.ndarray
    peak_time_s: np.ndarray
    error_estimate: np.ndarray
    inputs: tuple[str, ...]
    input_history: np.ndarray
    mounts: MountTable
    method: str
    step_s: float
    note: str = ""
    input_functions: tuple = ()
    contacts: ContactTable | None = None

    def sway_summary(self) -> str:
        """The sway-space answer in one line: without contact the first mount to bottom
        out (or "within travel"); with contact where and when a stop closes, its peak
        force and the peak of each response, e.g. ``joints.upper.mounts[2].y bottoms out
        at 4 mm at 12.3 ms; snubber force 812 N peak (...); platform.y 94.9 g``."""
        peaks = "; ".join(f"{name} {self.peak[i]:.4g} {self.units[i]}"
                          for i, name in enumerate(self.responses))
        if self.contacts is not None and len(self.contacts):
            return f"{self.contacts.summary()}; {peaks}"
        first = self.mounts.first_to_bottom_out
        if first is None:
            return peaks
        k = self.mounts.names.index(first)
        margin = self.mounts.margin(k)
        assert margin is not None
        state = "within travel" if np.all(margin >= 0) else "BOTTOMS OUT"
        return (f"{state}: smallest margin {float(np.min(margin)) * 1e3:.3g} mm at {first}; "
                f"{peaks}")

    def to_dict(self) -> dict:
        """JSON-ready dictionary with ``time_s``, ``responses`` and ``mounts``; an error
        estimate that could not be formed (one level) is None."""
        return {"time_s": self.time.seconds.tolist(), "quantity": self.quantity,
                "method": self.method, "step_s": self.step_s, "note": self.note,
                "responses": {name: {"units": unit, "peak": float(self.peak[i]),
                                     "peak_time_s": float(self.peak_time_s[i]),
                                     "error_estimate": float(self.error_estimate[i]),
                                     "history": self.history[:, i].tolist()}
                              for i, (name, unit) in enumerate(zip(self.responses,
                                                                   self.units))},
                "mounts": self.mounts.to_dict(),
                "first_to_bottom_out": self.mounts.first_to_bottom_out,
                "contacts": None if self.contacts is None else self.contacts.to_dict(),
                "sway_summary": self.sway_summary()}

    def to_xarray(self):
        """Histories (time_s x response, units per response) and the base input
        (time_s x input, SI), peaks and error estimates as per-response variables."""
        return dataset(
            {"history": (("time_s", "response"), self.history, ", ".join(sorted(set(self.units)))),
             "input_history": (("time_s", "input"), np.asarray(self.input_history), "SI"),
             "peak": (("response",), self.peak, ", ".join(sorted(set(self.units)))),
             "peak_time_s": (("response",), self.peak_time_s, "s"),
             "error_estimate": (("response",), self.error_estimate,
                                ", ".join(sorted(set(self.units))))},
            {"time_s": self.time.seconds, "response": list(self.responses),
             "units": ("response", list(self.units)), "input": list(self.inputs)},
            {"quantity": self.quantity, "method": self.method, "step_s": self.step_s})

    def to_csv(self, path: str | Path) -> None:
        """Time, then each response, units in every header (``platform.y_acceleration_g``)."""
        header = ["time_s"] + [f"{name}_{self.quantity}_{unit_suffix(unit)}"
                               for name, unit in zip(self.responses, self.units)]
        write_csv(path, header, [self.time.seconds, self.history])

    def plot(self, ax=None):
        """Response histories with the base acceleration overlaid; returns the figure."""
        return plot_with("transient.plot_transient_response", self, ax=ax)

    def srs_frequencies(self, per_octave: int = 12) -> np.ndarray:
        """The default SRS frequencies: ``per_octave`` per octave from 10 Hz up to the
        Nyquist frequency of the output step (at most 10 kHz), and for a record input
        up to a tenth of its sample rate (the band it holds)."""
        from ..environments.srs import RECORD_BAND_FRACTION, octave_frequencies
        from ..errors import TransientError
        top = min(10_000.0, 0.5 / self.time.step)
        for function in self.input_functions:
            record_time = getattr(function, "time", None)
            if record_time is not None:
                top = min(top, RECORD_BAND_FRACTION / record_time.step)
        if top <= 10.0:
            raise TransientError(f"srs: the output step {self.time.step:.6g} s (or the "
                                 "record's) resolves nothing above 10 Hz; give frequency_hz "
                                 "or a finer step")
        return octave_frequencies(10.0, top, per_octave)

    def srs(self, frequency_hz=None, q: float = 10.0, requirement=None, **options):
        """Maximax absolute-acceleration SRS of the input(s) and of every response.

        Parameters
        ----------
        frequency_hz : array_like, optional
            Natural frequencies, Hz; by default :meth:`srs_frequencies`.
        q : float
            Quality factor (10 by default).
        requirement : RequiredSRS, optional
            Checked against the first input's SRS and drawn by ``plot()``.
        **options
            Passed to :func:`~mstmm.environments.srs.shock_response_spectrum`.

        Returns
        -------
        ShockSpectrum
            Signals named ``input`` (the first excited DOF; further ones by their
            name, ``base.x``), then each response, translations in g.

        Notes
        -----
        An input given as a callable (a pulse, a record channel) has the exact
        SRS of that callable over the output axis, jumps included; a sampled
        input and the responses are taken as linear between their samples on
        the output axis, which is exact for a record and, for a response, as
        good as its output step.  A record warns (MstmmWarning) for frequencies
        above a tenth of its sample rate.  Only an absolute acceleration has an
        SRS: other quantities raise.

        Examples
        --------
        >>> import numpy as np, mstmm
        >>> from mstmm.environments import HalfSine
        >>> model = mstmm.Model.from_dict({
        ...     "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        ...     "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
        ...                      "stiffness": [4e4] * 6, "damping": [20] * 6}}})
        >>> result = model.transient(np.arange(0, 0.02, 1e-4),
        ...                          {"base.y": HalfSine.from_g(30, 0.01)}, ["m.y"], end_s=0.1)
        >>> spectrum = result.srs([20.0, 100.0])
        >>> spectrum.names, spectrum.units
        (('input', 'm.y'), ('g', 'g'))
        """
        from ..environments.srs import warn_above_record_band
        from ..errors import TransientError
        from ..units import STANDARD_GRAVITY
        from .srs import ShockSpectrum
        if self.quantity != "acceleration":
            raise TransientError(f"srs: the SRS is of absolute acceleration, this result holds "
                                 f"{self.quantity!r}; compute it with quantity='acceleration'")
        if frequency_hz is None:
            frequency_hz = self.srs_frequencies()
        signals, units = {}, []
        functions = self.input_functions or (None,) * len(self.inputs)
        for j, (name, function) in enumerate(zip(self.inputs, functions)):
            signals["input" if j == 0 else name] = (
                function if function is not None else np.asarray(self.input_history)[:, j])
            units.append("rad/s^2" if dof_is_rotation(name) else "g")
            record_time = getattr(function, "time", None)
            if record_time is not None:
                warn_above_record_band(frequency_hz, record_time.step, f"the {name} record")
        for i, (name, unit) in enumerate(zip(self.responses, self.units)):
            signals[name] = self.history[:, i] * (STANDARD_GRAVITY if unit == "g" else 1.0)
            units.append(unit)
        end = self.time.start + self.time.duration
        return ShockSpectrum.compute(signals, self.time.step, frequency_hz, q=q, units=units,
                                     requirement=requirement, span_s=(self.time.start, end),
                                     **options)


@dataclass(frozen=True)
class OverloadResult(Result):
    """Static response to a sustained base acceleration.

    Attributes
    ----------
    acceleration : float
        m/s² along ``axis`` (positive: the base accelerates along +axis).
    axis : str
    bodies : tuple of str
    displacement : ndarray, shape (nbodies, 6)
        Centroid displacement of each body relative to the base, SI (m, rad).
    mounts : MountTable
    contacts : ContactTable, optional
        The snubbers engaged at equilibrium (times NaN: a static load), with their
        penetration and force; None when the model has no snubbers.
    responses : tuple of str
        Points asked for (``BODY[.POINT].DOF``, ``beams.NAME[xi].DOF``).
    response_values : ndarray, shape (nresponses,), optional
        Their static displacement relative to the base, SI (m, rad).
    """

    acceleration: float
    axis: str
    bodies: tuple[str, ...]
    displacement: np.ndarray
    mounts: MountTable
    contacts: ContactTable | None = None
    responses: tuple[str, ...] = ()
    response_values: np.ndarray | None = None

    def to_dict(self) -> dict:
        return {"acceleration_m_s2": self.acceleration, "axis": self.axis,
                "bodies": {name: {"displacement": self.displacement[i].tolist()}
                           for i, name in enumerate(self.bodies)},
                "mounts": self.mounts.to_dict(),
                "first_to_bottom_out": self.mounts.first_to_bottom_out,
                "contacts": None if self.contacts is None else self.contacts.to_dict(),
                "responses": {name: float(value) for name, value in zip(
                    self.responses, () if self.response_values is None
                    else self.response_values)}}

    def to_csv(self, path: str | Path) -> None:
        """One row per body: centroid displacement relative to the base (mm, mrad)."""
        header = ["body"] + [f"{d}_{'mrad' if k >= 3 else 'mm'}"
                             for k, d in enumerate(("x", "y", "z", "rx", "ry", "rz"))]
        write_csv(path, header, [np.arange(len(self.bodies)), 1e3 * self.displacement])

    def plot(self, ax=None):
        """Static deflection of every mount per axis against its travel; the figure."""
        return self.mounts.plot(ax=ax)


def unit_suffix(unit: str) -> str:
    """``m/s^2`` → ``m_s2``: a unit as a CSV header suffix."""
    return unit.replace("/", "_").replace("^", "").replace(" ", "")
