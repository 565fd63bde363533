"""Benchmark: shock with snubbers against the same shock with the stops open.

    python benchmarks/snubbers.py            # the LGSIMU and chains of 1000 and 5000
    python benchmarks/snubbers.py --quick    # chains of 200 and 1000

* LGSIMU (examples/lgsimu.toml): every mount with a travel gets a snubber (ten times
  the mount's largest translational stiffness, 50 N s/m) unless the example has one;
  a 30 g, 11 ms half-sine along y, the whole transient analysis at its default
  tolerance (automatic step, end and Richardson levels), platform.y and gyro_x.y.
  Target (issue 19 §4): at most 3x the time with the stops open.
* Chains (benchmarks/models.py) with a stop on the base spring (all three axes) at
  half its peak deflection with the stops open, 2000 fixed steps of 10 us (one
  level, as benchmarks/transient.py): t(5000) / t(1000) at most 6.

Times are medians of interleaved repeats (`run.measure_together`), from this one run.
Not a test: CI never runs it.
"""

from __future__ import annotations

import argparse
import copy
import sys
import tomllib
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
import mstmm  # noqa: E402
from mstmm.analyses.time.transient import transient_response  # noqa: E402
from mstmm.environments import HalfSine  # noqa: E402
from mstmm.time_axis import Time  # noqa: E402
from models import chain  # noqa: E402
from run import measure_together  # noqa: E402

EXAMPLE = HERE.parent / "examples" / "lgsimu.toml"


def _open(data: dict) -> dict:
    out = copy.deepcopy(data)
    for joint in out["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount.pop("snubber", None)
    return out


def _snubbed(data: dict) -> dict:
    out = copy.deepcopy(data)
    for joint in out["joints"].values():
        for mount in joint.get("mounts", [joint]):
            if "travel" in mount and "snubber" not in mount:
                k = max(mstmm.units.to_si(v, "stiffness") for v in mount["stiffness"][:3])
                mount["snubber"] = {"stiffness": 10 * k, "damping": 50.0}
    return out


def lgsimu(repeats: int) -> None:
    data = tomllib.loads(EXAMPLE.read_text())
    models = {"stops open": mstmm.Model.from_dict(_open(data)),
              "snubbers": mstmm.Model.from_dict(_snubbed(data))}
    pulse = {"base.y": HalfSine.from_g(30, 0.011)}

    def job(model):
        return lambda: model.transient_response(None, pulse, ["platform.y", "gyro_x.y"])
    jobs = [job(m) for m in models.values()]
    for go in jobs:
        go()                                    # compile and cache the kernels
    results = measure_together(jobs, repeats=repeats)
    base = results[0][0]
    for (name, _), (seconds, memory, result) in zip(models.items(), results):
        events = len(result.contacts) if result.contacts is not None else 0
        print(f"LGSIMU 30 g 11 ms | {name} | {seconds:.3g} s | {seconds / base:.2f}x | "
              f"{memory:.0f} MiB | {events} contact events | steps {result.step_s:.3g} s | "
              f"platform.y {result.peak[0]:.4g} g")
        if events:
            print(f"    {result.sway_summary()}")


def chains(sizes, repeats: int, nsteps: int = 2000) -> None:
    times = {}
    axis = Time(1e-5, nsteps + 1)
    a = 30 * 9.80665 * np.where(axis.seconds < 0.005, np.sin(np.pi * axis.seconds / 0.005), 0.0)
    for n in sizes:
        data = chain(n)
        free = transient_response(mstmm.Model.from_dict(data).spec, axis, {"base.y": a},
                                  [f"b{n - 1}.y"], step_s=1e-5, end_s=axis.duration, levels=1)
        travel = 0.5 * float(free.mounts.peak_deflection[0].max())
        data["joints"]["j0"].update(travel=f"{travel!r} m",
                                    snubber={"stiffness": 1e8, "damping": 100.0})
        spec = mstmm.Model.from_dict(data).spec

        def go():
            return transient_response(spec, axis, {"base.y": a}, [f"b{n - 1}.y"], step_s=1e-5,
                                      end_s=axis.duration, levels=1)
        go()
        (seconds, memory, result), = measure_together([go], repeats=repeats)
        times[n] = seconds
        print(f"chain N={n}, {nsteps} steps, stop on j0 | {seconds:.3g} s | "
              f"{seconds / times[sizes[0]]:.2f}x of N={sizes[0]} | {memory:.0f} MiB | "
              f"{len(result.contacts)} contact events")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    lgsimu(args.repeats)
    chains([200, 1000] if args.quick else [1000, 5000], max(args.repeats // 2, 1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
