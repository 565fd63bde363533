"""Chain runs (consecutive one-body levels in one compiled call) against the level-by-level
path they replace: the same arithmetic, so the same responses to the last bit, on chains
(root at an end and in the middle, gains kept inside runs, a re-rooting at a clamped
subtree resonance) and on branched trees whose branches are long chains; and against an
independent dense solve of the Newton–Euler dynamic stiffness."""

import sys
from pathlib import Path

import numpy as np
import pytest

import mstmm
from mstmm.solvers.riccati import _chain_run
from mstmm.solvers.riccati._chain_run import chain_runs

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from models import chain  # noqa: E402


def spider(legs=3, length=12, seed=0):
    """A platform on the base carrying ``legs`` chains of ``length`` bodies, the last leg
    branching again halfway: runs that end where branches join."""
    data = chain(1, seed=seed)
    rng = np.random.default_rng(seed)
    for leg in range(legs):
        up = "b0"
        for i in range(length):
            name = f"l{leg}_{i}"
            c = [0.05 * (i + 1), 0.04 * leg, 0.01 * np.sin(i + leg)]
            data["bodies"][name] = {"mass": float(rng.uniform(0.5, 1.5)), "centroid": c,
                                    "inertia": [1e-3, 1.1e-3, 0.9e-3]}
            data["joints"][f"h{leg}_{i}"] = {
                "connects": [name, up], "at": [c[0] - 0.025, c[1], c[2]],
                "stiffness": rng.uniform(5e6, 2e7, 3).tolist() + rng.uniform(2e3, 8e3, 3).tolist(),
                "damping": [40, 40, 40, 5e-3, 5e-3, 5e-3]}
            up = name if not (leg == legs - 1 and i == length // 2) else up
    return data


def responses(data, bodies, omega, runs, monkeypatch):
    """Base responses of ``bodies`` with chain runs on or off (a fresh model each time)."""
    with monkeypatch.context() as patch:
        if not runs:
            patch.setattr(_chain_run, "MIN_RUN", 10**9)
        model = mstmm.Model.from_dict(data)
        out = model.riccati.base_response(omega, bodies=bodies)
        used = [chain_runs(plan) for plan in model.riccati.plans._plans.values()]
    return out, used


CASES = {
    "chain, root at the tip": (chain(40), ["b39"]),
    "chain, root off the middle, gains kept in runs": (chain(40), ["b8", "b3", "b37", "b20"]),
    "spider": (spider(), ["l0_11", "l2_11", "b0", "l1_4"]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_chain_runs_give_the_level_path_bit_for_bit(case, monkeypatch):
    data, bodies = CASES[case]
    omega = 2 * np.pi * np.linspace(5, 3000, 41)
    fast, used = responses(data, bodies, omega, True, monkeypatch)
    slow, unused = responses(data, bodies, omega, False, monkeypatch)
    assert any(used) and not any(unused)  # the runs really ran, and really did not
    assert np.array_equal(fast, slow)


def test_chain_runs_through_a_re_rooting_at_a_clamped_subtree_resonance(monkeypatch):
    """An undamped chain whose tip subtree, clamped, resonates on the grid: the frequency
    is re-solved from another root; both paths agree bit for bit, and with a dense solve."""
    data = chain(30, damped=False)
    tip = {"bodies": {k: v for k, v in data["bodies"].items() if int(k[1:]) >= 10},
           "joints": {k: dict(v) for k, v in data["joints"].items() if int(k[1:]) >= 10}}
    tip["joints"]["j10"]["connects"] = ["b10", "base"]
    f_c = mstmm.Model.from_dict(tip).natural_frequencies(20000, method="newton-euler")[0]
    for joint in data["joints"].values():  # a trace of damping: the FRF exists everywhere
        joint["damping"] = [1e-6] * 6
    omega = 2 * np.pi * np.array([0.5 * f_c, f_c, 1.7 * f_c])
    model = mstmm.Model(mstmm.Model.from_dict(data).spec, root="b0")  # as for ["b0", ...]
    assert model.riccati.worst_transmissibility(omega[1:2])[0] > 1e6  # really re-rooted
    fast, _ = responses(data, ["b0", "b29"], omega, True, monkeypatch)
    slow, _ = responses(data, ["b0", "b29"], omega, False, monkeypatch)
    assert np.array_equal(fast, slow)
    dense = model.newton_euler.base_response(omega)  # one dense solve per frequency
    for b, name in enumerate(["b0", "b29"]):
        exact = dense[:, list(data["bodies"]).index(name)]
        scale = np.abs(exact).max(axis=(1, 2))[:, None, None]
        assert np.max(np.abs(fast[:, b] - exact) / scale) < 1e-8
