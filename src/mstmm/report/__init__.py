"""``mstmm report``: one standalone HTML file reproducing the paper's analysis.

`compute` runs the analyses and studies; `html` lays the results out.
"""

from .._optional import require

# Before the imports below (ruff's E402 is off for this file): a missing extra is one
# clear error, not a traceback.
require("plots", "studies", feature="the report (mstmm.report)")

from .compute import ReportData, ReportSettings, compute_report, default_isolator_joint
from .sections import Section
from .html import model_notes, render_html, write_report

__all__ = ["ReportData", "ReportSettings", "Section", "compute_report", "default_isolator_joint",
           "model_notes", "render_html", "write_report"]
