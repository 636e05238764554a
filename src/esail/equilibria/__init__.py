"""L1-type artificial equilibrium points (AEP) of an E-sail in the Sun-[Earth+Moon] system.

Niccolai, Caruso, Quarta & Mengali, "Artificial collinear Lagrangian point maintenance with
electric solar wind sail" (AEP): a Sun-facing E-sail held between the Sun and L1 by voltage
feedback, in the circular and the elliptic restricted three-body problem, under a constant or a
random solar wind. SI units in every signature; canonical units (1 au, 1/omega) only inside.

Map of the package
------------------
``design``       :class:`Aep`, :func:`aep_at_distance`, :func:`aep_for_acceleration` (Eq. 12 and its
                 inverse), :func:`lightness_number`, :func:`natural_l1_distance`, ``Aep.warning_time``
``linear``       matrices A, B, K, C (Eqs. 16-23), :func:`closed_loop_eigenvalues`, :func:`critical_gain`
                 (k*, root finder), :func:`eigenvalue_curves` (Figs. 3, 5), :func:`out_of_plane_frequency`
``control``      :class:`Feedback` (k1, k2), :class:`VoltageLaw` (Eqs. 24-27, the V_max cap),
                 :class:`Perturbation` (Eq. 28)
``kernels``      the equations written once for heyoka and numpy: circular (Eq. 2 with Eqs. 9-10) and
                 elliptic (pulsating frame) problems, planar or spatial, and their events
``dynamics``     :func:`synodic_scales`, the propagator, :func:`jacobi_constant`, anomaly conversions
``closed_loop``  :func:`simulate` (P/PD, circular or elliptic; Figs. 4, 6), :class:`RunOptions`,
                 :func:`anomaly_scan`
``results``      :class:`ClosedLoopResult`, :class:`RandomWindResult`, :class:`ClosedLoopStatus`
``random_wind``  :func:`simulate_random_wind` (one run with leg-wise pressures, Eqs. 24-27)
``hermite``, ``sampling``  extrema and means of a run from its samples (closed-form Hermite maxima)
``montecarlo``   :func:`run_monte_carlo` through :mod:`esail.sweep` (reproducible seeds),
                 :func:`monte_carlo_run` (re-run run i), :class:`RandomWindSettings`, :func:`random_wind_point`
``sensitivity``  :func:`tail_sensitivity`: the Monte Carlo against the pressure model's lower tail
``quantities``   every input declared once (key with unit, SI name, range, help)
``scenario``     the ``analysis = "equilibria"`` scenario files (``"aep"`` is accepted as an alias);
                 ``targets``: sweep targets; ``analysis``: ``run(spec)``, ``write_outputs``;
                 ``cli``: ``esail equilibria`` (alias ``esail aep``)

Example::

    from esail.constants import MM_S2, KM, YEAR
    from esail.equilibria import aep_for_acceleration, critical_gain, simulate, Feedback

    aep = aep_for_acceleration(0.3 * MM_S2)            # rho_sun0 = 0.9805205
    critical_gain(aep).k_star                          # 3.816
    r = simulate(aep, Feedback(k1=5.0), 50 * YEAR)     # from the insertion error of Eq. (28)
    r.max_distance / KM, r.max_beta_variation          # 7381.8 km, 0.0035

The pressure models are in :mod:`esail.solarwind`; figures in :mod:`esail.plotting.equilibria`.
Names are imported lazily, so ``import esail.equilibria`` (done by the ``esail`` command) is cheap.
"""

from __future__ import annotations

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach(__name__, submod_attrs={
    "design": ["Aep", "aep_at_distance", "aep_for_acceleration", "lightness_number", "natural_l1_distance"],
    "linear": ["state_matrix", "control_matrix", "gain_matrix", "closed_loop_matrix", "closed_loop_eigenvalues",
               "unstable_eigenvalue", "out_of_plane_frequency", "critical_gain", "CriticalGainStatus", "CriticalGain",
               "EigenvalueCurves", "eigenvalue_curves"],
    "control": ["Feedback", "VoltageLaw", "Perturbation", "PAPER_PERTURBATION"],
    "dynamics": ["jacobi_constant", "jacobi_drift", "synodic_scales"],
    "results": ["ClosedLoopStatus", "ClosedLoopResult", "RandomWindResult", "STATUS_OK", "STATUS_LOST", "STATUS_FAILED"],
    "closed_loop": ["RunOptions", "simulate", "AnomalyScan", "anomaly_scan"],
    "random_wind": ["simulate_random_wind"],
    "montecarlo": ["run_monte_carlo", "monte_carlo_run", "random_wind_point", "random_wind_run", "MonteCarloResult",
                   "MonteCarloStatus", "RandomWindSettings", "PAPER_RHO_SUN0"],
    "sensitivity": ["tail_sensitivity", "SensitivityStudy", "SensitivityRow", "pressure_tail", "PressureTail",
                    "lognormal_family"],
})
