"""From the joint graph to oriented trees.

Bodies joined by body-body joints form the graph; joints to ``base`` are
boundary ends and never close a loop.  Each connected component needs at
least one joint to the base.  Components that meet only at the base are
independent systems and are solved separately.

A body-body joint that closes a loop is *cut* (theory §10): the beams, then
the joints are taken in file order, parallel ones between the same two bodies
merged, and each joint whose bodies the earlier ones already connect becomes a
`Cut` of its tree instead of a hinge (a beam that closes a loop of beams alone,
a `BeamCut`).  The tree without its cuts is what the sweeps
eliminate; the cut joints' wrenches are solved for in
`mstmm.solvers.riccati.loops`.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from .elements import IsolatorGroup
from .elements.beam import BeamElement
from .elements.beam_hinge import BeamHinge
from .errors import ModelError
from .model.spec import BASE, Joint, ModelSpec
from .topology_cuts import (BeamCut, Cut, beam_cuts_of, cuts_of, refuse_cuts,
                           restrain_loop_paths, spanning_pairs)

__all__ = ["BeamCut", "Cut", "Tree", "base_end_names", "build_forest", "hinge_element",
           "refuse_cuts", "reroot",
           "transfer_equation_order", "with_joints_of"]


@dataclass(frozen=True)
class Tree:
    """One connected component, oriented from its tips to its root.

    Attributes
    ----------
    root : str
        Body at the root of the transfer (its output end is a free end).
    order : tuple of str
        Every body, children before parents, root last.
    parent : mapping
        Parent of every non-root body.
    children : mapping
        Children of every body, sorted by name.
    hinge : mapping
        Element joining each non-root body to its parent (parallel joints merged; a
        `BeamHinge` where beams join them).
    base_hinges : mapping
        For each body, the elements joining it to the base: each one its own boundary end
        (a beam to the base is a `BeamHinge`).
    cuts : tuple of Cut
        Loop-closing joints of this component, cut (empty for a tree).
    beam_cuts : tuple of BeamCut
        Beams that close a loop of beams alone, cut (joints are cut in preference).
    """

    root: str
    order: tuple[str, ...]
    parent: Mapping[str, str]
    children: Mapping[str, tuple[str, ...]]
    hinge: Mapping[str, IsolatorGroup | BeamHinge]
    base_hinges: Mapping[str, tuple[IsolatorGroup | BeamHinge, ...]]
    cuts: tuple[Cut, ...] = ()
    beam_cuts: tuple[BeamCut, ...] = ()

    @property
    def depth(self) -> int:
        """Number of hinges on the longest path from a body to the root."""
        level = {self.root: 0}
        for body in reversed(self.order):  # parents before children
            if body != self.root:
                level[body] = level[self.parent[body]] + 1
        return max(level.values())


def hinge_element(joints: tuple[Joint, ...]) -> IsolatorGroup:
    """Merge parallel joints between the same two bodies into one isolator group."""
    mounts = [mount for joint in joints for mount in joint.mounts]
    return IsolatorGroup(mounts, reference=joints[0].reference)


def build_forest(spec: ModelSpec, root: str | None = None) -> tuple[Tree, ...]:
    """Orient every connected component of the model as a tree.

    Parameters
    ----------
    spec : ModelSpec
    root : str, optional
        Body to use as the root of its component.  By default each component
        is rooted at its centre (the body with the shortest longest path),
        which keeps the transfer paths short.

    Raises
    ------
    ModelError
        For a body with no path to the base.
        (Statically unrestrained motions are found by the solver, which sees
        all the joints acting together.)
    """
    pair_joints, base_joints = _joints_by_connection(spec)
    neighbours: dict[str, set[str]] = {name: set() for name in spec.bodies}
    beam_pairs, beam_base = _beam_edges(spec)
    tree_pairs, cut_pairs, beam_cut_pairs = spanning_pairs(spec, pair_joints, beam_pairs)
    for pair in tree_pairs:
        a, b = sorted(pair)
        neighbours[a].add(b)
        neighbours[b].add(a)

    trees = []
    for component in _components(neighbours):
        if not any(base_joints.get(body) or beam_base.get(body) for body in component):
            raise ModelError(
                f"bodies {', '.join(sorted(component))} have no path to 'base', so they are "
                "free to drift; connect one of them to the base with a joint", "joints")
        if root is not None and root in component:
            chosen = root
        else:
            chosen = _centre(component, neighbours)
        tree = _orient(chosen, neighbours, pair_joints, base_joints, spec)
        cuts = cuts_of([p for p in cut_pairs if next(iter(p)) in tree.children], pair_joints)
        beam_cuts = beam_cuts_of([p for p in beam_cut_pairs if next(iter(p)) in tree.children],
                                 beam_pairs)
        trees.append(restrain_loop_paths(
            dataclasses.replace(tree, cuts=cuts, beam_cuts=beam_cuts), spec))
    if root is not None and root not in spec.bodies:
        raise ModelError(f"unknown root body {root!r}; choose one of {', '.join(spec.bodies)}")
    return tuple(trees)


def with_joints_of(tree: Tree, spec: ModelSpec) -> Tree:
    """The same orientation with the joints of ``spec``, a design variant of the model the
    tree was built from (same bodies, joint names and connections; other values)."""
    pair_joints, base_joints = _joints_by_connection(spec)
    hinge, base = _hinges(tree.parent, tree.order, pair_joints, base_joints, spec)
    cuts = cuts_of([frozenset(c.bodies) for c in tree.cuts if c.joints], pair_joints)
    beam_cuts = beam_cuts_of(list(dict.fromkeys(frozenset(c.bodies) for c in tree.beam_cuts)),
                             _beam_edges(spec)[0])
    return restrain_loop_paths(
        Tree(tree.root, tree.order, tree.parent, tree.children, hinge, base, cuts, beam_cuts),
        spec)


def _joints_by_connection(spec: ModelSpec):
    pair_joints: dict[frozenset[str], list[Joint]] = defaultdict(list)
    base_joints: dict[str, list[Joint]] = defaultdict(list)
    for joint in spec.joints:
        if joint.to_base:
            base_joints[joint.other(BASE)].append(joint)
        else:
            pair_joints[frozenset(joint.connects)].append(joint)
    return pair_joints, base_joints


def _hinges(parent, bodies, pair_joints, base_joints, spec):
    def name(joint):
        return joint.name
    pair_beams, base_beams = _beam_edges(spec)

    def edge(child, up):
        joints = tuple(sorted(pair_joints.get(frozenset((child, up)), []), key=name))
        group = hinge_element(joints) if joints else None
        beams = pair_beams.get(frozenset((child, up)))
        return BeamHinge(group, beams) if beams else group
    hinge = {child: edge(child, up) for child, up in parent.items()}
    base = {body: tuple(hinge_element((j,)) for j in sorted(base_joints.get(body, []), key=name))
            + tuple(BeamHinge(None, (b,)) for b in base_beams.get(body, ()))
            for body in bodies}
    return MappingProxyType(hinge), MappingProxyType(base)


def _beam_edges(spec: ModelSpec) -> tuple[dict, dict]:
    """Beam elements by the pair of bodies they weld, and by body for beams to the base
    (built once per spec: the elements hold only the beam's constants)."""
    pair: dict[frozenset[str], list[BeamElement]] = defaultdict(list)
    base: dict[str, list[BeamElement]] = defaultdict(list)
    for beam in spec.beams:
        element = BeamElement(beam)
        a, b = beam.connects
        if BASE in beam.connects:
            base[b if a == BASE else a].append(element)
        else:
            pair[frozenset((a, b))].append(element)
    return dict(pair), dict(base)


def _components(neighbours: Mapping[str, set[str]]) -> list[list[str]]:
    seen: set[str] = set()
    components = []
    for start in sorted(neighbours):
        if start in seen:
            continue
        stack, component = [start], []
        seen.add(start)
        while stack:
            body = stack.pop()
            component.append(body)
            for other in sorted(neighbours[body] - seen):
                seen.add(other)
                stack.append(other)
        components.append(sorted(component))
    return components


def _centre(component, neighbours) -> str:
    """The body of least eccentricity (longest hinge path to another body); ties go to
    more neighbours, then the first name.

    In a tree the bodies of least eccentricity are the middle one or two of any longest
    path, which two breadth-first searches find (from any body to a farthest one u, then
    from u to a farthest one v): O(N) instead of one search per body.
    """
    far, _ = _farthest(component[0], neighbours)
    end, parent = _farthest(far, neighbours)
    path = [end]
    while path[-1] != far:
        path.append(parent[path[-1]])
    length = len(path) - 1
    middle = {path[length // 2], path[(length + 1) // 2]}
    return min(middle, key=lambda b: (-len(neighbours[b]), b))


def _farthest(start: str, neighbours) -> tuple[str, dict[str, str]]:
    """A body farthest from ``start`` (the first in breadth-first order) and the
    breadth-first parents."""
    parent, frontier, last = {start: start}, [start], start
    while frontier:
        last = frontier[0]
        nxt = []
        for body in frontier:
            for other in neighbours[body]:
                if other not in parent:
                    parent[other] = body
                    nxt.append(other)
        frontier = nxt
    return last, parent


def _orient(root, neighbours, pair_joints, base_joints, spec) -> Tree:
    parent, children, preorder = _traverse(root, neighbours)
    hinge, base = _hinges(parent, preorder, pair_joints, base_joints, spec)
    return Tree(root=root, order=tuple(reversed(preorder)), parent=MappingProxyType(parent),
                children=MappingProxyType(children), hinge=hinge, base_hinges=base)


def _traverse(root, neighbours):
    """Depth-first from ``root``, children in name order: parents, children, preorder."""
    parent: dict[str, str] = {}
    children: dict[str, tuple[str, ...]] = {}
    preorder, stack = [], [root]
    while stack:
        body = stack.pop()
        preorder.append(body)
        kids = tuple(sorted(n for n in neighbours[body] if n != parent.get(body)))
        children[body] = kids
        for kid in kids:
            parent[kid] = body
        stack.extend(reversed(kids))
    return parent, children, preorder


def reroot(tree: Tree, root: str) -> Tree:
    """The same tree oriented from another root, reusing its hinge elements.

    Equal to the tree of ``build_forest(spec, root=root)`` holding ``root``,
    without searching the joint graph or building the elements again: a hinge
    is the same element whichever of its bodies is the parent.  O(N).

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> tree = reroot(model.forest[0], "gyro_x")
    >>> tree.root, tree.parent["platform"]
    ('gyro_x', 'gyro_x')
    """
    if root not in tree.children:
        raise ModelError(f"cannot root the tree at {root!r}: it holds "
                         f"{', '.join(sorted(tree.order))}", "root")
    neighbours = {b: set(kids) for b, kids in tree.children.items()}
    for child, up in tree.parent.items():
        neighbours[child].add(up)
    parent, children, preorder = _traverse(root, neighbours)
    hinge = {child: tree.hinge[child] if tree.parent.get(child) == up else tree.hinge[up]
             for child, up in parent.items()}
    return Tree(root=root, order=tuple(reversed(preorder)), parent=MappingProxyType(parent),
                children=MappingProxyType(children), hinge=MappingProxyType(hinge),
                base_hinges=tree.base_hinges, cuts=tree.cuts, beam_cuts=tree.beam_cuts)


def base_end_names(tree: Tree, spec: ModelSpec) -> list[str]:
    """The joints (by name) and beams (``beams.NAME``) that tie the tree to the base."""
    names = []
    for body in tree.order:
        for hinge in tree.base_hinges[body]:
            names += [f"beams.{beam.name}" for beam in getattr(hinge, "beams", ())]
            mounts = getattr(hinge, "group", hinge)
            mounts = () if mounts is None else mounts.mounts
            names += [j.name for j in spec.joints
                      if j.to_base and j.other(BASE) == body and len(j.mounts) == len(mounts)
                      and all(a is b for a, b in zip(j.mounts, mounts))]
    return names


def transfer_equation_order(tree: Tree) -> int:
    """Order of the overall transfer equation U_sub of one tree (automatic deduction).

    The root's free end gives 12 state variables; every body with k > 1
    inputs (children and base ends) adds 6 (k - 1) unknowns at its extra
    input ends.  For the paper's LGSIMU (30) it equals the Newton–Euler DOF count; in
    general it does not: a chain's is 12 whatever its length, the method's economy.
    """
    return 12 + 6 * sum(max(len(tree.children[b]) + len(tree.base_hinges[b]) - 1, 0)
                        for b in tree.order)
