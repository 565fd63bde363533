"""Where the paper's plain products lose precision, and the Riccati form does not.

Measured range of the plain form (|H − H_ref| ≤ 1e-8|H_ref| + 1e-12): the
bundled 5-body example up to 100 Hz, an 8-body chain up to 100 Hz.  Above
1 kHz the 8-body chain loses 1e-5 and more of relative accuracy, because
the 12x12 products mix solutions that grow and decay along the chain.

At these frequencies double-precision Newton–Euler is not accurate enough
to judge to 1e-9 either, so the reference is a 30-digit solve.
"""

import numpy as np
import pytest

import mstmm
from random_models import random_tree
from reference import exact_base_response

CHAIN = random_tree(0, nbodies=8, chain=True)


def relative_error(actual, reference):
    return np.max(np.abs(actual - reference) / np.abs(reference))


@pytest.mark.parametrize("freq_hz", [1200.0, 2500.0, 4300.0])
def test_plain_form_loses_precision_on_a_deep_chain_at_high_frequency(freq_hz):
    model = mstmm.Model.from_dict(CHAIN)
    exact = exact_base_response(model, freq_hz, column=1)
    stable = model.base_response([freq_hz])[0, :, :, 1]
    plain = model.base_response([freq_hz], method="mstmm-plain")[0, :, :, 1]
    # Every DOF of every body, down to responses of 1e-20, to near machine precision.
    assert relative_error(stable, exact) < 1e-11
    assert relative_error(plain, exact) > 1e-6


def test_plain_form_is_accurate_at_low_frequency_on_the_same_chain():
    model = mstmm.Model.from_dict(CHAIN)
    f = np.geomspace(0.1, 100, 200)
    reference = model.base_response(f, method="newton-euler")
    excess = (np.abs(model.base_response(f, method="mstmm-plain") - reference)
              - 1e-8 * np.abs(reference) - 1e-12)
    assert excess.max() <= 0


def test_plain_form_refuses_to_return_overflowed_products():
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
    from models import chain

    from mstmm.errors import SolverError
    model = mstmm.Model.from_dict(chain(1000))
    with pytest.raises(SolverError, match="overflow.*use method='mstmm'"):
        model.frf([1500.0], "base.y", "b999.y", method="mstmm-plain")
    assert np.isfinite(model.frf([1500.0], "base.y", "b999.y")).all()
