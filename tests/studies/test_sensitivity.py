"""Sensitivity rankings on constructed studies whose answer is known."""

import numpy as np
import pytest
import xarray as xr
from numpy.testing import assert_allclose
from scipy.stats import rankdata

from mstmm.errors import MstmmError
from mstmm.studies import study_summary
from mstmm.studies.sensitivity import metric_elements, select_element, sensitivity


def constructed(n=400, sampling="lhs", seed=3):
    """Three parameters; mode 1 depends on `stiffness` only, mode 2 on `mass` only
    (non-monotone), `offset` is on `damping` only; `constant` never varies."""
    rng = np.random.default_rng(seed)
    k, m, c = rng.uniform(0.5, 2.0, size=(3, n))
    modes = np.column_stack([np.sqrt(k), np.cos(4 * m), np.sqrt(k / m)])
    error = np.array([""] * n, dtype=object)
    error[:5] = "singular"                 # failed points carry NaN and are dropped
    modes[:5] = np.nan
    return xr.Dataset(
        {"natural_frequency_hz": (("point", "mode"), modes, {"units": "Hz"}),
         "rate": (("point", "axis"), np.column_stack([c**3, np.zeros(n), k + c]),
                  {"units": "deg/h"}),
         "constant": ("point", np.ones(n)),
         "error": ("point", error.astype(str))},
        {"stiffness": ("point", k), "mass": ("point", m), "damping": ("point", c),
         "mode": [1, 2, 3], "axis": ["x", "y", "z"]},
        attrs={"parameters": ["stiffness", "mass", "damping"], "sampling": sampling})


@pytest.mark.parametrize("element, driver", [("natural_frequency_hz[1]", "stiffness"),
                                              ("natural_frequency_hz[2]", "mass"),
                                              ("rate[x]", "damping")])
def test_a_metric_of_one_parameter_ranks_it_first_and_the_others_near_zero(element, driver):
    r = sensitivity(constructed(), element)
    assert r.parameters[0] == driver and r.points == 395
    # RBD-FAST on 395 points: S1 of the driver is 1 up to the estimator's bias and noise
    # (a few 1/N); the others are 0 within the same.
    assert r.first_order[0] > 0.9
    assert_allclose(r.first_order[1:], 0.0, atol=0.06)
    assert_allclose(r.spearman[1:], 0.0, atol=0.15)   # 3.5 sigma of rho at N = 395


def test_spearman_is_the_rank_correlation_computed_here():
    data = constructed()
    r = sensitivity(data, "natural_frequency_hz[3]")
    ok = data["error"].values == ""
    y = data["natural_frequency_hz"].values[ok, 2]
    for name, rho in zip(r.parameters, r.spearman):
        expected = np.corrcoef(rankdata(data[name].values[ok]), rankdata(y))[0, 1]
        assert_allclose(rho, expected, rtol=1e-12)
    # sqrt(k/m): stiffness up, mass down, damping nothing.
    assert set(r.parameters[:2]) == {"stiffness", "mass"}
    assert r.parameters[2] == "damping"
    assert dict(zip(r.parameters, np.sign(r.spearman)))["mass"] == -1


def test_a_metric_that_does_not_vary_has_no_index():
    for element in ("constant", "rate[y]"):
        r = sensitivity(constructed(), element)
        assert np.all(np.isnan(r.first_order)) and np.all(np.isnan(r.spearman))


def test_element_selection_and_its_errors():
    data = constructed(n=20)
    assert select_element(data, "rate[z]") == ("rate", {"axis": "z"})
    assert select_element(data, "natural_frequency_hz[3]") == ("natural_frequency_hz",
                                                               {"mode": 3})
    assert [lab for lab, _ in metric_elements(data, "rate")] == ["rate[x]", "rate[y]",
                                                                "rate[z]"]
    for bad, says in (("rate", "pick one"), ("rate[w]", "no such element"),
                      ("nope[1]", "unknown variable")):
        with pytest.raises(MstmmError, match=says):
            select_element(data, bad)
    with pytest.raises(MstmmError, match="random or lhs"):
        sensitivity(constructed(n=20, sampling="grid"), "rate[x]")


def test_summary_ranks_every_element_of_a_random_study():
    s = study_summary(constructed(sampling="random"), "natural_frequency_hz")
    assert list(s["sensitivity"]) == [f"natural_frequency_hz[{k}]" for k in (1, 2, 3)]
    first = s["sensitivity"]["natural_frequency_hz[2]"]["ranking"][0]
    assert first["parameter"] == "mass" and first["first_order"] > 0.9
    assert "sensitivity" not in study_summary(constructed(sampling="grid"), "constant")


def test_ranking_plot_has_one_bar_pair_per_parameter():
    fig = sensitivity(constructed(), "rate[x]").plot()
    ax = fig.axes[0]
    top = max(ax.get_yticklabels(), key=lambda t: t.get_position()[1])
    assert top.get_text() == "damping"  # the most influential on top
    assert len(ax.patches) == 6
