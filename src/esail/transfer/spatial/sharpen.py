"""The multi-arc sharpening of a smoothed 3-D extremal: its bang-off structure fixed, the switch
times unknowns.

Where the smoothed homotopy (:func:`.homotopy.smoothed_rest`) reaches its end but the sharp law
does not converge from there, the single shooting has no smooth function to work on: on a coast
that grazes the switching surface (the primer within 0.002 rad of the switch angle for a fifth
of the flight, measured on Earth-Bennu at 1 mm/s^2 on 2031-07-02), a small change of the
unknowns makes the sharp extremal thrust throughout, and the switches found as events jump. So
the structure is taken from the smoothed extremal instead (the arcs where its switching function
S is positive, thrust, or negative, coast), each arc is integrated in its own mode with no
switching events, and the switch times become unknowns with one condition each,
S(t_j) / |lam_v(t_j)| = 0: the multiple-arc form of the bang-off problem (Maurer 1976's switching
conditions; the planar :mod:`esail.transfer.multiarc` poses its arcs the same way). The Jacobian
is by central differences of the residual (2 (n + m) plain integrations), Newton's bounded steps
first and Levenberg-Marquardt after.

A converged structure is verified on dense samples of every arc (:func:`check_structure`):
the boundary residual, H constant across the arcs, and the sign of the normalised switching
function sigma = S / |lam_v| on each arc: sigma >= -:data:`SIGN_TOL` on a thrust arc,
sigma <= :data:`SIGN_TOL` on a coast (a coast that grazes S = 0 inside is accepted as long as the
sign never goes wrong by more than that). Where a sign is wrong, the structure is read again from
the signs of sigma on the converged extremal and solved again (:func:`repaired`). A verified
structure is polished by Newton on the single shooting, whose events find the same switches when
the signs hold, and the solver returns the single shooting's unknowns, so the caller checks them
as before (:func:`.homotopy.light_accept`, then :func:`.verify.accept`). A structure with arcs too
short for the events (a chattering entry: Earth-Bennu at 1 mm/s^2 on 2032-07-02 and 2033-07-02)
verifies here but not there, and is not handed on.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import work
from .laws import N_STATE
from .shooting import SpatialProblem, newton_solve

__all__ = ["Structure", "MultiArcSharp", "SharpenStatus", "SharpenResult", "structure_of", "sharpen",
           "check_structure", "repaired", "sigma", "SIGN_TOL", "MIN_ARC", "MAX_SWITCHES", "SAMPLES",
           "REPAIRS"]

#: The largest wrong-signed normalised switching function S / |lam_v| accepted on an arc, against
#: ~1e-10 of integration error in sigma (rtol 1e-12). Measured on Earth-Bennu at 1 mm/s^2: the
#: converged grazing coast of 2031-07-02 comes within 1.5e-7 of zero and never crosses it; the
#: chattering entries of 2032-07-02 were wrong by 3.8e-6, then 4.3e-7, then 7.9e-8.
SIGN_TOL = 1e-7
#: Arcs of the smoothed extremal shorter than this fraction of the flight, and at least one of its
#: 8 SAMPLES samples, are merged into their neighbours (a sign change of S inside the smoothing
#: width, not an arc of the sharp law).
MIN_ARC = 1e-4
#: Switches at most in a structure (more: not a bang-off extremal the sharpening can pose).
MAX_SWITCHES = 16
#: Dense samples per arc for the structure and its check.
SAMPLES = 400
#: Newton iterations, then Levenberg-Marquardt iterations, of the sharpening.
NEWTON_ITERATIONS = 25
LM_ITERATIONS = 80
#: Newton iterations of the single shooting's polish of a multi-arc root.
POLISH_ITERATIONS = 6
_NO_EVENT = (0.0, 0.0, -1.0)     # exit-event coefficients that never vanish: g = |lam_v|


@dataclass(frozen=True)
class Structure:
    """A bang-off structure: the mode of each arc and the switch times as fractions of t1.

    Parameters
    ----------
    modes : tuple of int
        The law's mode index on each arc (one more than the switches).
    fractions : tuple of float
        The switch times over the flight time, increasing in (0, 1).
    """

    modes: tuple[int, ...]
    fractions: tuple[float, ...]


def _switching(law: Any) -> tuple[int, int, float, float]:
    """(thrust mode, coast mode, k0_r, k1) of a law of one thrust mode and a coast."""
    on = [i for i, m in enumerate(law.modes) if m.kind == "axial" and m.tau == 1.0]
    off = [i for i, m in enumerate(law.modes) if m.kind == "off"]
    if len(law.modes) != 2 or len(on) != 1 or len(off) != 1:
        raise ValueError(f"law = {law.name!r}: the sharpening needs one thrust mode and a coast")
    m = law.modes[on[0]]
    return on[0], off[0], m.k0_r, m.k1


def sigma(law: Any, ys: np.ndarray) -> np.ndarray:
    """The normalised switching function S / |lam_v| = k0_r cos(delta) + k1 of states ``ys``
    (n, 12): positive where the sharp law thrusts.

    Parameters
    ----------
    law : SpatialLaw
        The sharp law (one thrust mode and a coast).
    ys : numpy.ndarray
        States and costates (n, 12) or (12,).

    Returns
    -------
    numpy.ndarray
        sigma at each state.
    """
    _on, _off, k0_r, k1 = _switching(law)
    ys = np.atleast_2d(ys)
    r = np.linalg.norm(ys[:, :3], axis=1)
    lam = np.linalg.norm(ys[:, 9:12], axis=1)
    return k0_r * np.sum(ys[:, :3] * ys[:, 9:12], axis=1) / (r * np.maximum(lam, 1e-300)) + k1


def _runs(values: np.ndarray, shortest: int) -> list[list]:
    """[[start, end, value]] of the runs of equal ``values``, a run of fewer than ``shortest``
    samples joined to the run before it (the first to the one after it)."""
    cuts = [0] + [i for i in range(1, len(values)) if values[i] != values[i - 1]] + [len(values)]
    merged: list[list] = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        if merged and (b - a < shortest or merged[-1][2] == values[a]):
            merged[-1][1] = b
        else:
            merged.append([a, b, values[a]])
    while len(merged) > 1 and merged[0][1] - merged[0][0] < shortest:
        merged[1][0] = 0
        merged.pop(0)
    out: list[list] = []
    for run in merged:          # neighbours of equal value after the joins become one run
        if out and out[-1][2] == run[2]:
            out[-1][1] = run[1]
        else:
            out.append(run)
    return out


def structure_of(prob: SpatialProblem, smooth: SpatialProblem, z: np.ndarray) -> Structure | None:
    """The bang-off structure of the smoothed extremal ``z`` of ``smooth``: the sign changes of
    the sharp law's switching function on a dense resampling, arcs shorter than :data:`MIN_ARC`
    of the flight merged.

    Parameters
    ----------
    prob : SpatialProblem
        The problem on the sharp law.
    smooth : SpatialProblem
        The same problem on the smoothed law.
    z : numpy.ndarray
        The smoothed problem's solution.

    Returns
    -------
    Structure or None
        The structure, or None where the extremal does not integrate or has more than
        :data:`MAX_SWITCHES` switches.
    """
    on, off, _k0, _k1 = _switching(prob.law)
    t1 = smooth.split(z)[2]
    ex = smooth.prop0.propagate(smooth.initial_state(z), t1, dense=True)
    if not ex.success:
        return None
    n = SAMPLES * 8
    ts = np.linspace(0.0, t1, n + 1)
    s = sigma(prob.law, ex.sample(ts)[0])
    merged = _runs(s >= 0.0, max(1, int(MIN_ARC * n)))
    fractions = []
    for k in range(1, len(merged)):
        i = merged[k][0]
        lo, hi = ts[i - 1], ts[i]     # the sign change, located by bisection on the dense output
        s_lo = sigma(prob.law, ex.sample(np.array([lo]))[0])[0]
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            s_mid = sigma(prob.law, ex.sample(np.array([mid]))[0])[0]
            if (s_mid >= 0.0) == (s_lo >= 0.0):
                lo, s_lo = mid, s_mid
            else:
                hi = mid
        fractions.append(0.5 * (lo + hi) / t1)
    if len(fractions) > MAX_SWITCHES:
        return None
    return Structure(tuple(on if bool(m[2]) else off for m in merged), tuple(fractions))


@dataclass
class MultiArcSharp:
    """The single-shooting problem ``prob`` with the structure's switch fractions appended to its
    unknowns and S / |lam_v| = 0 at each switch appended to its residuals; each arc integrated in
    its own mode with no switching events.

    Parameters
    ----------
    prob : SpatialProblem
        The problem on the sharp law.
    modes : tuple of int
        The mode of each arc.
    """

    prob: SpatialProblem
    modes: tuple[int, ...]
    nfev: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        self.m = len(self.modes) - 1
        self.n_base = self.prob.n_unknown
        self.n_unknown = self.n_base + self.m
        self.meter = self.prob.meter
        prop = self.prob.prop0           # its compiled systems, the exit event switched off
        self._props = [prop._props[self.prob.law.modes[i].system] for i in self.modes]
        self._pars = [np.concatenate([prop._pars[i][:4], _NO_EVENT]) for i in self.modes]

    @property
    def max_step(self) -> tuple[float, ...]:
        """The single shooting's steps, and 0.02 of the flight for each switch."""
        return tuple(self.prob.max_step) + (0.02,) * self.m

    def clip(self, Z: np.ndarray) -> np.ndarray:
        """The single shooting's clip; the switch fractions kept in (0, 1)."""
        Z = np.array(Z, dtype=float)
        Z[:self.n_base] = self.prob.clip(Z[:self.n_base])
        Z[self.n_base:] = np.clip(Z[self.n_base:], 1e-9, 1.0 - 1e-9)
        return Z

    def arcs(self, Z: np.ndarray, dense: bool = False) -> list | None:
        """[(t_a, t_b, y_a, y_b, dense output or None)] of each arc, or None where the switch
        times are out of order or an arc fails to integrate."""
        t1 = self.prob.split(Z[:self.n_base])[2]
        edges = np.concatenate([[0.0], Z[self.n_base:] * t1, [t1]])
        if np.any(np.diff(edges) <= 0.0):
            return None
        y = self.prob.initial_state(Z[:self.n_base])
        out = []
        for k in range(self.m + 1):
            res = self._props[k].propagate(y, edges[k], edges[k + 1], self._pars[k], dense=dense) if dense \
                else self._props[k].advance(y, edges[k], edges[k + 1], self._pars[k])
            work.charge(self.meter, res.n_steps)
            if not res.success or res.status != 0 or not np.all(np.isfinite(res.y_final)):
                return None
            out.append((edges[k], edges[k + 1], y, res.y_final[:N_STATE].copy(), res.dense))
            y = out[-1][3]
        return out

    def residual(self, Z: np.ndarray) -> np.ndarray | None:
        """The single shooting's residuals, then sigma at each switch; None where it fails."""
        arcs = self.arcs(Z)
        if arcs is None:
            return None
        prob = self.prob
        q, lam0, t1, qa = prob.split(Z[:self.n_base])
        lv0 = lam0[3:]
        dep_F = prob.departure.residuals(q, lam0)[0]
        F = np.concatenate([[0.5 * (lv0 @ lv0 - 1.0)], dep_F, prob.arrival.residuals(arcs[-1][3], t1, qa),
                            sigma(prob.law, np.array([a[3] for a in arcs[:-1]])) if self.m else []])
        return F if np.all(np.isfinite(F)) else None

    def evaluate(self, Z: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray | None, np.ndarray | None, None]:
        """(F, J by central differences or None, None); F None where the arcs fail.

        Parameters
        ----------
        Z : numpy.ndarray
            The single shooting's unknowns, then the switch fractions.
        jacobian : bool
            Whether to compute J.

        Returns
        -------
        tuple
            (F, J, None).
        """
        self.nfev += 1
        F = self.residual(Z)
        if F is None or not jacobian:
            return F, None, None
        cols = []
        for i in range(self.n_unknown):
            h = 1e-6 * max(1.0, abs(Z[i]))
            e = np.zeros(self.n_unknown)
            e[i] = h
            Fp, Fm = self.residual(Z + e), self.residual(Z - e)
            if Fp is None or Fm is None:
                return None, None, None
            cols.append((Fp - Fm) / (2.0 * h))
        return F, np.column_stack(cols), None


class SharpenStatus(enum.IntEnum):
    """The status of a :class:`SharpenResult`.

    Attributes
    ----------
    OK : 0
        Converged, and the structure's checks hold.
    NO_STRUCTURE : 1
        The smoothed extremal gives no structure (it does not integrate, or too many switches).
    NOT_CONVERGED : 2
        Newton and Levenberg-Marquardt did not converge.
    SIGN_WRONG : 3
        Converged, but the switching function has the wrong sign on some arc.
    NOT_VERIFIED : 4
        Converged, but H is not constant or the costate scale is not positive.
    """

    OK = 0
    NO_STRUCTURE = 1
    NOT_CONVERGED = 2
    SIGN_WRONG = 3
    NOT_VERIFIED = 4


@dataclass(frozen=True)
class SharpenResult:
    """The outcome of :func:`sharpen`.

    Parameters
    ----------
    success : bool
        Whether ``z`` is a verified bang-off extremal of the structure.
    status : SharpenStatus
        Why not.
    message : str
        What happened, with the checks' numbers.
    z : numpy.ndarray
        The single-shooting unknowns reached.
    structure : Structure or None
        The structure posed (its switch fractions as converged).
    residual : float
        |F|_inf of the multi-arc residual [-].
    h_drift : float
        max |H / H(0) - 1| over the arcs' samples [-].
    sign_error : float
        The largest wrong-signed sigma on any arc (<= 0: every sign right) [-].
    iterations : int
        Newton and LM iterations.
    """

    success: bool
    status: SharpenStatus
    message: str
    z: np.ndarray
    structure: Structure | None = None
    residual: float = math.inf
    h_drift: float = math.nan
    sign_error: float = math.nan
    iterations: int = 0


def _arc_samples(problem: MultiArcSharp, Z: np.ndarray) -> list | None:
    """[(times, states (SAMPLES, 12), mode)] of each arc on its dense output, or None."""
    arcs = problem.arcs(Z, dense=True)
    if arcs is None:
        return None
    out = []
    for (ta, tb, _ya, _yb, dense), mode in zip(arcs, problem.modes):
        ts = np.linspace(ta, tb, SAMPLES)
        out.append((ts, dense(np.clip(ts, dense.t_min, dense.t_max))[:, :N_STATE], mode))
    return out


def _wrong(law: Any, ys: np.ndarray, mode: int) -> np.ndarray:
    """How far each state's sigma has the wrong sign for ``mode`` (negative: the right sign)."""
    s = sigma(law, ys)
    return -s if mode == _switching(law)[0] else s


def check_structure(problem: MultiArcSharp, Z: np.ndarray) -> tuple[float, float, float]:
    """The structure's checks on :data:`SAMPLES` dense samples of each arc.

    Parameters
    ----------
    problem : MultiArcSharp
        The multi-arc problem.
    Z : numpy.ndarray
        Its unknowns.

    Returns
    -------
    tuple
        (|F|_inf, H drift, sign error): the sign error is the largest of -sigma on thrust arcs
        and sigma on coasts, the arcs' ends (the switches, sigma = 0) left out (NaN where the
        arcs fail to integrate).
    """
    F = problem.residual(Z)
    samples = _arc_samples(problem, Z)
    if F is None or samples is None:
        return math.inf, math.nan, math.nan
    h0, drift, wrong = None, 0.0, -math.inf
    for _ts, ys, mode in samples:
        h = np.array([problem.prob.hamiltonian(y, mode) for y in ys])
        h0 = h[0] if h0 is None else h0
        drift = max(drift, float(np.max(np.abs(h / h0 - 1.0))))
        wrong = max(wrong, float(np.max(_wrong(problem.prob.law, ys[1:-1], mode))))
    return float(np.max(np.abs(F))), drift, wrong


def repaired(problem: MultiArcSharp, Z: np.ndarray) -> tuple[tuple[int, ...], np.ndarray] | None:
    """The structure read again from the converged ``Z`` where its sigma has the wrong sign (by
    more than :data:`SIGN_TOL`) on an arc: on :data:`REPAIR_SAMPLES` samples of the flight, each
    sample's mode is the sign of sigma where it is wrong by more than the tolerance and its arc's
    mode elsewhere, and the runs of equal modes are the new arcs (measured on Earth-Bennu at
    1 mm/s^2, 2032-07-02: sigma of the wrong sign by 3.4e-6 and 3.8e-6 on either side of the
    first switch; with a coast and a thrust arc more there, 4e-7).

    Parameters
    ----------
    problem : MultiArcSharp
        The multi-arc problem.
    Z : numpy.ndarray
        Its unknowns.

    Returns
    -------
    tuple or None
        (modes, unknowns) of the new structure, or None (the same structure, more than
        :data:`MAX_SWITCHES` switches, or the arcs fail).
    """
    arcs = problem.arcs(Z, dense=True)
    if arcs is None:
        return None
    law, n = problem.prob.law, problem.n_base
    t1 = problem.prob.split(Z[:n])[2]
    on, off, _k0, _k1 = _switching(law)
    ts = np.linspace(0.0, t1, REPAIR_SAMPLES + 1)
    idx = np.clip(np.searchsorted([a[1] for a in arcs], ts, side="left"), 0, len(arcs) - 1)
    want = np.empty(len(ts), dtype=int)
    for k, (ta, tb, _ya, _yb, dense) in enumerate(arcs):
        sel = idx == k
        ys = dense(np.clip(ts[sel], dense.t_min, dense.t_max))[:, :N_STATE]
        wrong = _wrong(law, ys, problem.modes[k]) > SIGN_TOL
        want[sel] = np.where(wrong, off if problem.modes[k] == on else on, problem.modes[k])
    runs = _runs(want, REPAIR_SHORTEST)
    modes = tuple(int(r[2]) for r in runs)
    cuts = np.array([r[0] for r in runs[1:]], dtype=int)
    if len(cuts) > MAX_SWITCHES or modes == problem.modes:
        return None
    fractions = 0.5 * (ts[cuts - 1] + ts[cuts]) / t1
    return modes, np.concatenate([Z[:n], fractions])


#: Structure changes (:func:`repaired`) at most in one sharpening.
REPAIRS = 4
#: Samples of the flight from which :func:`repaired` reads a structure again.
REPAIR_SAMPLES = 20000
#: The shortest run of samples :func:`repaired` makes an arc of (5e-4 of the flight; the arcs it
#: added on Earth-Bennu were 0.002-0.003 of the flight).
REPAIR_SHORTEST = 10


def _solve(problem: MultiArcSharp, Z0: np.ndarray) -> tuple[bool, np.ndarray, float, int]:
    """Newton, then Levenberg-Marquardt from the same start."""
    from ..shooting import lm_solve

    ok, Z, norm, it = newton_solve(problem, Z0, 1e-10, NEWTON_ITERATIONS)
    if ok:
        return ok, Z, norm, it
    meter = problem.meter
    sol = lm_solve(problem, Z0, tol=1e-10, max_iter=LM_ITERATIONS, max_step=problem.max_step,
                   work_limit=meter.max_work if meter else math.inf)
    return bool(sol.success), np.asarray(sol.z), float(sol.residual), it + int(sol.iterations)


def sharpen(prob: SpatialProblem, smooth: SpatialProblem, z: np.ndarray) -> SharpenResult:
    """The bang-off extremal of ``prob`` with the structure of the smoothed extremal ``z`` of
    ``smooth`` (module docstring): Newton from the smoothed unknowns and switches, then
    Levenberg-Marquardt, then :func:`check_structure`; a structure whose switching function has
    the wrong sign on an arc is changed there (:func:`repaired`) and solved again, at most
    :data:`REPAIRS` times.

    Parameters
    ----------
    prob : SpatialProblem
        The problem on the sharp law (one thrust mode and a coast).
    smooth : SpatialProblem
        The same problem on the smoothed law.
    z : numpy.ndarray
        The smoothed problem's solution (at a small eps: :data:`.homotopy.EPS_MIN`).

    Returns
    -------
    SharpenResult
        The outcome; its ``z`` the single-shooting unknowns.
    """
    from .verify import H_TOL, RESIDUAL_TOL

    z = np.asarray(z, dtype=float)
    st = structure_of(prob, smooth, z)
    if st is None:
        return SharpenResult(False, SharpenStatus.NO_STRUCTURE, "the smoothed extremal gives no bang-off structure", z)
    modes, Z, its, n = st.modes, np.concatenate([z, st.fractions]), 0, prob.n_unknown
    for repair in range(REPAIRS + 1):
        problem = MultiArcSharp(prob, modes)
        ok, Z, norm, it = _solve(problem, Z)
        its += it
        names = "-".join("thrust" if prob.law.modes[m].kind != "off" else "coast" for m in modes)
        found = Structure(modes, tuple(float(x) for x in Z[n:]))
        if not ok:
            return SharpenResult(False, SharpenStatus.NOT_CONVERGED, f"{names}: not converged (|F| = {norm:.3g})",
                                 Z[:n], found, norm, iterations=its)
        res, drift, wrong = check_structure(problem, Z)
        nums = f"residual {res:.2g}, H drift {drift:.2g}, worst sign {wrong:.2g}"
        if wrong <= SIGN_TOL:
            break
        change = repaired(problem, Z) if repair < REPAIRS else None
        if change is None:
            return SharpenResult(False, SharpenStatus.SIGN_WRONG, f"{names}: switching function of the wrong "
                                 f"sign ({nums})", Z[:n], found, res, drift, wrong, its)
        modes, Z = change
    arcs = problem.arcs(Z)
    scale = prob.costate_scale(Z[:n], arcs[-1][3]) if arcs else -1.0
    if res > RESIDUAL_TOL or drift > H_TOL or scale <= 0.0:
        return SharpenResult(False, SharpenStatus.NOT_VERIFIED, f"{names}: not verified ({nums}, costate scale "
                             f"{scale:.3g})", Z[:n], found, res, drift, wrong, its)
    z1, note = _single_shooting(prob, Z[:n], modes)
    fixed = f", {repair} structure change(s)" if repair else ""
    return SharpenResult(True, SharpenStatus.OK, f"{names}: verified ({nums}{fixed}){note}", z1, found, res,
                         drift, wrong, its)
def _single_shooting(prob: SpatialProblem, z: np.ndarray, modes: tuple[int, ...]) -> tuple[np.ndarray, str]:
    """The multi-arc root polished by Newton on the single shooting, whose events find the law's
    own switches (measured on Earth-Bennu at 1 mm/s^2, 2031-07-02: the events' switch times differ
    by 6e-10 of the flight, which leaves a boundary residual of 3.7e-8, and one Newton step brings
    it to 8e-12). The polished unknowns where they converge, else the multi-arc ones; the note
    says whether the events found the structure's arcs."""
    ok, z1, norm, _it = newton_solve(prob, z, 1e-10, POLISH_ITERATIONS)
    if not ok:
        return z, f"; the single shooting's polish failed (|F| = {norm:.2g})"
    ex = prob.evaluate(z1, jacobian=False)[2]
    same = ex.success and tuple(ex.modes) == tuple(modes)
    return z1, "; single shooting polished" + ("" if same else f" (its events find {len(ex.modes)} arcs)")
