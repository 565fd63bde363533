"""Regenerate examples/lgsimu.toml from examples/lgsimu.toml.in.

The paper's parameter tables are lost.  This script chooses the isolator
stiffnesses and the stiffness asymmetry of the platform isolators of the
illustrative model so that the three modes that dominate the platform's y
response below 200 Hz sit at 25, 46 and 85 Hz (the paper's values), with
each of the three contributing visibly (residue at least 4% of the largest).
The platform isolators' damping is then scaled so that the platform's
y-acceleration Grms under examples/lgsimu-psd.csv (6.03 Grms) is 1.55 g
(the paper's value); damping does not move the undamped modes.
Run ``python scripts/tune_lgsimu.py`` after editing the template.
"""

from __future__ import annotations

import dataclasses
import re
import sys
import tomllib
from pathlib import Path

import numpy as np
import scipy.optimize

import mstmm
from mstmm.model import DOFS, parse_model

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "examples" / "lgsimu.toml.in"
OUTPUT = ROOT / "examples" / "lgsimu.toml"
TARGETS_HZ = np.array([25.0, 46.0, 85.0])
KEYS = ("PA1", "PA2", "PS1", "PS2", "FA1", "FA2", "FS1", "FS2", "PDA", "PDS", "FDA", "FDS")
# Viscous isolator damping before the random-response tuning: c = 2 ζ sqrt(k m / 4).
DAMPING_RATIO = {"platform": 0.05, "foundation": 0.05}


# Labelled assumptions of the template (its header says so): the platform isolators'
# inclination, and every isolator's stiffness and damping against temperature relative to
# the reference temperature (20 degC, factor 1: the tuning holds there).
INCLINATION_DEG = 20.0
PLATFORM_MOUNTS_MM = [(81, 75), (-75, 79), (-78, -74), (77, -81)]   # (x, z), as the template
TEMPERATURES_C = [-40, -10, 20, 45, 70]
STIFFNESS_FACTORS = [2.0, 1.4, 1.0, 0.85, 0.75]
DAMPING_FACTORS = [2.8, 1.7, 1.0, 0.75, 0.6]


def inclined_axes(x: float, z: float, degrees: float = INCLINATION_DEG) -> np.ndarray:
    """Rows local x, y, z: y (axial) tilted from the vertical towards the centre line."""
    radial = np.array([x, 0.0, z]) / np.hypot(x, z)
    up, tilt = np.array([0.0, 1.0, 0.0]), np.radians(degrees)
    axial = np.cos(tilt) * up - np.sin(tilt) * radial
    inplane = np.sin(tilt) * up + np.cos(tilt) * radial
    return np.array([inplane, axial, np.cross(inplane, axial)])


def _table(values: list[float], factors: list[float], digits: int) -> str:
    rows = "".join(f"    [{', '.join(f'{v * f:.{digits}g}' for v in values)}],   # {t} degC\n"
                   for t, f in zip(TEMPERATURES_C, factors))
    return (f"{{ temperature_c = [{', '.join(str(t) for t in TEMPERATURES_C)}], values = [\n"
            f"{rows}] }}")


def render(params: dict[str, float], digits: int = 10) -> str:
    text = TEMPLATE.read_text()
    for kind, factors in (("STIFFNESS", STIFFNESS_FACTORS), ("DAMPING", DAMPING_FACTORS)):
        for keys in set(re.findall(rf"@{kind}\(([A-Z0-9,]+)\)@", text)):
            values = [params[k] for k in keys.split(",")]
            text = text.replace(f"@{kind}({keys})@", _table(values, factors, digits))
    for i, (x, z) in enumerate(PLATFORM_MOUNTS_MM):
        rows = inclined_axes(x, z)
        text = text.replace(f"@AXES{i}@", "[" + ", ".join(
            "[" + ", ".join(f"{v:.12f}" for v in row) + "]" for row in rows) + "]")
    text = (text.replace("@INCLINATION_DEG@", f"{INCLINATION_DEG:g}")
            .replace("@TEMPERATURES@", ", ".join(f"{t:+d}" for t in TEMPERATURES_C))
            .replace("@STIFFNESS_FACTORS@", "/".join(f"{f:g}" for f in STIFFNESS_FACTORS))
            .replace("@DAMPING_FACTORS@", "/".join(f"{f:g}" for f in DAMPING_FACTORS)))
    for key, value in params.items():
        text = text.replace(f"@{key}@", f"{value:.{digits}g}")
    if "@" in text:
        raise SystemExit(f"unfilled placeholder in {TEMPLATE}: "
                         f"{re.search(r'@[^@]*@', text).group(0)}")
    return text


def parameters(x: np.ndarray, damping=(0.0, 0.0, 0.0, 0.0)) -> dict:
    pa, rp, fa, rf, pasym, fasym = np.exp(x)
    values = (pa, pasym * pa, rp * pa, rp * pasym * pa,
              fa, fasym * fa, rf * fa, rf * fasym * fa) + tuple(damping)
    return dict(zip(KEYS, values))


class FastModel:
    """The template parsed once (pint is slow); variants only swap mount coefficients."""

    def __init__(self) -> None:
        sentinels = {key: 1000.0 + i for i, key in enumerate(KEYS)}
        self.spec = parse_model(tomllib.loads(render(sentinels)))
        self.sentinels = {v: k for k, v in sentinels.items()}

    def model(self, params: dict[str, float]) -> mstmm.Model:
        def swap(array):
            return np.array([params[self.sentinels[v]] if v in self.sentinels else v
                             for v in array])
        joints = tuple(dataclasses.replace(j, mounts=tuple(
            dataclasses.replace(m, stiffness=swap(m.stiffness), damping=swap(m.damping))
            for m in j.mounts)) for j in self.spec.joints)
        return mstmm.Model(dataclasses.replace(self.spec, joints=joints))


def contributions(model: mstmm.Model, response: str = "platform.y", limit_hz: float = 200.0):
    """Frequencies below ``limit_hz`` and each mode's residue |φ(response) Γ| in the
    undamped base-y transmissibility (Γ = φᵀ M x_rigid)."""
    modes = model.mode_shapes(limit_hz, method="newton-euler")
    ne = model.newton_euler
    shapes = modes.shapes.reshape(len(modes.frequencies_hz), -1)
    gamma = shapes @ ne.mass @ ne.rigid_motion[:, 1]
    body, dof = response.split(".")
    index = list(model.spec.bodies).index(body) * 6 + DOFS.index(dof)
    return modes.frequencies_hz, np.abs(shapes[:, index] * gamma)


def dominant_frequencies(model: mstmm.Model, count: int = 3) -> tuple[np.ndarray, np.ndarray]:
    freqs, residue = contributions(model)
    top = np.sort(np.argsort(residue)[-count:])
    return freqs[top], residue[top] / residue.max()


def tune_stiffness(fast: FastModel) -> np.ndarray:
    """Bounded least squares from a physical start.

    The start comes from the vertical two-mass estimate (25 and 85 Hz for
    2.9 kg below 4.2 kg need about 1.25e5 N/m above and 6.9e5 N/m below),
    with stiffer +x platform mounts so that a rocking mode couples into y.
    Which modes dominate changes with the parameters, so a start far from
    this one can stall on another branch.
    """
    def residual(x):
        f, share = dominant_frequencies(fast.model(parameters(x)))
        return np.r_[np.log(f / TARGETS_HZ), np.clip(np.log(0.04 / share), 0, None)]
    lower = np.log([1e4, 0.2, 3e4, 0.2, 0.3, 0.3])
    upper = np.log([2e6, 1.0, 3e6, 1.0, 1.0, 1.0])
    start = np.log([5e4, 0.5, 2e5, 0.3, 0.35, 0.8])
    return scipy.optimize.least_squares(residual, start, bounds=(lower, upper), diff_step=1e-4,
                                        xtol=1e-12, ftol=1e-12).x


TARGET_GRMS = 1.55


def platform_grms(model: mstmm.Model) -> float:
    psd = mstmm.RandomSpectrum.read(ROOT / "examples" / "lgsimu-psd.csv")
    return float(mstmm.random_response(model, {"base.y": psd}, "platform.y").rms[0])


def main() -> int:
    fast = FastModel()
    x = tune_stiffness(fast)
    p = parameters(x)
    masses = {"platform": 2.35 + 3 * 0.62, "foundation": 2.9 + 2.35 + 3 * 0.62}
    cp = 2 * DAMPING_RATIO["platform"] * np.sqrt(p["PA1"] * masses["platform"] / 4)
    cf = 2 * DAMPING_RATIO["foundation"] * np.sqrt(p["FA1"] * masses["foundation"] / 4)
    rp, rf = p["PS1"] / p["PA1"], p["FS1"] / p["FA1"]

    def damping(scale):
        return (scale * cp, scale * cp * np.sqrt(rp), cf, cf * np.sqrt(rf))
    scale = scipy.optimize.brentq(
        lambda k: platform_grms(fast.model(parameters(x, damping(k)))) - TARGET_GRMS, 0.2, 3.0,
        xtol=1e-10)
    text = render(parameters(x, damping(scale)))
    model = mstmm.Model.from_dict(tomllib.loads(text))
    print(f"platform isolator damping x{scale:.4f}: platform y Grms {platform_grms(model):.4f} g")
    f, share = dominant_frequencies(model)
    print("dominant platform-y modes [Hz]:", np.round(f, 3), "relative residues:",
          np.round(share, 3))
    print("all modes below 200 Hz:", np.round(model.natural_frequencies(200), 2))
    print("parameters:", {k: f"{v:.6g}" for k, v in p.items() if k[1] in "SA"})
    OUTPUT.write_text(text)
    print(f"wrote {OUTPUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
