"""The papers' scenarios as named, sourced presets.

Each :class:`Case` holds SI parameters and the place in the paper it comes from. Tests, the
report and the CLI (``--case NAME``) use these instead of retyping the numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Mapping

from .constants import AU, DEG, KM, KV, MASS_RATIO_SUN_EARTH_MOON, MM_S2, RPH, YEAR
from .errors import check_choice

__all__ = ["Case", "CASES", "get_case", "case_names"]


@dataclass(frozen=True)
class Case:
    """A named scenario: ``kind`` says which analysis it feeds; ``params`` are SI.

    Parameters
    ----------
    name : str
        The preset's name, as given to ``--case`` (for example ``"earth-mars"``).
    kind : str
        The analysis it feeds: ``"thrust"``, ``"transfer"``, ``"equilibria"`` or ``"attitude"``
        (see :mod:`esail.registry`).
    title : str
        A one-line description.
    source : str
        Where in the paper the numbers come from (author, year, section, figure or table).
    params : mapping of str to object, optional
        The scenario's parameters in SI units (m, s, m/s^2, rad, V, ...), keyed by their SI
        names; stored as a read-only mapping.
    """

    name: str
    kind: str
    title: str
    source: str
    params: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", MappingProxyType(dict(self.params)))


_CASES: list[Case] = [
    # --- thrust models -------------------------------------------------------------------
    Case("mt-refined", "thrust", "Refined (Yamaguchi-Yamakawa) model, a_c = 1 mm/s^2",
         "Quarta & Mengali (2016), Sec. 2 and Table 1", {"model": "refined", "a_c": 1.0 * MM_S2}),
    Case("mt-circle", "thrust", "Analytical circle form of the refined model, a_c = 1 mm/s^2",
         "Quarta & Mengali (2016), Eqs. (29)-(35)", {"model": "circle", "a_c": 1.0 * MM_S2}),
    Case("mt-classical", "thrust", "Classical model, 1/r, alpha_max = 30 deg (the MT comparison)",
         "Quarta & Mengali (2016), Eq. (3) and Sec. 5",
         {"model": "classical", "a_c": 1.0 * MM_S2, "alpha_max": 30.0 * DEG, "exponent": 1.0}),
    Case("dnko-original", "thrust", "Original displaced-orbit model, 1/r^(7/6), alpha_max = 35 deg",
         "Niccolai, Quarta & Mengali (2018), Sec. 1 and Fig. 4 (Mengali & Quarta 2009)",
         {"model": "classical", "a_c": 1.0 * MM_S2, "alpha_max": 35.0 * DEG, "exponent": 7.0 / 6.0}),
    Case("aep-geometric", "thrust", "Flat-sail model of Huo et al., a_c = 0.3 mm/s^2",
         "Niccolai et al. (AEP), Eq. (7)", {"model": "geometric", "a_c": 0.3 * MM_S2}),
    # --- minimum-time transfers ----------------------------------------------------------
    Case("earth-mars", "transfer", "Earth-Mars circle-to-circle, refined model, a_c = 1 mm/s^2",
         "Quarta & Mengali (2016), Sec. 5, Fig. 15",
         {"r0": 1.0 * AU, "r1": 1.524 * AU, "a_c": 1.0 * MM_S2, "model": "circle"}),
    Case("earth-mars-low", "transfer", "Earth-Mars circle-to-circle, refined model, a_c = 0.1 mm/s^2 (about 3281 days)",
         "Quarta & Mengali (2016), Sec. 5, Figs. 15 and 17",
         {"r0": 1.0 * AU, "r1": 1.524 * AU, "a_c": 0.1 * MM_S2, "model": "circle"}),
    Case("earth-mars-classical", "transfer", "Earth-Mars circle-to-circle, classical model alpha_max = 30 deg, a_c = 1 mm/s^2",
         "Quarta & Mengali (2016), Sec. 5, Fig. 15",
         {"r0": 1.0 * AU, "r1": 1.524 * AU, "a_c": 1.0 * MM_S2, "model": "classical", "alpha_max": 30.0 * DEG}),
    # --- artificial equilibrium points ---------------------------------------------------
    *[
        Case(f"aep-{label}", "equilibria", f"L1-type AEP with a_c0 = {label} mm/s^2",
             "Niccolai et al. (AEP), Eq. (12) and Sec. III",
             {"a_c0": value * MM_S2, "rho_sun0_published": rho, "k_star_published": kstar,
              "mass_ratio": MASS_RATIO_SUN_EARTH_MOON})
        for label, value, rho, kstar in (
            ("0.1", 0.1, 0.987730, 6.272), ("0.3", 0.3, 0.980521, 3.816), ("1", 1.0, 0.943555, 3.043)
        )
    ],
    Case("aep-random-wind", "equilibria", "AEP a_c0 = 0.3 mm/s^2 under a random solar-wind pressure, 10 years, 1-day legs",
         "Niccolai et al. (AEP), Sec. III-B and Eqs. (24)-(27)",
         {"a_c0": 0.3 * MM_S2, "V0": 25.0 * KV, "V_max": 80.0 * KV, "duration": 10.0 * YEAR,
          "leg": 86_400.0, "runs": 100, "perturbation_position": 1000.0 * KM, "perturbation_velocity": 1.0,
          "mass_ratio": MASS_RATIO_SUN_EARTH_MOON}),
    # --- attitude: Bassetto et al. (2019) Table 1 ----------------------------------------
    *[
        Case(f"att-sail-{i}", "attitude", f"ATT Table 1 sail {i}: L = {L_km} km, N = {N}, omega = {w} rph",
             "Bassetto, Mengali & Quarta (2019), Table 1 and Sec. 3",
             {"L": L_km * 1000.0, "N": N, "omega": w * RPH, "V": 20.0 * KV, "lam": -0.5, "I_t": 1000.0,
              "alpha_n0": 10.0 * DEG, "delta_n0": 90.0 * DEG})
        for i, (L_km, N, w) in enumerate(
            ((2, 500, 43.46), (4, 250, 21.73), (6, 168, 14.49), (8, 126, 10.86), (10, 100, 8.69)), start=1
        )
    ],
]

CASES: Mapping[str, Case] = MappingProxyType({c.name: c for c in _CASES})


def case_names(kind: str | None = None) -> tuple[str, ...]:
    """Names of the presets, optionally only those of one ``kind``.

    Parameters
    ----------
    kind : str or None, optional
        Only the presets that feed this analysis (see :class:`Case`), by its name or an older
        alias (``"aep"``); None (default) for all.

    Returns
    -------
    tuple of str
        The names, in the order of definition.
    """
    if kind is not None:
        from .registry import resolve_name

        kind = resolve_name(kind)  # an analysis's older name (``aep``) selects its cases too
    return tuple(name for name, c in CASES.items() if kind is None or c.kind == kind)


def get_case(name: str, kind: str | None = None) -> Case:
    """The preset ``name`` (of ``kind``, when given); the error lists the valid names.

    Parameters
    ----------
    name : str
        The preset's name (see :func:`case_names`).
    kind : str or None, optional
        When given, only presets of this analysis (name or alias) are accepted.

    Returns
    -------
    Case
        The preset.

    Raises
    ------
    InputError
        If there is no preset ``name`` (of ``kind``); the message lists the valid names.
    """
    check_choice("case", name, case_names(kind))
    return CASES[name]
