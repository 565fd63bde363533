"""Readable matplotlib curve plots (issue 14, item 5): what was asked only, dB, wrapped
phase on request, PSD floors, log tick labels, legends off the curves, units."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import mstmm
from mstmm.plots import (PSD_FLOOR_DECADES, plot_attitude_sine, plot_frequency_response,
                         plot_input_spectrum, plot_random_response, plot_sine_response,
                         readable_log_axis, wrap_phase)


@pytest.fixture(scope="module")
def example():
    return mstmm.load(mstmm.example_path())


@pytest.fixture(scope="module")
def frf(example):
    freq = mstmm.Frequency.from_range(1, 2000, 300, log=True)
    return example.frequency_response(freq, "base.y", "platform.y")


def drawn(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(fig).draw()
    return fig


def test_frf_shows_only_the_magnitude_unless_phase_is_asked(frf):
    fig = drawn(plot_frequency_response([frf]))
    (ax,) = fig.axes
    (line,) = ax.get_lines()                            # no Newton–Euler unless given
    assert_array_equal(line.get_ydata(), np.abs(frf.values[:, 0]))
    assert ax.get_ylabel() == "|H| (ratio)" and ax.get_xlabel() == "frequency [Hz]"
    assert ax.get_legend() is None and len(fig.legends) == 1   # the legend is outside
    fig = drawn(plot_frequency_response([frf], phase=True, db=True))
    mag, phase = fig.axes
    assert_allclose(mag.get_lines()[0].get_ydata(), 20 * np.log10(np.abs(frf.values[:, 0])),
                    rtol=1e-14)
    assert mag.get_ylabel() == "|H| [dB]" and mag.get_yscale() == "linear"
    wrapped = phase.get_lines()[0].get_ydata()
    expected = np.degrees(np.angle(frf.values[:, 0]))
    ok = np.isfinite(wrapped)
    # Same angle wherever drawn; NaN only at the wrap (the line breaks, no vertical stroke).
    assert_allclose(np.exp(1j * np.radians(wrapped[ok])), np.exp(1j * np.radians(expected[ok])),
                    atol=1e-12)
    assert np.all(np.abs(np.diff(expected)[~ok[1:]]) > 180)
    assert list(phase.get_yticks()) == [-180, -90, 0, 90, 180]


def test_wrap_phase_closed_form():
    degrees = np.array([0.0, 179.0, 181.0, 540.0, -190.0])
    assert_allclose(wrap_phase(degrees)[[0, 1, 3]], [0.0, 179.0, -180.0])
    assert np.isnan(wrap_phase(degrees)[2]) and np.isnan(wrap_phase(np.array([0, 179, 181.]))[2])


def test_psd_axis_spans_the_data_down_to_eight_decades_below_the_peak(example):
    psd = mstmm.RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    result = mstmm.random_response(example, {"base.y": psd}, "platform.y")
    fig = drawn(plot_random_response(result))
    ax = fig.axes[0]
    peak = max(result.output_psd.max(), result.input_psd.max())
    low, high = ax.get_ylim()
    assert result.output_psd.min() < peak * 10**-PSD_FLOOR_DECADES   # the data go lower
    assert_allclose([low, high], [peak * 10**-PSD_FLOOR_DECADES / 1.5, peak * 1.5], rtol=1e-12)
    assert_allclose(ax.get_xlim(), result.frequency.hz[[0, -1]], rtol=1e-12)
    assert ax.get_ylabel() == "PSD [g²/Hz]"
    # A flat spectrum spans its own data (not 8 empty decades).
    fig = drawn(plot_input_spectrum(psd))
    low, high = fig.axes[0].get_ylim()
    assert_allclose([low, high], [psd.level.min() / 1.5, psd.level.max() * 1.5], rtol=1e-9)


def test_log_ticks_are_plain_numbers_and_label_2_and_5_on_short_spans(frf):
    fig = drawn(plot_frequency_response([frf]))
    ax = fig.axes[0]
    low, high = ax.get_xlim()
    labels = [t.get_text() for t in ax.get_xticklabels()
              if t.get_text() and low <= t.get_position()[0] <= high]
    assert labels == ["1", "10", "100", "1000"]
    from matplotlib.figure import Figure
    ax = Figure().subplots()
    ax.loglog([20, 2000], [1, 2])
    readable_log_axis(ax.xaxis, np.array([20, 2000]))
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(ax.figure).draw()
    minor = [t.get_text() for t in ax.xaxis.get_minorticklabels()
             if t.get_text() and 20 <= t.get_position()[0] <= 2000]
    assert minor == ["20", "50", "200", "500", "2000"]


def test_every_axis_has_units_and_a_given_axes_gets_a_framed_best_legend(example):
    sine = mstmm.SineInput.parse("10:1000:50", "0.2 mm", "base.y", log=True)
    from mstmm.analyses.frequency.sine import sine_response
    result = sine_response(example, sine, ["platform.y"])
    fig = drawn(plot_sine_response(result))
    assert fig.axes[0].get_ylabel() == f"{result.quantity} amplitude [{result.units[0]}]"
    from mstmm.analyses.attitude.frequency_domain import attitude_error_sine
    attitude = attitude_error_sine(example, sine, "platform", 0.02, "uncompensated")
    from matplotlib.figure import Figure
    ax = Figure().subplots()
    plot_attitude_sine(attitude, ax=ax, natural_frequencies_hz=[25.0, 46.0])
    assert ax.get_ylabel() == "rate [deg/h]"
    legend = ax.get_legend()
    assert legend is not None and legend.get_frame().get_alpha() == 0.85
    assert [t.get_text() for t in legend.get_texts()][-1] == "natural frequencies"
