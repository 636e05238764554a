"""Minimum-time circle-to-circle transfers of an E-sail by the indirect method.

Quarta & Mengali (2016), "Minimum-time trajectories of electric sail with advanced thrust model",
Secs. 3-5: the refined (Yamaguchi-Yamakawa) thrust model with its analytical optimal control
law, the classical cone-limited model for comparison, the two-point boundary-value problem, the
parametric studies and the approximate formula Eq. (49).

>>> from esail.constants import AU, MM_S2
>>> from esail.transfer import min_time_transfer
>>> res = min_time_transfer(1.0 * AU, 1.524 * AU, 1.0 * MM_S2, "refined")   # no guess needed
>>> res.success, round(res.tof_days, 1), res.method                        # doctest: +SKIP

Map of the package
------------------
``hamiltonian``  H written once (Eqs. 17-18 at the optimum of each control-law mode); the laws:
                 :class:`CircleLaw` (refined, Eqs. 37-44 with |delta| in Eq. 41),
                 :class:`ClassicalLaw` (Eq. 3, alpha_max a parameter), :class:`PolynomialLaw`
                 (Eq. 25 maximised numerically: the check of the analytical law); control-law
                 tables for Figs. 7-9
``dynamics``     the state-costate system (Eqs. 11-14, 19-22) and its variational form compiled by
                 heyoka (:mod:`esail.core.propagate`); extremals with the bang-off switches located
                 as events and the saltation of the tangents at each switch
``shooting``     the TPBVP (Eqs. 27-28, H(t1) = 1, lam_theta = 0 or a fixed final angle): unknowns,
                 residuals, exact Jacobian, Levenberg-Marquardt
``solve``        :func:`min_time_transfer` (SI in, :class:`TransferResult` out): cold start without a
                 guess (adjoint-control starts, Eq. 49, multistart, continuation in a_c, a direct
                 seed as last resort), verification, the fastest of the verified extremals;
                 :func:`eq49_flight_time`
``direct``       direct collocation (CasADi + IPOPT, Hermite-Simpson): the independent cross-check
``study``        Figs. 13 and 15 through :func:`esail.sweep.run_sweep` continuation chains
``targets``      the sweep target ``transfer``
``scenario``     the ``analysis = "transfer"`` scenario model;  ``cli``: ``esail transfer``
"""

from .hamiltonian import (
    STATE_NAMES, CircleLaw, ClassicalLaw, ControlLaw, ControlLawTable, PolynomialLaw, control_law_table,
    hamiltonian, law_for,
)
from .solve import (
    EFFORTS, Attempt, Seed, TransferHistory, TransferResult, eq49_flight_time, min_time_transfer, verify,
)
from .study import TransferStudy, study_point_result, transfer_study

__all__ = [
    "STATE_NAMES", "hamiltonian", "ControlLaw", "CircleLaw", "ClassicalLaw", "PolynomialLaw", "law_for",
    "ControlLawTable", "control_law_table", "min_time_transfer", "TransferResult", "TransferHistory",
    "Attempt", "Seed", "EFFORTS", "eq49_flight_time", "verify", "TransferStudy", "transfer_study",
    "study_point_result",
]
