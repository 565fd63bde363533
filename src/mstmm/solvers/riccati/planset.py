"""The sweeps of a set of oriented trees: chunking over frequency, re-rooting at clamped
subtree resonances, mode counts with their doubtful-count retries.

`RiccatiSolver` (one model) and `DesignBatch` (stacked variants) both delegate
to a `PlanSet`.
"""

from __future__ import annotations

import warnings
from typing import Iterable, Sequence

import numpy as np

from .plan import Plan
from .sweep import count_sweep, response_sweep

__all__ = ["PlanSet"]

#: Subtree transmissibility above which a frequency is re-solved with another root.
_TRANSMISSIBILITY_LIMIT = 1e6
#: Working-memory budget of one frequency chunk, bytes.
_CHUNK_BYTES = 24 * 2**20
#: Memory budget of the gains kept on the paths to the wanted bodies, bytes.
_KEPT_BYTES = 512 * 2**20
#: Relative frequency shifts at which a doubtful mode count is re-taken.
_COUNT_SHIFTS = (0.0, 3e-14, -5e-14, 8e-14)


class PlanSet:
    """The oriented trees of one model (or of a stacked design batch) and their sweeps.

    ``rooted_at(body)`` gives the plan of the tree holding ``body`` with the
    root on it (built on demand and kept).  `RiccatiSolver` and
    `DesignBatch` both delegate their sweeps to one of these.
    """

    def __init__(self, body_names: Iterable[str], forest: Sequence[Plan], rooted_at) -> None:
        self.body_names = list(body_names)
        self.forest = tuple(forest)
        self._rooted_at = rooted_at
        self._plans = {plan.tree.root: plan for plan in self.forest}

    def rooted_at(self, body: str) -> Plan:
        if body not in self._plans:
            self._plans[body] = self._rooted_at(body)
        return self._plans[body]

    def solve(self, omega, bodies, columns, loads, damped, reroot, members=None):
        names = self.body_names if bodies is None else list(bodies)
        nrhs = len(columns) if loads is None else loads.shape[-1]
        out = np.zeros((len(omega), len(names), 6, nrhs), complex)
        for plan in self.forest:
            rows = [i for i, n in enumerate(names) if n in plan.tree.parent
                    or n == plan.tree.root]
            if not rows:
                continue  # an independent tree with nothing asked of it
            if bodies is not None:
                plan = self.rooted_at(names[rows[0]])
            wanted = [names[i] for i in rows]
            out[:, rows] = self._solve_tree(plan, omega, wanted, columns, loads, damped,
                                            3 if reroot else None, members)
        return out

    def _solve_tree(self, plan, omega, wanted, columns, loads, damped, attempts, members=None):
        """Solve one tree; ``attempts`` re-rootings are left (None: do not check)."""
        position = {n: i for i, n in enumerate(plan.names)}
        wanted_positions = np.array([position[n] for n in wanted])
        nrhs = len(columns) if loads is None else loads.shape[-1]
        # The level-wide temporaries set the chunk (_CHUNK_BYTES); the gains kept on the
        # paths to ``wanted`` are written once per level, so they may take up to
        # _KEPT_BYTES: on a long path (a re-rooted chain: the response 10^4 hinges from
        # the root) a chunk of one frequency made each re-solved frequency its own
        # O(N)-level sweep.
        nkept = len(plan.kept_positions(wanted_positions)) + 1
        chunk = min(_chunk_size(plan, 0, nrhs),
                    max(1, _KEPT_BYTES // (16 * 6 * (6 + max(nrhs, 1)) * 2 * nkept)))
        out = np.zeros((len(omega), len(wanted), 6, nrhs), complex)
        worst = np.zeros(len(omega))
        worst_position = np.zeros(len(omega), dtype=int)
        singular = np.zeros(len(omega), dtype=bool)
        for start in range(0, len(omega), chunk):
            s = slice(start, start + chunk)
            part = response_sweep(plan, omega[s], columns, None if loads is None else loads[s],
                                  damped, wanted_positions, _part(members, s))
            out[s], worst[s], worst_position[s] = part.motion, part.worst, part.worst_position
            singular[s] = part.singular_root
        if singular.any() and attempts is not None:
            warnings.warn(
                f"MSTMM: the dynamic stiffness is exactly singular at {_hz_list(omega[singular])}"
                " Hz (an undamped natural frequency); the response there is NaN. Add damping "
                "or move the frequencies off the resonance.", RuntimeWarning, stacklevel=2)
        bad = np.flatnonzero(worst > _TRANSMISSIBILITY_LIMIT)
        if bad.size == 0 or attempts is None:
            return out
        if attempts == 0:
            warnings.warn(
                "MSTMM: a subtree is within a relative "
                f"{1 / worst[bad].min():.1e} of a clamped resonance at "
                f"{_hz_list(omega[bad])} Hz and no other root avoids it; results there may "
                "lose digits. Add a little damping or shift the frequencies.",
                RuntimeWarning, stacklevel=2)
            return out
        for root, offenders in _reroot_groups(plan, worst_position[bad]):
            sel = bad[np.isin(worst_position[bad], offenders)]
            other = self.rooted_at(plan.names[root])
            out[sel] = self._solve_tree(other, omega[sel], wanted, columns,
                                        None if loads is None else loads[sel], damped,
                                        attempts - 1, _part(members, sel))
        return out

    def determinant(self, omega, members=None):
        sign, logdet = np.ones(len(omega)), np.zeros(len(omega))
        for plan in self.forest:
            chunk = _chunk_size(plan, 0, 1)
            for start in range(0, len(omega), chunk):
                s = slice(start, start + chunk)
                part = count_sweep(plan, omega[s], _part(members, s))
                sign[s] *= part.sign
                logdet[s] += part.logdet
        return sign, logdet

    def mode_count(self, omega, members=None, warn_doubtful=True):
        count = np.zeros(len(omega), dtype=int)
        for plan in self.forest:
            chunk = _chunk_size(plan, 0, 1)
            pending = np.arange(len(omega))
            for attempt, shift in enumerate(_COUNT_SHIFTS):
                trial = omega[pending] * (1 + shift)
                trial_members = _part(members, pending)
                tree_count = np.zeros(len(trial), dtype=int)
                doubtful = np.zeros(len(trial), dtype=bool)
                for start in range(0, len(trial), chunk):
                    s = slice(start, start + chunk)
                    part = count_sweep(plan, trial[s], _part(trial_members, s))
                    tree_count[s], doubtful[s] = part.counts, part.doubtful
                if attempt == len(_COUNT_SHIFTS) - 1 and doubtful.any() and warn_doubtful:
                    warnings.warn(
                        "MSTMM: the mode count at "
                        f"{_hz_list(omega[pending[doubtful]])} Hz stays doubtful after "
                        f"{len(_COUNT_SHIFTS) - 1} shifted retries (a clamped subtree "
                        "frequency coincides with it); it is taken as computed.",
                        RuntimeWarning, stacklevel=2)
                if attempt == len(_COUNT_SHIFTS) - 1:
                    doubtful[:] = False
                count[pending[~doubtful]] += tree_count[~doubtful]
                pending = pending[doubtful]
                if pending.size == 0:
                    break
        return count


def _reroot_groups(plan: Plan, offending: np.ndarray) -> list[tuple[int, list[int]]]:
    """New roots for the frequencies whose worst subtree hangs below ``offending``.

    Rooting the tree at a body R reverses exactly the hinges on the path from
    the old root to R, so every offending body on that path gets the other
    side of its hinge as its subtree.  One new root, the deepest offender not
    yet served, therefore serves all offenders above it: a chain needs one
    re-rooted plan, whatever the number of offending frequencies, instead of
    one plan (an O(N) build) per offender.
    """
    depth = np.zeros(len(plan.parent), dtype=int)
    for i in range(len(plan.parent) - 2, -1, -1):  # parents come after their children
        depth[i] = depth[plan.parent[i]] + 1
    remaining = {int(p) for p in np.unique(offending)}
    groups = []
    for root in sorted(remaining, key=lambda p: (-depth[p], p)):
        if root not in remaining:
            continue
        served, p = [], root
        while p >= 0:
            if p in remaining:
                served.append(p)
                remaining.discard(p)
            p = int(plan.parent[p])
        groups.append((root, served))
    return groups


def _chunk_size(plan: Plan, nkept: int, nrhs: int) -> int:
    """Frequencies per chunk: about ten level-wide temporaries plus the kept gains.

    A level thousands of bodies wide is batched over its bodies alone: a
    16-frequency floor made the 5000-body tree's chunks 30 MB per array and
    its time per body 1.2x that of the 1000-body tree (measured).
    """
    per_frequency = 16 * 6 * (6 + max(nrhs, 1)) * (10 * plan.max_width + 2 * nkept)
    return int(max(1, _CHUNK_BYTES // per_frequency))


def _part(members: np.ndarray | None, index) -> np.ndarray | None:
    return None if members is None else members[index]


def _hz_list(omega: np.ndarray, limit: int = 5) -> str:
    hz = omega / (2 * np.pi)
    text = ", ".join(f"{f:.6g}" for f in hz[:limit])
    return text + (f" and {len(hz) - limit} more" if len(hz) > limit else "")
