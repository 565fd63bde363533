import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))

import os  # noqa: E402
import tempfile  # noqa: E402

# The tests never read or write the user's real unit cache (mstmm.units.pint_cache): one
# fresh cache file for this run, inherited by the CLI subprocesses the tests start.
os.environ["MSTMM_UNIT_CACHE"] = str(Path(tempfile.mkdtemp(prefix="mstmm-units-"))
                                     / "units.json")

from hypothesis import settings  # noqa: E402

# CI runs the default profile, derandomized so that a run is repeatable;
# HYPOTHESIS_PROFILE=thorough tries 400 fresh random trees each time.
settings.register_profile("default", max_examples=20, deadline=None, derandomize=True)
settings.register_profile("thorough", max_examples=400, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

