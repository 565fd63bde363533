"""The report's plotly figures show exactly the CSV columns, on readable axes."""

import numpy as np
from numpy.testing import assert_allclose, assert_array_equal

from mstmm.report.compute import Section
from mstmm.report.interactive import FLOOR_DECADES, column_label, section_figure


def frf_section():
    f = np.geomspace(1, 2000, 300)
    h = 1 / (1 - (f / 25) ** 2 + 0.1j * f / 25)
    return Section("Fig. 1: FRF (cf. the paper's Figs. 7–8)", None, "fig07-08-frf",
                   ["frequency_hz", "mstmm_abs_ratio", "mstmm_phase_deg",
                    "newton_euler_abs_ratio", "newton_euler_phase_deg"],
                   [f, np.abs(h), np.degrees(np.angle(h)) + 360.0, np.abs(h),
                    np.degrees(np.angle(h))]), f, h


def test_frf_curves_are_the_columns_with_phase_wrapped_to_180():
    section, f, h = frf_section()
    fig = section_figure(section, number=7)
    names = [t.name for t in fig.data]
    assert names == ["mstmm abs [1]", "newton euler abs [1]", "mstmm phase [deg]",
                     "newton euler phase [deg]"]
    assert_array_equal(fig.data[0].x, f)
    assert_array_equal(fig.data[1].y, np.abs(h))
    # A phase column stored 360° off is drawn wrapped into [-180, 180): the same angle.
    assert_allclose(fig.data[2].y, np.degrees(np.angle(h)), rtol=0, atol=1e-9)
    assert np.all((fig.data[3].y >= -180) & (fig.data[3].y < 180))
    assert fig.data[1].line.dash == "dash"      # the reference method is dashed
    assert fig.layout.xaxis.type == "log" and fig.layout.yaxis.type == "log"
    assert fig.layout.yaxis.title.text == "|H| [1]"
    assert fig.layout.yaxis2.title.text == "phase [deg]"
    assert fig.layout.xaxis2.title.text == "frequency [Hz]"
    assert fig.layout.title.text.startswith("Fig. 7: FRF")
    assert section_figure(section, title=False).layout.title.text == ""


def test_psd_axis_stops_eight_decades_below_the_peak():
    f = np.geomspace(20, 2000, 200)
    psd = 0.04 * (f / 100) ** -12.0          # 24 decades over the band
    fig = section_figure(Section("Fig. 4: PSD", None, "psd",
                                 ["frequency_hz", "output_g2_per_hz"], [f, psd]))
    low, high = fig.layout.yaxis.range
    assert_allclose(high - low, FLOOR_DECADES * 1.06, rtol=1e-12)   # 3% padding each side
    assert_allclose(high, np.log10(psd.max()) + 0.03 * FLOOR_DECADES, rtol=1e-12)
    assert fig.layout.yaxis.type == "log"
    assert fig.layout.yaxis.title.text == "output [g²/Hz]"


def test_damping_study_uses_the_damping_as_x_and_the_scale_in_the_hover():
    scales = np.array([0.5, 1.0, 2.0])
    section = Section("Fig. 5: damping", None, "fig12",
                      ["damping_scale", "largest_mount_damping_n_s_per_m",
                       "mean_error_rate_deg_per_h"], [scales, 40 * scales, [3.0, 2.0, 1.5]])
    fig = section_figure(section)
    (trace,) = fig.data
    assert_array_equal(trace.x, 40 * scales)
    assert_array_equal(trace.customdata, scales)
    assert fig.layout.xaxis.title.text == "largest mount damping [N s/m]"
    assert fig.layout.xaxis.type is None    # less than a decade: linear
    assert column_label("error_magnitude_deg_per_h") == ("error magnitude", "deg/h")


def test_two_dimensional_columns_are_split_per_header_name():
    f = np.linspace(10, 20, 5)
    rates = np.arange(15.0).reshape(5, 3)
    section = Section("Fig. 2: rates", None, "rates",
                      ["frequency_hz", "error_x_deg_per_h", "error_y_deg_per_h",
                       "error_z_deg_per_h"], [f, rates])
    fig = section_figure(section)
    for k in range(3):
        assert_array_equal(fig.data[k].y, rates[:, k])
    assert fig.layout.yaxis.title.text == "error [deg/h]"
