"""Exceptions raised by mstmm.

Every error a user can cause is a :class:`MstmmError`.  Each subclasses the
matching built-in so that generic ``except ValueError`` code keeps working,
and each message names where the problem is, what is wrong and how to fix it.
"""

from __future__ import annotations

__all__ = ["DesignBatchError", "FrequencyError", "InputError", "MissingExtraError", "MstmmError",
           "MstmmWarning", "ModelError", "OutputError", "ResultsError", "SearchOptionError",
           "SelectionError", "SolverError", "TimeError", "TransientError"]


class MstmmError(Exception):
    """Base class of every error mstmm raises on purpose."""


class ModelError(MstmmError, ValueError):
    """A model file or dictionary is invalid.

    Parameters
    ----------
    message : str
        What is wrong and how to fix it.
    path : str, optional
        Key path inside the model, e.g. ``joints.upper.mounts[2].stiffness``.
    source : str, optional
        File the model was read from.
    """

    def __init__(self, message: str, path: str = "", source: str = "") -> None:
        self.message = message
        self.path = path
        self.source = source
        super().__init__(self._format())

    def _format(self) -> str:
        where = ": ".join(part for part in (self.source, self.path) if part)
        return f"{where}: {self.message}" if where else self.message

    def with_source(self, source: str) -> "ModelError":
        """Return a copy of this error that names the file it came from."""
        return ModelError(self.message, self.path, source)


class InputError(ModelError):
    """A shock pulse, measured record or required SRS is invalid.

    Subclasses :class:`ModelError` (hence ``MstmmError`` and ``ValueError``);
    ``path`` names the option, column or row, ``source`` the file.
    """

    def with_source(self, source: str) -> "InputError":
        """Return a copy of this error that names the file it came from."""
        return InputError(self.message, self.path, source)


class TransientError(MstmmError, ValueError):
    """A transient request is malformed (input, time axis or size)."""


class SelectionError(MstmmError, KeyError):
    """An excitation, response or body name does not exist in the model."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class SolverError(MstmmError, ArithmeticError):
    """A system is singular or ill-posed at the requested frequencies."""


class DesignBatchError(MstmmError, ValueError):
    """Design variants cannot be swept together (different topology, tabulated joints)."""


class FrequencyError(MstmmError, ValueError):
    """A frequency specification is malformed."""


class TimeError(MstmmError, ValueError):
    """A time axis specification is malformed."""


class ResultsError(MstmmError, RuntimeError):
    """A results file cannot be read, written or resumed."""


class OutputError(MstmmError, OSError):
    """An output file cannot be written (the message names the user's path)."""


class SearchOptionError(MstmmError, ValueError):
    """An option of the natural-frequency search is out of range."""


class MissingExtraError(MstmmError, ImportError):
    """A feature needs an optional dependency that is not installed.

    The message names the extra that brings it and the pip command, e.g.
    ``mstmm sweep needs the studies extra: pip install 'mstmm[studies]'``.
    """


class MstmmWarning(UserWarning):
    """Base class of the warnings mstmm gives: a result is computed, but part of it may not
    mean what it seems (e.g. an SRS above the band a record holds)."""
