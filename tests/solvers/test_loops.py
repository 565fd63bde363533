"""Closed loops by cutting (issue 20 §2) against the independent Newton–Euler model.

Newton–Euler assembles K, C and M mount by mount from every joint, so a loop is
just more joints there; MSTMM cuts the loop-closing joints and solves for
their wrenches (`mstmm.solvers.riccati.loops`).  Nothing here is computed with
the code under test.
"""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st

import mstmm
from mstmm.errors import ModelError
from mstmm.solvers import NewtonEulerModel, PlainSolver
from mstmm.topology import build_forest
from random_models import random_joint, random_tree

FREQ_HZ = np.geomspace(0.5, 3000, 120)


def assert_frf_close(actual, reference, rtol=1e-8, atol=1e-12):
    """|H − H_ref| ≤ rtol |H_ref| + atol element-wise (the issue's FRF target)."""
    excess = np.abs(actual - reference) - (rtol * np.abs(reference) + atol)
    worst = np.unravel_index(np.argmax(excess), excess.shape)
    assert excess.max() <= 0, f"worst at {worst}: {actual[worst]} vs {reference[worst]}"


def loop_model(seed: int, cuts: int, nbodies: int = 6, three_value: bool = False,
               undamped: bool = False) -> dict:
    """A random tree plus ``cuts`` joints between random body pairs not joined yet (never
    the base; fewer if there are not that many pairs)."""
    model = random_tree(seed, nbodies=nbodies, undamped=undamped)
    rng = np.random.default_rng(seed + 7)
    names = list(model["bodies"])
    joined = {frozenset(j["connects"]) for j in model["joints"].values()}
    free = [(a, b) for a in range(len(names)) for b in range(a + 1, len(names))
            if frozenset((names[a], names[b])) not in joined]
    for k in range(min(cuts, len(free))):
        # A pair not joined yet: each of these joints closes a loop of its own.
        a, b = free.pop(int(rng.integers(len(free))))
        ca = np.array(model["bodies"][names[a]]["centroid"])
        cb = np.array(model["bodies"][names[b]]["centroid"])
        joint = random_joint(rng, names[a], names[b], 0.5 * (ca + cb), undamped)
        if three_value or (k == 0 and seed % 3 == 0):
            # A 3-value spring at one point: zero rotational stiffness, Z_c singular.
            joint = {"connects": [names[a], names[b]],
                     "at": (0.5 * (ca + cb)).tolist(),
                     "stiffness": rng.uniform(1e5, 1e6, 3).tolist()}
            if not undamped:
                joint["damping"] = rng.uniform(10, 100, 3).tolist()
        model["joints"][f"loop{k}"] = joint
    return model


def reference_modes_hz(model):
    """Every natural frequency from eigh(K, M) of the Newton–Euler matrices (dense)."""
    ne = NewtonEulerModel(model.spec)
    return np.sqrt(np.abs(scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True))) / (
        2 * np.pi)


CASES = [(seed, cuts) for seed in range(4) for cuts in (1, 2, 3)]


@pytest.mark.parametrize("seed, cuts", CASES)
def test_loop_modes_match_newton_euler(seed, cuts):
    model = mstmm.Model.from_dict(loop_model(seed, cuts))
    assert sum(len(t.cuts) for t in model.forest) == cuts
    reference, _ = NewtonEulerModel(model.spec).natural_frequencies()
    top = 0.5 * (reference[-3] + reference[-2])   # all but the top two: a bound between modes
    found = model.natural_frequencies(top, method="mstmm")
    expected = reference[reference < top]
    assert len(found) == len(expected)
    np.testing.assert_allclose(found, expected, rtol=1e-9, atol=0)


@given(seed=st.integers(0, 2**31), cuts=st.integers(1, 5), nbodies=st.integers(4, 12),
       three_value=st.booleans())
def test_random_loop_models_against_newton_euler(seed, cuts, nbodies, three_value):
    """Random trees with up to five loop-closing joints (hypothesis; 400 fresh ones per
    `thorough` run): every mode with its count, and the FRF."""
    model = mstmm.Model.from_dict(loop_model(seed, cuts, nbodies, three_value))
    ne = NewtonEulerModel(model.spec)
    reference, _ = ne.natural_frequencies()
    top = 0.5 * (reference[-3] + reference[-2])
    found = model.natural_frequencies(top)
    assert len(found) == np.count_nonzero(reference < top)
    np.testing.assert_allclose(found, reference[reference < top], rtol=1e-9, atol=0)
    omega = 2 * np.pi * FREQ_HZ[::3]
    assert_frf_close(model.riccati.base_response(omega), ne.base_response(omega))


@pytest.mark.parametrize("seed, cuts", CASES[::2])
def test_loop_mode_count_is_the_sturm_count_of_the_whole_model(seed, cuts):
    """N(Ω) at trial frequencies between, and very near, the modes equals the number of
    eigh(K, M) eigenvalues below Ω, including next to the cut tree's own modes."""
    model = mstmm.Model.from_dict(loop_model(seed, cuts))
    hz = reference_modes_hz(model)
    spec = model.spec
    cut_names = {n for t in model.forest for c in t.cuts for n in c.joints}
    tree_only = mstmm.Model.from_dict({
        "bodies": {n: {"mass": b.mass, "centroid": b.centroid.tolist(),
                       "inertia": b.inertia.tolist()} for n, b in spec.bodies.items()},
        "joints": {j.name: {"connects": list(j.connects),
                            "mounts": [{"at": m.at.tolist(), "stiffness": m.stiffness.tolist()}
                                       for m in j.mounts]}
                   for j in spec.joints if j.name not in cut_names}})
    tree_hz = reference_modes_hz(tree_only)
    trial = np.sort(np.r_[0.5 * (hz[1:] + hz[:-1]), hz * (1 + 1e-6), hz * (1 - 1e-6),
                          tree_hz * (1 + 1e-9), tree_hz * (1 - 1e-9), 0.3 * hz[0]])
    trial = trial[trial < hz[-1]]
    expected = np.searchsorted(hz, trial)
    with np.errstate(all="ignore"):
        count = model.riccati.mode_count(2 * np.pi * trial)
    np.testing.assert_array_equal(count, expected)


@pytest.mark.parametrize("seed, cuts", CASES)
def test_loop_frf_matches_newton_euler(seed, cuts):
    model = mstmm.Model.from_dict(loop_model(seed, cuts))
    omega = 2 * np.pi * FREQ_HZ
    reference = NewtonEulerModel(model.spec).base_response(omega)
    assert_frf_close(model.riccati.base_response(omega), reference)
    # A subset of bodies (the root moves to the first one asked for) and of columns.
    names = list(model.spec.bodies)
    wanted = [names[-1], names[0]]
    part = model.riccati.base_response(omega, bodies=wanted, columns=[1, 5])
    rows = [names.index(n) for n in wanted]
    assert_frf_close(part, reference[:, rows][..., [1, 5]])


@pytest.mark.parametrize("seed", range(3))
def test_loop_load_response_matches_a_dense_solve(seed):
    model = mstmm.Model.from_dict(loop_model(seed, 2))
    ne = NewtonEulerModel(model.spec)
    omega = 2 * np.pi * FREQ_HZ[::6]
    rng = np.random.default_rng(seed)
    loads = rng.standard_normal((len(omega), len(model.spec.bodies), 6, 2))
    x = model.riccati.load_response(omega, loads)
    dynamic = ne.dynamic_stiffness(omega) - omega[:, None, None] ** 2 * ne.mass
    reference = np.linalg.solve(dynamic, loads.reshape(len(omega), -1, 2)).reshape(x.shape)
    assert_frf_close(x, reference, atol=1e-12 * np.abs(reference).max())


def test_a_singular_cut_three_value_spring():
    """Every cut a 3-value spring (zero rotational stiffness: Z_c singular, the
    augmented count without Z_c⁻¹): modes, counts and FRF."""
    model = mstmm.Model.from_dict(loop_model(11, 2, three_value=True))
    cuts = [c for t in model.forest for c in t.cuts]
    assert cuts and all(np.linalg.matrix_rank(c.element.stiffness) == 3 for c in cuts)
    reference, _ = NewtonEulerModel(model.spec).natural_frequencies()
    top = 0.5 * (reference[-3] + reference[-2])
    found = model.natural_frequencies(top, method="mstmm")
    expected = reference[reference < top]
    assert len(found) == len(expected)
    np.testing.assert_allclose(found, expected, rtol=1e-9, atol=0)
    omega = 2 * np.pi * FREQ_HZ
    assert_frf_close(model.riccati.base_response(omega),
                     NewtonEulerModel(model.spec).base_response(omega))


def test_loop_mode_shapes_match_newton_euler():
    model = mstmm.Model.from_dict(loop_model(5, 2))
    ne_hz, ne_shapes = NewtonEulerModel(model.spec).natural_frequencies()
    top = 0.5 * (ne_hz[7] + ne_hz[8])
    shapes = model.mode_shapes(top).shapes
    assert shapes.shape[0] == 8
    for k in range(8):
        a, b = shapes[k].ravel(), ne_shapes[k].ravel()
        b = b * np.sign(a @ b)   # both M-normalised: equal up to sign
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-7 * np.abs(b).max())


def test_static_overload_with_a_loop_matches_k_inverse():
    from mstmm.analyses.time.overload import static_overload
    model = mstmm.Model.from_dict(loop_model(2, 2))
    ne = NewtonEulerModel(model.spec)
    result = static_overload(model.spec, 3 * 9.80665, "z")
    force = -(ne.mass @ ne.rigid_motion[:, 2]) * 3 * 9.80665
    expected = np.linalg.solve(ne.stiffness, force).reshape(-1, 6)
    np.testing.assert_allclose(result.displacement, expected, rtol=0,
                               atol=1e-10 * np.abs(expected).max())


def test_the_later_joint_in_the_file_is_cut_and_the_base_closes_no_loop():
    bodies = {n: {"mass": 1.0, "centroid": c, "inertia": [1e-3] * 3}
              for n, c in (("a", [0, 0, 0]), ("b", [0.1, 0, 0]), ("c", [0.05, 0.1, 0]))}
    k6 = [1e5] * 3 + [100] * 3
    joints = {"ab": {"connects": ["a", "b"], "at": [0.05, 0, 0], "stiffness": k6},
              "a0": {"connects": ["a", "base"], "at": [0, 0, 0], "stiffness": k6},
              "b0": {"connects": ["base", "b"], "at": [0.1, 0, 0], "stiffness": k6},
              "ca": {"connects": ["c", "a"], "at": [0, 0.05, 0], "stiffness": k6}}
    # a - b - base - a is no loop: joints to the base are boundary ends.
    spec = mstmm.Model.from_dict({"bodies": bodies, "joints": joints}).spec
    assert [t.cuts for t in build_forest(spec)] == [()]
    joints["bc"] = {"connects": ["b", "c"], "at": [0.1, 0.05, 0], "stiffness": k6}
    joints["bc2"] = {"connects": ["c", "b"], "at": [0.08, 0.06, 0], "stiffness": k6}
    spec = mstmm.Model.from_dict({"bodies": bodies, "joints": joints}).spec
    (tree,) = build_forest(spec)
    # ab, then ca, hinge; bc closes a - b - c - a and is cut, merged with its parallel bc2.
    assert [(c.bodies, c.joints) for c in tree.cuts] == [(("b", "c"), ("bc", "bc2"))]
    assert set(tree.parent.items()) | set((v, k) for k, v in tree.parent.items()) >= {
        ("a", "b"), ("c", "a")} - set()
    # The same cuts whatever the root.
    for root in "abc":
        (other,) = build_forest(spec, root=root)
        assert [c.joints for c in other.cuts] == [("bc", "bc2")]


def test_methods_that_take_trees_only_say_so():
    model = mstmm.Model.from_dict(loop_model(1, 1))
    with pytest.raises(ModelError, match="close loops among bodies.*mstmm-plain"):
        PlainSolver(model.spec)


@pytest.mark.parametrize("seed, method", [(2, "step"), (9, "step"), pytest.param(
    2, "fft", marks=pytest.mark.thorough)])   # (the FFT route on a loop: 21 s)
def test_shock_of_a_loop_model_against_the_exact_state_space(seed, method):
    """Time domain with loops, Newmark stepping (the cut joints' Schur complement of the
    effective stiffness) and the FFT route, against the exact Newton–Euler state space
    (matrix exponential, input linear between samples, as in
    tests/analyses/time/test_transient.py)."""
    assert_shock_matches_exact(mstmm.Model.from_dict(loop_model(seed, 2)).spec, method)


def assert_shock_matches_exact(spec, method, tolerance=1e-5):
    from mstmm.analyses.time.transient import transient_response
    from mstmm.elements import point_map
    from mstmm.time_axis import Time
    from transient_reference import ExactStateSpace
    g = 9.80665
    time = Time(1e-4, 81)
    t = time.seconds
    accel = {"base.y": 20 * g * np.where(t <= 0.004, np.sin(np.pi * t / 0.004) ** 2, 0.0)}
    body = list(spec.bodies)[-1]
    result = transient_response(spec, time, accel, [f"{body}.y"], quantity="acceleration",
                                end_s=0.03, tolerance=tolerance, method=method)
    sub, n = 16, result.time.n
    coarse = np.zeros(n)
    coarse[:time.n] = accel["base.y"]
    fine_t = np.arange((n - 1) * sub + 1) / sub
    fine = np.interp(fine_t, np.arange(n), coarse)[:, None]
    _, _, a, _, _ = ExactStateSpace(spec, [1]).run(time.step / sub, fine)
    b = list(spec.bodies).index(body)
    absolute = a[:, 6 * b + 1] + fine[:, 0] * point_map(spec.bodies[body].centroid)[1, 1]
    exact = absolute[::sub] / g
    peak = np.abs(exact).max()
    np.testing.assert_allclose(result.history[:, 0], exact, rtol=0, atol=tolerance * peak)


def tied_sensor(ties: int) -> dict:
    """A sensor hung from a platform by one 3-value cable and tied to the housing by
    ``ties`` more: whichever joint is a hinge, the tree left after cutting leaves the
    sensor free to turn; with two ties the loop restrains it, with one it does not."""
    k6 = [1e5] * 3 + [100] * 3
    points = ([0.04, 0.09, 0.01], [0.0, 0.1, -0.02])
    joints = {
        "mount": {"connects": ["housing", "base"], "at": [0, 0, 0],
                  "stiffness": [1e6] * 3 + [1e3] * 3, "damping": [50] * 3 + [0.1] * 3},
        "iso": {"connects": ["platform", "housing"], "at": [0, 0.03, 0], "stiffness": k6,
                "damping": [20] * 3 + [0.01] * 3},
        "cable": {"connects": ["sensor", "platform"], "at": [0.02, 0.07, 0],
                  "stiffness": [2e4] * 3, "damping": [5] * 3}}
    for k in range(ties):
        joints[f"tie{k}"] = {"connects": ["sensor", "housing"], "at": points[k],
                             "stiffness": [3e4, 2.5e4, 3.5e4], "damping": [3] * 3}
    return {"bodies": {
        "housing": {"mass": 3.0, "centroid": [0, 0, 0], "inertia": [1e-2] * 3},
        "platform": {"mass": 1.0, "centroid": [0, 0.05, 0], "inertia": [1e-3] * 3},
        "sensor": {"mass": 0.2, "centroid": [0.02, 0.08, 0], "inertia": [1e-4] * 3}},
        "joints": joints}


def test_a_loop_restrains_what_the_tree_left_after_cutting_leaves_free():
    """The hinge on the loop's path gets a restraint that a negative cut takes back
    (topology): modes, FRF, static and time stepping still equal Newton–Euler's."""
    model = mstmm.Model.from_dict(tied_sensor(2))
    (tree,) = model.forest
    assert [(c.joints, c.scale) for c in tree.cuts] == [(("tie0", "tie1"), 1.0), ((), -1.0)]
    assert model.summary()["trees"][0]["cut_joints"] == ["tie0", "tie1"]
    ne = NewtonEulerModel(model.spec)
    reference, _ = ne.natural_frequencies()
    found = model.natural_frequencies(0.5 * (reference[-2] + reference[-1]))
    assert len(found) == len(reference) - 1
    np.testing.assert_allclose(found, reference[:-1], rtol=1e-9, atol=0)
    omega = 2 * np.pi * FREQ_HZ
    assert_frf_close(model.riccati.base_response(omega), ne.base_response(omega))
    from mstmm.analyses.time.overload import static_overload
    force = -(ne.mass @ ne.rigid_motion[:, 1]) * 9.80665
    expected = np.linalg.solve(ne.stiffness, force).reshape(-1, 6)
    np.testing.assert_allclose(static_overload(model.spec, 9.80665, "y").displacement,
                               expected, rtol=0, atol=1e-10 * np.abs(expected).max())
    assert_shock_matches_exact(model.spec, "step")


def test_a_mechanism_that_the_loop_does_not_restrain_is_refused():
    with pytest.raises(ModelError, match="mechanism.*sensor"):
        mstmm.Model.from_dict(tied_sensor(1))


def test_hysteretic_and_tabulated_cut_joints_match_newton_euler():
    """A cut joint of rubber mounts (stiffness and loss factor tables against frequency)
    and a hysteretic one: Z_c(Ω) per frequency in the cut system."""
    data = loop_model(4, 2)
    rubber = {"frequency_hz": [1.0, 20.0, 200.0, 2000.0],
              "values": [[1.0e5, 3.0e5, 1.0e5], [1.2e5, 3.5e5, 1.2e5], [1.6e5, 4.6e5, 1.5e5],
                         [2.4e5, 6.5e5, 2.2e5]]}
    loss = {"frequency_hz": [1.0, 100.0, 3000.0], "values": [[0.08] * 3, [0.15] * 3, [0.25] * 3]}
    a, b = data["joints"]["loop0"]["connects"]
    centre = np.array(data["bodies"][a]["centroid"])
    data["joints"]["loop0"] = {"connects": [a, b], "mounts": [
        {"at": (centre + offset).tolist(), "stiffness": rubber, "loss_factor": loss}
        for offset in ([0.05, 0, 0.03], [-0.05, 0, 0.03], [0, 0.04, -0.05])]}
    loop1 = data["joints"]["loop1"]
    for mount in loop1.get("mounts", [loop1]):
        mount["loss_factor"] = [0.12] * len(mount["stiffness"])
    model = mstmm.Model.from_dict(data)
    assert {n for t in model.forest for c in t.cuts for n in c.joints} == {"loop0", "loop1"}
    omega = 2 * np.pi * FREQ_HZ
    assert_frf_close(model.riccati.base_response(omega),
                     NewtonEulerModel(model.spec).base_response(omega))
    # The count with K(Ω): against eigh of the real dynamic stiffness at each trial.
    ne = NewtonEulerModel(model.spec)
    trial = 2 * np.pi * np.geomspace(2, 2000, 25)
    dynamic = ne.dynamic_stiffness(trial, damped=False).real
    expected = [int((scipy.linalg.eigh(d - w**2 * ne.mass, eigvals_only=True) < 0).sum())
                for d, w in zip(dynamic, trial)]
    np.testing.assert_array_equal(model.riccati.mode_count(trial), expected)


def test_numpy_kernels_and_the_newton_euler_square_root_form_on_loops():
    from mstmm.analyses.modal.search import find_natural_frequencies
    from mstmm.solvers import RiccatiSolver
    model = mstmm.Model.from_dict(loop_model(6, 3))
    eigh_hz = reference_modes_hz(model)
    ne_hz, _ = NewtonEulerModel(model.spec).natural_frequencies()
    # Newton–Euler takes the loop as just more joints: its SVD form equals eigh(K, M).
    np.testing.assert_allclose(ne_hz, eigh_hz, rtol=1e-9)
    top = 2 * np.pi * 0.5 * (eigh_hz[-3] + eigh_hz[-2])
    found = find_natural_frequencies(RiccatiSolver(model.spec, kernels="numpy"), top)
    np.testing.assert_allclose(found / (2 * np.pi), ne_hz[:len(found)], rtol=1e-9)
    assert len(found) == len(ne_hz) - 2


def test_a_study_of_a_loop_model_solves_its_points_one_by_one(tmp_path):
    """Design batches take trees only; a study of a loop model still runs (point by point)
    and equals the edited model's natural frequencies (Newton–Euler)."""
    from mstmm.studies import read_study
    data = loop_model(1, 2)
    (tmp_path / "loop.toml").write_text(_toml(data), encoding="utf-8")
    study = tmp_path / "study.toml"
    study.write_text('model = "loop.toml"\n[[parameters]]\nname = "k"\n'
                     'path = "joints.loop1.mounts[*].stiffness[*]"\nmode = "scale"\n'
                     'values = [0.5, 2.0]\n[[metrics]]\nkind = "natural_frequencies"\n'
                     'first = 4\n', encoding="utf-8")
    result = read_study(study).run(workers=1)
    got = np.asarray(result.natural_frequency_hz.values)
    for k, factor in enumerate([0.5, 2.0]):
        edited = {**data, "joints": dict(data["joints"])}
        joint = dict(edited["joints"]["loop1"])
        joint["mounts"] = [{**m, "stiffness": [factor * v for v in m["stiffness"]]}
                           for m in joint["mounts"]]
        edited["joints"]["loop1"] = joint
        expected, _ = NewtonEulerModel(mstmm.Model.from_dict(edited).spec).natural_frequencies()
        np.testing.assert_allclose(got[k], expected[:4], rtol=1e-9)


def _toml(data: dict) -> str:
    import tomlkit   # a dependency of mstmm (its model writer)
    return tomlkit.dumps(data)


def test_the_force_in_a_cut_joint_matches_newton_euler():
    """Mount responses of a cut joint (deflection and force, from the body motions),
    against the deflection and force computed here from the Newton–Euler motions."""
    from mstmm.elements import point_map
    model = mstmm.Model.from_dict(loop_model(0, 2))
    joint = next(j for j in model.spec.joints if j.name == "loop0")
    assert len(joint.mounts) == 1 and "loop0" in {n for t in model.forest for c in t.cuts
                                                  for n in c.joints}
    mount = joint.mounts[0]
    omega = 2 * np.pi * FREQ_HZ
    x = NewtonEulerModel(model.spec).base_response(omega)[..., 1]     # per unit base.y
    names = list(model.spec.bodies)
    a, b = joint.connects
    side = [point_map(mount.at - model.spec.bodies[n].centroid) @ x[:, names.index(n)].T
            for n in (a, b)]
    delta = (side[0] - side[1]).T                                     # first minus second
    force = mount.dynamic_stiffness(omega) * delta
    for quantity, expected in (("displacement", delta), ("force", force)):
        got = model.frf(FREQ_HZ, "base.y", [f"joints.loop0.{d}" for d in ("x", "y", "z")],
                        quantity=quantity)
        assert_frf_close(got, expected[:, :3], atol=1e-12 * np.abs(expected).max())
