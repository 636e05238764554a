"""Sweep targets of the transfer analysis (``esail sweep`` with ``target = "transfer"``).

``transfer``: the minimum flight time of a circle-to-circle transfer for (r0, r1, a_c, model,
alpha_max, theta1). Along a continuation chain (``run.chain``) each point starts from its
neighbour's solution and also tries cold starts, keeping the fastest verified extremal.

``transfer3d``: the minimum flight time of a 3-D orbit-to-orbit transfer (both phases free,
:func:`esail.transfer.spatial.min_time_transfer_3d`) for the departure orbit (a0, e0; in the
reference plane, perihelion on the x axis), the arrival orbit relative to it (a1, e1, i1,
argp1; its node on the x axis), a_c, model and alpha_max. Along a chain (in i1 or a_c) each point
starts from its neighbour's converged unknowns and cold-starts only where they fail.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Mapping

from ..constants import AU
from ..sweep import STATUS_FAILED, PointResult
from ..sweep.targets import Target, register_target
from .quantities import QUANTITIES, SWEEP_3D_QUANTITIES

__all__ = ["transfer_point", "prior_transfer_point", "study_point", "StudyCarry", "transfer3d_point"]


def transfer_point(r1: float, a_c: float, model: str = "refined", r0: float = AU,
                   alpha_max: float | None = None, theta1: float | None = None,
                   effort: str = "normal", guess: Any = None) -> PointResult:
    """One minimum-time transfer (SI arguments) as a sweep point; carries its seed.

    Parameters
    ----------
    r1 : float
        Final circular orbit radius [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    model : str
        ``"refined"``, ``"circle"`` or ``"classical"``.
    r0 : float
        Initial circular orbit radius [m].
    alpha_max : float or None
        Classical model: largest cone angle [rad] (ignored by the other models).
    theta1 : float or None
        Fixed final polar angle [rad]; None or NaN leaves it free.
    effort : str
        Search effort: ``"quick"``, ``"normal"`` or ``"thorough"``.
    guess : TransferResult or Seed or None
        The neighbour's solution along a continuation chain (the sweep layer passes it).

    Returns
    -------
    PointResult
        The outputs listed in the target's table, success, status, message, and the seed
        carried to the next point of the chain.
    """
    if theta1 is not None and isinstance(theta1, float) and math.isnan(theta1):
        theta1 = None
    return _point(r1, a_c, model, r0, alpha_max, theta1, effort, [guess])


def prior_transfer_point(r1: float, a_c: float, model: str = "refined", r0: float = AU,
                         alpha_max: float | None = None, effort: str = "normal", guess: Any = None,
                         prior_z0: float = 0.0, prior_z1: float = 0.0, prior_z2: float = 0.0) -> PointResult:
    """A free-angle transfer point that also starts from an earlier solution of the same point.

    The second, reversed pass of a study (:func:`esail.transfer.study.transfer_study`) gives
    each point the canonical unknowns its first pass found, tried beside the chain's guess.

    Parameters
    ----------
    r1, a_c, model, r0, alpha_max, effort, guess
        As for :func:`transfer_point` (the final angle is free).
    prior_z0, prior_z1, prior_z2 : float
        The earlier solution's unknowns [-] (canonical units); all three zero when there is none
        (zero costates are never an extremal: H(t1) = 1 needs a nonzero costate).

    Returns
    -------
    PointResult
        As :func:`transfer_point`.
    """
    guesses = [guess]
    if (prior_z0, prior_z1, prior_z2) != (0.0, 0.0, 0.0):
        from .hamiltonian import law_for
        from .results import Seed

        law = law_for(model, alpha_max=alpha_max if model == "classical" else None)[0]
        guesses.append(Seed((prior_z0, prior_z1, prior_z2), r0, r1, a_c, law.describe()))
    return _point(r1, a_c, model, r0, alpha_max, None, effort, guesses)


@dataclass(frozen=True)
class StudyCarry:
    """What a study's chain carries from point to point (:func:`study_point`).

    Parameters
    ----------
    seed : Seed or None
        The last converged point's solution (the chain's guess).
    pass_no : int
        The pass that point belongs to (1 or 2).
    first : mapping of int to tuple of float
        The canonical unknowns (delta0, lam_r0, ln t1) each point converged to in the first
        pass, by the point's ``key``.
    """

    seed: Any = None
    pass_no: int = 1
    first: Mapping[int, tuple[float, float, float]] = field(default_factory=dict)


def study_point(r1: float, a_c: float, model: str = "refined", r0: float = AU, alpha_max: float | None = None,
                effort: str = "normal", key: int = 0, pass_no: int = 1, guess: Any = None) -> PointResult:
    """One point of a study's chain, which runs out and back (:func:`esail.transfer.study.transfer_study`).

    The first pass is :func:`transfer_point` with the previous point's solution as guess. The
    second runs the chain backwards: each point starts from the previous point of the second
    pass (none at the turn) and from its own first-pass solution, as
    :func:`prior_transfer_point`. Where that first-pass solution is given, the two cold starts
    beside the guesses are not run again: the first pass ran them on the same problem, and
    what they converge to cannot be faster than the first pass's answer, which the second pass
    starts from (the same deterministic starts on the same problem; equal flight times keep the
    extremal found first, and they come last).

    Parameters
    ----------
    r1, a_c, model, r0, alpha_max, effort
        As for :func:`transfer_point` (the final angle is free).
    key : int
        The point's key, the same in both passes.
    pass_no : int
        1 (out) or 2 (back).
    guess : StudyCarry or None
        What the chain carries (the sweep layer passes it).

    Returns
    -------
    PointResult
        As :func:`transfer_point`, carrying a :class:`StudyCarry`.
    """
    carry = guess if isinstance(guess, StudyCarry) else StudyCarry()
    revisit = False
    if pass_no == 1:
        guesses = [carry.seed]
    else:
        guesses = [carry.seed if carry.pass_no == 2 else None]
        z = carry.first.get(key)
        if z is not None:
            from .hamiltonian import law_for
            from .results import Seed

            law = law_for(model, alpha_max=alpha_max if model == "classical" else None)[0]
            guesses.append(Seed(z, r0, r1, a_c, law.describe()))
            revisit = True
    pr = _point(r1, a_c, model, r0, alpha_max, None, effort, guesses, revisit)
    if not pr.success:
        return pr
    first = carry.first
    if pass_no == 1:
        first = {**first, key: tuple(float(pr.outputs[f"z{k}"]) for k in range(3))}
    return dataclasses.replace(pr, carry=StudyCarry(pr.carry, pass_no, first))


def _revisit_settings() -> Any:
    """The search settings of a point solved before on the same problem: effort "normal" without the
    two cold starts beside the guesses."""
    from types import MappingProxyType

    from .settings import EFFORT_PRESETS, SearchSettings

    normal = dataclasses.replace(EFFORT_PRESETS["normal"], beside_guess=False)
    return SearchSettings(n_output=2, efforts=MappingProxyType({**EFFORT_PRESETS, "normal": normal}))


def _point(r1: float, a_c: float, model: str, r0: float, alpha_max: float | None, theta1: float | None,
           effort: str, guesses: list[Any], revisit: bool = False) -> PointResult:
    from .settings import SearchSettings
    from .solve import min_time_transfer

    am = alpha_max if model == "classical" else None
    settings = _revisit_settings() if revisit else SearchSettings(n_output=2)
    res = min_time_transfer(r0, r1, a_c, model, alpha_max=am, theta1=theta1, guess=guesses,
                            effort=effort, settings=settings)
    z = list(res.seed.z) + [math.nan] * (4 - len(res.seed.z)) if res.seed is not None else [math.nan] * 4
    out = {"tof": res.tof, "tof_days": res.tof_days, "revolutions": res.revolutions,
           "n_switches": res.n_switches, "n_coast_arcs": len(res.coast_arcs), "residual": res.residual,
           "h_drift": res.h_drift, "method": res.method, "law": res.law, "seconds": res.seconds,
           "solver": res.solver, "n_singular_arcs": len(res.singular_arcs),
           **{f"z{k}": z[k] for k in range(4)}}
    return PointResult(out, res.success, 0 if res.success else STATUS_FAILED, res.message,
                       carry=res.seed if res.success else None)


register_target(Target(
    "transfer", transfer_point,
    {key: QUANTITIES[key] for key in ("r0_au", "r1_au", "a_c_mm_s2", "model", "alpha_max_deg", "theta1_deg")},
    {"tof": "s, minimum flight time", "tof_days": "days, minimum flight time",
     "revolutions": "-, polar angle swept / 360 deg", "n_switches": "-, thrust switches",
     "n_coast_arcs": "-, thrust-off arcs", "residual": "-, boundary residual",
     "h_drift": "-, largest |H/H(t0) - 1|", "method": "how the extremal was found",
     "solver": "indirect (verified extremal) or direct (collocation; fixed final angle)",
     "n_singular_arcs": "-, arcs with the throttle strictly between 0 and 1"},
    "minimum-time circle-to-circle transfer (Quarta & Mengali 2016)",
    {"r0_au": 1.0, "model": "refined", "alpha_max_deg": 30.0},
))


def transfer3d_point(a1: float, a_c: float, i1: float = 0.0, model: str = "refined", a0: float = AU,
                     e0: float = 0.0, e1: float = 0.0, argp1: float = 0.0, alpha_max: float | None = None,
                     guess: Any = None) -> PointResult:
    """One 3-D orbit-to-orbit minimum-time transfer (SI arguments) as a sweep point.

    Both phases are free, so only the relative geometry matters: the departure orbit lies in
    the reference plane with its perihelion on the x axis, the arrival orbit's node on that
    axis.

    Parameters
    ----------
    a1 : float
        Arrival orbit's semi-major axis [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    i1 : float
        Arrival orbit's inclination to the departure orbit [rad].
    model : str
        ``"refined"``, ``"circle"``, ``"classical"``, ``"photon"`` or ``"radial"``.
    a0 : float
        Departure orbit's semi-major axis [m].
    e0, e1 : float
        Eccentricities of the departure and arrival orbits [-].
    argp1 : float
        Arrival orbit's argument of perihelion [rad].
    alpha_max : float or None
        Classical model: largest cone angle [rad] (ignored by the other models).
    guess : tuple of float or None
        The neighbour's converged unknowns along a continuation chain (the sweep layer passes it).

    Returns
    -------
    PointResult
        The outputs listed in the target's table, success, status, message, and the unknowns
        carried to the next point of the chain.
    """
    from .spatial.orbits import Orbit
    from .spatial.solve import min_time_transfer_3d

    res = min_time_transfer_3d(Orbit(a0, e0), Orbit(a1, e1, i1, 0.0, argp1), a_c, model,
                               alpha_max=alpha_max if model == "classical" else None, guess=guess, samples=201)
    out = {"tof": res.tof, "tof_days": res.tof_days, "n_switches": len(res.switch_times),
           "n_coast_arcs": len(res.coast_arcs), "residual": res.residual, "h_drift": res.h_drift,
           "min_radius_au": res.min_radius / AU, "nu0_deg": math.degrees(res.nu0), "nu1_deg": math.degrees(res.nu1),
           "method": res.method, "law": res.law, "work": res.work, "seconds": res.seconds}
    return PointResult(out, res.success, 0 if res.success else STATUS_FAILED, res.message,
                       carry=res.z if res.success else None)


register_target(Target(
    "transfer3d", transfer3d_point, dict(SWEEP_3D_QUANTITIES),
    {"tof": "s, minimum flight time", "tof_days": "days, minimum flight time",
     "n_switches": "-, thrust switches", "n_coast_arcs": "-, thrust-off arcs", "residual": "-, boundary residual",
     "h_drift": "-, largest |H/H(t0) - 1|", "min_radius_au": "au, closest approach to the Sun",
     "nu0_deg": "deg, departure true anomaly", "nu1_deg": "deg, arrival true anomaly",
     "method": "how the extremal was found", "work": "work units spent (integration steps)"},
    "minimum-time 3-D orbit-to-orbit transfer (esail.transfer.spatial), phases free",
    {"a0_au": 1.0, "model": "refined", "alpha_max_deg": 30.0},
))
