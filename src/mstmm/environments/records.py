"""Measured base-acceleration records read from CSV.

File format: a header line, then one row per sample::

    time_s,base.y,base.rx [rad/s^2],base.z [m/s^2]
    0.0,0.0,0.0,0.0
    0.0001,0.52,0.01,3.1

* ``time_s``: sample times in seconds, strictly increasing (required, any column).
* One column per excited base DOF, ``base.x`` … ``base.rz``, each at most once.
* **Units**: a translation column without a unit is in g; a rotation column without a
  unit is in rad/s².  Any other unit goes in square brackets after the name,
  ``base.y [m/s^2]``, ``base.y [mm/s^2]``, ``base.rz [deg/s^2]``, and must be an
  acceleration (translations) or an angular acceleration (rotations).  Any other
  spelling (``base.y_g``, ``base.y(g)``, ``y``) is refused with the way to write it.
* Rows starting with ``#`` and blank rows are skipped.

A non-uniform time step (relative spread above 1e-6) is resampled linearly onto a
uniform grid with the median step, from the first sample to the last whole step
before the last one; the record then says so (``resampled`` and ``note``).  A
record whose resampling would take more than 100 times its rows (at least 10⁶
samples: a gap) is refused with the count and the gap.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..time_axis import Time
from ..errors import ModelError
from ..io import read_input_bytes
from ..model.spec import DOFS
from ..units import STANDARD_GRAVITY, to_si
from ..errors import InputError

__all__ = ["Record", "RecordChannel", "read_record"]

_COLUMN = re.compile(r"^\s*base\.(x|y|z|rx|ry|rz)\s*(?:\[\s*([^\]]+?)\s*\])?\s*$")
_UNIFORM_RTOL = 1e-6
#: A non-uniform record is resampled onto at most this many times its rows (and at least
#: this floor): more means gaps, which resampling would fill with a straight line.
MAX_RESAMPLE_FACTOR = 100
MAX_RESAMPLE_FLOOR = 1_000_000


@dataclass(frozen=True)
class RecordChannel:
    """One DOF of a record: piecewise-linear in time, zero before the start and after the end.

    Examples
    --------
    >>> channel = RecordChannel(Time(0.5, 3), np.array([0.0, 2.0, 0.0]))
    >>> channel(np.array([-1.0, 0.25, 0.5, 1.0, 1.5])).tolist()
    [0.0, 1.0, 2.0, 0.0, 0.0]
    >>> channel.velocity_change
    1.0
    """

    time: Time
    values: np.ndarray

    def __call__(self, t_s: np.ndarray) -> np.ndarray:
        """Acceleration at ``t_s``, SI (linear between samples, 0 outside)."""
        return np.interp(np.asarray(t_s, float), self.time.seconds, self.values, left=0.0,
                         right=0.0)

    def limits(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Left and right limits at ``t_s``, SI: they differ at the first sample (zero
        before it) and at the last (zero after it)."""
        t = np.asarray(t_s, float)
        value = self(t)
        return (np.where(t <= self.time.start, 0.0, value),
                np.where(t >= self.end, 0.0, value))

    @property
    def breakpoints(self) -> np.ndarray:
        """The sample times (the slope may change at each), s."""
        return self.time.seconds

    @property
    def end(self) -> float:
        return self.time.start + self.time.duration

    @property
    def peak(self) -> float:
        """Largest magnitude, SI."""
        return float(np.max(np.abs(self.values)))

    @property
    def velocity_change(self) -> float:
        """∫ a dt of the piecewise-linear record (trapezoid rule, exact for it), m/s."""
        v = self.values
        return float(self.time.step * (np.sum(v) - (v[0] + v[-1]) / 2))


@dataclass(frozen=True)
class Record:
    """A measured base-acceleration record on a uniform time axis.

    Attributes
    ----------
    time : Time
    acceleration : dict of str to ndarray
        ``"base.y"`` → values in SI (m/s², rad/s²), one per sample.
    resampled : bool
        True when the file's step was not uniform and the record was resampled.
    source : str
        The file it came from.
    units : dict of str to str
        The unit each column was given in.
    note : str
        What was done to the data, for the user ("" when nothing).

    Examples
    --------
    >>> record = Record(Time(0.001, 3), {"base.y": np.array([0.0, 9.8, 0.0])})
    >>> record.excites, record["base.y"](np.array([0.0005])).tolist()
    (('base.y',), [4.9])
    """

    time: Time
    acceleration: dict[str, np.ndarray]
    resampled: bool = False
    source: str = ""
    units: dict[str, str] = field(default_factory=dict)
    note: str = ""

    @property
    def excites(self) -> tuple[str, ...]:
        return tuple(self.acceleration)

    def __getitem__(self, excite: str) -> RecordChannel:
        if excite not in self.acceleration:
            raise InputError(f"the record has no column {excite!r}; it has "
                             f"{', '.join(self.acceleration)}", "excite", self.source)
        return RecordChannel(self.time, self.acceleration[excite])


def _column_scale(name: str, unit: str | None, where: str, source: str) -> tuple[str, float]:
    dof = name
    rotation = DOFS.index(dof) >= 3 if dof in DOFS else False
    if unit is None:
        return ("rad/s^2", 1.0) if rotation else ("g", STANDARD_GRAVITY)
    example = "rad/s^2 or deg/s^2" if rotation else "g, m/s^2 or mm/s^2"
    try:  # the one strict unit parser: no arithmetic evaluated, g read as an acceleration
        scale = to_si(f"1 {unit}", "angular_acceleration" if rotation else "acceleration")
    except ModelError:
        raise InputError(f"unit {unit!r} is not an {'angular ' if rotation else ''}"
                         f"acceleration; write e.g. 'base.{dof} [{example.split(' or ')[0]}]' "
                         f"({example})", where, source) from None
    return unit, scale


def read_record(path: str | Path) -> Record:
    """Read a measured record CSV (see the module notes for the format).

    Raises
    ------
    InputError
        One line naming the file and the column or row.

    Examples
    --------
    >>> import tempfile
    >>> file = Path(tempfile.mkdtemp()) / "shock.csv"
    >>> _ = file.write_text("time_s,base.y,base.rz [deg/s^2]\\n0,0,0\\n0.001,2,90\\n")
    >>> record = read_record(file)
    >>> record.excites, record.time.step, record.acceleration["base.y"].tolist()
    (('base.y', 'base.rz'), 0.001, [0.0, 19.6133])
    >>> round(float(record["base.rz"].peak), 6)      # 90 deg/s² in rad/s²
    1.570796
    """
    path = Path(path)
    source = str(path)
    # regular files only, bounded: a FIFO or /dev/zero is refused before it is read
    data = read_input_bytes(path, "record (CSV)", error=InputError)
    if b"\x00" in data:
        raise InputError("this is a binary file, not a CSV text record", source=source)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start}); save the record as a UTF-8 CSV",
                         source=source) from None
    rows = [(i, r) for i, r in enumerate(csv.reader(io.StringIO(text)), 1)
            if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    if not rows:
        raise InputError("the file is empty; expected a header time_s,base.y,... and rows",
                         source=source)
    header_line, header = rows[0]
    names = [c.strip() for c in header]
    if "time_s" not in names:
        raise InputError(f"no time_s column in the header {','.join(names)!r}; the first "
                         "line must name time_s and the base DOFs, e.g. time_s,base.y",
                         f"line {header_line}", source)
    columns: dict[str, tuple[int, str, float]] = {}
    for index, name in enumerate(names):
        if name == "time_s":
            if names.count("time_s") > 1:
                raise InputError("duplicate column 'time_s'", f"column {index + 1}", source)
            continue
        match = _COLUMN.match(name)
        if match is None:
            raise InputError(f"unknown column {name!r}; write base.DOF with DOF one of "
                             f"{', '.join(DOFS)}, and any unit in brackets, e.g. "
                             "'base.y [m/s^2]' (no unit: g, or rad/s^2 for rotations)",
                             f"column {index + 1}", source)
        excite = f"base.{match.group(1)}"
        if excite in columns:
            raise InputError(f"duplicate column for {excite} ({name!r} and "
                             f"{names[columns[excite][0]]!r})", f"column {index + 1}", source)
        unit, scale = _column_scale(match.group(1), match.group(2), f"column {name!r}",
                                    source)
        columns[excite] = (index, unit, scale)
    if not columns:
        raise InputError("no base DOF column; add one such as base.y (g)",
                         f"line {header_line}", source)
    values = np.empty((len(rows) - 1, len(names)))
    for r, (line, row) in enumerate(rows[1:]):
        if len(row) != len(names):
            raise InputError(f"expected {len(names)} values, got {len(row)}", f"row {line}",
                             source)
        for c, cell in enumerate(row):
            try:
                values[r, c] = float(cell)
            except ValueError:
                raise InputError(f"{cell.strip()!r} is not a number", f"row {line}, column "
                                 f"{names[c]!r}", source) from None
            if not np.isfinite(values[r, c]):
                raise InputError(f"{cell.strip()!r} is not finite; fill or remove the sample",
                                 f"row {line}, column {names[c]!r}", source)
    if len(values) < 2:
        raise InputError(f"need at least 2 samples, got {len(values)}", source=source)
    t = values[:, names.index("time_s")]
    steps = np.diff(t)
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 1
        raise InputError(f"time_s must increase strictly; {t[bad]:.9g} s follows "
                         f"{t[bad - 1]:.9g} s",
                         f"row {rows[bad + 1][0]}", source)
    step = float(np.median(steps))
    resampled = bool(np.max(np.abs(steps - step)) > _UNIFORM_RTOL * step)
    signals = {e: values[:, i] * scale for e, (i, _, scale) in columns.items()}
    note = ""
    if resampled:
        n = int(np.floor((t[-1] - t[0]) / step * (1 + 1e-12))) + 1
        if n > max(MAX_RESAMPLE_FACTOR * len(t), MAX_RESAMPLE_FLOOR):
            gap = int(np.argmax(steps))
            raise InputError(
                f"the time step is not uniform, and resampling at the median step {step:.6g} s "
                f"would take {n:.3g} samples for the {len(t)} rows (a gap of {steps[gap]:.6g} s "
                f"after {t[gap]:.9g} s, row {rows[gap + 1][0]}); split the record at its gaps "
                "or resample it onto a uniform step yourself", source=source)
        grid = t[0] + step * np.arange(n)
        signals = {e: np.interp(grid, t, v) for e, v in signals.items()}
        note = (f"time step not uniform ({steps.min():.6g} to {steps.max():.6g} s): resampled "
                f"linearly onto {n} samples at the median step {step:.6g} s")
    else:
        n = len(t)
        step = float((t[-1] - t[0]) / (n - 1))
    for v in signals.values():
        v.setflags(write=False)
    return Record(Time(step, n, float(t[0])), signals, resampled, source,
                  {e: u for e, (_, u, _) in columns.items()}, note)
