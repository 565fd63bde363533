"""The lower-level analyses: functions on a `ModelSpec` and a solver, by domain.

Most users never import from here: the `mstmm.Model` methods (and the free functions
of the same names in :mod:`mstmm`) are the API, with one set of conventions.  These
modules are what those methods call, for studies, benchmarks and new analyses that
need a solver directly (a design batch, a custom integrand):

- :mod:`mstmm.analyses.frequency`: FRFs (``frequency_response(spec, solver, ...)``),
  sine responses, mount deflections and forces, refined FRF peaks;
- :mod:`mstmm.analyses.random`: PSD integrals on a grid and adaptive (Gauss–Kronrod
  panels placed at the poles), RMS, design batches;
- :mod:`mstmm.analyses.modal`: the Sturm-count natural-frequency search, mode shapes
  by inverse iteration, modal tables, Rayleigh-quotient modal damping;
- :mod:`mstmm.analyses.time`: transient responses (Newmark on the tree, FFT route),
  peaks between samples, static overload;
- :mod:`mstmm.analyses.attitude`: Savage's coning and sculling formulas on FRFs and
  PSDs, and the attitude error simulated in time;
- shared: :mod:`~mstmm.analyses.selection` (response and excitation names),
  :mod:`~mstmm.analyses.protocols`, :mod:`~mstmm.analyses.limits`,
  :mod:`~mstmm.analyses.conventions`.

Units here are SI throughout (base accelerations in m/s²), unlike the facade, which
takes g for base accelerations given as numbers.
"""
