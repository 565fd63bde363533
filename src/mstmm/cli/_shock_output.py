"""What ``mstmm shock``, ``srs`` and ``overload`` print: peaks, mount travel against its
verdict, snubber engagements and the SRS against its requirement."""

from __future__ import annotations

import numpy as np

from ._output import say

__all__ = ["print_contacts", "print_mounts", "print_requirement", "print_shock",
           "requirement_verdicts",
           "srs_json", "travel_verdicts"]


def _mm(values) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


def print_mounts(table, what: str = "peak deflection") -> None:
    """Each mount's deflection (peak, or static), margin and verdict, then the mount with
    the least margin: the first to bottom out when one does."""
    if not table.names:
        return
    # Rounding noise (1e-18 m on an axis the load does not drive) prints as 0.
    noise = 1e-12 * max(float(np.max(table.peak_deflection)), 1e-300)
    for k, name in enumerate(table.names):
        peak = np.where(table.peak_deflection[k] > noise, table.peak_deflection[k], 0.0) * 1e3
        axes = "local x, y, z" if table.oriented and table.oriented[k] else "x, y, z"
        text = f"{name}: {what} {axes} = {_mm(peak)} mm"
        if table.peak_positive is not None and table.peak_negative is not None:
            # both sides, each judged against its own travel
            sides = [f"+{p:.4g}/-{n:.4g}" for p, n in zip(
                np.where(table.peak_positive[k] > noise, table.peak_positive[k], 0) * 1e3,
                np.where(table.peak_negative[k] > noise, table.peak_negative[k], 0) * 1e3)]
            text = f"{name}: {what} {axes} = [{', '.join(sides)}] mm"
        margin = table.margin(k)
        if margin is None:
            say(text + " (no travel declared)")
            continue
        verdict = "PASS" if table.passed(k) else "FAIL"
        # two-sided: each side against its own travel, the tighter one shown
        which = " (tighter side)" if table.peak_positive is not None else ""
        say(f"{text}, margin{which} {_mm(margin * 1e3)} mm: {verdict}",
            style="green" if table.passed(k) else "red")
    first = table.first_to_bottom_out
    if first is not None:
        verdicts = [table.passed(k) for k in range(len(table.names))]
        judged = [v for v in verdicts if v is not None]
        passed = all(judged)
        label = "least margin" if passed else "first to bottom out"
        say(f"{label}: {first}; travel {'PASS' if passed else 'FAIL'} "
            f"({sum(judged)}/{len(judged)} mounts pass)", style="green" if passed else "red")


def travel_verdicts(table) -> list:
    """Each mount's travel verdict (None: no travel declared)."""
    return [] if table is None else [table.passed(k) for k in range(len(table.names))]


def print_contacts(result) -> None:
    """Each snubber engagement, then the sway-space answer in one line."""
    table = result.contacts
    if table is None:
        return
    if not len(table):
        say(f"snubbers: no contact ({table.snubbers} stop(s) stay open)", style="green")
        return
    shown = 10
    for k, name in enumerate(table.axes[:shown]):
        out = (f"{table.time_out_s[k] * 1e3:.4g} ms" if np.isfinite(table.time_out_s[k])
               else "the end (still closed)")
        say(f"{name}: snubber closed on the {'positive' if table.side[k] > 0 else 'negative'} "
            f"side from {table.time_in_s[k] * 1e3:.4g} to {out}; "
            f"{table.penetration_m[k] * 1e3:.3g} mm past the travel, peak force "
            f"{table.force_n[k]:.4g} N at {table.force_time_s[k] * 1e3:.4g} ms")
    if len(table) > shown:
        say(f"... and {len(table) - shown} later engagement(s) (all in --json)")
    say(f"sway: {result.sway_summary()}", style="yellow")


def srs_json(spectrum) -> dict:
    """The contract's ``srs`` object: frequencies, Q, the maximax per signal, units."""
    out = {"frequency_hz": spectrum.frequency.hz.tolist(), "q": spectrum.q}
    for i, name in enumerate(spectrum.names):
        out[name] = spectrum.maximax[:, i].tolist()
    out["units"] = dict(zip(spectrum.names, spectrum.units))
    if spectrum.requirement is not None:
        out["requirement"] = spectrum.to_dict()["requirement"]
    return out


def requirement_verdicts(spectrum) -> list:
    """The required-SRS verdict of the first column, if a requirement was given."""
    if spectrum is None or spectrum.requirement is None:
        return []
    return [bool(spectrum.check(0).all_passed)]


def print_requirement(spectrum) -> None:
    if spectrum.requirement is None:
        return
    check = spectrum.check(0)
    below, above = spectrum.requirement.tolerance_db
    say(f"{spectrum.names[0]} against the required SRS (tolerance band -{below:g}/+{above:g} "
        f"dB): {'PASS' if check.all_passed else 'FAIL'}, worst margin to the band's nearer "
        f"edge {check.worst_margin_db:.2f} dB at {check.worst_frequency_hz:.4g} Hz",
        style="green" if check.all_passed else "red")


def print_shock(result, spectrum, quantity: str, q: float) -> None:
    say(f"{result.method} solution to {result.time.duration:.6g} s, finest step "
        f"{result.step_s:.3g} s, output step {result.time.step:.3g} s")
    for i, (name, unit) in enumerate(zip(result.responses, result.units)):
        estimate = result.error_estimate[i]
        said = f"{estimate:.2g} {unit}" if np.isfinite(estimate) else "none (one level)"
        say(f"{name}: peak {quantity} {result.peak[i]:.6g} {unit} at "
            f"{result.peak_time_s[i]:.6g} s (error estimate {said})")
    print_mounts(result.mounts)
    print_contacts(result)
    if spectrum is not None:
        for i, name in enumerate(spectrum.names):
            k = int(np.argmax(spectrum.maximax[:, i]))
            say(f"SRS {name} (Q = {q:g}): largest {spectrum.maximax[k, i]:.4g} "
                f"{spectrum.units[i]} at {spectrum.frequency.hz[k]:.4g} Hz")
        print_requirement(spectrum)


