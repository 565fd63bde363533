"""RMS under random vibration with a guaranteed error, and the poles that place the panels.

The mean square of each response of :func:`~mstmm.analyses.random.response.random_response`,
taken by the pole-aware adaptive quadrature of :mod:`mstmm.analyses.random.quadrature`
instead of a fixed log grid (the attitude rates of ``attitude_error_random`` are in
:mod:`mstmm.analyses.attitude.rates`, design batches in :mod:`mstmm.analyses.random.design`).
One tolerance, :data:`DEFAULT_RTOL`, serves every caller.

Notes
-----
**Poles.**  The initial panels need the damped natural frequencies f_k and
their half-power bandwidths Δf_k = 2 ζ_k f_k, which :func:`modal_poles` takes
from the damped Newton–Euler model.  With constant joints the FRF's poles are
exact: the roots s of det(s² M + s C + K(1 + iη)) = 0, from the linearised
pencil [[0, I], [−K̂, −C]] − s [[I, 0], [0, M]], give Ω = s / i = 2π(f_k + i Δf_k/2)
(those with Re Ω > 0; overdamped roots make no peak).  With tabulated
(frequency-dependent) joints, the dynamic stiffness is frozen at each
undamped natural frequency ω_k, D_k = K(ω_k)(1 + iη(ω_k)) + iω_k C, and the
eigenvalue λ of L⁻¹ D_k L⁻ᵀ (M = L Lᵀ) nearest ω_k² gives √λ = 2π(f_k + i Δf_k/2):
exact to O(ζ²) relative for light damping (one DOF: λ = ω_n²(1 + 2iζ),
√λ ≈ ω_n(1 + iζ), against the exact ω_n(√(1−ζ²) + iζ)).  The quadrature's
accuracy does not rest on these values, only its cost.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
import scipy.linalg

from ...environments import RandomSpectrum
from ...errors import SelectionError
from ...model.beams import undamped_beam_error
from ...model.spec import ModelSpec
from ...solvers import NewtonEulerModel
from ..frequency.frf import FRF_QUANTITIES
from ..selection import names_rotation
from .quadrature import DEFAULT_MAX_EVALUATIONS, QuadratureError, integrate_adaptive
from ...units import quantity_unit, unit_scale
from .grid import analysis_grid, input_scale
from .grid import integrate_on_grid
from ...results.rms import RmsResult

__all__ = ["DEFAULT_RTOL", "DENSE_POLE_DOF", "POLE_MARGIN", "POLE_METHODS", "RmsResult",
           "kinks_hz", "modal_poles", "model_poles", "pole_method", "sturm_poles",
           "psd_integrand", "random_integrand", "random_rms", "spectra_band"]

#: Relative tolerance on every mean-square integral (the RMS is then good to rtol / 2).
DEFAULT_RTOL = 1e-6
#: Poles up to this multiple of the band's top frequency grade the panels.
POLE_MARGIN = 2.0


def modal_poles(spec: ModelSpec, max_hz: float,
                natural_frequencies_hz: np.ndarray | None = None) -> tuple[np.ndarray,
                                                                            np.ndarray]:
    """Damped natural frequencies and half-power bandwidths of the modes below ``max_hz``.

    Parameters
    ----------
    spec : ModelSpec
        Solved densely (the pencil has order 12 × the number of bodies).
    max_hz : float
    natural_frequencies_hz : ndarray, optional
        Undamped natural frequencies, Hz (for example ``Model.natural_frequencies``),
        needed only for a model with tabulated joints (see the module notes).

    Returns
    -------
    frequency_hz, half_power_bandwidth_hz : ndarray, shape (nmodes,)
        Re Ω / 2π and 2 |Im Ω| / 2π of each pole Ω, ascending; Δf = 2 ζ f.

    Examples
    --------
    >>> import mstmm
    >>> model = mstmm.Model.from_dict({
    ...     "bodies": {"m": {"mass": 2.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
    ...     "joints": {"s": {"connects": ["base", "m"], "at": [0, 0, 0],
    ...                      "stiffness": [8e5] * 6, "damping": [80.0] * 6}}})
    >>> f, width = modal_poles(model.spec, 200)
    >>> zeta, fn = 80.0 / (2 * (8e5 * 2.0) ** 0.5), (8e5 / 2.0) ** 0.5 / (2 * np.pi)
    >>> bool(abs(width[0] / 2 - zeta * fn) < 1e-12 * fn)
    True
    """
    ne = NewtonEulerModel(spec)
    if _tabulated(spec):
        if natural_frequencies_hz is None:
            raise SelectionError("a model with tabulated joints needs natural_frequencies_hz "
                                 "(e.g. model.natural_frequencies(max_hz)) to find its poles")
        omega = _frozen_poles(ne, spec, np.asarray(natural_frequencies_hz, dtype=float),
                              max_hz)
    else:
        n = ne.mass.shape[0]
        stiffness = ne.dynamic_stiffness(np.zeros(1))[0]  # K (1 + iη), no viscous part
        eye, zero = np.eye(n), np.zeros((n, n))
        s = scipy.linalg.eigvals(np.block([[zero, eye], [-stiffness, -ne.damping]]),
                                 np.block([[eye, zero], [zero, ne.mass]]))
        omega = -1j * s[np.isfinite(s)]
    omega = omega[omega.real > 0]
    hz = omega.real / (2 * np.pi)
    keep = hz < max_hz
    order = np.argsort(hz[keep])
    return hz[keep][order], (2 * np.abs(omega.imag) / (2 * np.pi))[keep][order]


def _frozen_poles(ne: NewtonEulerModel, spec: ModelSpec, fn: np.ndarray,
                  max_hz: float) -> np.ndarray:
    """√λ of the dynamic stiffness frozen at each undamped natural frequency (rad/s)."""
    fn = fn[(fn > 0) & (fn < max_hz)]
    omega = 2 * np.pi * fn
    chol_inv = scipy.linalg.block_diag(*[
        scipy.linalg.solve_triangular(scipy.linalg.cholesky(b.mass_matrix, lower=True),
                                      np.eye(6), lower=True) for b in spec.bodies.values()])
    lam = np.empty(fn.size, complex)
    chunk = max(1, int(2e7 // max(1, chol_inv.shape[0] ** 2)))  # bounds memory, not a hot loop
    for start in range(0, fn.size, chunk):
        w = omega[start:start + chunk]
        dynamic = chol_inv @ ne.dynamic_stiffness(w) @ chol_inv.T
        eig = np.linalg.eigvals(dynamic)
        pick = np.argmin(np.abs(eig - (w**2)[:, None]), axis=1)
        lam[start:start + chunk] = eig[np.arange(w.size), pick]
    return np.sqrt(lam)


def random_integrand(model, inputs: Mapping[str, RandomSpectrum], responses: Sequence[str],
                     quantity: str = "acceleration", method: str = "mstmm",
                     cross_psd: Mapping[tuple[str, str], Callable] | None = None
                     ) -> tuple[Callable[[np.ndarray], np.ndarray], tuple[str, ...]]:
    """Output PSD of each response as a function of frequency, as in ``random_response``.

    Returns ``evaluate(f_hz) -> (nf, nresp)`` (g²/Hz for translational
    accelerations, SI²/Hz otherwise) and the responses' units; one ``model.frf``
    call per input per evaluation.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import RandomSpectrum
    >>> model = mstmm.load(mstmm.example_path())
    >>> psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    >>> evaluate, units = random_integrand(model, {"base.y": psd}, ["platform.y"])
    >>> old = mstmm.random_response(model, {"base.y": psd}, "platform.y", points=100)
    >>> f = old.frequency.hz
    >>> bool(np.allclose(evaluate(f), old.output_psd, rtol=1e-12)), units
    (True, ('g',))
    """
    names = list(responses)

    def transfer(f_hz: np.ndarray) -> np.ndarray:
        return np.stack([np.asarray(model.frf(f_hz, e, names, method=method,
                                              quantity=quantity, per="displacement")
                                    ).reshape(f_hz.size, -1)
                         for e in inputs], axis=-1)

    return psd_integrand(transfer, inputs, names, quantity, cross_psd)


def psd_integrand(transfer: Callable[..., np.ndarray], inputs: Mapping[str, RandomSpectrum],
                  responses: Sequence[str], quantity: str = "acceleration",
                  cross_psd: Mapping[tuple[str, str], Callable] | None = None
                  ) -> tuple[Callable[..., np.ndarray], tuple[str, ...]]:
    """Output PSDs G_y = T G_u Tᴴ from FRFs per unit base motion.

    ``transfer(f_hz, *args)`` returns (nf, nresp, ninputs): the ``quantity`` of
    each response per unit displacement of each base DOF of ``inputs`` (in
    order), as ``Model.frf`` gives it; the returned ``evaluate(f_hz, *args)``
    passes ``args`` on (e.g. the design members of a batch).

    Examples
    --------
    One input, a response that follows the base rigidly (T = 1): G_y = G_u.

    >>> from mstmm.environments import RandomSpectrum
    >>> psd = RandomSpectrum([20.0, 2000.0], [0.04, 0.04])
    >>> rigid = lambda f: np.ones((f.size, 1, 1))
    >>> evaluate, units = psd_integrand(rigid, {"base.y": psd}, ["box.y"],
    ...                                 quantity="displacement")
    >>> f = np.array([100.0])
    >>> bool(np.isclose(evaluate(f)[0, 0], 0.04 * 9.80665**2 / (2 * np.pi * 100) ** 4))
    True
    """
    names = list(responses)
    excites = list(inputs)
    if not excites:
        raise SelectionError("give at least one input spectrum")
    if quantity not in FRF_QUANTITIES:
        raise SelectionError(f"unknown quantity {quantity!r}; use one of {', '.join(FRF_QUANTITIES)}")
    scales = np.array([input_scale(e) for e in excites])
    # One rule for units (g for translational accelerations, N / N*m for forces, SI else).
    units = [quantity_unit(names_rotation(name), quantity) for name in names]
    out_scale = np.array([unit_scale(u) for u in units])
    pairs = [(excites.index(a), excites.index(b), func)
             for (a, b), func in (cross_psd or {}).items()]

    def evaluate(f_hz: np.ndarray, *args) -> np.ndarray:
        omega = 2 * np.pi * f_hz
        g_in = np.zeros((f_hz.size, len(excites), len(excites)), complex)
        for k, e in enumerate(excites):
            g_in[:, k, k] = inputs[e](f_hz)
        for i, j, func in pairs:
            g_in[:, i, j] = func(f_hz)
            g_in[:, j, i] = np.conj(g_in[:, i, j])
        g_in *= scales[:, None] * scales[None, :]
        # Per unit base acceleration: divide the per-displacement FRF by -Ω².
        t = transfer(f_hz, *args) / (-omega**2)[:, None, None]
        g_out = np.einsum("fri,fij,frj->fr", t, g_in, t.conj()).real
        return g_out / out_scale**2

    return evaluate, tuple(units)


def random_rms(model, inputs: Mapping[str, RandomSpectrum], responses: str | Sequence[str],
               quantity: str = "acceleration", method: str = "mstmm",
               rtol: float = DEFAULT_RTOL, points: int | None = None,
               cross_psd: Mapping[tuple[str, str], Callable] | None = None,
               poles: tuple[np.ndarray, np.ndarray] | None = None,
               max_evaluations: int = DEFAULT_MAX_EVALUATIONS) -> RmsResult:
    """RMS of responses to random base accelerations, to a guaranteed relative error.

    The same quantity as ``random_response(...).rms``; the integral is adaptive
    (:func:`~mstmm.analyses.random.quadrature.integrate_adaptive`) unless ``points`` is given.

    Parameters
    ----------
    model : Model
        Anything with ``spec`` and ``frf(freq_hz, excite, responses, method, quantity)``,
        and ``natural_frequencies(max_hz)`` if it has tabulated joints.
    inputs : mapping of base DOF to RandomSpectrum
        Uncorrelated unless ``cross_psd`` gives G_ab(f) for a pair (as in
        ``random_response``; taken to be smooth between the inputs' breakpoints).
    responses : str or sequence of str
    quantity : {"acceleration", "velocity", "displacement"}
    method : {"mstmm", "mstmm-plain", "newton-euler"}
    rtol : float
        Relative tolerance on each mean square; the RMS is then good to rtol / 2.
    points : int, optional
        Expert override: Simpson's rule in ln f on the old fixed log grid of
        this size (no error estimate: NaN).
    poles : (ndarray, ndarray), optional
        Damped natural frequencies and half-power bandwidths, Hz, instead of
        :func:`modal_poles` (for example computed once for a batch).
    max_evaluations : int

    Returns
    -------
    RmsResult

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.environments import RandomSpectrum
    >>> model = mstmm.load(mstmm.example_path())
    >>> psd = RandomSpectrum.read(mstmm.example_path("lgsimu-psd.csv"))
    >>> r = random_rms(model, {"base.y": psd}, "platform.y")
    >>> round(float(r.rms[0]), 2), bool(r.rms_error_estimate[0] < 1e-6 * r.rms[0])
    (1.55, True)
    >>> bool(r.evaluations < 4000)
    True
    """
    names = [responses] if isinstance(responses, str) else list(responses)
    if not names:
        raise SelectionError("give at least one response, e.g. responses='platform.y'")
    evaluate, units = random_integrand(model, inputs, names, quantity, method, cross_psd)
    spectra = list(inputs.values())
    if points is not None:
        f = analysis_grid(spectra, int(points)).hz
        psd = evaluate(f)
        return RmsResult(tuple(names), units, quantity, integrate_on_grid(f, psd),
                         np.full(len(names), np.nan), f.size, f, psd, None,
                         method=f"Simpson's rule in ln f on a fixed grid of {f.size} points "
                                "(points given: no error estimate)")
    band, breakpoints = spectra_band(spectra)
    pole_hz, width_hz = model_poles(model, band, poles)
    route = "given" if poles is not None else pole_method(model)
    if route == "sturm" and pole_hz.size == 0:
        route = "blind"
    breakpoints = np.r_[breakpoints, kinks_hz(model.spec)]
    try:
        q = integrate_adaptive(evaluate, band, pole_hz, width_hz, breakpoints, rtol=rtol,
                               max_evaluations=max_evaluations)
    except QuadratureError as exc:
        if "max_evaluations" not in str(exc):  # (the budget is the one case the caller can fix)
            beam = undamped_beam_error(model.spec, "the RMS integral does not converge at a "
                                       "resonance (an undamped beam's are unbounded)")
            raise beam or exc from None
        grid = int(min(1_000_000, max(4000, 4 * breakpoints.size)))
        raise QuadratureError(
            f"the adaptive RMS integral needs more than {max_evaluations:,} evaluations of "
            f"the response to reach rtol={rtol:g} (the band holds {breakpoints.size:,} PSD "
            f"breakpoints and {pole_hz.size:,} modes, each a panel edge); integrate on a fixed "
            f"log grid instead, --points N on the command line or points=N in Python (e.g. "
            f"{grid:,}), or give the spectrum with fewer breakpoints") from None
    return RmsResult(tuple(names), units, quantity, q.value, q.error_estimate, q.evaluations,
                     q.frequency_hz, q.integrand, rtol, q,
                     method=f"adaptive Gauss–Kronrod to rtol {rtol:g}; "
                            + POLE_METHODS.get(route, "panels placed at the poles given"))


def kinks_hz(spec: ModelSpec) -> np.ndarray:
    """Frequencies where a tabulated joint's interpolation has a kink (its table points).

    >>> import mstmm
    >>> kinks_hz(mstmm.load(mstmm.example_path()).spec).size   # constant joints
    0
    """
    tables = [t.frequency_hz for j in spec.joints for m in j.mounts
              for t in (m.stiffness_table, m.loss_factor_table) if t is not None]
    return np.unique(np.concatenate(tables)) if tables else np.empty(0)


def spectra_band(spectra: Sequence[RandomSpectrum]) -> tuple[tuple[float, float], np.ndarray]:
    """The band covered by the spectra (the old grid's range) and all their breakpoints.

    >>> spectra_band([RandomSpectrum([20, 80, 2000], [0.01, 0.04, 0.01]),
    ...               RandomSpectrum([10, 500], [0.02, 0.02])])[0]
    (10.0, 2000.0)
    """
    lo = min(s.frequency_hz[0] for s in spectra)
    hi = max(s.frequency_hz[-1] for s in spectra)
    return (float(lo), float(hi)), np.unique(np.concatenate([s.frequency_hz for s in spectra]))


def model_poles(model, band: tuple[float, float], poles=None) -> tuple[np.ndarray, np.ndarray]:
    """``poles`` if given, else the modes up to POLE_MARGIN × the band's top, by
    :func:`pole_method`: the dense damped pencil (:func:`modal_poles`) up to
    `DENSE_POLE_DOF` DOF, else the O(N) route of :func:`sturm_poles`.

    >>> import mstmm
    >>> f, width = model_poles(mstmm.load(mstmm.example_path()), (20.0, 2000.0))
    >>> len(f), bool(np.all(width > 0))
    (30, True)
    """
    if poles is not None:
        return np.asarray(poles[0], float), np.asarray(poles[1], float)
    top = POLE_MARGIN * band[1]
    if pole_method(model) == "beams":  # no dense pencil: the search's frequencies
        hz = model.natural_frequencies(top)
        eta = min((b.loss_factor for b in model.spec.beams), default=0.0)
        return hz, hz * max(eta, BEAM_BANDWIDTH_FLOOR)
    if pole_method(model) == "sturm":
        return sturm_poles(model, top)
    natural = model.natural_frequencies(top) if _tabulated(model.spec) else None
    return modal_poles(model.spec, top, natural)


#: Largest model (DOF) whose panels are placed from the dense damped pencil's exact poles
#: (an eigenproblem of twice this order); larger models use :func:`sturm_poles`.
DENSE_POLE_DOF = 600
#: More modes than this below the pole margin are not resolved one by one: the panels are
#: then placed blind (the adaptive error control still holds, with more evaluations).
MAX_SEED_MODES = 3000

#: What each pole route is, for results and the CLI.
POLE_METHODS = {
    "dense": "panels placed at the damped poles of the dense Newton–Euler pencil",
    "sturm": "panels placed at the Sturm-count natural frequencies with Rayleigh-quotient "
             f"half-power bandwidths (the model has more than {DENSE_POLE_DOF} DOF)",
    "blind": f"panels placed blind (more than {MAX_SEED_MODES} modes below the pole margin)",
    "beams": "panels placed at the Sturm-count natural frequencies with half-power "
             "bandwidths f max(the beams' least loss factor, 1e-4) (the model has beams)",
}


#: Relative half-power bandwidth below which no beam mode's is assumed (the panels of a
#: model with beams sit at its natural frequencies with width f max(η_min, this)).
BEAM_BANDWIDTH_FLOOR = 1e-4


def pole_method(model) -> str:
    """``"dense"``, ``"sturm"`` or ``"beams"``: how :func:`model_poles` finds the poles."""
    if getattr(model.spec, "beams", ()):
        return "beams"
    large = 6 * len(model.spec.bodies) > DENSE_POLE_DOF
    return "sturm" if large and getattr(model, "riccati", None) is not None else "dense"


def sturm_poles(model, max_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies below ``max_hz`` and their half-power bandwidths, Hz, at O(N)
    per sweep: the Sturm-count search, inverse iteration for the shapes, and the Rayleigh
    quotient of the dissipation (:func:`mstmm.analyses.modal.damping.half_power_bandwidths`).

    With more than `MAX_SEED_MODES` modes below ``max_hz`` it returns none (blind panels).
    """
    from ..modal.damping import half_power_bandwidths
    from ..modal.modes import mode_shapes_by_inverse_iteration
    solver = model.riccati
    if int(solver.mode_count(np.array([2 * np.pi * max_hz]))[0]) > MAX_SEED_MODES:
        return np.zeros(0), np.zeros(0)
    hz = model.natural_frequencies(max_hz)
    omega = 2 * np.pi * hz[hz > 0]
    mass = np.array([b.mass_matrix for b in model.spec.bodies.values()])
    shapes = mode_shapes_by_inverse_iteration(solver, omega, mass)
    return omega / (2 * np.pi), half_power_bandwidths(model.spec, omega, shapes)


def _tabulated(spec: ModelSpec) -> bool:
    return any(m.frequency_dependent for j in spec.joints for m in j.mounts)
