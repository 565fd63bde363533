"""The result contract (issue 17, item 2), for every name in ``mstmm.results.__all__``:
a frozen `Result` with ``to_dict``, strict ``to_json``, ``to_csv`` with a unit in every
numeric header, ``plot`` returning a figure, and ``to_xarray`` where there is a frequency
or time axis."""

import csv
import dataclasses
import json
import re

import numpy as np
import pytest
from matplotlib.figure import Figure

import mstmm.results
from mstmm.results._base import Result

NAMES = sorted(mstmm.results.__all__)

#: Header fields that name a unit: ``_hz``/``_s``/``_g``/``_mm``/``_deg_per_h`` style
#: suffixes, or ``[unit]`` in brackets; counters and labels are listed by name.
UNIT = re.compile(r"(\[[^\]]+\]$)|_(hz|s|g|m|mm|mrad|rad|deg|db|kg|n|1|m_s2|rad_s2|m_s|"
                  r"rad_s|n_m|db_per_octave|deg_per_h|deg_per_h_per_hz|m_per_s2|"
                  r"m_per_sqrt_kg|rad_per_sqrt_kg|phase_deg|abs_db|ratio)$")
LABELS = {"mode", "mount", "body", "passed"}
AXES = {"frequency_hz", "time_s"}


def test_every_result_class_has_an_instance_here(every_result):
    assert set(every_result) == set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_a_result_is_a_frozen_result(name, every_result):
    result = every_result[name]
    assert type(result) is getattr(mstmm.results, name)
    assert isinstance(result, Result)
    assert dataclasses.is_dataclass(result) and type(result).__dataclass_params__.frozen


def _no_constants(text):
    raise ValueError(f"non-strict JSON constant {text}")


@pytest.mark.parametrize("name", NAMES)
def test_to_json_is_strict_and_is_to_dict(name, every_result):
    result = every_result[name]
    data = result.to_dict()
    assert isinstance(data, dict) and data
    parsed = json.loads(result.to_json(), parse_constant=_no_constants)
    assert set(parsed) == set(data)


def _poisoned(value):
    if isinstance(value, np.ndarray) and value.dtype.kind in "fc":
        bad = np.full_like(value, np.nan)
        bad.flat[::2] = np.inf
        return bad
    if isinstance(value, float):
        return np.inf
    return value


@pytest.mark.parametrize("name", NAMES)
def test_to_json_stays_strict_with_nan_and_inf(name, every_result):
    result = every_result[name]
    changes = {f.name: _poisoned(getattr(result, f.name)) for f in dataclasses.fields(result)
               if _poisoned(getattr(result, f.name)) is not getattr(result, f.name)}
    assert changes, f"{name} has no float to poison"
    with np.errstate(all="ignore"):     # NaN arithmetic is the point here
        text = dataclasses.replace(result, **changes).to_json()
    assert "NaN" not in text and "Infinity" not in text
    json.loads(text, parse_constant=_no_constants)


@pytest.mark.parametrize("name", NAMES)
def test_to_csv_has_a_unit_in_every_numeric_header(name, every_result, tmp_path):
    result = every_result[name]
    path = tmp_path / f"{name}.csv"
    result.to_csv(path)
    rows = list(csv.reader(path.read_text().splitlines()))
    header, body = rows[0], rows[1:]
    assert body, "no data rows"
    assert all(len(r) == len(header) for r in body)
    for row in body:
        [float(v) for v in row]          # every cell is a number
    missing = [h for h in header if h not in LABELS and not UNIT.search(h.lower())]
    assert not missing, f"{name}.to_csv headers without a unit: {missing[:5]}"


@pytest.mark.parametrize("name", NAMES)
def test_plot_returns_a_figure(name, every_result):
    assert isinstance(every_result[name].plot(), Figure)


@pytest.mark.parametrize("name", NAMES)
def test_results_on_a_frequency_or_time_axis_have_to_xarray(name, every_result):
    result = every_result[name]
    axis = [a for a in ("frequency", "time", "frequency_hz") if hasattr(result, a)]
    if not axis:
        assert name in {"ContactTable", "IndexVerdict", "ModalTables", "ModeShapes",
                        "MountTable",
                        "OverloadResult"}, f"{name}: say whether it has an axis"
        return
    labelled = result.to_xarray()
    assert set(labelled.dims) & AXES, labelled.dims
    variables = labelled.data_vars.values() if hasattr(labelled, "data_vars") else [labelled]
    shared = "units" in labelled.coords or "units" in getattr(labelled, "data_vars", {})
    for v in variables:
        assert shared or "units" in v.attrs, f"{name}: {v.name} carries no units"
