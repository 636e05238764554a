"""The fixed-final-angle search: lam_theta continuation, direct collocation and singular arcs.

Two revolution counts are tried, theta1 + 2 pi m just below and just above the free solution's
final angle. For each, the bang-off extremals are followed in lam_theta from the free solution
(:func:`fixed_goal_indirect`); where that family ends (the optimum grows a singular arc, or the
goal is out of its reach), direct collocation continued in the goal takes over
(:func:`fixed_goal_direct`), and multi-arc shooting on the structure it shows
(:func:`singular_extremal`) solves the extremal with singular arcs; failing that, the direct
solution itself is kept (status 3).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from .hamiltonian import CircleLaw, thrust_scale_nd
from .results import Attempt
from .search import DirectCandidate, MultiArcCandidate, Search, coast_mode, consider, lm_both
from .shooting import ShootResult, lm_solve
from .verify import check_extremal, direct_checks

__all__ = ["fixed_angle", "fixed_goal_indirect", "fixed_goal_direct", "singular_extremal"]


def fixed_angle(s: Search, z_free: np.ndarray | None, theta1: float, moving: bool, limit: float,
                free_history: Any = None) -> None:
    """Search the fixed final angle ``theta1`` from the free solution.

    Parameters
    ----------
    s : Search
        The search (the candidates go to it).
    z_free : numpy.ndarray or None
        The unknowns of the free-angle extremal (None with ``free_history``).
    theta1 : float
        The final angle modulo 2 pi [rad] (the target's angle at t0 with ``moving``).
    moving : bool
        Whether the target moves on the final orbit (rendezvous).
    limit : float
        Work limit.
    free_history : TransferHistory or None
        The free-angle optimum's history where it has singular arcs (the direct search only).
    """
    rate = s.r1 ** -1.5 if moving else 0.0
    if free_history is not None:
        base = float(free_history.theta[-1]) - rate * float(free_history.t[-1]) / s.scales.time
    else:
        ex = s.shooting().evaluate(z_free, jacobian=False)[2]
        base = float(ex.y1[1]) - rate * math.exp(z_free[2])
    m_lo = math.floor((base - theta1) / (2 * math.pi))
    for m in (m_lo, m_lo + 1):
        goal = theta1 + 2 * math.pi * m
        label = f"free solution followed to the final angle theta1 + {m} x 360 deg"
        if s.spent > limit:
            s.failed(label, "work budget spent")
            continue
        if free_history is not None:
            fixed_goal_direct(s, None, (base, goal, rate), limit, label, free_history=free_history)
        elif not fixed_goal_indirect(s, z_free, (base, goal, rate), limit, label):
            fixed_goal_direct(s, z_free, (base, goal, rate), limit, label)


def fixed_goal_indirect(s: Search, z_free: np.ndarray, goal: tuple[float, float, float], limit: float,
                        label: str) -> bool:
    """Follow lam_theta from 0 (the free solution) to the goal angle.

    The three-unknown problem is solved at each value of lam_theta until the final angle minus
    the goal changes sign; Brent's method then finds lam_theta (a 1-D root, robust where the
    four-unknown Newton step is not: the fixed-angle extremals are very sensitive to delta0).

    Parameters
    ----------
    s : Search
        The search.
    z_free : numpy.ndarray
        The free-angle unknowns.
    goal : tuple of float
        (base, goal, rate): the free solution's final angle [rad], the total goal angle [rad]
        and the target's rate (canonical).
    limit : float
        Work limit.
    label : str
        The attempt's description.

    Returns
    -------
    bool
        Whether a verified extremal was found.
    """
    from scipy.optimize import brentq

    base, goal, rate = goal
    cache: dict[float, np.ndarray] = {0.0: z_free.copy()}

    def solve3(lt: float) -> tuple[np.ndarray, float] | None:
        near = min(cache, key=lambda k: abs(k - lt))
        sp = s.shooting(target_rate=rate, lam_theta=lt)
        res = lm_solve(sp, cache[near], tol=s.settings.residual_tol * 0.1, max_iter=40)
        if not res.success:
            return None
        cache[lt] = res.z
        ex = sp.evaluate(res.z, jacobian=False)[2]
        if sp.hamiltonian_scale(res.z) <= 0:
            return None
        return res.z, float(ex.y1[1]) - rate * sp.t1(res.z)      # the goal this extremal meets

    label = label + " in lam_theta (bang-off extremals)"
    bracket, lt, g_prev = _bracket_lam_theta(s, solve3, base, goal, limit)
    if bracket is None:
        s.failed(label, f"the family ends {abs(g_prev):.3g} rad short of the goal" if lt else "no bracket in lam_theta")
        return False
    try:
        lt_star = brentq(lambda x: (solve3(x) or (None, math.nan))[1] - goal, *sorted(bracket),
                         xtol=1e-13, rtol=1e-13, maxiter=100)
    except (ValueError, RuntimeError) as exc:
        s.failed(label, f"root search failed: {exc}")
        return False
    z3, _ = solve3(lt_star)
    z4 = np.concatenate([z3, [lt_star]])
    sp = s.shooting(theta_goal=goal, target_rate=rate)
    res = ShootResult(True, z4, None, 0.0, 0, 0, "converged")
    return consider(s, sp, res, label)


def _bracket_lam_theta(s: Search, solve3: Any, base: float, goal: float,
                       limit: float) -> tuple[tuple[float, float] | None, float, float]:
    """Secant steps in lam_theta until the goal is bracketed: (bracket or None, lam_theta, miss)."""
    direction = 1.0 if goal > base else -1.0
    lt, g_prev, step = 0.0, base - goal, 0.02 * direction
    receding = 0
    for _ in range(200):
        if receding >= 3:          # the final angle moves away from the goal: the family folds
            break
        if s.spent > limit:
            break
        out = solve3(lt + step)
        if out is None:
            step *= 0.5
            if abs(step) < 1e-7:
                break
            continue
        g = out[1] - goal
        if g * g_prev <= 0:
            return (lt, lt + step), lt, g_prev
        receding = receding + 1 if abs(g) > abs(g_prev) else 0
        # secant step towards the root, at most doubling
        slope = (g - g_prev) / step
        lt, g_prev = lt + step, g
        guess = -g / slope if slope != 0 else 2 * step
        step = math.copysign(min(abs(guess) * 1.2, abs(step) * 2.0), guess)
    return None, lt, g_prev


def fixed_goal_direct(s: Search, z_free: np.ndarray | None, goal: tuple[float, float, float], limit: float,
                      label: str, free_history: Any = None) -> None:
    """Direct collocation continued in the goal angle from the free solution.

    Warm starts with steps of at most ``settings.direct_step``, then solved again on a finer
    mesh. The fine mesh's multipliers seed the four-unknown shooting; if that gives a verified
    extremal it is kept, else the multi-arc shooting on its structure, else the direct solution
    when the two meshes agree and its multipliers are consistent with the control law.

    Parameters
    ----------
    s : Search
        The search.
    z_free : numpy.ndarray or None
        The free-angle unknowns (None with ``free_history``).
    goal : tuple of float
        (base, goal, rate) as in :func:`fixed_goal_indirect`.
    limit : float
        Work limit.
    label : str
        The attempt's description.
    free_history : TransferHistory or None
        The free-angle optimum's history where it has singular arcs.
    """
    from . import direct

    label = label + " by direct collocation"
    if not direct.available():
        s.failed(label, "skipped: CasADi is not installed")
        return
    if free_history is None:
        from .outcome import extremal_history

        sp_free = s.shooting()
        chk = check_extremal(sp_free, z_free, s.settings)
        free_history = extremal_history(sp_free, z_free, chk.extremal, 1.0 / chk.scale, 401, s.scales)
    coarse = _direct_continuation(s, free_history, goal, limit, label)
    if coarse is not None:
        _direct_fine(s, coarse, goal, limit, label)


def _direct_solve(s: Search, goal: tuple[float, float, float], theta: float, segments: int, tol: float,
                  max_iter: int, limit: float, initial: Any) -> Any:
    """One fixed-angle direct collocation (interpolated controls), charged to the search."""
    from . import direct

    sc = s.scales
    a_c = s.a_c_nd / thrust_scale_nd(1.0, s.law.exponent, sc)
    opts = direct.DirectOptions(tol=tol, max_iter=s.ipopt_iterations(max_iter, limit), scales=sc,
                                max_wall_time=s.seconds_left(), interpolate_controls=True)
    d = direct.direct_transfer(s.r0 * sc.length, s.r1 * sc.length, a_c, s.law, segments=segments,
                               initial=initial, theta1=theta, target_rate=goal[2] / sc.time, options=opts)
    s.charge_direct(d)
    return d


def _direct_continuation(s: Search, prev: Any, goal: tuple[float, float, float], limit: float,
                         label: str) -> Any:
    """The coarse-mesh continuation in the goal angle; its last solution, or None."""
    base, target, _ = goal
    n_steps = max(1, math.ceil(abs(target - base) / s.settings.direct_step))
    coarse = s.settings.direct_segments[0]
    for k in range(1, n_steps + 1):
        if s.spent >= limit:
            s.failed(label, f"work budget spent at step {k} of {n_steps}")
            return None
        g = base + (target - base) * k / n_steps
        d = _direct_solve(s, goal, g, coarse, 1e-8, 800, limit, prev)
        if not d.success:
            where = "the goal" if k == n_steps else f"{g - base:+.3g} rad from the free solution's angle"
            s.failed(label, f"no solution at {where} ({d.message}): the goal may be out of reach "
                     "with this revolution count", d.iterations)
            return None
        prev = d
    return prev


def _direct_fine(s: Search, prev: Any, goal: tuple[float, float, float], limit: float, label: str) -> None:
    """From the coarse solution: the multi-arc shooting, the fine mesh, its shooting or itself."""
    st = s.settings
    coarse, fine = st.direct_segments
    _, target, rate = goal
    refined = isinstance(s.law, CircleLaw)
    prev = _pmp_corrected(s, prev, goal, coarse, limit)
    # the coarse solution's structure and multipliers are often enough for the multi-arc shooting
    if refined and singular_extremal(s, prev, direct_checks(s.law, prev, prev, st), (target, rate), limit,
                                     label + f" ({coarse} segments)"):
        return
    df = _direct_solve(s, goal, target, fine, 1e-10, 1500, limit, prev)
    if not df.success or df.lam_nd is None:
        s.failed(label, f"{fine}-segment mesh: {df.message}", df.iterations)
        return
    lam = df.lam0_nd
    norm = math.hypot(lam[2], lam[3])
    z0 = np.array([math.atan2(lam[3], lam[2]), lam[0] / norm, math.log(df.tof / s.scales.time), lam[1] / norm])
    sp = s.shooting(theta_goal=target, target_rate=rate)
    res = lm_both(s, sp, z0, 60)
    if consider(s, sp, res, label.replace(" by direct", ", shooting seeded by direct")):
        return
    dc = direct_checks(s.law, df, prev, st)
    if refined and singular_extremal(s, df, dc, (target, rate), limit, label + f" ({fine} segments)"):
        return
    # the multipliers' switching function is reported, not required: its O(h) estimate is
    # poor on long coast arcs, where IPOPT's own optimality conditions hold regardless
    ok = dc["mesh_difference"] <= st.mesh_accept and dc["h_drift"] <= st.direct_h_accept
    note = (f"{fine}/{coarse} segments differ by {dc['mesh_difference']:.1e}, H drift {dc['h_drift']:.1e} "
            f"(multipliers), {len(dc['singular'])} singular arc(s)"
            + ("" if dc["structure_ok"] else "; the multipliers' switching function disagrees with the "
               "throttle at some nodes"))
    s.attempts.append(Attempt(label, True, ok, dc["residual"], df.tof, df.iterations, note))
    if ok:
        s.found_direct.append(DirectCandidate(df.tof, df, prev, label))


def _pmp_corrected(s: Search, d: Any, goal: tuple[float, float, float], segments: int, limit: float) -> Any:
    """The coarse solution, or the same mesh solved again from its throttle set by its own multipliers
    where they disagree with it (``direct_checks``'s throttle_asked), when that gives a shorter flight.

    The fixed-angle NLP has local optima: at the Earth-Mars point 0.2 rad behind the free optimum at
    1 mm/s^2 a continuation reached a coast of 3 segments where its multipliers' switching function
    was positive (thrust) throughout, 4.6e-5 longer than the optimum, and the multi-arc shooting from
    its structure stalled (session 12)."""
    if d.lam_nd is None or s.spent >= limit:
        return d
    asked = direct_checks(s.law, d, d, s.settings)["throttle_asked"]
    wrong = ~np.isnan(asked)
    if not np.any(wrong[1:-1]):
        return d
    tau = np.where(wrong, asked, d.tau)
    again = _direct_solve(s, goal, goal[1], segments, 1e-8, 800, limit, replace(d, tau=tau))
    return again if again.success and again.tof < d.tof else d


def singular_extremal(s: Search, df: Any, dc: dict[str, Any], goal: tuple[float, float], limit: float,
                      label: str) -> bool:
    """Multi-arc shooting with singular arcs on a direct solution's structure.

    Seeded by the direct solution's multipliers (:mod:`esail.transfer.multiarc`); a verified
    extremal is kept.

    Parameters
    ----------
    s : Search
        The search.
    df : DirectResult
        The direct solution.
    dc : dict
        Its :func:`~esail.transfer.verify.direct_checks`.
    goal : tuple of float
        (goal, rate): the total goal angle [rad] and the target's rate (canonical).
    limit : float
        Work limit.
    label : str
        The attempt's description.

    Returns
    -------
    bool
        Whether a verified extremal was found.
    """
    from .multiarc import Leg, check_structure, solve_structure, structure_from_direct
    from .singular import SINGULAR

    T = s.scales.time
    off = coast_mode(s.law)
    on = next(i for i, m in enumerate(s.law.modes) if m.tau > 0.0)
    arcs = [(k, a / T, b / T) for k, a, b in dc["arcs"]]
    label = label.replace(" by direct collocation", ", singular arcs by multi-arc shooting seeded by direct "
                          "collocation")
    st = structure_from_direct(arcs, min_singular=0.03 * df.tof / T, off_mode=off, on_mode=on)
    if st is None:
        s.failed(label, "a singular arc at t0 or t1: not handled by the multi-arc shooting")
        return False
    modes, tj = st
    if SINGULAR not in modes or df.lam_nd is None or df.h_nd is None:
        return False
    lam = df.lam_nd[:, 0]
    nrm = math.hypot(lam[2], lam[3])
    z0 = np.array([math.atan2(lam[3], lam[2]), lam[0] / nrm, math.log(df.tof / T), lam[1] / nrm, *tj])
    leg = Leg(s.law, s.a_c_nd, s.r0, s.r1, goal[0], goal[1], s.rtol)
    try:
        mp, res = solve_structure(leg, modes, on, z0, tol=s.settings.residual_tol, work_limit=limit, meter=s.meter)
    except ValueError as exc:      # an unbalanced structure
        s.failed(label, str(exc))
        return False
    if res is None or not res.success:
        s.failed(label, "not converged" if res is None else res.message, 0 if res is None else res.iterations,
                 math.inf if res is None else res.residual)
        return False
    chk = check_structure(mp, res.z)
    tof = mp.t1(res.z) * T
    s.attempts.append(Attempt(label, True, chk["ok"], chk.get("residual", math.nan), tof, res.iterations,
                              chk["note"]))
    if chk["ok"]:
        s.found_multi.append(MultiArcCandidate(tof, mp, res.z.copy(), chk, label))
    return chk["ok"]
