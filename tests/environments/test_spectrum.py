"""PSD breakpoint spectra: exact areas against brute-force integration, presets against
their published Grms, files."""

import numpy as np
import pytest
import scipy.integrate
from numpy.testing import assert_allclose

import mstmm
from mstmm.environments import PRESETS, RandomSpectrum, spectrum_from
from mstmm.errors import ModelError


def brute_force_area(spectrum):
    """∫P df of each segment by adaptive quadrature of the interpolant, in ln f."""
    areas = []
    for f1, f2 in zip(spectrum.frequency_hz[:-1], spectrum.frequency_hz[1:]):
        value, _ = scipy.integrate.quad(lambda u: spectrum(np.exp(u)) * np.exp(u),
                                        np.log(f1), np.log(f2), epsabs=0, epsrel=1e-13)
        areas.append(value)
    return np.array(areas)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_presets_match_their_published_grms(name):
    preset = PRESETS[name]
    # Published values are rounded to 0.1 g ("about 6" for NAVMAT, which is 6.06).
    assert preset.spectrum.grms == pytest.approx(preset.published_grms, abs=0.07)
    assert_allclose(preset.spectrum.segment_areas, brute_force_area(preset.spectrum), rtol=1e-10)


@pytest.mark.parametrize("slope_db", [-12.0, -6.0, -3.0103, -3.0103 + 1e-7, 0.0, 3.0, 9.0])
def test_closed_form_area_including_slope_minus_one(slope_db):
    """-3.0103 dB/oct is n = -1, the logarithmic case, and 1e-7 dB/oct off it."""
    spectrum = RandomSpectrum.from_slopes(30.0, 0.05, [(400.0, slope_db)])
    assert_allclose(spectrum.segment_areas, brute_force_area(spectrum), rtol=1e-11)


def test_slope_minus_one_is_the_logarithm():
    spectrum = RandomSpectrum([100.0, 1000.0], [0.1, 0.01])
    assert spectrum.slopes[0] == pytest.approx(-1, abs=1e-15)
    assert spectrum.mean_square == pytest.approx(0.1 * 100 * np.log(10), rel=1e-14)


def test_slopes_form_equals_breakpoints():
    by_slopes = RandomSpectrum.from_slopes(20, 0.026, [(50, 6.0), (800, 0), (2000, -6.0)])
    rise = 10 ** (0.6 * np.log2(50 / 20))  # 6 dB per octave over 20-50 Hz
    fall = 10 ** (-0.6 * np.log2(2000 / 800))
    assert_allclose(by_slopes.level, 0.026 * np.array([1, rise, rise, rise * fall]), rtol=1e-14)
    assert_allclose(by_slopes.slopes_db_per_octave, [6, 0, -6], atol=1e-12)


def test_interpolation_is_log_log_and_zero_outside():
    spectrum = RandomSpectrum([10.0, 1000.0], [1.0, 1e-4])
    assert_allclose(spectrum(np.array([100.0])), [1e-2], rtol=1e-14)
    assert_allclose(spectrum(np.array([5.0, 2000.0])), [0.0, 0.0])


def test_bundled_lgsimu_psd_is_6_03_grms():
    spectrum = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    assert spectrum.grms == pytest.approx(6.03, rel=1e-12)
    shape = PRESETS["navmat-p9492"].spectrum
    assert_allclose(spectrum.level / shape.level, spectrum.level[0] / shape.level[0], rtol=1e-12)


def test_toml_files(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text('name = "gevs"\nstart = [20, 0.026]\n'
                    'slopes = [[50, 6], [800, 0], [2000, -6]]\nscale_to_grms = 10.0\n')
    assert spectrum_from(str(path)).grms == pytest.approx(10.0, rel=1e-14)
    path.write_text("breakpoints = [[20, 0.01], [80, 0.04], [350, 0.04], [2000, 0.007]]\n")
    assert spectrum_from(str(path)).grms == pytest.approx(6.06, abs=0.005)


@pytest.mark.parametrize("text, fragment", [
    ("freq,psd\n20,0.01\n", "header frequency_hz,g2_per_hz"),
    ("frequency_hz,g2_per_hz\n20,0.01\n80,abc\n", "line 3"),
    ("frequency_hz,g2_per_hz\n20,0.01\n10,0.04\n", "strictly increasing"),
    ("frequency_hz,g2_per_hz\n20,0.01\n80,0\n", "positive"),
    ("frequency_hz,g2_per_hz\n20,0.01\n", "at least 2 breakpoints"),
])
def test_bad_psd_files(tmp_path, text, fragment):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ModelError, match=fragment) as info:
        RandomSpectrum.read(path)
    assert str(path) in str(info.value)


def test_unknown_preset():
    with pytest.raises(ModelError, match="neither a PSD file nor a preset"):
        spectrum_from("gevs-qualificaton")


# -- issue 10 items 16, 18: malformed, binary and rotational PSD files ----------------------

@pytest.mark.parametrize("text, fragment", [
    ("frequency_hz,g2_per_hz\n20,0.01,5\n80,0.04\n", r"line 2: expected two columns .* got 3"),
    ("# comment\nfrequency_hz,g2_per_hz\n20,0.01\n80,abc\n", "line 4: expected two numbers"),
    ("frequency_hz,g2_per_hz,extra\n20,0.01,1\n", "header frequency_hz,g2_per_hz"),
    ("frequency_hz,g2_per_hz\n20,0.01\n80,nan\n", "positive"),
    ("frequency_hz,g2_per_hz\n20,0.01\n80,1e999\n", "positive"),
])
def test_malformed_csv_files_name_the_line(tmp_path, text, fragment):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ModelError, match=fragment) as info:
        RandomSpectrum.read(path)
    assert str(info.value).startswith(str(path))


@pytest.mark.parametrize("suffix", [".csv", ".toml"])
def test_binary_psd_files_are_one_message(tmp_path, suffix):
    path = tmp_path / f"bad{suffix}"
    path.write_bytes(bytes(range(256)))
    with pytest.raises(ModelError, match="not a UTF-8 text file") as info:
        spectrum_from(str(path))
    assert str(info.value).startswith(str(path))


@pytest.mark.parametrize("text, fragment", [
    ("breakpoints = [[20, 0.01], [80]]\n", r"breakpoints\[1\]: expected a pair of numbers"),
    ('breakpoints = [[20, 0.01], [80, "0.04"]]\n', r"breakpoints\[1\]: expected a pair"),
    ('breakpoints = [[20, 0.01], ["x", 0.04]]\n', r"breakpoints\[1\]: expected a pair"),
    ("breakpoints = 5\n", "breakpoints: expected a list of pairs"),
    ("breakpoints = [[20, 0.01], [80, [0.04]]]\n", r"breakpoints\[1\]"),
    ("start = [20]\nslopes = [[80, 3]]\n", r"start\[0\]: expected a pair"),
    ("start = [20, 0.01]\nslopes = [[80, 3, 4]]\n", r"slopes\[0\]: expected a pair"),
    ("breakpoints = [[20, 0.01], [80, 0.04]]\nscale_to_grms = -6.0\n",
     "scale_to_grms: must be a positive, finite RMS, got -6.0"),
    ("breakpoints = [[20, 0.01], [80, 0.04]]\nscale_to_grms = nan\n", "scale_to_grms: must be"),
    ('breakpoints = [[20, 0.01], [80, 0.04]]\nscale_to_grms = "6"\n', "scale_to_grms: expected"),
    ("breakpoints = [[20, 0.01], [80, 0.04]]\nscale_to_gmrs = 6\n", "unknown key 'scale_to_gmrs'"),
    ("breakpoints = [[20, 0.01], [80, 0.04]]\nname = 5\n", "name: expected a string"),
    ("breakpoints = " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
    ("breakpoints = [[20, " + "1" * 5000 + "]]\n", "cannot read a value"),
])
def test_malformed_toml_files_name_file_and_key(tmp_path, text, fragment):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ModelError, match=fragment) as info:
        spectrum_from(str(path))
    assert str(info.value).startswith(str(path))


def test_negative_scale_is_refused_in_code_too():
    with pytest.raises(ModelError, match="positive"):
        PRESETS["gevs-workmanship"].spectrum.scaled_to(-6.0)


def test_a_rotational_spectrum_is_not_in_g():
    spectrum = PRESETS["gevs-workmanship"].spectrum
    assert (spectrum.rms_units, spectrum.level_units, spectrum.rms_label) == (
        "g", "g^2/Hz", "Grms")
    rotational = spectrum.for_excitation("base.ry")
    assert (rotational.rms_units, rotational.level_units, rotational.rms_label) == (
        "rad/s^2", "(rad/s^2)^2/Hz", "rad/s^2 RMS")
    assert rotational.rms == spectrum.grms  # same levels, other units
    assert not rotational.for_excitation("base.z").rotational
    assert rotational.scaled_to(2.0).rotational


@pytest.mark.parametrize("name", ["a\0b", "x" * 5000])
def test_unusable_names_are_not_a_traceback(name):
    with pytest.raises(ModelError, match="neither a PSD file nor a preset"):
        spectrum_from(name)
