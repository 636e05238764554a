"""Start generation: the cold start of the search and the continuation from a guess.

The unknowns are the initial primer cone angle delta0, lam_r0 and ln t1 (the adjoint-control
transformation). The cold start (:func:`cold_start`) tries, in order, until its
:class:`~esail.transfer.settings.Effort` says stop:

1. **spiral starts**: delta0 = +-90 deg (largest transverse thrust, Quarta & Mengali 2016
   Sec. 5), d(delta)/dt = 0 at t0 and t1 from Eq. (49), and a fixed list of variations of it;
2. on a long spiral (5 revolutions or more), and on a shorter inward transfer of the
   classical law (of the refined law from one revolution), the **smoothed spiral seed**
   (:mod:`esail.transfer.spiral_seed`): the switch to the coast smoothed, followed from a
   spiral start to the sharp law;
3. **continuation in a_c** from a_c x 2^k, where a spiral start converges, back to a_c;
4. **continuation in r1** from a closer final orbit;
5. for an inward transfer, the **time-reversed** extremal of the outward problem (its spiral
   starts; under one revolution also its continuation in a_c);
6. the **chain of final orbits** (:mod:`esail.transfer.chain`);
7. a **direct-collocation seed** as the last resort.

A guess (:func:`from_seed`) is continued to the problem: its flight time rescaled by Eq. (49),
or in small steps of (a_c, r1); a neighbour with singular arcs by the structure continuation.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..constants import AU, MM_S2
from ..errors import InputError
from .continuation import continue_ac
from .hamiltonian import thrust_scale_nd
from .results import Attempt, Seed, TransferResult
from .search import Search, coast_mode, consider, lm_both
from .settings import Effort
from .shooting import lm_solve

__all__ = ["spiral_start", "cold_start", "time_reversed", "direct_seed", "from_seed", "seeds", "STARTS"]

# the lists of starts: (delta0 offset [rad], primer rate [n0], flight time factor). The
# classical law keeps its direction fixed while delta stays in a clipped arc, so its starts
# need primer rates that carry delta across the arcs (else the Jacobian has zero columns).
STARTS = {
    "refined": (
        (0.0, 0.0, 1.0), (-0.35, 0.0, 0.9), (0.2, 0.0, 1.0), (-0.7, 0.5, 0.8), (0.0, 0.5, 0.7),
        (0.0, -0.5, 1.2), (-0.35, -0.5, 1.1), (0.35, 0.5, 0.8), (-1.0, 0.0, 1.0), (-0.5, 1.0, 0.9),
    ),
    "classical": (
        (-0.7, 0.5, 0.8), (0.0, -1.0, 0.9), (-0.4, 1.0, 1.1), (0.2, -2.0, 0.7), (-1.0, 2.0, 1.0),
        (-0.2, -0.6, 0.9), (0.2, -1.5, 1.2), (-1.2, 0.8, 0.7), (-0.6, 2.8, 1.1), (-0.1, 0.7, 1.0),
    ),
}


def spiral_start(s: Search, a_c_nd: float, dd: float = 0.0, rate: float = 0.0, tf: float = 1.0) -> np.ndarray:
    """The spiral start: delta0 = +-(90 deg + dd), d(delta)/dt(t0) = rate n0, t1 = tf x Eq. (49).

    From Eqs. (21)-(22) at t0 (u = 0, lam_theta = 0, |lam| = 1):
    d(delta)/dt = lam_r sin(delta) - omega0 (1 + cos^2 delta).

    Parameters
    ----------
    s : Search
        The problem (r0, r1, law).
    a_c_nd : float
        a_c r_E^n, canonical [-].
    dd : float
        Offset of delta0 [rad].
    rate : float
        Initial primer rate in units of the initial mean motion [-].
    tf : float
        Flight time in units of Eq. (49) [-].

    Returns
    -------
    numpy.ndarray
        The unknowns (delta0 [rad], lam_r0, ln t1).
    """
    sgn = 1.0 if s.r1 > s.r0 else -1.0
    d0 = sgn * (0.5 * math.pi + dd)
    w0 = s.r0 ** -1.5
    lam_r0 = (w0 * (1.0 + math.cos(d0) ** 2) + rate * w0) / math.sin(d0)
    return np.array([d0, lam_r0, math.log(tf * s.t49(a_c_nd))])


def cold_start(s: Search, effort: Effort, limit: float, spiral_direct: bool = True) -> None:
    """The cold start (see the module docstring), filling ``s``.

    Parameters
    ----------
    s : Search
        The search.
    effort : Effort
        How far it goes.
    limit : float
        Work limit.
    spiral_direct : bool
        Whether the direct-collocation seed from the tangential spiral is the last resort.
    """
    sp = s.shooting()
    if _spiral_starts(s, sp, effort, limit):
        return
    if (s.found and not effort.exhaustive) or effort.starts_only:
        return
    if s.chain:
        from .spiral_seed import smoothed_start

        if smoothed_start(s, limit) and not effort.exhaustive:
            return
    if _continuation_in_ac(s, sp, effort, limit) or effort.ac_only:
        return
    _continuation_in_r1(s, sp, limit)
    if s.found or s.spent >= limit:
        return
    if s.r1 < s.r0 and s.chain:
        if time_reversed(s, limit) and not effort.exhaustive:
            return
    if s.chain:
        from .chain import chain_r1

        chain_r1(s, limit)
    if s.found or s.found_multi or s.spent >= limit or not spiral_direct:
        return
    direct_seed(s, sp, limit)


def _spiral_starts(s: Search, sp: Any, effort: Effort, limit: float) -> bool:
    """The spiral starts; True when the effort stops at the first verified one and it came."""
    # the starts get a share of the work too (on a decade-long transfer one iteration takes seconds)
    d_st = s.share(limit, s.settings.stage_shares[0]) if s.chain else limit
    for i, (dd, rate, tf) in enumerate(STARTS[s.law.name][:effort.n_starts]):
        if s.spent > d_st:
            break
        z0 = spiral_start(s, s.a_c_nd, dd, rate, tf)
        res = lm_both(s, sp, z0, 50, d_st)
        ok = consider(s, sp, res, f"start {i + 1}: delta0 = {math.degrees(z0[0]):.0f} deg, "
                                  f"primer rate {rate:+.1f} n0, t1 = {tf:.2f} x Eq. (49)")
        if ok and effort.stop_at_first:
            return True
    return False


def _continuation_in_ac(s: Search, sp: Any, effort: Effort, limit: float) -> bool:
    """Seeds at a_c x 2^-k and 2^k (the spiral start is best at small a_c for outward transfers,
    other starts at larger a_c), followed back to a_c; True when the search may stop."""
    # a share of the work left, so that the chain of final orbits keeps one
    d_ac = s.share(limit, s.settings.stage_shares[0]) if s.chain else limit
    tol = s.settings.residual_tol
    for k in (-1, 1, -2, 2, -3, 3):
        if s.spent > d_ac:
            break
        a_seed = s.a_c_nd * 2.0 ** k
        sps = s.shooting(a_seed)
        f = f"x {2 ** k}" if k > 0 else f"/ {2 ** -k}"
        label = f"continuation in a_c from a_c {f}"
        for i, (dd, rate, tf) in enumerate(STARTS[s.law.name][:4]):
            res = lm_solve(sps, spiral_start(s, a_seed, dd, rate, tf), tol=tol, max_iter=40, work_limit=d_ac)
            if res.success:
                z = continue_ac(s, res.z, a_seed, s.a_c_nd, limit=d_ac)
                if z is None:
                    s.failed(f"{label} (start {i + 1} there)", "the continuation stalled")
                else:
                    res2 = lm_solve(sp, z, tol=tol, max_iter=20)
                    if consider(s, sp, res2, f"{label} (start {i + 1} there)") and not effort.exhaustive:
                        return True
                break
        else:
            s.failed(label, "no start converged there")
    return False


def _continuation_in_r1(s: Search, sp: Any, limit: float) -> None:
    """From a closer final orbit r0 (r1/r0)^(1/2^k), continued to r1."""
    d_r1 = s.share(limit, s.settings.stage_shares[1]) if s.chain else limit
    tol = s.settings.residual_tol
    for k in (1, 2, 3):
        if s.found or s.spent > d_r1:
            break
        r1_s = s.r0 * (s.r1 / s.r0) ** (0.5 ** k)
        sps = s.shooting(r1=r1_s)
        label = f"continuation in r1 from r1 = {r1_s * s.scales.length / AU:.4g} au"
        for i, (dd, rate, tf) in enumerate(STARTS[s.law.name][:4]):
            q = s.nested(r1=r1_s, chain=True)
            res = lm_both(s, sps, spiral_start(q, s.a_c_nd, dd, rate, tf), 40)
            if res.success:
                z = continue_ac(s, res.z, s.a_c_nd, s.a_c_nd, r1_from=r1_s, limit=d_r1)
                if z is None:
                    s.failed(f"{label} (start {i + 1} there)", "the continuation stalled")
                else:
                    res2 = lm_solve(sp, z, tol=tol, max_iter=20)
                    consider(s, sp, res2, f"{label} (start {i + 1} there)")
                break
        else:
            s.failed(label, "no start converged there")


def time_reversed(s: Search, limit: float) -> bool:
    """An inward transfer from the outward one r1 -> r0 (its own cold start).

    Reversing time and mirroring the polar angle maps an extremal of one onto an extremal of the
    other with the same flight time (the thrust sets are symmetric in a_theta). The mirror image
    starts with delta(0) = -delta*(T) and d(delta)/dt(0) = d(delta*)/dt(T), which give delta0 and
    lam_r0 by Quarta & Mengali (2016) Eqs. (21)-(22) at t0 (see :func:`spiral_start`); the
    shooting then converges in a few iterations.

    Parameters
    ----------
    s : Search
        The inward search.
    limit : float
        Work limit.

    Returns
    -------
    bool
        Whether a verified extremal was found.
    """
    from .spiral_seed import spiral_revolutions

    q = s.nested(r0=s.r1, r1=s.r0)
    # its starts only (cheap; the chain comes next), and under one revolution its continuation in a_c
    short = spiral_revolutions(s.r0, s.r1, s.a_c_nd, s.law.transverse_max) < 1.0
    cold_start(q, s.settings.effort("short reversed" if short else "starts"), limit, spiral_direct=False)
    label = "time-reversed solution of the outward problem r1 -> r0"
    if not q.found:
        s.failed(label, "the outward problem did not converge")
        return False
    sp = s.shooting()
    ok = False
    w0 = s.r0 ** -1.5
    for f in sorted(q.found, key=lambda f: f.tof)[:3]:
        t1 = f.problem.t1(f.z)
        Y, modes = f.check.extremal.sample(np.array([t1]))
        y = Y[0]
        fy = f.problem.prop0.f(y, int(modes[0]))
        rate = (y[6] * fy[7] - y[7] * fy[6]) / (y[6] ** 2 + y[7] ** 2)
        d0 = -math.atan2(y[7], y[6])
        if abs(math.sin(d0)) < 1e-6:
            continue
        lr0 = (rate + w0 * (1.0 + math.cos(d0) ** 2)) / math.sin(d0)
        res = lm_solve(sp, np.array([d0, lr0, math.log(t1)]), tol=s.settings.residual_tol, max_iter=20)
        ok |= consider(s, sp, res, f"{label} ({f.start})")
    return ok


def direct_seed(s: Search, sp: Any, limit: float = math.inf, initial: Any = None, label: str = "",
                max_iter: int | None = None) -> None:
    """A coarse direct collocation whose multipliers give the initial costates and t1.

    Parameters
    ----------
    s : Search
        The search.
    sp : ShootingProblem
        The problem to shoot from the seed.
    limit : float
        Work limit.
    initial : TransferHistory or None
        A neighbouring extremal's history (None: the tangential spiral).
    label : str
        Appended to the attempt's description.
    max_iter : int or None
        IPOPT iterations at most (None: ``settings.seed_direct_iter``).
    """
    from . import direct

    if not direct.available():
        s.failed("direct collocation seed", "skipped: CasADi is not installed")
        return
    sc = s.scales
    max_iter = s.settings.seed_direct_iter if max_iter is None else max_iter
    a_c = s.a_c_nd / thrust_scale_nd(1.0, s.law.exponent, sc)
    opts = direct.DirectOptions(tol=1e-7, max_iter=s.ipopt_iterations(max_iter, limit), scales=sc,
                                max_wall_time=s.seconds_left())
    d = direct.direct_transfer(s.r0 * sc.length, s.r1 * sc.length, a_c, s.law, segments=80, initial=initial,
                               options=opts)
    s.charge_direct(d)
    name = "direct collocation seed" + label
    if not d.success or d.lam0_nd is None or not np.all(np.isfinite(d.lam0_nd)):
        s.failed(name, d.message, d.iterations)
        return
    lam = d.lam0_nd
    norm = math.hypot(lam[2], lam[3])
    z0 = np.array([math.atan2(lam[3], lam[2]), lam[0] / norm, math.log(d.tof / sc.time)])
    res = lm_solve(sp, z0, tol=s.settings.residual_tol, max_iter=60)
    consider(s, sp, res, f"seeded by direct collocation (80 segments{label}, {d.tof_days:.1f} days)")


def from_seed(s: Search, seed: Seed) -> None:
    """Continue a neighbour's solution to this problem.

    Parameters
    ----------
    s : Search
        The search.
    seed : Seed
        The neighbour (a seed of the same family of laws and of the same r0 only).
    """
    if seed.law.split(" (")[0] != s.law.name:   # a seed of the same family of laws only
        return
    sc = s.scales
    old = Search(s.law, s.model, seed.r0 / sc.length, seed.r1 / sc.length,
                 thrust_scale_nd(seed.a_c, s.law.exponent, sc), s.settings, s.meter)
    if (s.r1 > s.r0) != (old.r1 > old.r0) or abs(old.r0 - s.r0) > 1e-12 * s.r0:
        return
    label = (f"continued from the neighbour r1 = {seed.r1 / AU:.4g} au, "
             f"a_c = {seed.a_c / MM_S2:.4g} mm/s^2")
    if seed.structure is not None:
        _from_structure_seed(s, old, seed, label)
        return
    z0 = np.array(seed.z[:3], dtype=float)
    z0[2] += math.log(s.t49() / old.t49())           # rescale the flight time by Eq. (49)
    sp = s.shooting()
    res = lm_both(s, sp, z0, 50)
    if res.success:
        consider(s, sp, res, label)
        return
    # a path of small steps from the neighbour's problem to this one
    z = continue_ac(s, np.array(seed.z[:3], dtype=float), old.a_c_nd, s.a_c_nd, r1_from=old.r1)
    if z is None:
        consider(s, sp, res, label)
        return
    res = lm_solve(sp, z, tol=s.settings.residual_tol, max_iter=20)
    consider(s, sp, res, label + " in small steps")


def _from_structure_seed(s: Search, old: Search, seed: Seed, label: str) -> None:
    """A neighbour with singular arcs (far outward, free final angle): its multi-arc extremal
    continued in r1 to this problem (with the structure changes it meets), or solved again at
    the same radius."""
    from . import structures as sg
    from .chain import keep_structure
    from .multiarc import Leg, check_structure, solve_structure

    label = label.replace("continued", "structure continuation")
    if abs(old.a_c_nd - s.a_c_nd) > 1e-12 * s.a_c_nd:
        s.failed(label, "skipped: the structure continuation runs in r1 at the neighbour's a_c only")
        return
    off = coast_mode(s.law)
    z = np.array(seed.z, dtype=float)
    dx = abs(math.log(s.r1 / old.r1))
    tol = s.settings.residual_tol
    if dx < 1e-12:
        leg = Leg(s.law, s.a_c_nd, s.r0, s.r1, rtol=s.rtol)
        mp, res = solve_structure(leg, seed.structure, seed.on_mode, z, tol=tol, work_limit=s.budget,
                                  meter=s.meter)
        chk = check_structure(mp, res.z) if res is not None and res.success else None
        c = sg.StructureContinuation(chk is not None and chk["ok"], "solved again" if chk else "not converged",
                                     mp, None if res is None else res.z, chk, s.r1, 1, [mp.structure])
    else:
        leg = Leg(s.law, s.a_c_nd, s.r0, old.r1, rtol=s.rtol)
        steps = dataclasses.replace(s.settings.structure, first_step=min(s.settings.structure.first_step, dx))
        c = sg.continue_in_r1(leg, s.r1, [(seed.structure, z)], seed.on_mode, off, meter=s.meter,
                              work_limit=s.budget, tol=tol, steps=steps)
    if not c.success:
        note = c.message if c.check is None or c.check.get("ok") else c.check.get("note", c.message)
        s.failed(label, note, c.steps)
        return
    keep_structure(s, c, label + f" ({c.steps} step(s))")


def seeds(guess: Any) -> list[Seed]:
    """The seeds of ``guess``.

    Parameters
    ----------
    guess : TransferResult, Seed, list of them, or None
        Neighbouring solutions.

    Returns
    -------
    list of Seed
        Their seeds (results without one are skipped).

    Raises
    ------
    esail.errors.InputError
        If an item is neither a TransferResult nor a Seed.
    """
    if guess is None:
        return []
    items = guess if isinstance(guess, (list, tuple)) else [guess]
    out = []
    for g in items:
        if g is None:
            continue
        seed = g.seed if isinstance(g, TransferResult) else g
        if seed is None and isinstance(g, TransferResult):
            continue
        if not isinstance(seed, Seed):
            raise InputError(f"guess = {g!r}: must be a TransferResult or a Seed (or a list of them)")
        out.append(seed)
    return out
