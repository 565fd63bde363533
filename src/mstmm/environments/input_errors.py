"""The error raised for a malformed time-domain input (pulse, record, required SRS).

It lives in :mod:`mstmm.errors` with every other error; re-exported here for old imports.
"""

from __future__ import annotations

from ..errors import InputError

__all__ = ["InputError"]
