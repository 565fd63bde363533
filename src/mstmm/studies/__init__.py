"""Design studies: parameter sweeps, Monte Carlo tolerances and isolator tuning.

>>> import mstmm
>>> from mstmm.studies import Study
>>> study = Study.from_dict({
...     "model": str(mstmm.example_path()),
...     "parameters": [{"name": "damping", "mode": "scale", "values": [0.5, 2.0],
...                     "path": "joints.platform_isolators.mounts[*].damping"}],
...     "metrics": [{"kind": "peak_transmissibility", "response": "platform.y"}]})
>>> result = study.run(workers=1)
>>> bool(result.peak_transmissibility[0] > result.peak_transmissibility[1])
True
"""

from .._optional import require

# Before the imports below (ruff's E402 is off for this file): a missing extra is one
# clear error, not a traceback.
require("studies", feature="design studies (mstmm.studies)")

from .evaluate import BatchResult, evaluate_points
from .metrics import METRICS, Metric, Variable, parse_metric
from .parameters import MODES, Parameter
from .runner import SCHEDULER_VARIABLE, Execution, choose_workers, plan_tasks, run_study
from .store import ResultsError
from .study import Study, read_study
from .sensitivity import SensitivityRanking, sensitivity
from .summary import study_summary
from .tune import Target, TuneResult, tune

__all__ = ["BatchResult", "Execution", "METRICS", "MODES", "Metric", "Parameter", "ResultsError",
           "SCHEDULER_VARIABLE", "SensitivityRanking", "Study", "Target", "TuneResult",
           "Variable", "choose_workers", "evaluate_points", "parse_metric", "read_study", "run_study",
           "plan_tasks", "sensitivity", "study_summary", "tune"]
