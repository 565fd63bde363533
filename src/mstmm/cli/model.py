"""``mstmm check`` and ``mstmm modes``."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich.table import Table
from rich.text import Text

from ..api import load
from ..errors import SelectionError
from ._options import CsvOpt, JsonOpt, MethodOpt, ModelArg
from ._output import check_outputs, console, emit_json, say, user_errors, wrote

__all__ = ["check", "modes"]


def check(model: Path = ModelArg, as_json: bool = JsonOpt) -> None:
    """Validate a model and summarise its bodies, joints and deduced trees."""
    with user_errors():
        summary = load(model).summary()
    if as_json:
        emit_json(summary)
        return
    console.print(Text(f"{summary['title'] or model}", style="bold") + Text(": valid"))
    table = Table("body", "mass [kg]", "centroid [m]", "points")
    for name, body in summary["bodies"].items():
        table.add_row(Text(name), f"{body['mass_kg']:.4g}",
                      str(np.round(body["centroid_m"], 4).tolist()),
                      Text(", ".join(body["points"])))
    console.print(table)
    table = Table("joint", "connects", "mounts")
    for name, joint in summary["joints"].items():
        table.add_row(Text(name), Text(" - ".join(joint["connects"])), str(joint["mounts"]))
    console.print(table)
    for i, tree in enumerate(summary["trees"], 1):
        say(f"tree {i}: root {tree['root']}, bodies {', '.join(tree['bodies'])}")
        for body, kids in tree["branches"].items():
            say(f"  {body} <- {', '.join(kids)}")
        say(f"  boundary ends: free {tree['free_ends'] or '-'}, base {tree['base_ends']}")
        say(f"  overall transfer equation order {tree['transfer_equation_order']} vs "
            f"{tree['newton_euler_dof']} Newton–Euler DOF")


def modes(model: Path = ModelArg,
          max_hz: float = typer.Option(..., "--max-hz", help="Upper frequency limit, Hz "
                                       "(finite, > 0)."),
          method: str = MethodOpt,
          shapes: bool = typer.Option(False, "--shapes", help="Mode shapes: a table of each "
                                      "mode's dominant motion (and the shapes in --json/--csv)."),
          csv: Optional[Path] = CsvOpt,
          as_json: bool = JsonOpt) -> None:
    """Undamped natural frequencies with the base fixed, with multiplicity."""
    with user_errors():
        if not (np.isfinite(max_hz) and max_hz > 0):
            raise SelectionError(f"--max-hz {max_hz!r}: give a finite upper limit > 0 Hz")
        check_outputs(csv=csv)
        m = load(model)
        result = m.mode_shapes(max_hz, method=method) if shapes or csv else None
        frequencies = (result.frequencies_hz if result is not None
                       else m.natural_frequencies(max_hz, method=method))
        if csv:
            result.to_csv(csv)
    if as_json:
        out = {"frequencies_hz": frequencies.tolist(), "count": len(frequencies),
               "max_hz": max_hz, "method": method}
        if shapes:
            out["shapes"] = result.to_dict()["shapes"]
            out["shape_reference"] = result.to_dict()["reference"]
        emit_json(out)
        return
    columns = ["mode", "frequency [Hz]"] + (["dominant motion"] if shapes else [])
    table = Table(*columns, title=f"natural frequencies below {max_hz:g} Hz ({method})")
    for i, f in enumerate(frequencies, 1):
        row = [str(i), f"{f:.6f}"]
        if shapes:
            row.append(Text(result.dominant(i - 1)))
        table.add_row(*row)
    console.print(table)
    wrote([csv])
