"""Issue 18 §5-§7: verdicts only where asked, unit slips, and the second bad-input corpus.

Every refusal is checked the same way (`refused`): exit status 1, one line on stderr that
starts with "error:" and names the input, what is wrong and the fix, no traceback, the
inputs byte for byte as they were, and a bounded run time.  Inputs that could block or
never end (FIFOs, devices) and the one that used to take memory quadratic in its size run
in a subprocess with a timeout and an address-space limit.
"""

import hashlib
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app

EXAMPLE = str(mstmm.example_path())
PSD = str(mstmm.example_path("lgsimu-psd.csv"))
runner = CliRunner()

ONE_BODY = """title = "one body"
[bodies.b]
mass = 1.0
centroid = [0, 0, 0]
inertia = [1e-3, 1e-3, 1e-3]
[joints.j]
connects = ["base", "b"]
at = [0, 0, 0]
stiffness = [1e5, 1e5, 1e5, 15.79, 15.79, 15.79]
damping = [10, 10, 10, 0.001, 0.001, 0.001]
"""

ISOLATED = """title = "isolated"
[bodies.b]
mass = 2.0
centroid = [0, 0.1, 0]
inertia = [5e-3, 6e-3, 7e-3]
[joints.iso]
connects = ["base", "b"]
mounts = [
  {at = [0.05, 0.05, 0.04], stiffness = ["30 N/mm", 1e5, 3e4], MOUNT},
  {at = [-0.05, 0.05, 0.04], stiffness = [3e4, 1e5, 3e4], damping_ratio = 0.05},
  {at = [0.0, 0.05, -0.05], stiffness = [3e4, 1e5, 3e4], damping_ratio = 0.05},
]
"""


def digest(paths) -> dict:
    return {str(p): hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in paths
            if Path(p).is_file()}


def refused(args, *fragments, inputs=(), seconds=60.0) -> str:
    """Run the CLI in process; assert a clean one-line refusal and return that line."""
    before = digest(inputs)
    started = time.perf_counter()
    result = runner.invoke(app, [str(a) for a in args])
    elapsed = time.perf_counter() - started
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    assert digest(inputs) == before
    assert elapsed < seconds
    return lines[0]


def _limits(memory_bytes):
    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    return apply


def refused_in_subprocess(args, *fragments, seconds=60, memory=3 * 2**30) -> str:
    """The same checks in a child process, killed after ``seconds`` or above ``memory``."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(Path(mstmm.__file__).parents[1]), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-m", "mstmm.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=seconds, env=env,
                          preexec_fn=_limits(memory))
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), proc.stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


def write(tmp_path, text, name="model.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def run_json(args):
    result = runner.invoke(app, [*map(str, args), "--json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


# -- §5 verdicts -------------------------------------------------------------------------

def soft_chain(n: int) -> str:
    """A chain of n 1 kg bodies on 0.01 N/m springs: attenuated by (f_n/f)^2 per stage, the
    tip's PSD above 200 Hz underflows to 0 for n = 26 (its RMS does not)."""
    out = ['title = "soft chain"']
    for i in range(n):
        out.append(f"[bodies.b{i}]\nmass = 1.0\ncentroid = [0, 0, {0.01 * i}]\n"
                   "inertia = [1e-3, 1e-3, 1e-3]")
        other = f"b{i - 1}" if i else "base"
        out.append(f'[joints.j{i}]\nconnects = ["{other}", "b{i}"]\nat = [0, 0, '
                   f"{0.01 * i - 0.005}]\nstiffness = [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]\n"
                   "damping = [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6]")
    return "\n".join(out) + "\n"


def test_the_rms_is_printed_when_no_slope_can_be_formed(tmp_path):
    """A response attenuated below the range of a double above 200 Hz: RMS printed, the slope
    not judged and why, the verdict on the RMS; without --limit no verdict at all."""
    model = write(tmp_path, soft_chain(26))
    result = runner.invoke(app, ["random", str(model), "--psd", PSD, "--response", "b25.y"],
                           catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert "b25.y: " in result.output and " g rms" in result.output
    assert "no index verdict" in result.output and "PASS" not in result.output
    data = run_json(["random", model, "--psd", PSD, "--response", "b25.y", "--limit", "1 g"])
    verdict = data["index"]["b25.y"]
    psd = np.array(data["output_psd_g2_per_hz"])
    f = np.array(data["frequency_hz"])
    assert np.any(psd[f >= 200] == 0)  # underflowed: no slope in dB there
    assert 0 < data["output_rms_g"] < 1e-60  # finite, positive, printed
    assert verdict["slope_db_per_octave"] is None and verdict["slope_passed"] is None
    assert "the output PSD is 0 at" in verdict["slope_note"]
    assert verdict["rms_passed"] is True and verdict["passed"] is True and data["passed"]
    text = runner.invoke(app, ["random", str(model), "--psd", PSD, "--response", "b25.y",
                               "--limit", "1 g"]).output
    assert "PSD slope above 200 Hz not judged: the output PSD is 0 at" in text


def test_a_band_above_the_input_is_not_judged_and_says_why():
    data = run_json(["random", EXAMPLE, "--psd", PSD, "--response", "platform.y",
                     "--band-start", "3000"])
    verdict = data["index"]["platform.y"]
    assert verdict["passed"] is None and data["passed"] is None
    assert "the input spectrum ends at 2000 Hz" in verdict["slope_note"]


@pytest.mark.parametrize("option, value, fragment", [
    ("--band-start", "-100", "--band-start -100.0: give the start of the band"),
    ("--band-start", "0", "finite frequency > 0 Hz"),
    ("--band-start", "inf", "finite frequency > 0 Hz"),
    ("--min-drop", "nan", "--min-drop nan: give the required fall"),
])
def test_index_options_without_meaning_are_refused(option, value, fragment):
    refused(["random", EXAMPLE, "--psd", PSD, "--response", "platform.y", option, value],
            fragment, inputs=[EXAMPLE, PSD])


# -- §6 unit slips --------------------------------------------------------------------------

def test_a_damping_ratio_above_one_names_the_likely_percentage(tmp_path):
    path = write(tmp_path, ISOLATED.replace("MOUNT", "damping_ratio = 8"))
    refused(["check", path], "joints.iso.mounts[0].damping_ratio", "above 1",
            "write 0.08", "for 8 %", inputs=[path])
    ok = write(tmp_path, ISOLATED.replace("MOUNT", 'damping_ratio = "5 %"'), "ok.toml")
    ratio = mstmm.load(ok).spec.joints[0].mounts[0].damping_ratio
    assert ratio[0] == 0.05  # "5 %" is 0.05 exactly


def test_a_bare_travel_above_a_tenth_of_a_metre_needs_its_unit(tmp_path):
    path = write(tmp_path, ISOLATED.replace("MOUNT", "travel = 3"))
    refused(["check", path], "joints.iso.mounts[0].travel", "read as 3 m",
            '"3 mm"', inputs=[path])
    for given, metres in (('"3 m"', 3.0), ('"3 mm"', 3e-3), ("0.004", 4e-3)):
        ok = write(tmp_path, ISOLATED.replace("MOUNT", f"travel = {given}"), "ok.toml")
        assert mstmm.load(ok).spec.joints[0].mounts[0].travel.tolist() == [metres] * 3


def test_a_written_model_keeps_its_travel_readable(tmp_path):
    """model_to_toml writes travel with its unit, so a 0.2 m travel reads back."""
    from mstmm.model.writer import model_to_toml
    path = write(tmp_path, ISOLATED.replace("MOUNT", 'travel = "0.2 m"'))
    again = write(tmp_path, model_to_toml(mstmm.load(path).spec), "again.toml")
    assert mstmm.load(again).spec.joints[0].mounts[0].travel.tolist() == [0.2] * 3


# -- §7 tracebacks and unbounded reads -------------------------------------------------------

def test_scale_to_grms_out_of_range(tmp_path):
    psd = write(tmp_path, "breakpoints = [[20, 0.01], [2000, 0.01]]\nscale_to_grms = 1e308\n",
                "psd.toml")
    refused(["random", EXAMPLE, "--psd", psd, "--response", "platform.y"],
            f"{psd}: scale_to_grms", "out of range", inputs=[psd])


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
@pytest.mark.parametrize("role", ["model", "psd", "cross-psd"])
def test_devices_are_not_read(device, role):
    args = {"model": ["check", device],
            "psd": ["random", EXAMPLE, "--psd", device, "--response", "platform.y"],
            "cross-psd": ["random", EXAMPLE, "--psd", PSD, "--psd", PSD, "--excite", "base.y",
                          "--excite", "base.z", "--cross-psd", f"base.y,base.z={device}",
                          "--response", "platform.y"]}[role]
    refused_in_subprocess(args, f"{device}: is a character device, not a regular file")


@pytest.mark.parametrize("role", ["model", "psd", "cross-psd"])
def test_a_fifo_never_blocks(tmp_path, role):
    fifo = tmp_path / ("pipe.toml" if role == "model" else "pipe.csv")
    os.mkfifo(fifo)
    args = {"model": ["check", fifo],
            "psd": ["random", EXAMPLE, "--psd", fifo, "--response", "platform.y"],
            "cross-psd": ["random", EXAMPLE, "--psd", PSD, "--psd", PSD, "--excite", "base.y",
                          "--excite", "base.z", "--cross-psd", f"base.y,base.z={fifo}",
                          "--response", "platform.y"]}[role]
    refused_in_subprocess(args, f"{fifo}: is a FIFO (named pipe), not a regular file",
                          seconds=30)


def test_a_symlink_to_a_device_and_a_directory_are_refused(tmp_path):
    link = tmp_path / "model.toml"
    link.symlink_to("/dev/zero")
    refused(["check", link], f"{link}: is a character device")
    refused(["check", tmp_path], f"{tmp_path}: is a directory")


def test_a_model_above_the_size_cap_is_refused_unread(tmp_path):
    big = tmp_path / "big.toml"
    with open(big, "wb") as handle:  # sparse: 33 MiB of size, no data written
        handle.truncate(33 * 2**20)
    refused(["check", big], f"{big}: is 33 MiB, above the 32 MiB limit on a model file",
            seconds=10)


def test_a_long_dotted_key_is_refused_in_linear_time(tmp_path):
    """20,000 parts took 2.4 GB in Python's TOML parser (quadratic); refused at once."""
    path = write(tmp_path, "a" + ".a" * 19_999 + " = 1\n")
    refused_in_subprocess(["check", path], "line 1: a dotted key of 20,000 parts",
                          "at most 32 parts", seconds=30, memory=1 * 2**30)


@pytest.mark.parametrize("args, fragment", [
    (["random", EXAMPLE, "--psd", PSD, "--response", "platform.y", "--points", "1e9"],
     "--points 1e9: give at least 100 and at most 1,000,000"),
    (["random", EXAMPLE, "--psd", PSD, "--response", "platform.y", "--points", "1000000000"],
     "at most 1,000,000"),
    (["random", EXAMPLE, "--psd", PSD, "--response", "platform.y", "--points", "2.5"],
     "--points '2.5': give a whole number"),
    (["attitude", EXAMPLE, "--psd", PSD, "--time-domain", "--realisations", "1e9"],
     "--realisations 1e9: give at least 2 and at most 10,000"),
    (["frf", EXAMPLE] + ["--response", "platform.y"] * 200,
     "--response platform.y is given twice"),
    (["sine", EXAMPLE, "--freq", "10:100:5"] + ["--response", "platform.y"] * 200,
     "--response platform.y is given twice"),
    (["random", EXAMPLE, "--psd", PSD] + ["--response", "platform.y"] * 200,
     "--response platform.y is given twice"),
])
def test_counts_have_upper_bounds(args, fragment):
    refused(args, fragment, inputs=[EXAMPLE, PSD], seconds=30)


def test_peak_refinement_evaluates_one_response_at_a_time():
    """Distinct responses cost linearly: each refinement evaluates its own response only."""
    from mstmm.analyses.frequency.peaks import frf_peaks
    f0 = np.array([50.0, 80.0, 120.0])
    calls = []

    def magnitude_of(f, i):
        calls.append(i)
        return 1 / np.abs(1 - (f / f0[i]) ** 2 + 0.02j * f / f0[i])
    grid = np.linspace(10, 200, 50)
    sampled = np.column_stack([magnitude_of(grid, i) for i in range(3)])
    calls.clear()
    peaks = frf_peaks(magnitude_of, grid, sampled, np.array([]), keys=["a", "b", "a"])
    assert peaks[2] is peaks[0]
    assert set(calls) == {0, 1}  # the repeated key "a" is refined once
    for i in (0, 1):  # |H| of a damped SDOF peaks at f0 sqrt(1 - 2 zeta^2), zeta = 0.01
        assert abs(peaks[i][0].frequency_hz / (f0[i] * np.sqrt(1 - 2e-4)) - 1) < 1e-6


# -- §7 inputs overwritten ------------------------------------------------------------------

@pytest.fixture
def copies(tmp_path):
    model, psd = tmp_path / "model.toml", tmp_path / "psd.csv"
    model.write_bytes(Path(EXAMPLE).read_bytes())
    psd.write_bytes(Path(PSD).read_bytes())
    coherence = tmp_path / "coherence.csv"
    coherence.write_text("frequency_hz,coherence,phase_deg\n10,0.5,0\n")
    return model, psd, coherence


def test_outputs_never_overwrite_inputs(tmp_path, copies):
    model, psd, coherence = copies
    link = tmp_path / "link.csv"
    link.symlink_to(model)
    hard = tmp_path / "hard.csv"
    os.link(psd, hard)
    inputs = [model, psd, coherence]
    random = ["random", model, "--psd", psd, "--response", "platform.y"]
    refused(["frf", model, "--response", "platform.y", "--csv", model],
            f"--csv {model} is the input {model}", inputs=inputs)
    refused([*random, "--csv", psd], f"--csv {psd} is the input {psd}", inputs=inputs)
    refused([*random, "--csv", link], f"--csv {link} is a link to the input {model}",
            inputs=inputs)
    refused([*random, "--csv", hard], f"--csv {hard} is a link to the input {psd}",
            inputs=inputs)
    refused(["random", model, "--psd", psd, "--psd", psd, "--excite", "base.y", "--excite",
             "base.z", "--cross-psd", f"base.y,base.z={coherence}", "--response",
             "platform.y", "--csv", coherence], "is the input", inputs=inputs)
    refused(["modes", model, "--max-hz", "100", "--csv", model], "is the input",
            inputs=inputs)
    refused(["attitude", model, "--psd", psd, "--csv", psd], "is the input", inputs=inputs)
    refused(["sine", model, "--response", "platform.y", "--freq", "10:100:5", "--csv",
             model], "is the input", inputs=inputs)
    refused(["report", model, "-o", model], f"--output {model} is the input", inputs=inputs)
    named = tmp_path / "r-fig10-input-psd.csv"
    named.write_bytes(psd.read_bytes())
    refused(["report", model, "--psd", named, "-o", tmp_path / "r.html"],
            "the report writes its CSVs as r-*.csv next to it", inputs=[*inputs, named])


def test_an_output_below_a_file_names_the_file(tmp_path, copies):
    model, _, _ = copies
    refused(["frf", model, "--response", "platform.y", "--csv", model / "out.csv"],
            f"{model} is a file, not a directory", inputs=[model])


# -- §7 silent wrong answers ----------------------------------------------------------------

def test_a_model_beyond_double_precision_is_refused(tmp_path):
    """mass = 1e-30 beside 1e5 N/m: sqrt(k/m) is 5e16 Hz beside a 20 Hz rotation."""
    path = write(tmp_path, ONE_BODY.replace("mass = 1.0", "mass = 1e-30"))
    refused(["modes", path, "--max-hz", "1e8"], "bodies.b.mass", "5.03e+16 Hz", "b.rx",
            "20 Hz", "beyond double precision", inputs=[path])


@pytest.mark.parametrize("limit", ["1e160", "1e100", "2e8"])
def test_modes_max_hz_is_bounded(limit):
    refused(["modes", EXAMPLE, "--max-hz", limit], "the mode search takes limits up to "
            "1e+08 Hz", inputs=[EXAMPLE])


def test_modes_up_to_the_bound_finds_every_mode():
    data = run_json(["modes", EXAMPLE, "--max-hz", "1e8"])
    assert data["count"] == 30  # 5 bodies x 6 DOF, all below 1e8 Hz
    assert data["frequencies_hz"] == pytest.approx(mstmm.load(EXAMPLE).natural_frequencies(
        1e8, method="newton-euler"), rel=1e-9)


def test_control_characters_are_escaped_in_tables_and_messages(tmp_path):
    text = ONE_BODY.replace('title = "one body"', 'title = "\\u001b]0;owned\\u0007'
                            '\\u001b[2J \\u202egnp.exe"')
    path = write(tmp_path, text)
    result = runner.invoke(app, ["check", str(path)], catch_exceptions=False)
    assert result.exit_code == 0
    assert "\x1b" not in result.output and "\u202e" not in result.output
    assert "\\x1b]0;owned" in result.output and "\\u202egnp.exe" in result.output
    line = refused(["frf", path, "--response", "b.\x1b[2J"], "unknown DOF")
    assert "\x1b" not in line
    name = tmp_path / "m\x1b[2J\u202e.toml"
    line = refused(["check", name], "no such file")
    assert "\x1b" not in line and "\u202e" not in line and "m\\x1b[2J\\u202e.toml" in line


def test_a_flat_frf_reports_no_peak(tmp_path):
    """Far below the first mode the transmissibility is 1 to 4e-14: rounding, not peaks."""
    data = run_json(["frf", EXAMPLE, "--response", "platform.y", "--quantity", "acceleration",
                     "--freq", "1e-6:1e-5:50"])
    assert data["peaks"]["platform.y"] == []
    result = runner.invoke(app, ["frf", EXAMPLE, "--response", "platform.y", "--quantity",
                                 "acceleration", "--freq", "1e-6:1e-5:50"])
    assert "platform.y: no peak: |H| is flat to rounding" in result.output
    # A real resonance in the same call keeps its peak.
    data = run_json(["frf", EXAMPLE, "--response", "platform.y", "--quantity", "acceleration",
                     "--freq", "1e-6:100:400"])
    assert 24 < data["peaks"]["platform.y"][0]["frequency_hz"] < 26


# -- §7 unclear messages --------------------------------------------------------------------

def test_a_byte_order_mark_is_accepted(tmp_path):
    model = tmp_path / "bom.toml"
    model.write_bytes(b"\xef\xbb\xbf" + Path(EXAMPLE).read_bytes())
    psd = tmp_path / "bom.csv"
    psd.write_bytes(b"\xef\xbb\xbf" + Path(PSD).read_bytes())
    toml = tmp_path / "bom-psd.toml"
    toml.write_bytes(b"\xef\xbb\xbfbreakpoints = [[20, 0.01], [2000, 0.01]]\n")
    plain = run_json(["random", EXAMPLE, "--psd", PSD, "--response", "platform.y"])
    bom = run_json(["random", model, "--psd", psd, "--response", "platform.y"])
    assert bom["output_rms_g"] == plain["output_rms_g"]
    flat = run_json(["random", model, "--psd", toml, "--response", "platform.y"])
    assert flat["input_rms_g"] == pytest.approx(np.sqrt(0.01 * 1980), rel=1e-12)


def test_a_psd_of_100000_rows_says_what_the_cli_user_can_do(tmp_path):
    f = np.geomspace(20, 2000, 100_000)
    levels = 0.01 * np.exp(np.random.default_rng(1).normal(size=f.size))
    psd = tmp_path / "rows.csv"
    psd.write_text("frequency_hz,g2_per_hz\n" + "".join(
        f"{a!r},{b!r}\n" for a, b in zip(f.tolist(), levels.tolist())))
    line = refused(["random", EXAMPLE, "--psd", psd, "--response", "platform.y"],
                   "100,000 PSD breakpoints", "--points N", inputs=[psd])
    assert "max_evaluations" not in line.split("(")[0] and "raise max_evaluations" not in line


@pytest.mark.parametrize("args, fragments", [
    (["overload", EXAMPLE, "--accel", "1e308"],
     ["--accel '1e308': out of range: at most 1.02e+14 g"]),
    (["overload", EXAMPLE, "--accel", "1e308 g"], ["'1e308 g' is out of range"]),
    (["sine", EXAMPLE, "--response", "platform.y", "--freq", "10:100:5", "--amplitude",
      "1e20 m"], ["--amplitude: amplitude '1e20 m' is out of range"]),
])
def test_range_messages_say_out_of_range(args, fragments):
    line = refused(args, *fragments, inputs=[EXAMPLE])
    assert "got inf" not in line and "cannot read" not in line


@pytest.mark.parametrize("which", ["record", "required SRS"])
def test_a_fifo_record_or_required_srs_is_refused_without_blocking(tmp_path, which):
    # The shared input guard (mstmm.io.read_input_bytes) also reads shock records and
    # required SRS files: a FIFO is refused at once, never opened for a blocking read.
    import os
    import subprocess
    import sys
    fifo = tmp_path / "input.csv"
    os.mkfifo(fifo)
    args = (["srs", str(fifo)] if which == "record" else
            ["shock", str(mstmm_example()), "--pulse", "half-sine", "--peak", "30",
             "--duration-ms", "11", "--response", "platform.y", "--srs",
             "--required-srs", str(fifo)])
    done = subprocess.run([sys.executable, "-m", "mstmm.cli", *args], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 1, done.stdout + done.stderr
    assert "is a FIFO (named pipe), not a regular file" in done.stderr + done.stdout
    assert "Traceback" not in done.stderr


def mstmm_example():
    import mstmm
    return mstmm.example_path()
