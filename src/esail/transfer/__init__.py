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
                 :class:`CircleLaw` (refined, Eqs. 37-44), :class:`ClassicalLaw` (Eq. 3),
                 :class:`PolynomialLaw` (Eq. 25 maximised numerically); control-law tables
``kernels``      the state-costate system (Eqs. 11-14, 19-22) and its variational form compiled by
                 heyoka; extremals with the switches located as events and the saltation
``shooting``     the TPBVP (Eqs. 27-28): unknowns, residuals, exact Jacobian, Levenberg-Marquardt
``singular``     the singular throttle and singular-arc dynamics; ``multiarc``: shooting on a
                 prescribed structure of bang and singular arcs; ``structures``: structure
                 changes and the structure continuation in r1
``solve``        :func:`min_time_transfer` (SI in, :class:`TransferResult` out): the strategy;
                 :func:`eq49_flight_time`
``results``      :class:`TransferResult`, :class:`TransferStatus`, :class:`Attempt`, :class:`Seed`,
                 :class:`TransferHistory`
``settings``     :class:`SearchSettings` (options and tuning constants), the ``effort`` presets
``work``         the explicit work meter (budgets in integration steps, the wall-clock guard)
``search``       the state of one search and its candidates; ``starts``: the cold start and the
                 continuation from a guess; ``continuation``: the one continuation driver;
                 ``chain``: the chain of final orbits; ``fixed_angle``: the fixed-final-angle
                 search; ``verify``: the checks; ``outcome``: the result from the candidates
``direct``       direct collocation (CasADi + IPOPT, Hermite-Simpson): the independent cross-check
``study``        Figs. 13 and 15 through :func:`esail.sweep.run_sweep` continuation chains
``targets``      the sweep target ``transfer``; ``scenario``: the scenario model; ``cli``: the command
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach(__name__, submod_attrs={
    "hamiltonian": ["STATE_NAMES", "hamiltonian", "ControlLaw", "CircleLaw", "ClassicalLaw", "PolynomialLaw",
                    "law_for", "ControlLawTable", "control_law_table"],
    "solve": ["min_time_transfer", "eq49_flight_time"],
    "results": ["TransferResult", "TransferHistory", "TransferStatus", "Attempt", "Seed"],
    "settings": ["SearchSettings", "Effort", "EFFORTS"],
    "verify": ["verify"],
    "study": ["TransferStudy", "transfer_study", "study_point_result"],
})
