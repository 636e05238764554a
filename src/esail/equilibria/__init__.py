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
``dynamics``     the equations written once for heyoka and numpy: circular (Eq. 2 with Eqs. 9-10) and
                 elliptic (pulsating frame) problems, planar or spatial; :func:`jacobi_constant`
``closed_loop``  :func:`simulate` (P/PD, circular or elliptic; Figs. 4, 6), :func:`simulate_random_wind`
                 (one run with leg-wise pressures), :func:`anomaly_scan`; results with success/status/message
``montecarlo``   :func:`run_monte_carlo` through :mod:`esail.sweep` (reproducible seeds),
                 :func:`monte_carlo_run` (re-run run i), :func:`random_wind_point` (the sweep target)
``sensitivity``  :func:`tail_sensitivity`: the Monte Carlo against the pressure model's lower tail
``scenario``     the ``analysis = "aep"`` scenario files; ``targets``: sweep targets; ``cli``: ``esail aep``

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

from .._plugins import lazy_exports

_NAMES = {
    "design": ("Aep", "aep_at_distance", "aep_for_acceleration", "lightness_number", "natural_l1_distance"),
    "linear": ("state_matrix", "control_matrix", "gain_matrix", "closed_loop_matrix", "closed_loop_eigenvalues",
               "unstable_eigenvalue", "out_of_plane_frequency", "critical_gain", "CriticalGain", "EigenvalueCurves",
               "eigenvalue_curves"),
    "control": ("Feedback", "VoltageLaw", "Perturbation", "PAPER_PERTURBATION"),
    "dynamics": ("jacobi_constant", "jacobi_drift", "synodic_scales"),
    "closed_loop": ("ClosedLoopResult", "RandomWindResult", "simulate", "simulate_random_wind", "AnomalyScan",
                 "anomaly_scan", "STATUS_OK", "STATUS_LOST", "STATUS_FAILED"),
    "montecarlo": ("run_monte_carlo", "monte_carlo_run", "random_wind_point", "random_wind_run", "MonteCarloResult",
                   "PAPER_RHO_SUN0"),
    "sensitivity": ("tail_sensitivity", "SensitivityStudy", "SensitivityRow", "pressure_tail", "PressureTail",
                    "lognormal_family"),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _NAMES)
