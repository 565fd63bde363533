"""The report's Shock and overload sections hold the API's numbers."""

import tomllib

import numpy as np
from numpy.testing import assert_allclose

import mstmm
from mstmm.environments import HalfSine
from mstmm.report.shock import shock_sections


def test_sections_carry_the_api_results():
    model = mstmm.load(mstmm.example_path())
    sections = shock_sections(model, "base.y", "platform.y", first_number=6)
    assert [s.csv_name for s in sections] == ["shock-history", "shock-srs", "shock-mounts",
                                              "shock-contacts", "overload-mounts"]
    assert sections[0].title.startswith("Fig. 6: shock and overload")
    for section in sections:          # every CSV is rectangular with its header
        rows = np.column_stack(section.columns)
        assert rows.shape[1] == len(section.header)
    # The analysis' own output axis, step and end: what `mstmm shock` and Python users get.
    shock = model.transient(None, {"base.y": HalfSine.from_g(30, 0.011)}, ["platform.y"])
    assert shock.time.step == 0.011 / 100
    history = sections[0].columns[2]
    assert_allclose(history, shock.history[:, 0], rtol=1e-12)
    assert f"{shock.peak[0]:.4g} g" in sections[0].caption
    # The example's snubbers catch the platform: the contacts section is the API's table.
    contacts = sections[3]
    assert len(shock.contacts) > 0
    assert_allclose(contacts.columns[2], shock.contacts.time_in_s * 1e3, rtol=1e-12)
    assert_allclose(contacts.columns[5], shock.contacts.force_n, rtol=1e-12)
    assert shock.sway_summary() in contacts.caption
    assert sections[4].title.startswith("Fig. 10: static mount deflections")
    static = model.overload(15, "y")
    assert_allclose(sections[4].columns[1], static.mounts.peak_deflection * 1e3, rtol=1e-12)
    # The example declares 4 mm of travel on its isolators; the hinges declare none.
    travel = sections[4].columns[2]
    assert np.all(np.isnan(travel[:3])) and np.allclose(travel[3:], 4.0)
    expected = "PASS" if all(static.mounts.passed(k) is not False
                             for k in range(len(static.mounts.names))) else "FAIL"
    assert f"**{expected}**" in sections[4].caption   # plain text; bold in the HTML


def _without_snubbers():
    data = tomllib.loads(mstmm.example_path().read_text())
    for joint in data["joints"].values():
        for mount in joint.get("mounts", [joint]):
            mount.pop("snubber", None)
    return mstmm.Model.from_dict(data)


def test_the_shock_and_overload_are_the_ones_asked_for():
    # Linear system (the example without its snubbers): half the shock and half the
    # overload give exactly half the deflections (same steps, same pulse shape), and the
    # titles say what was applied.
    model = _without_snubbers()
    full = shock_sections(model, "base.y", "platform.y", peak_g=30.0, duration_s=0.011,
                          overload_g=15.0)
    half = shock_sections(model, "base.y", "platform.y", peak_g=15.0, duration_s=0.011,
                          overload_g=7.5)
    assert_allclose(half[2].columns[1], full[2].columns[1] / 2, rtol=1e-6)
    assert_allclose(half[3].columns[1], full[3].columns[1] / 2, rtol=1e-12)
    assert "a 15 g, 11 ms half-sine along base.y" in half[0].title
    assert "sustained 7.5 g along +y" in half[3].title
    short = shock_sections(model, "base.y", "platform.y", peak_g=30.0, duration_s=0.006)
    shock = model.transient(None, {"base.y": HalfSine.from_g(30, 0.006)}, ["platform.y"])
    assert_allclose(short[0].columns[2], shock.history[:, 0], rtol=1e-12)


def test_the_interactive_contacts_figure_is_a_timeline_per_mount_axis():
    from mstmm.report.interactive import section_figure
    model = mstmm.load(mstmm.example_path())
    section = shock_sections(model, "base.y", "platform.y")[3]
    assert section.csv_name == "shock-contacts" and len(section.labels) == len(
        section.columns[0])
    fig = section_figure(section)
    bars = [trace for trace in fig.data if trace.type == "bar"]
    assert {trace.name for trace in bars} == {"positive side", "negative side"}
    assert all(trace.orientation == "h" for trace in bars)
    starts = np.concatenate([np.asarray(trace.base, float) for trace in bars])
    assert_allclose(np.sort(starts), np.sort(section.columns[2]), rtol=1e-12)
    rows = {y for trace in bars for y in trace.y}
    assert rows == {name.replace("joints.", "") for name in section.labels}
