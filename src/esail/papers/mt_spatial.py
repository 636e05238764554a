"""Quarta & Mengali (2016) through the three-dimensional solver (issue 16), and beyond the paper.

The MT parts "The 3-D solver" (registered in :mod:`esail.papers.mt`) run :func:`spatial_part`
(the first three items) and :func:`escape_part` (the last):

* the coplanar circular special case: the Earth-Mars flight times behind MT's published numbers
  (Figs. 15 and 17) solved by :func:`esail.transfer.spatial.min_time_transfer_3d`, once seeded
  with the planar extremal and once from a perturbed start with the departure phase fixed;
* an ideal photon sail (model "photon", the same a_c) against the E-sail over the Fig. 13 radii
  at a_c = 1 mm/s^2, the only a_c of Fig. 13 (esail's extension: the paper has no photon sail);
* Kelley's (1962) minimum-time transfer of an ideal sail from Earth's orbit to Mars's, as posed
  in the MATLAB files of Bryson's *Dynamic Optimization* (1999), ``martss.m`` and
  ``p4_7_21f.m`` (MathWorks File Exchange #2429): canonical units (1 au, GM_sun), a_c = 0.17,
  r = 1 -> 1.5237, free final angle;
* :func:`escape_table`, the times to 100 au of :data:`ESCAPE_CASES` with a perihelion bound, by
  the indirect method (touch points of the bound) beside the collocation started from each
  extremal (:func:`escape_cases`).

The planar studies of Figs. 13 and 15 are shared results of the paper (:func:`esail.papers.mt.studies`),
computed here only where they are missing.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from ..constants import AU, DAY, GM_SUN, MM_S2, YEAR
from .base import PartContext

__all__ = ["spatial_part", "escape_part", "escape_table", "escape_cases", "perturbed_fixed_phase", "photon_chains",
           "kelley_transfers", "ESCAPE_CASES", "ESCAPE_RADIUS", "ESCAPE_SEARCH", "KELLEY_A_C", "KELLEY_R1",
           "KELLEY_V1", "COPLANAR_POINTS", "PERTURBATION"]

#: Kelley's sail: 0.17 of the Sun's gravity at 1 au (``martss.m``: ``al=.17``), 1.008 mm/s^2.
KELLEY_A_C = 0.17 * GM_SUN / AU**2
#: Mars's orbit radius in Kelley's problem [au] (``martss.m``: ``r-1.5237``).
KELLEY_R1 = 1.5237
#: The final speed of ``martss.m`` (``v-.8101``), canonical: the circular speed 1/sqrt(1.5237) =
#: 0.810122 rounded to four digits.
KELLEY_V1 = 0.8101

#: The Earth-Mars points whose 3-D flight times are set beside the planar ones: (model, a_c [mm/s^2]).
COPLANAR_POINTS = (("refined", 1.0), ("classical", 1.0), ("refined", 0.1), ("classical", 0.1))

#: The escapes of :func:`escape_table`: (a_c [mm/s^2], closest solar distance allowed [au]).
ESCAPE_CASES = tuple((a_c, bound) for a_c in (0.5, 1.0, 2.0) for bound in (0.3, 0.5))
#: The escape radius of :func:`escape_table` [m].
ESCAPE_RADIUS = 100.0 * AU
#: The report's escape search at the largest bound: the fall from 8 au (150 segments, refined onto
#: 300 as the seed); each smaller bound is continued from the one above. The full search of
#: :class:`~esail.transfer.spatial.escape_bounded.BoundedEscapeOptions` (a dive and falls from 3,
#: 8 and 16 au) finds the same six minima (docs/transfer.md), in some three times the time.
ESCAPE_SEARCH = {"fall_aphelia": (8.0 * AU,), "dive": False, "seeds": 1}

PHOTON_SEEDS_AU = (1.26, 0.83)   # where the photon chains start cold (outside and inside 1 au): cheap cold starts
CHAIN_WORK = 2.0e4             # integration work of one continuation step (a verified step takes 4e3-1.9e4)
H_NAME = "H (maximised Hamiltonian, H/H(t0) - 1)"


def spatial_part(ctx: PartContext) -> None:
    """The part's sections, in the report's order.

    Parameters
    ----------
    ctx : PartContext
        The part's context.
    """
    st13, st15, ac_vals = _studies(ctx)
    _coplanar(ctx, st15, ac_vals)
    _photon_contrast(ctx, st13)
    _kelley(ctx)


def escape_part(ctx: PartContext) -> None:
    """The MT part "The 3-D solver: escapes": :func:`escape_table` of :func:`escape_cases`.

    Parameters
    ----------
    ctx : PartContext
        The part's context.
    """
    escape_table(ctx, escape_cases())


def _studies(ctx: PartContext):
    from .mt import studies

    return studies(ctx)


def _spatial_tol() -> float:
    from ..transfer.spatial.verify import H_TOL

    return H_TOL


# --- the coplanar special case -----------------------------------------------------------------

PERTURBATION = 1e-4   # relative; 1e-3 already leaves the basin of the 3283-day spiral (a_c = 0.1 mm/s^2)


def perturbed_fixed_phase(result: Any, model: str, r0: float, r1: float, a_c: float, **options: Any):
    """Solve a coplanar 3-D result's problem again from its unknowns perturbed by
    :data:`PERTURBATION` (in-plane costates relative, out-of-plane costates set to it, ln t1 and
    the arrival phase moved by it), with the departure phase fixed at 0: the shooting has to
    converge by itself.

    Parameters
    ----------
    result : SpatialTransferResult
        A verified coplanar circle-to-circle result (its ``z`` is (lam0 (6), ln t1, nu1)).
    model : str
        The thrust model.
    r0, r1 : float
        The radii [m].
    a_c : float
        Characteristic acceleration [m/s^2].
    **options
        Passed to :func:`~esail.transfer.spatial.min_time_transfer_3d` (``alpha_max``).

    Returns
    -------
    SpatialTransferResult
        The result of the perturbed start.

    Raises
    ------
    ValueError
        If ``result`` is not a coplanar circle-to-circle result (eight unknowns).
    """
    from ..transfer.spatial import OrbitDeparture, circular_orbit, min_time_transfer_3d

    z = np.array(result.z, dtype=float)                         # (lam0, ln t1, nu1)
    if z.size != 8:
        raise ValueError(f"result has {z.size} unknowns: a coplanar circle-to-circle result has 8")
    z[[0, 1, 3, 4]] *= 1.0 + PERTURBATION * np.array([1.0, -1.0, 1.0, -1.0])
    z[[2, 5]] = PERTURBATION
    z[6:] += PERTURBATION
    return min_time_transfer_3d(OrbitDeparture(circular_orbit(r0), nu=0.0), circular_orbit(r1), a_c, model,
                                guess=z, **options)


def _coplanar(ctx: PartContext, st15, ac_vals: np.ndarray) -> None:
    """The Earth-Mars points of :data:`COPLANAR_POINTS`: planar, 3-D seeded, 3-D perturbed."""
    from ..transfer.spatial import circular_orbit, min_time_transfer_3d
    from ..transfer.study import study_point_result

    rows, drifts, worst = [], [], 0.0
    r0, r1 = st15.r0, float(st15.table["r1"].iloc[0])
    for model, ac in COPLANAR_POINTS:
        planar = study_point_result(st15, model, int(np.argmin(np.abs(ac_vals - ac * MM_S2))), n_output=2)
        seeded = min_time_transfer_3d(circular_orbit(r0), circular_orbit(r1), planar.a_c, model, guess=planar)
        own = perturbed_fixed_phase(seeded, model, r0, r1, planar.a_c) if seeded.success else seeded
        diffs = [abs(r.tof / planar.tof - 1.0) for r in (seeded, own) if r.success]
        worst = max([worst, *diffs])
        drifts += [r.h_drift for r in (seeded, own) if r.success]
        iters = "/".join(str(next((a.iterations for a in r.attempts if a.verified), "-")) for r in (seeded, own))
        rows.append((model, f"{ac:g}", f"{planar.tof_days:.4f}", _days(seeded), _days(own), iters,
                     f"{max(diffs):.1e}" if len(diffs) == 2 else "not verified"))
    ctx.table(f"The coplanar circular special case (r0 = 1 au, r1 = 1.524 au, free phases): the Earth-Mars flight "
              f"times behind MT's numbers (Figs. 15 and 17) by the planar solver and by the 3-D solver, seeded with "
              f"the planar extremal, and from that solution perturbed by {PERTURBATION:g} (out-of-plane costates "
              f"included) with the departure phase fixed at 0.",
              ("model", "a_c [mm/s^2]", "planar [days]", "3-D, planar seed [days]", "3-D, perturbed start [days]",
               "shooting iterations (seeded/perturbed)", "largest |3-D/planar - 1|"), rows)
    ctx.note(f"The 3-D solver keeps the planar flight times: largest relative difference {worst:.1e} over "
             f"{len(COPLANAR_POINTS)} points (tests/transfer/test_spatial_coplanar.py checks 1e-6 over the Fig. 13 "
             f"and Fig. 15 grids). With the planar seed the 3-D shooting starts on its root (the planar extremal "
             f"meets the 3-D boundary and transversality conditions to the shooting tolerance); from the perturbed "
             f"start it converges back to it.")
    ctx.invariant(f"3-D coplanar Earth-Mars extremals: {len(drifts)} (refined, classical)", H_NAME,
                  max(drifts) if drifts else math.nan, _spatial_tol())


def _days(result: Any) -> str:
    return f"{result.tof_days:.4f}" if result.success else "not verified"


# --- an ideal photon sail against the E-sail ---------------------------------------------------

def _free_phase(z: tuple[float, ...]) -> np.ndarray:
    """A coplanar result's unknowns as a guess of the free-phase problem: a coplanar solution has
    its departure phase fixed at 0 (z = (lam0, ln t1, nu1)); the free-phase problem takes the
    phase first (z = (nu0, lam0, ln t1, nu1), :mod:`esail.transfer.spatial.shooting`)."""
    z = np.asarray(z, dtype=float)
    return z if z.size == 9 else np.concatenate([[0.0], z])


def photon_chains(r0: float, radii: np.ndarray, a_c: float) -> dict[int, Any]:
    """Minimum-time transfers of an ideal photon sail from the circle r0 to the circles of
    ``radii``, along two continuation chains (outside and inside r0), each started cold at the
    radius nearest :data:`PHOTON_SEEDS_AU` and continued both ways by :func:`_chain_step` (each
    solve from a secant prediction, with a budget of :data:`CHAIN_WORK`); a direction stops at
    its first failed step.

    Parameters
    ----------
    r0 : float
        The departure radius [m].
    radii : numpy.ndarray
        The arrival radii [m] (r0 itself left out).
    a_c : float
        Characteristic acceleration [m/s^2].

    Returns
    -------
    dict
        Index into ``radii`` -> SpatialTransferResult, for the radii attempted.
    """
    from ..transfer.spatial import circular_orbit, min_time_transfer_3d

    out: dict[int, Any] = {}
    outer = [int(i) for i in np.argsort(radii) if radii[i] > r0]
    inner = [int(i) for i in np.argsort(-radii) if radii[i] < r0]
    for chain, seed_au in ((outer, PHOTON_SEEDS_AU[0]), (inner, PHOTON_SEEDS_AU[1])):
        if not chain:
            continue
        k = int(np.argmin(np.abs(radii[chain] / AU - seed_au)))
        out[chain[k]] = seed = min_time_transfer_3d(circular_orbit(r0), circular_orbit(float(radii[chain[k]])),
                                                    a_c, "photon")
        for part in (chain[k + 1:], chain[:k][::-1]):
            path = [(float(radii[chain[k]]), _free_phase(seed.z))] if seed.success else []
            for i in part:
                if not path:
                    break
                out[i] = _chain_step(r0, a_c, path, float(radii[i]))
                if not out[i].success:
                    break
    return out


#: Halvings of a failed chain step at most (down to an eighth of the step). Measured: the step from
#: 0.396 to 0.348 au fails from its neighbour's solution, and in steps of 0.006 au (an eighth)
#: the family goes on to 0.300 au.
CHAIN_HALVINGS = 3


def _chain_step(r0: float, a_c: float, path: list, r1: float) -> Any:
    """The photon transfer to the circle r1 [m] from the verified ``path`` [(radius, z), ...]
    (extended in place with every solution on the way): predicted by the secant of the last two
    solutions, and where that fails, by halving the step towards r1 (:data:`CHAIN_HALVINGS`
    times at most); the last result (verified, or the failure)."""
    from ..transfer.spatial import circular_orbit, min_time_transfer_3d

    targets, res = [r1], None
    while targets:
        r = targets[-1]
        (ra, za), (rb, zb) = path[-2] if len(path) > 1 else path[-1], path[-1]
        guess = zb + (zb - za) * (r - rb) / (rb - ra) if rb != ra else zb
        res = min_time_transfer_3d(circular_orbit(r0), circular_orbit(r), a_c, "photon", guess=guess,
                                   max_work=CHAIN_WORK)
        if res.success:
            path.append((r, _free_phase(res.z)))
            targets.pop()
        elif len(targets) <= CHAIN_HALVINGS:
            targets.append(0.5 * (rb + r))
        else:
            break
    return res


def _photon_contrast(ctx: PartContext, st13) -> None:
    """E-sail (refined, the Fig. 13 study) against an ideal photon sail over the Fig. 13 radii."""
    from ..transfer.spatial.laws import PHOTON_TIP_CONE

    a_c = float(st13.table["a_c"].iloc[0])
    esail = st13.tof("refined")
    photon = photon_chains(st13.r0, st13.values, a_c)
    rows = []
    for i in np.argsort(st13.values):
        p = photon.get(int(i))
        cell = "not attempted" if p is None else f"{p.tof_days:.1f}" if p.success else "not verified"
        rows.append((f"{st13.values[i] / AU:.3f}", f"{esail[i] / DAY:.1f}", cell,
                     f"{esail[i] / p.tof:.3f}" if p is not None and p.success else ""))
    ok = [p for p in photon.values() if p.success]
    ratio = [esail[i] / p.tof for i, p in photon.items() if p.success]
    ctx.table(f"esail's extension (no values in MT): the refined E-sail (Fig. 13 study) against an ideal photon sail "
              f"(model \"photon\", the same a_c = {a_c / MM_S2:g} mm/s^2 at 1 au, the only a_c of Fig. 13) from the "
              f"circle r0 = 1 au to the circle r1, free phases; the photon transfers by the 3-D solver, along "
              f"continuation chains from cold starts at {PHOTON_SEEDS_AU[0]:g} and {PHOTON_SEEDS_AU[1]:g} au.",
              ("r1 [au]", "E-sail [days]", "photon sail [days]", "E-sail / photon"), rows)
    lo, hi = (min(ratio), max(ratio)) if ratio else (math.nan, math.nan)
    ctx.note(f"The photon sail's thrust falls as 1/r^2 and the E-sail's as 1/r, and the sail turns its thrust up to "
             f"90 deg from the Sun line against the E-sail's 20 deg: the E-sail takes {lo:.2f} to {hi:.2f} times the "
             f"photon sail's time. {len(ok)} of {len(st13.values)} photon transfers are verified{_missing_note(ok, st13)} "
             f"A chain step that fails is halved, {CHAIN_HALVINGS} times at most. Where the photon sail's primer turns "
             f"through the sunward direction (here the extremals of r1 near 1 au) its optimal thrust vanishes as lam_perp^2 and "
             f"H' as lam_perp^3, not an analytic function there: the law coasts in a cone of {PHOTON_TIP_CONE:g} rad about "
             f"it (thrust at most {4.0 / 9.0 * PHOTON_TIP_CONE ** 2:.1e} a_c), so that the Taylor steps restart on its edge "
             f"(docs/transfer.md).")
    ctx.invariant(f"3-D photon-sail extremals, a_c = {a_c / MM_S2:g} mm/s^2, r1 = 0.3-1.6 au: {len(ok)}", H_NAME,
                  max(p.h_drift for p in ok) if ok else math.nan, _spatial_tol())


def _missing_note(ok: list, st13) -> str:
    if len(ok) == len(st13.values):
        return "."
    return ("; those marked did not pass the 3-D solver's checks within a step's budget, and a chain does not go "
            "on past a failed step.")


# --- Kelley's problem ----------------------------------------------------------------------------

def kelley_transfers() -> tuple[Any, Any]:
    """Kelley's (1962) problem with the exact circular final speed, and with ``martss.m``'s
    rounded final speed :data:`KELLEY_V1`.

    The rounded problem (r = 1.5237, u = 0, v = 0.8101, final angle free) is posed as a free
    departure phase on Earth's circle and a fixed final point: the aphelion of the ellipse whose
    aphelion is 1.5237 au with the speed 0.8101 there, at the exact extremal's final angle.
    Every departure phase of a circle is equivalent, so freeing the departure phase frees the
    angle swept, as Bryson's free final angle does.

    Returns
    -------
    tuple
        (exact, rounded): SpatialTransferResult each.
    """
    from ..scales import HELIO
    from ..transfer.spatial import Orbit, OrbitDeparture, PointArrival, circular_orbit, min_time_transfer_3d

    exact = min_time_transfer_3d(circular_orbit(AU), circular_orbit(KELLEY_R1 * AU), KELLEY_A_C, "photon")
    if not exact.success:
        return exact, exact
    e = 1.0 - KELLEY_V1**2 * KELLEY_R1 * AU / HELIO.length     # aphelion speed^2 = (1 - e)/r_a, canonical
    z = _free_phase(exact.z)                                    # (nu0, lam0, ln t1, nu1)
    ellipse = Orbit(KELLEY_R1 * AU / (1.0 + e), e, 0.0, 0.0, z[8] - math.pi)
    guess = z[:8]                                               # (nu0, lam0, ln t1): the point is fixed
    rounded = min_time_transfer_3d(OrbitDeparture(circular_orbit(AU)), PointArrival(ellipse, math.pi),
                                   KELLEY_A_C, "photon", guess=guess)
    return exact, rounded


def _kelley(ctx: PartContext) -> None:
    from ..scales import HELIO

    exact, rounded = kelley_transfers()
    ref = "Kelley (1962); Bryson (1999), p4_7_21f.m"
    inv = ctx.invariant("Kelley's Earth-Mars transfer of an ideal sail (a_c = 0.17 canonical), exact circular speed",
                        H_NAME, exact.h_drift, _spatial_tol())
    inv_r = ctx.invariant("the same with martss.m's final speed 0.8101", H_NAME, rounded.h_drift, _spatial_tol())
    t_exact, t_round = exact.tof / HELIO.time, rounded.tof / HELIO.time
    ctx.number(ref, "minimum time, ideal sail, a_c = 0.17 GM/au^2, r = 1 -> 1.5237 au, circular final speed, free "
               "final angle (esail: 3-D solver)", "canonical", "6.9923", t_exact, invariant=inv,
               reason=f"martss.m asks for the final speed 0.8101, the circular speed 0.810122 rounded down; with "
                      f"0.8101 esail gives {t_round:.5f} ({t_exact - t_round:.1e} less): the rounded boundary "
                      f"condition, not the solver, makes the difference")
    ctx.number(ref, "the same in days (canonical time unit 58.13 days)", "days", "406.5", exact.tof_days,
               invariant=inv)
    ctx.number(ref, "the same with martss.m's final speed v = 0.8101 (esail: free departure phase, fixed final "
               "point)", "canonical", "6.9923", t_round, invariant=inv_r,
               reason="foptf.m integrates with ode23 at reltol 1e-4, and the printed solutions (p4_7_21b.m, "
                      "p4_7_21f.m) span 6.9923-6.9925; an independent polar shooting at rtol 1e-11 "
                      "(tests/thrust/test_photon.py) agrees with esail's value to 1e-8")
    ctx.note(f"Kelley's problem: {t_exact:.5f} canonical units ({exact.tof_days:.2f} days) with the circular final "
             f"speed; {t_round:.5f} ({rounded.tof_days:.2f} days) with the MATLAB files' rounded 0.8101. The rounded "
             f"problem is solved with the public API as a free departure phase on Earth's circle and a fixed final "
             f"point (the aphelion of the ellipse with aphelion 1.5237 au and speed 0.8101 there): every departure "
             f"phase of a circle is equivalent, so this frees the swept angle as Bryson's free final angle does.")


# --- escapes ---------------------------------------------------------------------------------------

def escape_table(ctx: PartContext, escape: Callable[[float, float], Any]) -> None:
    """The minimum time from the 1 au circle to :data:`ESCAPE_RADIUS` for each of
    :data:`ESCAPE_CASES`, as a table of the part.

    Parameters
    ----------
    ctx : PartContext
        The part's context.
    escape : callable
        ``escape(a_c [m/s^2], min_radius [m])`` -> a result with ``success``, ``tof`` [s] and
        ``min_radius`` [m] (a :class:`~esail.transfer.spatial.SpatialTransferResult` or a
        :class:`~esail.transfer.spatial.escape_bounded.BoundedEscapeResult`); its ``h_drift``,
        where it has one (an indirect extremal), goes into the invariants; its ``tof_direct``
        and ``difference``, where it has them (the collocation's cross-check), become two more
        columns, with the passes that touch the bound.
    """
    rows, drifts, results = [], [], []
    for a_c_mm, bound_au in ESCAPE_CASES:
        res = escape(a_c_mm * MM_S2, bound_au * AU)
        results.append((a_c_mm, bound_au, res))
        drift = float(getattr(res, "h_drift", math.nan))
        if res.success and math.isfinite(drift):
            drifts.append(drift)
        row = (f"{a_c_mm:g}", f"{bound_au:g}", f"{res.tof / YEAR:.3f}" if res.success else "not verified",
               f"{res.min_radius / AU:.3f}" if res.success else "")
        rows.append(row + (_direct_cells(res) if hasattr(res, "tof_direct") else ()))
    head = ("a_c [mm/s^2]", "closest allowed [au]", f"time to {ESCAPE_RADIUS / AU:g} au [years]", "closest reached [au]")
    if any(hasattr(r, "tof_direct") for _, _, r in results):
        head += ("direct [years]", "indirect/direct - 1", "passes (on the bound)")
    ctx.table(f"esail's extension: the minimum time from the 1 au circle to {ESCAPE_RADIUS / AU:g} au (direction "
              f"and speed free), never closer to the Sun than the bound, refined E-sail.", head, rows)
    if any(hasattr(r, "tof_direct") for _, _, r in results):
        ctx.note(_escape_note(results))
    if drifts:      # a direct (collocation) solution is not a propagation: it has no invariant
        ctx.invariant(f"3-D escapes to {ESCAPE_RADIUS / AU:g} au: {len(drifts)} indirect extremals", H_NAME,
                      max(drifts), _spatial_tol())


def _direct_cells(res: Any) -> tuple[str, str, str]:
    if not res.success:
        return ("", "", "")
    passes = getattr(res, "passes", ())
    return (f"{res.tof_direct / YEAR:.3f}", f"{res.difference:+.1e}",
            f"{len(passes)} ({sum(p.touch for p in passes)})")


def _escape_note(results: list) -> str:
    """The agreement and the monotony in the bound, as measured."""
    ok = [(a, b, r) for a, b, r in results if r.success]
    worst = max((abs(r.difference) for _, _, r in ok), default=math.nan)
    order = []
    for a in sorted({a for a, _, _ in ok}):
        times = sorted((b, r.tof) for aa, b, r in ok if aa == a)
        order.append(all(t0 <= t1 for (_, t0), (_, t1) in zip(times, times[1:])))
    mono = "monotone in the bound for every a_c" if order and all(order) else "NOT monotone in the bound"
    return (f"{len(ok)} of {len(results)} escapes verified by the indirect method (multi-arc shooting, a touch "
            f"point of the bound at each pass that meets it, seeded from a collocation with the bound at every "
            f"point); each collocation agrees with its extremal to {worst:.1e} at most; the times are {mono} (each "
            f"bound continued from the larger one). They are the least over the guesses tried, local minima "
            f"(docs/transfer.md, \"Escapes to 100 au\"). Without a bound the problem is ill-posed: the time keeps "
            f"falling as the bound goes down.")


def escape_cases() -> Callable[[float, float], Any]:
    """The report's escape function for :func:`escape_table`: on the first call for an a_c it
    solves every bound of :data:`ESCAPE_CASES` at that a_c by
    :func:`~esail.transfer.spatial.escape_bounded.bounded_escape`, the largest bound from the
    guesses of :data:`ESCAPE_SEARCH`, each smaller one continued from the solution at the bound
    above (its collocation the only guess), and keeps them for this run only.

    Returns
    -------
    callable
        ``escape(a_c [m/s^2], min_radius [m])`` -> BoundedEscapeResult.
    """
    from ..transfer.spatial.escape_bounded import BoundedEscapeOptions, bounded_escape

    solved: dict[tuple[float, float], Any] = {}
    first, then = BoundedEscapeOptions(**ESCAPE_SEARCH), BoundedEscapeOptions(**{**ESCAPE_SEARCH, "fall_aphelia": ()})

    def escape(a_c: float, min_radius: float) -> Any:
        if (a_c, min_radius) not in solved:
            bounds = sorted({b * AU for a, b in ESCAPE_CASES if a * MM_S2 == a_c} | {min_radius}, reverse=True)
            prev = None
            for b in bounds:
                res = bounded_escape(a_c, ESCAPE_RADIUS, b, options=first if prev is None else then, start=prev)
                solved[(a_c, b)] = res
                prev = res if res.success else prev
        return solved[(a_c, min_radius)]
    return escape
