"""Closed loops in the joint graph: which joints are cut, and the restraint of the tree left.

`mstmm.topology.build_forest` takes the body-body joints in file order; each one whose
bodies the earlier ones already connect is cut (a `Cut` of its tree, theory §10).  The
solvers add the cut joints back (`mstmm.solvers.riccati.loops`,
`mstmm.solvers.loops_transient`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .elements import IsolatorGroup, static_stiffness_is_singular
from .elements.beam import BeamElement
from .errors import ModelError
from .model.spec import ModelSpec, Mount

__all__ = ["BeamCut", "Cut", "beam_cuts_of", "cuts_of", "refuse_cuts", "restrain_loop_paths",
           "spanning_pairs"]


@dataclass(frozen=True)
class Cut:
    """A loop-closing joint, cut: its bodies and its element.

    Attributes
    ----------
    bodies : tuple of str
        (a, b): the relative motion across the cut is u = L_b x_b − L_a x_a at
        the element's reference point (a, b in the ``connects`` order of its first joint).
    element : IsolatorGroup
        The joint (parallel joints between a and b merged).
    joints : tuple of str
        Names of the joints merged into it.
    """

    bodies: tuple[str, str]
    element: IsolatorGroup
    joints: tuple[str, ...]
    #: −1 for the negative spring that takes back a restraint added to a hinge
    #: (see `restrain_loop_paths`; no joint of the file, ``joints`` empty).
    scale: float = 1.0


@dataclass(frozen=True)
class BeamCut:
    """A beam that closes a loop of beams only, cut: entered with its exact 12x12 D(Ω).

    Attributes
    ----------
    bodies : tuple of str
        The bodies welded at ``from`` and at ``to`` (the beam's ``connects``).
    beam : BeamElement
    """

    bodies: tuple[str, str]
    beam: BeamElement

    @property
    def name(self) -> str:
        return self.beam.name


def refuse_cuts(forest, method: str, instead: str) -> None:
    """ModelError if ``forest`` has closed loops, for a method that solves trees only."""
    names = [name for tree in forest for cut in tree.cuts for name in cut.joints]
    if names:
        raise ModelError(
            f"the joints {', '.join(names)} close loops among bodies, which {method} cannot "
            f"solve (it takes trees only); {instead}", "joints")


def spanning_pairs(spec: ModelSpec, pair_joints, pair_beams=None
                   ) -> tuple[list, list, list]:
    """Body pairs of the spanning trees, the loop-closing (cut) joint pairs and the cut
    beam pairs.

    Kruskal's rule in file order, beams first: a beam or joint whose bodies are not yet
    connected by the ones before it is a hinge; one whose bodies are is cut.  Parallel
    beams and joints follow their pair's first connection (merged into its hinge, or cut
    with it).  Beams come first because a cut joint enters the loop solve with a 6x6
    impedance without poles, a cut beam with its exact D(Ω), whose clamped–clamped poles
    cost precision next to them: a beam is cut only in a loop of beams alone.
    Deterministic, and the user picks the cut by the order in the file.
    """
    leader = {name: name for name in spec.bodies}
    size = dict.fromkeys(spec.bodies, 1)

    def find(body: str) -> str:
        while leader[body] != body:
            leader[body] = leader[leader[body]]
            body = leader[body]
        return body

    tree_pairs: list[frozenset[str]] = []
    cut_pairs: list[frozenset[str]] = []
    beam_cut_pairs: list[frozenset[str]] = []
    seen: set[frozenset[str]] = set()
    beams = [frozenset(b.connects) for b in spec.beams if frozenset(b.connects) in
             (pair_beams or {})]
    joints = [frozenset(j.connects) for j in spec.joints
              if not j.to_base and frozenset(j.connects) in pair_joints]
    for pairs, cut in ((beams, beam_cut_pairs), (joints, cut_pairs)):
        for pair in pairs:
            if pair in seen:
                if pair in beam_cut_pairs and cut is cut_pairs and pair not in cut_pairs:
                    cut_pairs.append(pair)   # joints beside a cut beam are cut too
                continue
            seen.add(pair)
            a, b = (find(body) for body in pair)
            if a == b:
                cut.append(pair)
            else:  # union by size: the finds stay short whatever the order
                if size[a] > size[b]:
                    a, b = b, a
                leader[a] = b
                size[b] += size[a]
                tree_pairs.append(pair)
    return tree_pairs, cut_pairs, beam_cut_pairs


def cuts_of(pairs, pair_joints) -> tuple[Cut, ...]:
    out = []
    for pair in pairs:
        joints = tuple(sorted(pair_joints[pair], key=lambda j: j.name))
        first = min(pair_joints[pair], key=lambda j: j.name)
        # Merged as a hinge is (`mstmm.topology.hinge_element`): at its first joint's point.
        element = IsolatorGroup([m for j in joints for m in j.mounts], reference=joints[0].reference)
        out.append(Cut((first.connects[0], first.connects[1]), element,
                       tuple(j.name for j in joints)))
    return tuple(out)


def beam_cuts_of(pairs, pair_beams) -> tuple[BeamCut, ...]:
    """One `BeamCut` per beam of each cut pair (beams in parallel are cut each)."""
    return tuple(BeamCut((beam.spec.connects[0], beam.spec.connects[1]), beam)
                 for pair in pairs for beam in pair_beams[pair])


def restrain_loop_paths(tree, spec: ModelSpec):
    """Make every hinge on a cut's tree path statically regular, with a spring taken back.

    A loop can restrain what the tree left after cutting leaves free (a sensor held by
    three 3-value ties, one of them a hinge): the tree's static pivots would then be
    singular although the model is not.  Each hinge on the tree path between a cut's two
    ends that is singular on its own gets a spring R (6 values at its point) in parallel,
    and a cut between the same bodies with −R takes it back exactly: the tree's stiffness
    changes, the model's does not.  With every hinge on every cut's path regular, a free
    motion of the tree would move each cut's ends rigidly together, deforming no cut, so
    it would be a free motion of the model too.
    """
    if not tree.cuts and not tree.beam_cuts:
        return tree
    on_paths: set[str] = set()
    for cut in (*tree.cuts, *tree.beam_cuts):
        up = [cut.bodies[0]]
        while up[-1] in tree.parent:
            up.append(tree.parent[up[-1]])
        ancestors = set(up)
        body = cut.bodies[1]
        while body not in ancestors:
            on_paths.add(body)
            body = tree.parent[body]
        on_paths.update(up[:up.index(body)])
    hinge, extra = dict(tree.hinge), []
    for child in sorted(on_paths):
        element = hinge[child]
        # A welded beam is statically regular on its own (all six relative motions).
        if getattr(element, "beams", ()) or not static_stiffness_is_singular(
                element.stiffness):
            continue
        diagonal = np.diag(element.stiffness)
        translation = float(diagonal[:3].max())
        translation = translation if translation > 0 else float(diagonal.max())
        arm = max(float(np.linalg.norm(spec.bodies[b].centroid - element.reference))
                  for b in (child, tree.parent[child]))
        rotation = float(diagonal[3:].max())
        rotation = rotation if rotation > 0 else translation * max(arm, 1e-3) ** 2
        spring = Mount(at=element.reference, stiffness=np.r_[[translation] * 3, [rotation] * 3],
                       damping=np.zeros(6))
        hinge[child] = IsolatorGroup([*element.mounts, spring], reference=element.reference)
        extra.append(Cut((child, tree.parent[child]),
                         IsolatorGroup([spring], reference=element.reference), (), -1.0))
    if not extra:
        return tree
    return dataclasses.replace(tree, hinge=MappingProxyType(hinge), cuts=tree.cuts + tuple(extra))
