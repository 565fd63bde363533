"""Whole-process start-up of the CLI against a numpy/scipy baseline (issue 13, item 3).

Each command runs as a fresh process, interleaved with the baseline
``python -c "import numpy, scipy.sparse, scipy.linalg"`` so that both see the
same machine load; the table gives medians of wall and CPU (user + sys)
time and their ratios to the baseline.  Run warm (the numba and unit caches
are filled by the first, uncounted, round)::

    python benchmarks/startup.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = str(ROOT / "examples" / "lgsimu.toml")
MSTMM = [sys.executable, "-m", "mstmm.cli"]
COMMANDS = {
    "baseline": [sys.executable, "-c", "import numpy, scipy.sparse, scipy.linalg"],
    "mstmm --help": [*MSTMM, "--help"],
    "mstmm check": [*MSTMM, "check", EXAMPLE],
    "mstmm modes": [*MSTMM, "modes", EXAMPLE, "--max-hz", "200"],
    "mstmm frf": [*MSTMM, "frf", EXAMPLE, "--response", "platform.y"],
}


def _run(command) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env={**os.environ, "PYTHONWARNINGS": "ignore"})
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    for command in COMMANDS.values():  # warm: kernels and unit caches on disk
        _run(command)
    times = {name: [] for name in COMMANDS}
    for _ in range(args.repeats):
        for name, command in COMMANDS.items():
            times[name].append(_run(command))
    base_wall = statistics.median(t[0] for t in times["baseline"])
    base_cpu = statistics.median(t[1] for t in times["baseline"])
    print(f"{'command':<16} {'wall s':>8} {'x base':>7} {'cpu s':>8} {'x base':>7}")
    for name, runs in times.items():
        wall = statistics.median(t[0] for t in runs)
        cpu = statistics.median(t[1] for t in runs)
        print(f"{name:<16} {wall:8.3f} {wall / base_wall:7.2f} {cpu:8.3f} {cpu / base_cpu:7.2f}")


if __name__ == "__main__":
    main()
