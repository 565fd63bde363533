"""The user-facing :class:`Model`: a validated model plus its analyses."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from ..errors import ModelError, SelectionError
from ..frequency import MAX_HZ, Frequency
from ..model import ModelSpec, parse_model, read_model_file
from ..model.joint_summary import joint_summary
from ..topology import base_end_names
from ..results import FrequencyResponse, ModeShapes
from .design import DesignAnalyses
from .environments import EnvironmentAnalyses
from .temperature import AtTemperature
from ..analyses.beam_summary import beam_summary
from ..analyses.conventions import default_per, squeeze_responses

if TYPE_CHECKING:  # the solvers (numba kernels) load on first use, not with the facade
    from ..solvers import NewtonEulerModel, PlainSolver, RiccatiSolver
    from ..topology import Tree

__all__ = ["METHODS", "Model", "load"]

#: Solution methods: stable MSTMM (Riccati form), the paper's plain products, Newton–Euler.
METHODS = ("mstmm", "mstmm-plain", "newton-euler")
#: Largest number of natural frequencies found in one call (memory and time guard).
MAX_MODES = 100_000


def load(path: str | Path, root: str | None = None, kernels: str = "compiled",
         temperature: str | None = None) -> "Model":
    """Read a TOML model file (``root`` and ``kernels`` as in `Model`).

    ``temperature`` (``"-40 degC"``, ``"233.15 K"``, ``"-40 degF"``; a number without a
    unit is refused) evaluates the mounts' temperature tables; by default the file's
    ``reference_temperature`` (:mod:`mstmm.model.temperature`).  A model with
    temperature tables needs one or the other.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.load(mstmm.example_path())
    >>> sorted(model.spec.bodies)[:2]
    ['foundation', 'gyro_x']
    """
    return Model(read_model_file(path, temperature=temperature), root=root, kernels=kernels)


class Model(EnvironmentAnalyses, DesignAnalyses, AtTemperature):
    """A tree of rigid bodies and elastic joints on a moving base.

    Its methods are mstmm's API; each is also a free function of the same name
    taking the model first (``mstmm.frequency_response(model, ...)`` is
    ``model.frequency_response(...)``).

    Conventions shared by every analysis:

    - **Units.** Frequencies in Hz; base accelerations given as numbers or arrays
      are in g for translations and rad/s² for rotations (:meth:`transient_response`,
      :meth:`static_overload`); mstmm's input objects (`RandomSpectrum`,
      `SineInput`, pulses, records) carry their own units; everything else is SI.
    - **Responses.** ``response`` (or ``responses``) is a string or a sequence of
      strings.  Result objects always keep a response axis, in the order given
      (a string is a one-element list).  Only the array conveniences (:meth:`frf`)
      drop it, for a string, unless ``squeeze`` says otherwise.

    Parameters
    ----------
    spec : ModelSpec
        Validated model (see :func:`load` and :meth:`from_dict`).
    root : str, optional
        Root body of the transfer; by default the centre of each tree.
        Results do not depend on it.
    kernels : {"compiled", "numpy", "auto"}
        The Riccati sweep's level kernels: compiled (numba, the default), their numpy
        twins, or ``"auto"``: numpy for models of at most 12 bodies, so that a short
        process never imports numba (what the CLI uses;
        `mstmm.solvers.riccati.kernels`).  The numbers agree to rounding.

    Raises
    ------
    ModelError
        For loops, bodies with no path to the base and singular joints.
    """

    def __init__(self, spec: ModelSpec, root: str | None = None,
                 kernels: str = "compiled") -> None:
        self.spec = spec
        self.root = root
        self.kernels = kernels
        self._solvers: dict[str, Any] = {}
        try:
            _ = self.riccati  # validates the topology now, not at the first analysis
        except ModelError as exc:
            raise (exc.with_source(spec.source) if spec.source and not exc.source
                   else exc) from None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "",
                  root: str | None = None, kernels: str = "compiled",
                  temperature: str | None = None) -> "Model":
        """Build a model from a dictionary with the TOML file's structure
        (``temperature`` as in :func:`load`)."""
        return cls(parse_model(data, source=source, temperature=temperature), root=root,
                   kernels=kernels)


    def __repr__(self) -> str:
        title = f" {self.spec.title!r}" if self.spec.title else ""
        return (f"<Model{title}: {len(self.spec.bodies)} bodies, {len(self.spec.joints)} joints>")

    # -- solvers (each built on first use by its method, then reused) ------------

    def solver(self, method: str = "mstmm"):
        """The solver of ``method``, built the first time it is asked for.

        Only the solver a call needs is built, so one method's limitation
        (the plain products cannot take a joint that is singular on its own)
        never breaks an analysis that uses another.
        """
        method = _check_method(method)
        if method not in self._solvers:
            from ..solvers import NewtonEulerModel, PlainSolver, RiccatiSolver
            build = {"mstmm": lambda: RiccatiSolver(self.spec, self.root,
                                                    kernels=self.kernels),
                     "mstmm-plain": lambda: PlainSolver(self.spec, self.root),
                     "newton-euler": lambda: NewtonEulerModel(self.spec)}[method]
            self._solvers[method] = build()
        return self._solvers[method]

    @property
    def riccati(self) -> RiccatiSolver:
        return self.solver("mstmm")

    @property
    def plain(self) -> PlainSolver:
        return self.solver("mstmm-plain")

    @property
    def newton_euler(self) -> NewtonEulerModel:
        return self.solver("newton-euler")

    @property
    def forest(self) -> tuple[Tree, ...]:
        """The oriented trees (one per component meeting the base)."""
        return tuple(p.tree for p in self.riccati.forest)

    # -- frequency responses ------------------------------------------------------

    def base_response(self, freq_hz: Any, method: str = "mstmm",
                      damped: bool = True) -> np.ndarray:
        """Centroid motion of every body per unit base motion.

        Returns
        -------
        ndarray, shape (nf, nbodies, 6, 6)
            ``[f, b, i, j]``: DOF i of body b per unit motion of base DOF j
            (at the global origin), bodies in file order.
        """
        return self.solver(method).base_response(_frequency(freq_hz).omega, damped=damped)

    def frf(self, freq_hz: Any, excite: str = "base.y", response: str | Sequence[str] = "",
            method: str = "mstmm", quantity: str = "displacement",
            per: str | None = None, squeeze: bool | None = None) -> np.ndarray:
        """Frequency response functions per unit base motion, as an array.

        Parameters
        ----------
        freq_hz : array_like or Frequency
            Frequencies, Hz.
        excite : str
            Base DOF: ``base.x`` ... ``base.rz`` (motion given at the global origin).
        response : str or sequence of str
            ``BODY.DOF`` (at the centroid) or ``BODY.POINT.DOF``; DOF one of
            x, y, z, rx, ry, rz.  Mount responses ``joints.J.mounts[i].DOF``.
        method : {"mstmm", "mstmm-plain", "newton-euler"}
        quantity : {"displacement", "velocity", "acceleration", "force"}
            Response quantity.
        per : {"displacement", "acceleration"}, optional
            Per unit base displacement (or rotation), or per unit base
            acceleration.  By default acceleration per acceleration (the
            transmissibility, dimensionless, as ``mstmm frf --quantity
            acceleration``) when ``quantity="acceleration"``, per unit base
            displacement otherwise.
        squeeze : bool, optional
            The response rule of every analysis (see :class:`Model`): by default
            a single response named by a string gives shape (nf,), a sequence
            gives (nf, nresp).  ``True`` drops the response axis when it has
            length one; ``False`` always keeps it.

        Returns
        -------
        ndarray
            Complex, shape (nf,) or (nf, nresp) (see ``squeeze``).

        Examples
        --------
        >>> import mstmm
        >>> model = mstmm.load(mstmm.example_path())
        >>> h = model.frf([10.0, 100.0], "base.y", "platform.y")
        >>> h.shape
        (2,)
        >>> bool(abs(abs(model.frf([1e-3], "base.y", "platform.y")[0]) - 1) < 1e-6)
        True
        >>> t = model.frf([1e-3], "base.y", "platform.y", quantity="acceleration")
        >>> bool(abs(abs(t[0]) - 1) < 1e-6)            # g/g: the transmissibility
        True
        """
        result = self.frequency_response(freq_hz, excite, response, method, quantity, per)
        return squeeze_responses(result.values, response, squeeze)

    def frequency_response(self, freq_hz: Any, excite: str = "base.y",
                           response: str | Sequence[str] = "", method: str = "mstmm",
                           quantity: str = "displacement",
                           per: str | None = None) -> FrequencyResponse:
        """Same as :meth:`frf`, as a result object with its axis, units, ``peaks()`` and
        ``plot()``; ``per`` has the same default."""
        from ..analyses.frequency.frf import frequency_response
        from ..analyses.frequency.peaks import attach_peak_finder
        names = [response] if isinstance(response, str) else list(response)
        per = default_per(quantity, per)
        solver = (_AllBodies(self.solver(method), self.spec) if method != "mstmm"
                  else self.riccati)

        def evaluate(frequency: Frequency, chosen: list[str] = names) -> FrequencyResponse:
            return frequency_response(self.spec, solver, frequency, excite, chosen, quantity,
                                      method, per)

        result = evaluate(_frequency(freq_hz))
        # Each peak refinement evaluates its own response only: linear in the responses.
        return attach_peak_finder(
            result, self, lambda f, i: np.abs(evaluate(Frequency(f), [names[i]]).values[:, 0]),
            result.values)

    def modal_tables(self, max_hz: float, method: str = "mstmm"):
        """Energy shares, effective masses and decoupling of the modes below ``max_hz``
        (:func:`mstmm.analyses.modal.tables.modal_tables`)."""
        from ..analyses.modal.tables import modal_tables
        return modal_tables(self.spec, self.mode_shapes(max_hz, method))

    def plot(self, path: str | Path | None = None):
        """The 3D model view (plotly): inertia-equivalent boxes, mounts and springs.

        With ``path`` also write it: ``.html`` (standalone, opens offline) or ``.png``
        (matplotlib).  Returns the plotly figure.
        """
        from ..plots.model3d import model_figure, model_png, write_model_html
        if path is not None:
            suffix = Path(path).suffix.lower()
            if suffix not in (".html", ".png"):
                raise SelectionError(f"{path}: write the model view as .html or .png")
            (write_model_html if suffix == ".html" else model_png)(self.spec, path)
        return model_figure(self.spec)

    # -- modes -----------------------------------------------------------------------

    def natural_frequencies(self, max_hz: float, method: str = "mstmm") -> np.ndarray:
        """Undamped natural frequencies below ``max_hz``, base fixed, sorted, Hz.

        With ``method="mstmm"`` every root is found with its multiplicity:
        a Sturm / Wittrick–Williams count of the modes below a trial
        frequency isolates each root in its own bracket (so none is missed),
        then safeguarded Newton steps on det D(Ω²) and its slope (Brent's method
        where the slope is not compiled) converge it to 1e-13 relative; clusters
        are closed by counts (`mstmm.analyses.modal.search`).

        Examples
        --------
        >>> import mstmm
        >>> model = mstmm.load(mstmm.example_path())
        >>> f = model.natural_frequencies(200)
        >>> bool(abs(f - model.natural_frequencies(200, method="newton-euler")).max() < 1e-9 * 200)
        True
        """
        method = _check_method(method)
        if not (np.isfinite(max_hz) and max_hz > 0):
            raise SelectionError(f"max_hz must be finite and > 0 Hz, got {max_hz!r}")
        if max_hz > MAX_HZ:
            raise SelectionError(f"max_hz {max_hz:g} Hz: the mode search takes limits up to "
                                 f"{MAX_HZ:g} Hz, the highest frequency mstmm analyses (far "
                                 "above any rigid-body mode; the count's products of "
                                 "Omega^2 overflow well below 1e100 Hz); give max_hz <= "
                                 f"{MAX_HZ:g}")
        omega_max = 2 * np.pi * float(max_hz)
        if method == "mstmm":
            count = int(self.riccati.mode_count(np.array([omega_max]))[0])
            if count > MAX_MODES:
                raise SelectionError(f"{count:,} natural frequencies lie below {max_hz:g} Hz; "
                                     f"at most {MAX_MODES:,} are found at once: lower max_hz")
        if method == "newton-euler":
            hz, _ = self.newton_euler.natural_frequencies()
            return hz[hz < max_hz]
        if method == "mstmm-plain":
            from ..analyses.modal.modes import scan_natural_frequencies
            return scan_natural_frequencies(self.plain, omega_max) / (2 * np.pi)
        from ..analyses.modal.search import find_natural_frequencies
        return find_natural_frequencies(self.riccati, omega_max) / (2 * np.pi)

    def mode_count(self, freq_hz: Any) -> np.ndarray:
        """Number of natural frequencies below each frequency (Wittrick–Williams)."""
        return self.riccati.mode_count(_frequency(freq_hz).omega)

    def mode_shapes(self, max_hz: float, method: str = "mstmm",
                    beam_points: int | Sequence[float] = 5) -> ModeShapes:
        """Natural frequencies below ``max_hz`` and mass-normalised body motions.

        ``mstmm`` finds the shapes by inverse iteration with MSTMM solves;
        ``newton-euler`` from an SVD of the square-root factor of K (see
        `NewtonEulerModel.natural_frequencies`).  With beams, ``beam_points`` says where
        along each beam the shape is given (``ModeShapes.beam_shapes``): a number of
        equally spaced points from end to end (default 5: ξ = 0, 0.25, 0.5, 0.75, 1), or
        the fractions ξ of the length themselves.
        """
        method = _check_method(method)
        bodies = tuple(self.spec.bodies)
        mass = np.array([b.mass_matrix for b in self.spec.bodies.values()])
        from ..analyses.modal import beam_modes, modes
        if method == "newton-euler":
            hz, shapes = self.newton_euler.natural_frequencies()
            keep = hz < max_hz
            return ModeShapes(hz[keep], modes.normalise_sign(shapes[keep]), bodies, mass)
        if method == "mstmm-plain":
            raise SelectionError("mode shapes need method 'mstmm' or 'newton-euler'")
        xi = beam_modes.beam_points(beam_points)
        omega = 2 * np.pi * self.natural_frequencies(max_hz, method="mstmm")
        shapes = modes.mode_shapes_by_inverse_iteration(self.riccati, omega, mass)
        if not self.spec.beams:
            return ModeShapes(omega / (2 * np.pi), shapes, bodies, mass)
        return beam_modes.beam_mode_result(self.spec, omega, shapes, xi)

    # -- description -------------------------------------------------------------------

    def summary(self) -> dict:
        """Bodies, joints and the deduced trees, as a JSON-ready dictionary."""
        trees = []
        for tree in self.forest:
            tips = [b for b in tree.order if not tree.children[b]]
            trees.append({
                "root": tree.root,
                "bodies": list(reversed(tree.order)),
                "branches": {b: list(tree.children[b]) for b in tree.order if tree.children[b]},
                "free_ends": sorted(b for b in tips if not tree.base_hinges[b]),
                "base_ends": base_end_names(tree, self.spec),
                "depth": tree.depth,
                "transfer_equation_order": _order(tree),
                "newton_euler_dof": 6 * len(tree.order),
                "cut_joints": [name for cut in tree.cuts for name in cut.joints],
                "cut_beams": [cut.name for cut in tree.beam_cuts],  # loops of beams alone
            })
        return {
            "title": self.spec.title,
            "source": self.spec.source,
            "bodies": {name: {"mass_kg": b.mass, "centroid_m": b.centroid.tolist(),
                              "points": list(b.points)} for name, b in self.spec.bodies.items()},
            "joints": {j.name: joint_summary(j) for j in self.spec.joints},
            "trees": trees,
            "newton_euler_dof": 6 * len(self.spec.bodies),
            # degC the mounts are evaluated at (None: no temperature given or declared)
            "temperature_c": self.spec.temperature_c,
            "temperature_dependent": self.spec.temperature_dependent,
            "beams": beam_summary(self.spec),
        }


def _order(tree) -> int:
    from ..topology import transfer_equation_order
    return transfer_equation_order(tree)


class _AllBodies:
    """`SupportsBaseResponse` over a solver that solves every body at once (plain
    MSTMM, Newton–Euler): picks the bodies and columns asked for."""

    def __init__(self, solver, spec: ModelSpec) -> None:
        self.solver, self.names = solver, list(spec.bodies)

    def base_response(self, omega, damped=True, bodies=None, columns=tuple(range(6))):
        motion = self.solver.base_response(omega, damped=damped)
        rows = [self.names.index(b) for b in (bodies or self.names)]
        return motion[:, rows][..., list(columns)]


def _frequency(freq_hz: Any) -> Frequency:
    return freq_hz if isinstance(freq_hz, Frequency) else Frequency(freq_hz)


def _check_method(method: str) -> str:
    if method not in METHODS:
        raise SelectionError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
    return method
