"""One figure of the report with the data behind it, and how its caption becomes HTML.

Captions are plain text: the computing side never writes markup.  ``**text**``
marks what the HTML layer shows in bold (:func:`caption_html` escapes everything
else).
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass
from typing import Sequence

import numpy as np

__all__ = ["Section", "caption_html", "emphasis", "missing_section"]

_BOLD = re.compile(r"\*\*(.+?)\*\*")


@dataclass(frozen=True)
class Section:
    """One figure of the report with the data behind it."""

    title: str
    figure: object                     # matplotlib Figure
    csv_name: str
    header: Sequence[str]
    columns: Sequence[np.ndarray]
    caption: str = ""                  # plain text; **...** is shown in bold
    labels: Sequence[str] = ()         # a name per CSV row where rows are named things

    @property
    def missing(self) -> bool:
        """A section that could not be computed: its title and why, no figure and no CSV."""
        return self.figure is None and not self.header


def missing_section(title: str, csv_name: str, reason: str) -> Section:
    """A section that could not run: the caption says why and how to fix it, in one line.

    >>> missing_section("Fig. 6: shock", "shock-history", "Not computed: no loss factor.").missing
    True
    """
    return Section(title, None, csv_name, (), (), reason)


def emphasis(text: str) -> str:
    """``text`` marked for bold, with any ``*`` of its own kept literal.

    >>> emphasis("PASS"), emphasis("a**b")
    ('**PASS**', '**a\\\\*\\\\*b**')
    """
    return "**" + text.replace("*", "\\*") + "**"


def caption_html(caption: str) -> str:
    """A plain-text caption as HTML: escaped, with ``**...**`` in bold.

    >>> caption_html("verdict **PASS** for <platform.y>")
    'verdict <b>PASS</b> for &lt;platform.y&gt;'
    >>> caption_html(emphasis("2*x") + " kept")
    '<b>2*x</b> kept'
    """
    parts = []
    position = 0
    protected = caption.replace("\\*", "\x00")
    for match in _BOLD.finditer(protected):
        parts.append(html.escape(protected[position:match.start()], quote=False))
        parts.append(f"<b>{html.escape(match.group(1), quote=False)}</b>")
        position = match.end()
    parts.append(html.escape(protected[position:], quote=False))
    return "".join(parts).replace("\x00", "*")
