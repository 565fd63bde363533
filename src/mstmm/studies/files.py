"""Reading a study file: a regular file of bounded size, UTF-8, and the one-line errors
for what Python's TOML reader cannot say clearly (an integer of thousands of digits)."""

from __future__ import annotations

import re
from pathlib import Path


from ..io import read_input_text

__all__ = ["MAX_STUDY_BYTES", "read_text", "too_long"]

#: Largest study file read, bytes (a list of a million cases fits in it).
MAX_STUDY_BYTES = 64 * 2**20


def read_text(path: Path) -> str:
    """The text of a regular, bounded UTF-8 file (:func:`mstmm.io.read_input_text`): devices,
    FIFOs and huge files are refused before they are read (a FIFO would block, /dev/zero
    never ends)."""
    return read_input_text(path, "study file (TOML)", MAX_STUDY_BYTES, form="TOML text")


def too_long(text: str) -> str:
    """Where an integer of more than 4300 digits is (Python refuses to convert it)."""
    long = re.search(r"\d{4300,}", text)
    if long is None:
        return "a number has more digits than any value needs (over 4300); shorten it"
    number = text.count("\n", 0, long.start()) + 1
    line = text.splitlines()[number - 1]
    key = line.split("=", 1)[0].strip() if "=" in line else ""
    where = f"{key[:40]} (line {number})" if key and key[0] not in "[{" else f"line {number}"
    return (f"{where}: a number of {len(long.group())} digits is longer than any value needs "
            "(Python reads at most 4300); shorten it")
