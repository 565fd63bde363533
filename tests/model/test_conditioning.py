"""The refusal of models beyond double precision, and of TOML keys of many parts (issue 18 §7).

References: the Newton–Euler matrices (assembled independently, mount by mount through
the incidence matrix) and scipy's generalised eigenvalues.
"""

import numpy as np
import pytest
import scipy.linalg

import mstmm
from mstmm.errors import ModelError
from mstmm.model import parse_model
from mstmm.model.conditioning import MAX_STIFFNESS_SPREAD, diagonal_ratios
from mstmm.model.schema import MAX_KEY_PARTS, _longest_dotted_key, load_toml_text
from mstmm.solvers import NewtonEulerModel
from random_models import random_tree


@pytest.mark.parametrize("seed", range(12))
def test_the_ratios_are_the_diagonal_of_k_over_m_and_bound_the_eigenvalue_spread(seed):
    spec = mstmm.Model.from_dict(random_tree(seed)).spec
    ne = NewtonEulerModel(spec)
    ratios = diagonal_ratios(spec.bodies, spec.joints).ravel()
    expected = np.diag(ne.stiffness) / np.diag(ne.mass)
    np.testing.assert_allclose(ratios, expected, rtol=1e-12, atol=0)
    # Each K_ii / M_ii is a Rayleigh quotient, so it lies between the extreme eigenvalues.
    eigenvalues = scipy.linalg.eigh(ne.stiffness, ne.mass, eigvals_only=True)
    assert eigenvalues[0] * (1 - 1e-9) <= ratios.min()
    assert ratios.max() <= eigenvalues[-1] * (1 + 1e-9)


def _one_body(mass=1.0, inertia=1e-3, k=1e5):
    return {"bodies": {"b": {"mass": mass, "centroid": [0, 0, 0], "inertia": [inertia] * 3}},
            "joints": {"j": {"connects": ["base", "b"], "at": [0.01, 0, 0],
                             "stiffness": [k, k, k, 1e-4 * k, 1e-4 * k, 1e-4 * k]}}}


def test_the_refusal_starts_at_the_stated_spread():
    # Translation 1e5 / m, rotation about y and z (10 + 1e5 * 0.01^2) / 1e-3 = 1.1e4,
    # about x 10 / 1e-3 = 1e4: the spread is 1e5 / m / 1e4.
    below = 1e5 / (0.5 * MAX_STIFFNESS_SPREAD * 1e4)
    parse_model(_one_body(mass=below))
    with pytest.raises(ModelError, match=r"bodies\.b\.mass: this body's mass 5e-14 kg") as info:
        parse_model(_one_body(mass=below / 4))
    assert "2e+14 apart (more than 1e+14)" in str(info.value)
    assert "b.rx is near 15.9 Hz" in str(info.value)  # sqrt(1e4) / 2 pi


def test_a_scaled_model_is_not_refused():
    """Masses and stiffnesses 1e-30 times the usual: the same spread, the same modes."""
    small = parse_model(_one_body(mass=1e-30, inertia=1e-33, k=1e-25))
    assert small.bodies["b"].mass == 1e-30


@pytest.mark.parametrize("line, parts", [
    ("a.b.c = 1", 3),
    ('"a.b"."c" = 1', 2),                      # quoted parts keep their dots
    ("x = [0.1, 0.2, 0.3]", 2),                # floats are no keys of many parts
    ('title = "v1.2.3.4.5"', 1),               # strings are skipped
    ("[bodies.platform.points]", 3),
    ("a . b . c = 1  # d.e.f.g", 3),           # spaces around dots; comments skipped
    ('k = "\\\\" # a.b.c', 1),                 # an escaped backslash ends the string
])
def test_dotted_key_parts_are_counted_outside_strings(line, parts):
    assert _longest_dotted_key(line) == parts


def test_keys_of_too_many_parts_are_refused_and_fewer_are_read():
    ok = "a" + ".a" * (MAX_KEY_PARTS - 1) + " = 1\n"
    data = load_toml_text(ok, "t.toml")
    for _ in range(MAX_KEY_PARTS - 1):
        data = data["a"]
    assert data == {"a": 1}
    with pytest.raises(ModelError, match=r"t\.toml: line 2: a dotted key of 33 parts"):
        load_toml_text("x = 1\n" + "a" + ".a" * MAX_KEY_PARTS + " = 1\n", "t.toml")
    assert load_toml_text("\ufefftitle = 'x'\n", "t.toml") == {"title": "x"}  # BOM accepted
