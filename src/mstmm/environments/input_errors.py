"""The error raised for a malformed time-domain input (pulse, record, required SRS)."""

from __future__ import annotations

from ..errors import ModelError

__all__ = ["InputError"]


class InputError(ModelError):
    """A shock pulse, measured record or required SRS is invalid.

    Subclasses :class:`~mstmm.errors.ModelError` (hence ``MstmmError`` and
    ``ValueError``); ``path`` names the option, column or row, ``source`` the file.
    """

    def with_source(self, source: str) -> "InputError":
        """Return a copy of this error that names the file it came from."""
        return InputError(self.message, self.path, source)
