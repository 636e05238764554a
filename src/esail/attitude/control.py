"""Torque removal by two-half-sail voltage modulation, and its check in closed loop.

Bassetto, Mengali & Quarta (2019) (ATT), Sec. 4. The tethers are split by the partition plane
through the torque T and the spin axis k; those on the side of the transverse thrust carry
sigma2 = 2 sigma - sigma1, the others sigma1, and a tether switches when it crosses the plane
(every half turn). Eq. (40) gives sigma1 from the torque balance at the instant of Eq. (33)
(partition midway between two tethers), with the small-slope integrals of Eqs. (37)-(39).

* :func:`torque_removal` -- sigma1/sigma and sigma2/sigma of a law: ``"eq40"`` (the paper),
  ``"exact"`` (the same balance with the exact shape integrals: the root of the tether-by-tether
  torque at the Eq. 33 instant) or ``"averaged"`` (cancels the torque averaged over the partition
  cycle, see below). A pitch angle above 10 deg carries a warning (Sec. 4 assumes alpha_n <= 10 deg).
* :func:`torque_balance_root` -- sigma1 as the numerical root of the tether-by-tether torque (Eqs.
  24, 43-51, quadrature along every tether).
* :func:`toivanen_janhunen` -- the modulation law of Toivanen & Janhunen, (sigma1 - sigma)
  proportional to -sin(alpha_n)(1 + sin(alpha_n)) (Eq. 42), scaled to Eq. (40)'s small-angle slope.
* :func:`partition_average` -- the tether-by-tether torque under a law, averaged over the positions
  of the partition plane relative to the tethers (the residual that drives the attitude drift).
* :func:`~esail.attitude.closed_loop.simulate_torque_removal` (in :mod:`.closed_loop`) -- the attitude
  integrated under that torque, the voltages switching as tethers cross the partition plane.

The partition cycle: as the sail turns, the partition line sweeps past the tethers; between two
crossings the high-voltage set is fixed and the balance of Eq. (24) holds only at the mid point
(Eq. 33). Summing the per-tether torques exactly (docs/attitude.md), the modulation torque is
proportional to S5 = 2 cos(phi_s)/sin(pi/N), phi_s in (-pi/N, pi/N] the partition phase, whose mean
is 2N/pi: Eq. (40)'s factor N sin(pi/N)/4 becomes pi/4 on average, so Eq. (40) leaves a fraction
1 - (N/pi) sin(pi/N) ~ pi^2/(6 N^2) of the uncompensated torque.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

from ..errors import InputError, check_choice, check_finite, check_range
from .loads import half_sail_sigma, tether_loads
from .sail import SpinningSail
from .shape import TetherShape

__all__ = [
    "LAWS", "SMALL_PITCH_LIMIT", "RemovalStatus", "RootStatus", "TorqueRemoval", "torque_removal", "RootResult", "torque_balance_root",
    "toivanen_janhunen", "PartitionAverage", "partition_average", "symmetric_clock_angle", "law_ratio",
    "RemovalCurves", "removal_curves",
]

LAWS = ("eq40", "exact", "averaged")
SMALL_PITCH_LIMIT = math.radians(10.0)   # ATT Sec. 4: "small pitch angles (alpha_n <= 10 deg)"

def symmetric_clock_angle(N: int) -> float:
    """delta_n = 3 pi/2 - pi/N: the partition plane midway between two tethers (ATT Eq. 33).

    Parameters
    ----------
    N : int
        Number of tethers.

    Returns
    -------
    float
        The clock angle [rad].
    """
    return 1.5 * math.pi - math.pi / N


def _pitch(alpha_n: Any) -> float:
    return float(check_range("alpha_n", alpha_n, 0.0, 0.5 * math.pi, hi_open=True, unit="rad"))


def _small_pitch_warning(alpha_n: float) -> str:
    if alpha_n > SMALL_PITCH_LIMIT * (1 + 1e-12):
        return (f"alpha_n = {math.degrees(alpha_n):.4g} deg is above the 10 deg of ATT Sec. 4: Eq. (40) assumes the "
                "tethers keep their Sun-facing shape, which holds only for small pitch angles")
    return ""


def law_ratio(sail: SpinningSail, alpha_n: Any, law: str = "eq40", shape: TetherShape | None = None) -> Any:
    """Delta/sigma = 1 - sigma1/sigma of a law at pitch ``alpha_n`` (see :func:`torque_removal`).

    Vectorised over ``alpha_n``, no input checks (a kernel of :func:`torque_removal`).

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float or numpy.ndarray
        Pitch angle [rad].
    law : str
        ``"eq40"``, ``"exact"`` or ``"averaged"``.
    shape : TetherShape or None
        Tether shape; default the sail's logarithmic arc, exact tip.

    Returns
    -------
    float or numpy.ndarray
        Delta/sigma [-].
    """
    check_choice("law", law, LAWS)
    t = np.tan(alpha_n) if np.ndim(alpha_n) else math.tan(alpha_n)
    N = sail.N
    if law == "eq40":
        return _eq40_coefficient(sail) * t
    ints = (shape or sail.shape()).integrals()
    factor = 0.25 * N * math.sin(math.pi / N) if law == "exact" else 0.25 * math.pi
    return factor * t * ints.q_m / ints.q_c


def _eq40_coefficient(sail: SpinningSail) -> float:
    """N sin(pi/N) b_l ln2 / (2 [(b_l ln2)^2 + 1]): Eq. (40) is sigma1/sigma = 1 - this * tan(alpha_n)."""
    bl = sail.b_l * math.log(2.0)
    return sail.N * math.sin(math.pi / sail.N) * bl / (2.0 * (bl * bl + 1.0))


class RemovalStatus(IntEnum):
    """Whether a law's voltages exist (:class:`TorqueRemoval`)."""

    OK = 0           #: sigma1 >= 0
    NO_VOLTAGE = 1   #: sigma1 < 0: no tether voltage removes the torque


class RootStatus(IntEnum):
    """How the root of the tether-by-tether balance ended (:class:`RootResult`)."""

    OK = 0               #: root found in [0, 1]
    NO_SIGN_CHANGE = 1   #: the balance does not change sign for sigma1/sigma in [0, 1]


@dataclass(frozen=True, kw_only=True)
class TorqueRemoval:
    """Two-half-sail voltages that remove the torque at pitch ``alpha_n`` (ATT Eq. 40 and variants).

    Parameters
    ----------
    success : bool
        False when sigma1 < 0 (no voltage removes the torque).
    message : str
        What happened.
    law : str
        The law.
    alpha_n : float
        Pitch angle [rad].
    sigma1_ratio : float
        sigma1 / sigma [-].
    sigma2_ratio : float
        sigma2 / sigma = 2 - sigma1/sigma [-].
    V1 : float
        Voltage of the half-sail without the transverse thrust [V].
    V2 : float
        Voltage of the other half-sail [V].
    warning : str
        Above 10 deg of pitch: Sec. 4 assumes small angles.
    """

    success: bool
    message: str
    law: str
    alpha_n: float            # rad
    sigma1_ratio: float       # sigma1 / sigma
    sigma2_ratio: float       # sigma2 / sigma = 2 - sigma1/sigma
    V1: float                 # V, voltage of the half-sail without the transverse thrust
    V2: float                 # V
    warning: str = ""

    @property
    def status(self) -> RemovalStatus:
        """OK, or NO_VOLTAGE when sigma1 < 0."""
        return RemovalStatus.OK if self.success else RemovalStatus.NO_VOLTAGE


def torque_removal(sail: SpinningSail, alpha_n: float, law: str = "eq40",
                   shape: TetherShape | None = None) -> TorqueRemoval:
    """sigma1/sigma, sigma2/sigma and the voltages V1, V2 that hold the sail at ``alpha_n``.

    A pitch angle above 10 deg carries a warning; sigma1 < 0 (no voltage can do it) is a result
    with ``success=False``.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float
        Pitch angle [rad], in [0, 90) deg.
    law : str
        ``"eq40"`` ATT Eq. (40); ``"exact"`` Eq. (24) at the instant of Eq. (33) with the exact
        integrals of ``shape``; ``"averaged"`` the torque averaged over the partition cycle
        cancelled (factor pi/4 for N sin(pi/N)/4).
    shape : TetherShape or None
        Tether shape; default the sail's logarithmic arc, exact tip.

    Returns
    -------
    TorqueRemoval
        The ratios and voltages.

    Raises
    ------
    InputError
        When ``sail`` is not a SpinningSail or ``alpha_n`` is outside its range.
    """
    if not isinstance(sail, SpinningSail):
        raise InputError(f"sail = {sail!r}: must be a SpinningSail")
    a = _pitch(alpha_n)
    d = law_ratio(sail, a, law, shape)
    s1, s2 = 1.0 - d, 1.0 + d
    warn = _small_pitch_warning(a)
    dv = sail.V - sail.V_w
    if s1 < 0.0:
        return TorqueRemoval(success=False, message=f"sigma1/sigma = {s1:.6g} < 0: no tether voltage removes the "
                             f"torque at alpha_n = {math.degrees(a):.4g} deg", law=law, alpha_n=a, sigma1_ratio=s1,
                             sigma2_ratio=s2, V1=math.nan, V2=math.nan, warning=warn)
    msg = f"sigma1/sigma = {s1:.6f}, sigma2/sigma = {s2:.6f} ({law})"
    return TorqueRemoval(success=True, message=msg, law=law, alpha_n=a, sigma1_ratio=s1, sigma2_ratio=s2,
                         V1=sail.V_w + s1 * dv, V2=sail.V_w + s2 * dv, warning=warn)


@dataclass(frozen=True, eq=False, kw_only=True)
class RootResult:
    """sigma1/sigma from the numerical root of the tether-by-tether torque balance.

    Parameters
    ----------
    success : bool
        Whether a root was found in [0, 1].
    message : str
        What happened.
    alpha_n : float
        Pitch angle [rad].
    delta_n : float
        Clock angle of the balance [rad].
    sigma1_ratio : float
        The root sigma1 / sigma [-].
    residual_torque : numpy.ndarray
        (3,) torque at the root in T_B [N m].
    uncontrolled_torque : float
        |T| with equal voltages [N m].
    warning : str
        Above 10 deg of pitch.
    """

    success: bool
    message: str
    alpha_n: float
    delta_n: float
    sigma1_ratio: float
    residual_torque: np.ndarray = field(repr=False)   # (3,) N m at the root, T_B
    uncontrolled_torque: float = 0.0                   # |T| with equal voltages [N m]
    warning: str = ""

    @property
    def status(self) -> RootStatus:
        """OK, or NO_SIGN_CHANGE when no root lies in [0, 1]."""
        return RootStatus.OK if self.success else RootStatus.NO_SIGN_CHANGE


def torque_balance_root(sail: SpinningSail, alpha_n: float, shape: TetherShape | None = None,
                        delta_n: float | None = None) -> RootResult:
    """Solve E = 0 (ATT Eq. 24) for sigma1, sigma2 = 2 sigma - sigma1, with the tether-by-tether torque.

    The torque is integrated along every tether (Eqs. 43-51, ``method="direct"``) at ``delta_n``.
    The residual torque at the root is returned: F (Eq. 25) and G (Eq. 26) vanish with it at the
    instant of Eq. (33), as the paper states.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float
        Pitch angle [rad], in [0, 90) deg.
    shape : TetherShape or None
        Tether shape; default the sail's logarithmic arc, exact tip.
    delta_n : float or None
        Clock angle [rad]; default that of Eq. (33).

    Returns
    -------
    RootResult
        The root; ``success`` False when the balance does not change sign in [0, 1].
    """
    from scipy.optimize import brentq

    a = _pitch(alpha_n)
    d = symmetric_clock_angle(sail.N) if delta_n is None else float(check_finite("delta_n", delta_n))
    shp = shape or sail.shape()
    s = sail.sigma

    def torque(s1_ratio: float) -> np.ndarray:
        sk = half_sail_sigma(sail, d, s1_ratio * s, (2.0 - s1_ratio) * s)
        return tether_loads(sail, a, d, sigma_k=sk, shape=shp).torque

    t_unc = float(np.linalg.norm(torque(1.0)))
    if a == 0.0:
        return RootResult(success=True, message="Sun-facing: no torque to remove", alpha_n=a, delta_n=d,
                          sigma1_ratio=1.0, residual_torque=torque(1.0), uncontrolled_torque=t_unc)
    # solve the larger transverse component (E at the instant of Eq. 33); the other vanishes with it
    i = int(np.argmax(np.abs(torque(1.0)[:2])))

    def e(r: float) -> float:
        return float(torque(r)[i])

    e0, e1 = e(0.0), e(1.0)
    if e0 * e1 > 0:
        return RootResult(success=False, message="no sign change of the balance for sigma1/sigma in [0, 1]",
                          alpha_n=a, delta_n=d, sigma1_ratio=math.nan, residual_torque=np.full(3, math.nan),
                          uncontrolled_torque=t_unc, warning=_small_pitch_warning(a))
    root = brentq(e, 0.0, 1.0, xtol=1e-15, rtol=4 * np.finfo(float).eps)
    return RootResult(success=True, message=f"root sigma1/sigma = {root:.10f}", alpha_n=a, delta_n=d,
                      sigma1_ratio=root, residual_torque=torque(root), uncontrolled_torque=t_unc,
                      warning=_small_pitch_warning(a))


def toivanen_janhunen(sail: SpinningSail, alpha_n: Any) -> np.ndarray:
    """sigma1/sigma of Toivanen & Janhunen's law (ATT Eq. 42).

    (sigma1 - sigma) proportional to -sin(alpha_n)(1 + sin(alpha_n)), with the constant of
    proportionality (not given by ATT) set so that its small-angle slope equals Eq. (40)'s.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float or array_like
        Pitch angle [rad], in [0, 90) deg.

    Returns
    -------
    numpy.ndarray
        sigma1/sigma [-].
    """
    a = np.asarray(check_range("alpha_n", alpha_n, 0.0, 0.5 * math.pi, hi_open=True, unit="rad"), dtype=float)
    kappa = _eq40_coefficient(sail)
    return 1.0 - kappa * np.sin(a) * (1.0 + np.sin(a))


@dataclass(frozen=True, eq=False)
class PartitionAverage:
    """The tether-by-tether torque under a law, averaged over the partition cycle, at pitch alpha_n.

    Parameters
    ----------
    alpha_n : float
        Pitch angle [rad].
    sigma1_ratio : float
        sigma1 / sigma of the law [-].
    residual_fraction : float
        Mean torque along k x r_hat over the uncontrolled one (0: removed) [-].
    predicted_fraction : float
        The closed form 1 - (Delta/sigma) / (Delta/sigma of "averaged") [-].
    ripple_fraction : float
        Largest instantaneous torque over the uncontrolled one [-].
    phases : numpy.ndarray
        Partition phases phi_s [rad].
    torque_e : numpy.ndarray
        (n, 3) torque in (e1, e2, k) [N m].
    """

    alpha_n: float
    sigma1_ratio: float
    residual_fraction: float    # mean torque along k x r_hat over the uncontrolled one (0: removed)
    predicted_fraction: float   # the closed form 1 - (Delta/sigma) / (Delta/sigma of "averaged")
    ripple_fraction: float      # largest instantaneous torque over the uncontrolled one
    phases: np.ndarray = field(repr=False)          # partition phases phi_s [rad]
    torque_e: np.ndarray = field(repr=False)        # (n, 3) torque in (e1, e2, k) [N m]


def partition_average(sail: SpinningSail, alpha_n: float, sigma1_ratio: float, shape: TetherShape | None = None,
                      n_phase: int = 16) -> PartitionAverage:
    """Average of the tether-by-tether torque over the partition phase phi_s in (-pi/N, pi/N).

    Gauss-Legendre on ``n_phase`` nodes, the torque by direct quadrature with the voltages of
    ``sigma1_ratio``, resolved on e1 = r_hat's projection on the sail plane (unit), e2 = k x e1, k.

    Parameters
    ----------
    sail : SpinningSail
        The sail.
    alpha_n : float
        Pitch angle [rad], in (0, 90) deg.
    sigma1_ratio : float
        sigma1 / sigma [-], in [0, 2].
    shape : TetherShape or None
        Tether shape; default the sail's logarithmic arc, exact tip.
    n_phase : int
        Nodes of the average.

    Returns
    -------
    PartitionAverage
        The averaged torque.

    Raises
    ------
    InputError
        When ``alpha_n`` is 0 (no torque to remove) or an input is outside its range.
    """
    a = _pitch(alpha_n)
    if a == 0.0:
        raise InputError("alpha_n = 0: a Sun-facing sail has no torque to remove")
    r1 = float(check_range("sigma1_ratio", sigma1_ratio, 0.0, 2.0))
    shp = shape or sail.shape()
    N = sail.N
    xg, wg = np.polynomial.legendre.leggauss(int(n_phase))
    phases = xg * math.pi / N
    d_sym = symmetric_clock_angle(N)
    s = sail.sigma
    t_unc = tether_loads(sail, a, d_sym, shape=shp).torque
    e2_unc = float(np.hypot(t_unc[0], t_unc[1]))
    out = np.empty((len(phases), 3))
    for i, ph in enumerate(phases):
        d = d_sym - ph
        sk = half_sail_sigma(sail, d, r1 * s, (2.0 - r1) * s)
        t = tether_loads(sail, a, d, sigma_k=sk, shape=shp).torque
        e1 = np.array([math.cos(d), math.sin(d), 0.0])
        e2 = np.array([-math.sin(d), math.cos(d), 0.0])
        out[i] = [t @ e1, t @ e2, t[2]]
    mean = 0.5 * np.sum(wg[:, None] * out, axis=0)
    ratio_avg = law_ratio(sail, a, "averaged", shp)
    return PartitionAverage(a, r1, float(mean[1] / e2_unc), 1.0 - (1.0 - r1) / ratio_avg,
                            float(np.max(np.linalg.norm(out, axis=1)) / e2_unc), phases, out)


@dataclass(frozen=True, eq=False)
class RemovalCurves:
    """sigma1/sigma against pitch angle for several sails (ATT Fig. 9).

    Parameters
    ----------
    alpha_n : numpy.ndarray
        (m,) pitch angles [rad].
    labels : tuple of str
        The sails' names.
    eq40 : numpy.ndarray
        (n_sails, m) sigma1/sigma of Eq. (40) [-].
    toivanen : numpy.ndarray
        (n_sails, m) Eq. (42) scaled [-].
    alpha_root : numpy.ndarray
        (p,) pitch angles of the numerical root [rad].
    root : numpy.ndarray
        (n_sails, p) sigma1/sigma of the tether-by-tether balance [-].
    """

    alpha_n: np.ndarray = field(repr=False)       # (m,) rad
    labels: tuple[str, ...]
    eq40: np.ndarray = field(repr=False)          # (n_sails, m)
    toivanen: np.ndarray = field(repr=False)      # (n_sails, m)
    alpha_root: np.ndarray = field(repr=False)    # (p,) rad
    root: np.ndarray = field(repr=False)          # (n_sails, p)

    def columns(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {"alpha_n_deg": np.degrees(self.alpha_n)}
        for i, lab in enumerate(self.labels):
            out[f"sigma1_ratio_eq40[{lab}]"] = self.eq40[i]
            out[f"sigma1_ratio_eq42[{lab}]"] = self.toivanen[i]
        return out


def removal_curves(sails: dict[str, SpinningSail], alpha_n: Any, alpha_root: Any = ()) -> RemovalCurves:
    """:class:`RemovalCurves` for named sails over pitch angles (ATT Fig. 9).

    Parameters
    ----------
    sails : dict of str to SpinningSail
        Named sails.
    alpha_n : array_like
        Pitch angles [rad], in [0, 90) deg.
    alpha_root : array_like
        Pitch angles at which the tether-by-tether root is solved [rad].

    Returns
    -------
    RemovalCurves
        The curves.
    """
    a = np.asarray(check_range("alpha_n", alpha_n, 0.0, 0.5 * math.pi, hi_open=True, unit="rad"), dtype=float)
    ar = np.atleast_1d(np.asarray(check_range("alpha_root", alpha_root, 0.0, 0.5 * math.pi, hi_open=True,
                                              unit="rad"), dtype=float)) if len(np.atleast_1d(alpha_root)) else np.zeros(0)
    labels = tuple(sails)
    eq40 = np.array([[1.0 - law_ratio(s, x, "eq40") for x in a] for s in sails.values()])
    tj = np.array([toivanen_janhunen(s, a) for s in sails.values()])
    root = np.array([[torque_balance_root(s, x).sigma1_ratio for x in ar] for s in sails.values()]).reshape(len(sails), len(ar))
    return RemovalCurves(a, labels, eq40, tj, ar, root)
