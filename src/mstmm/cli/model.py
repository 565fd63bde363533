"""``mstmm check`` and ``mstmm modes``."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import numpy as np
import typer
from rich.table import Table
from rich.text import Text

from ..errors import SelectionError
from ..frequency import MAX_HZ
from ..model.joint_summary import travel_text
from ._options import JsonOpt, MethodOpt, ModelArg, check_method
from ._temperature import TemperatureOpt, load_model
from ._output import check_outputs, console, emit_json, needs_plots, say, user_errors, wrote

__all__ = ["check", "modes"]

#: The tables `modes --shapes` prints, with their titles.
MODAL_TABLES = (("summary", "dominant motion, decoupling and the largest energy shares"),
                ("effective_mass", "modal effective mass per base direction, % of the "
                                   "rigid-body mass or inertia about the origin (cumulative)"),
                ("kinetic_energy", "kinetic-energy share per body and per global direction"),
                ("strain_energy", "strain-energy share per mount and isolator group"))


def check(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt, as_json: bool = JsonOpt,
          plot: Optional[Path] = typer.Option(
              None, "--plot", help="Write the 3D model view: .html (interactive, opens "
              "offline) or .png.")) -> None:
    """Validate a model and summarise its bodies, joints and deduced trees."""
    with user_errors():
        needs_plots(plot=plot)
        if plot is not None and plot.suffix.lower() not in (".html", ".png"):
            raise SelectionError(f"--plot {plot}: the model view is written as .html "
                                 "(interactive) or .png; give one of these extensions")
        check_outputs(inputs=[model], free_format=["plot"], plot=plot)
        m = load_model(model, temperature, kernels="auto")
        summary = m.summary()
        summary["isolator_stiffness"] = {name: group.to_dict() for name, group in
                                         m.isolator_stiffness().items()}
        if plot is not None:
            from ..plots.model3d import model_png, write_model_html
            (write_model_html if plot.suffix.lower() == ".html" else model_png)(m.spec, plot)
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
    if summary["joints"]:
        table = Table("joint", "connects", "mounts", "travel [mm] (mount x, y, z)", "snubbers")
        for name, joint in summary["joints"].items():
            table.add_row(Text(name), Text(" - ".join(joint["connects"])),
                          str(joint["mounts"]), travel_text(joint),
                          str(joint["snubbers"]) if joint["snubbers"] else "-")
        console.print(table)
    if summary["beams"]:
        _print_beams(summary["beams"])
    for i, tree in enumerate(summary["trees"], 1):
        say(f"tree {i}: root {tree['root']}, bodies {', '.join(tree['bodies'])}")
        for body, kids in tree["branches"].items():
            say(f"  {body} <- {', '.join(kids)}")
        say(f"  boundary ends: free {tree['free_ends'] or '-'}, base {tree['base_ends']}")
        say(f"  overall transfer equation order {tree['transfer_equation_order']} (the "
            f"unknowns MSTMM solves for; Newton–Euler: {tree['newton_euler_dof']} DOF of the "
            "bodies)")
        if tree["cut_joints"]:
            say(f"  loops closed by {', '.join(tree['cut_joints'])} (cut; solved with the "
                "cut joints' forces as unknowns)")
        if tree.get("cut_beams"):
            say(f"  loops of beams closed by {', '.join(tree['cut_beams'])} (cut; solved with "
                "the beams' end forces as unknowns)")
    _print_stiffness(summary["isolator_stiffness"], summary["joints"])
    wrote([plot])


def _vector(values) -> str:
    return "-" if values is None else str(np.round(values, 4).tolist())


def _print_beams(beams: dict) -> None:
    table = Table("beam", "connects", "theory", "length [mm]", "mass [g]",
                  "A [mm^2]", "Iy, Iz, J [mm^4]", "kappa", "loss factor", "L / r",
                  "first clamped [Hz]")
    for name, b in beams.items():
        kappa = b["shear_coefficient"]
        table.add_row(Text(name), Text(" - ".join(b["connects"])), b["theory"],
                      f"{b['length_m'] * 1e3:.4g}", f"{b['mass_kg'] * 1e3:.4g}",
                      f"{b['area_m2'] * 1e6:.4g}",
                      ", ".join(f"{b[k] * 1e12:.4g}" for k in ("Iy_m4", "Iz_m4", "J_m4")),
                      "-" if kappa is None else f"{kappa:.4g}", f"{b['loss_factor']:.3g}",
                      f"{b['slenderness']:.4g}", f"{b['first_clamped_hz']:.6g}")
    console.print(table)
    console.print(Text("L / r: length over the least radius of gyration (Euler–Bernoulli: "
                       "above about 35); first clamped: the member's lowest frequency with "
                       "both ends clamped, where its own dynamics begin"))


def _print_stiffness(groups: dict, joints: dict) -> None:
    """The stiffness about each carried centre of mass (6x6 for groups of mounts)."""
    if not groups:
        return
    table = Table("joint", "carried [kg]", "centre of mass [m]", "elastic centre [m]",
                  "offset [m]", "coupling at CoM", "coupling at e.c.", "decoupled at e.c.")
    for name, g in groups.items():
        mass = "-" if g["carried_mass_kg"] is None else f"{g['carried_mass_kg']:.4g}"
        couplings = (g["coupling_at_centre_of_mass"], g["coupling_at_elastic_centre"])
        table.add_row(Text(name), mass, _vector(g["centre_of_mass_m"]),
                      _vector(g["elastic_centre_m"]), _vector(g["elastic_centre_offset_m"]),
                      *("-" if c is None else f"{c:.3g}" for c in couplings),
                      "yes" if g["decoupled"] else "no")
    console.print(Text("static stiffness about the carried centre of mass (coupling "
                       "||K_tr|| / sqrt(||K_tt|| ||K_rr||)); elastic centre (e.c.): where K_tr "
                       "is symmetric; decoupled: K_tr = 0 there, so translations and rotations "
                       "about it do not couple (about the CoM they do unless the two coincide)"))
    console.print(table)
    for name, g in groups.items():
        if joints[name]["mounts"] < 2:
            continue
        matrix = Table("6x6 " + name, *("x y z rx ry rz".split()))
        for dof, row in zip("x y z rx ry rz".split(), g["stiffness_6x6"]):
            matrix.add_row(dof, *(f"{v:.4g}" for v in row))
        console.print(matrix)
        say("  units: N/m, N/rad (x y z rows); N*m/m, N*m/rad (rx ry rz rows)")


def modes(model: Path = ModelArg,
        temperature: Optional[str] = TemperatureOpt,
          max_hz: float = typer.Option(..., "--max-hz", help="Upper frequency limit, Hz "
                                       "(finite, > 0)."),
          method: str = MethodOpt,
          shapes: bool = typer.Option(False, "--shapes", help="Modal tables: dominant DOF, "
                                      "decoupling, kinetic- and strain-energy shares, effective "
                                      "masses (and the shapes in --json)."),
          csv: Optional[Path] = typer.Option(
              None, "--csv", help="Write the modal tables, one row per mode (units in the "
              "header)."),
          html: Optional[Path] = typer.Option(
              None, "--html", help="Write the animated mode shapes (standalone HTML, offline)."),
          png_dir: Optional[Path] = typer.Option(
              None, "--png-dir", help="Write a static PNG of every mode shape into DIR."),
          beam_points: int = typer.Option(
              5, "--beam-points", help="With beams and --shapes --json: the shapes at this "
              "many equally spaced points along each beam, ends included (beam_xi, "
              "beam_shapes)."),
          as_json: bool = JsonOpt) -> None:
    """Undamped natural frequencies with the base fixed, with multiplicity.

    Shapes are the motions of the body centroids in global axes, mass-normalised
    (φᵀ M φ = 1), largest entry positive.
    """
    from ..analyses.modal.tables import modal_tables
    with user_errors():
        check_method(method)
        if not (np.isfinite(max_hz) and max_hz > 0):
            raise SelectionError(f"--max-hz {max_hz!r}: give a finite upper limit > 0 Hz")
        if max_hz > MAX_HZ:
            raise SelectionError(f"--max-hz {max_hz:g}: the mode search takes limits up to "
                                 f"{MAX_HZ:g} Hz, the highest frequency mstmm analyses (no "
                                 "rigid-body model has modes near it, and the count overflows "
                                 f"far above it); give --max-hz {MAX_HZ:g} or less to find "
                                 "every mode")
        if html is not None and html.suffix.lower() not in (".html", ".htm"):
            raise SelectionError(f"--html {html}: give a file name ending in .html")
        if png_dir is not None and png_dir.exists() and not png_dir.is_dir():
            raise SelectionError(f"--png-dir {png_dir} is a file; give a directory")
        needs_plots(png_dir=png_dir)
        check_outputs(inputs=[model], csv=csv, html=html)
        m = load_model(model, temperature, linear=True, kernels="auto")
        wants_shapes = shapes or csv or html or png_dir
        if beam_points < 2:
            raise SelectionError(f"--beam-points {beam_points}: give at least 2 (the ends)")
        result = (m.mode_shapes(max_hz, method=method, beam_points=beam_points)
                  if wants_shapes else None)
        frequencies = (result.frequencies_hz if result is not None
                       else m.natural_frequencies(max_hz, method=method))
        tables = modal_tables(m.spec, result) if result is not None and len(frequencies) else None
        damping: dict[str, Any] = m.modal_damping(max_hz, method=method) if tables is None else {
            "damping_ratio": tables.damping_ratio, "method": tables.damping_method,
            "damped_frequencies_hz": tables.damped_frequencies_hz}
        if csv:
            if tables is None:
                raise SelectionError(f"--csv: no mode below --max-hz {max_hz:g}; raise it")
            tables.to_csv(csv)
        pngs = []
        if html or png_dir:
            if tables is None or result is None:
                raise SelectionError(f"no mode below --max-hz {max_hz:g} to draw; raise it")
            from ..plots.modes3d import mode_shape_pngs, write_modes_html
            if html:
                write_modes_html(m.spec, result, html, tables)
            if png_dir:
                pngs = mode_shape_pngs(m.spec, result, png_dir, tables)
    if as_json:
        out = {"frequencies_hz": frequencies.tolist(), "count": len(frequencies),
               "max_hz": max_hz, "method": method,
               "damping_ratio": np.asarray(damping["damping_ratio"]).tolist(),
               "damped_frequencies_hz": [None if not np.isfinite(v) else float(v)
                                         for v in damping["damped_frequencies_hz"]],
               "damping_method": damping["method"]}
        if shapes and result is not None:
            shapes_dict = result.to_dict()
            out["shapes"] = shapes_dict["shapes"]
            out["shape_reference"] = shapes_dict["reference"]
            if "beam_shapes" in shapes_dict:   # along each beam: (mode, beam, point, DOF)
                out["beam_xi"], out["beam_shapes"] = (shapes_dict["beam_xi"],
                                                      shapes_dict["beam_shapes"])
            described = tables.to_dict() if tables is not None else {"modes": []}
            out["modes"] = described["modes"]
            out["shapes_refer_to"] = described.get("shapes_refer_to", "")
            out["rigid_mass"] = described.get("rigid_mass")
        emit_json(out)
        return
    if not len(frequencies):
        say(f"no natural frequency below {max_hz:g} Hz; raise --max-hz")
        return
    if shapes and tables is not None:
        for kind, title in MODAL_TABLES:
            header, rows = tables.to_table(kind)
            table = Table(*header, title=f"{title} ({method}, below {max_hz:g} Hz)")
            for row in rows:
                table.add_row(*(Text(cell) for cell in row))
            console.print(table)
        say("Shapes: body centroid motions in global axes, mass-normalised (phi^T M phi = 1); "
            "decoupling = kinetic-energy share of the dominant body DOF.")
    else:
        table = Table("mode", "frequency [Hz]", "damping ratio [%]", "damped frequency [Hz]",
                      title=f"natural frequencies below {max_hz:g} Hz ({method}; damping "
                      f"from the {damping['method']})")
        for i, (f, z, fd) in enumerate(zip(frequencies, damping["damping_ratio"],
                                           damping["damped_frequencies_hz"]), 1):
            table.add_row(str(i), f"{f:.6f}", f"{100 * z:.3g}", f"{fd:.6g}")
        console.print(table)
    wrote([csv, html])
    if png_dir:
        say(f"wrote {len(pngs)} PNG files in {png_dir}")
