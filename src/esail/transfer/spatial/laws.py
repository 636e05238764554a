"""The maximised Hamiltonian of the 3-D minimum-time problem and its control laws.

Cartesian state and costate (canonical units, 1 au, GM_sun = 1)::

    y = (x, y, z, vx, vy, vz, lam_x, lam_y, lam_z, lam_vx, lam_vy, lam_vz)   (STATE_NAMES)

    H = lam_r . v - lam_v . r / r^3 + H',   H' = a_c (r_E/r)^n tau lam_v . g

Every thrust model here (Quarta & Mengali 2016, Sec. 2; the refined model is 3-D by
construction) gives a thrust in the plane of the Sun line r_hat and the sail normal, whose size
depends only on the cone angle. Maximising H' over the attitude therefore puts the thrust in
the plane of r_hat and the primer vector lam_v, and the planar law applies in that plane with
the primer cone angle delta in [0, pi] (Eq. 23 with |sin delta|)::

    lam_rad = lam_v . r_hat,  lam_perp = |lam_v - lam_rad r_hat|,  delta = atan2(lam_perp, lam_rad)

On a mode of a planar law (:class:`esail.transfer.hamiltonian.Mode`) the maximum is
``k0_r lam_rad + |k0_theta| lam_perp + k1 |lam_v|`` (the planar modes with delta < 0 fold onto
those with delta > 0). The ideal photon sail (thrust along the normal, a_c (r_E/r)^2
cos^2(pitch)) thrusts with the classical optimal pitch,
tan(alpha*) = 2 sin(delta)/(3 cos(delta) + sqrt(9 cos^2(delta) + 8 sin^2(delta))); written with
P = lam_perp^2 its maximised H' is a smooth function of (lam_rad, P) away from the anti-Sun
primer, so one expression covers every other attitude.

At the anti-Sun primer (lam_rad < 0, P = 0) the photon H' goes as (4/27) P^(3/2) / lam_rad^2,
which is not analytic in the state where P is the square of a signed quantity crossing zero: on
every coplanar extremal whose primer turns through the sunward direction. A Taylor step across
that point has an error its own estimate does not see, and so do steps that pass within ~1e-4 rad
of it (measured on a 0.83 au extremal, against DOP853 at rtol 1e-13: 1e-6 through the point,
4e-7 and 1e-8 at 5e-5 and 1.7e-4 rad, 5e-13 at 1.7e-3 rad). So the photon law has a second mode,
a coast inside the cone of half-angle :data:`PHOTON_TIP_CONE` about the anti-Sun direction,
entered and left by the modes' exit events like a switch of the E-sail laws, with the tangents'
saltation there: the coast's H has no P^(3/2), and the integration restarts on the cone's edge,
where the photon H' is analytic. Inside the cone the optimal thrust is at most
(4/9) PHOTON_TIP_CONE^2 a_c (r_E/r)^2 (4.4e-7 a_c) and H' at most (4/27) PHOTON_TIP_CONE^3 |lam_v|
(1.5e-10 |lam_v|): the boundary residual at fixed unknowns moves by ~1e-10, the flight time by
less than the shooting tolerance (docs/transfer.md).
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..hamiltonian import ControlLaw, RadialLaw, law_for
from ...errors import InputError, check_range

__all__ = ["STATE_NAMES", "N_STATE", "PAR_NAMES", "SpatialMode", "SpatialLaw", "spatial_law",
           "spatial_hamiltonian", "exit_event", "primer_split", "photon_pitch", "PHOTON_TIP_CONE"]

STATE_NAMES = ("x", "y", "z", "vx", "vy", "vz", "lx", "ly", "lz", "lvx", "lvy", "lvz")
N_STATE = len(STATE_NAMES)
PAR_NAMES = ("a_c", "k0_r", "k0_p", "k1", "e_r", "e_p", "e_abs")
N_PAR = len(PAR_NAMES)
KINDS = ("axial", "perp", "photon", "off")
#: Half-angle [rad] of the cone about the anti-Sun direction in which the photon law coasts (the
#: module docstring): small enough that the thrust left out (4.4e-7 a_c at most) moves an extremal
#: by less than the shooting tolerance, large enough that the Taylor steps outside it are accurate.
PHOTON_TIP_CONE = 1e-3
#: The coast's own half-angle, 0.1% wider: an arc whose exit event is exactly zero where it starts
#: misses a zero within its first Taylor step (heyoka 7, measured: g = x (2a - x) from x = 0
#: never stops at x = 2a), and the coast's event is the negative of the one that started it.
_PHOTON_COAST_CONE = 1.001 * PHOTON_TIP_CONE


def primer_split(y: Sequence[Any], ops: Any) -> tuple[Any, Any, Any, Any]:
    """(r, lam_rad, P = lam_perp^2, |lam_v|) of a state ``y`` (floats or expressions).

    Parameters
    ----------
    y : sequence
        :data:`STATE_NAMES` (at least the first 12 entries).
    ops : object
        The operations of :mod:`esail.core.propagate`.

    Returns
    -------
    tuple
        The radius, the primer's radial component, the square of its perpendicular part and
        its magnitude.
    """
    x, yy, z = y[0], y[1], y[2]
    lvx, lvy, lvz = y[9], y[10], y[11]
    r2 = x * x + yy * yy + z * z
    r = ops.sqrt(r2)
    lam2 = lvx * lvx + lvy * lvy + lvz * lvz
    dot = x * lvx + yy * lvy + z * lvz
    cx, cy, cz = yy * lvz - z * lvy, z * lvx - x * lvz, x * lvy - yy * lvx
    perp2 = (cx * cx + cy * cy + cz * cz) / r2      # |r x lam_v|^2 / r^2: never negative
    return r, dot / r, perp2, ops.sqrt(lam2)


def spatial_hamiltonian(y: Sequence[Any], p: Sequence[Any], ops: Any, exponent: float = 1.0,
                        kind: str = "linear") -> Any:
    """The maximised Hamiltonian H* on one mode of a 3-D law.

    Parameters
    ----------
    y : sequence
        :data:`STATE_NAMES`, canonical.
    p : sequence
        (a_c r_E^n, k0_r, k0_p, k1, ...) canonical; the photon kind uses only p[0].
    ops : object
        The operations of :mod:`esail.core.propagate` (or its differentiating wrapper).
    exponent : float
        The thrust falls off as (r_E/r)^exponent.
    kind : str
        "axial" (k0_r lam_rad + k1 |lam_v|: no lam_perp, smooth where the primer is radial),
        "perp" (k0_r lam_rad + k0_p lam_perp, on modes where lam_perp > 0), "photon", "off"
        (a coast: no thrust term), or "smooth" (the on-off law smoothed, :meth:`SpatialLaw.smoothed`:
        the switching function S = k0_r lam_rad + k1 |lam_v| enters as (S + sqrt(S^2 + eps^2)) / 2
        with eps = k0_p, so the throttle (1 + S / sqrt(S^2 + eps^2)) / 2 goes from 0 to 1 smoothly).

    Returns
    -------
    Any
        H* (canonical).
    """
    x, yy, z, vx, vy, vz, lx, ly, lz, lvx, lvy, lvz = y[:N_STATE]
    r, lam_rad, perp2, lam = primer_split(y, ops)
    inv_r = 1.0 / r
    inv_r3 = inv_r * inv_r * inv_r
    h_ballistic = lx * vx + ly * vy + lz * vz - (lvx * x + lvy * yy + lvz * z) * inv_r3
    scale = inv_r if exponent == 1.0 else inv_r * inv_r if exponent == 2.0 else inv_r ** float(exponent)
    if kind == "photon":
        h_prime = p[0] * scale * _photon_h(lam_rad, perp2, ops)
    elif kind == "off":     # no thrust term at all: |lam_v| would limit the Taylor steps where lam_v -> 0
        return h_ballistic
    elif kind == "perp":
        h_prime = p[0] * scale * (p[1] * lam_rad + p[2] * ops.sqrt(perp2))
    elif kind == "smooth":      # 0.5 (S + sqrt(S^2 + eps^2)), a smooth max(S, 0), S the switching function
        s_fn = p[1] * lam_rad + p[3] * lam
        h_prime = p[0] * scale * 0.5 * (s_fn + ops.sqrt(s_fn * s_fn + p[2] * p[2]))
    else:
        h_prime = p[0] * scale * (p[1] * lam_rad + p[3] * lam)
    return h_ballistic + h_prime


def _photon_h(lam_rad: Any, perp2: Any, ops: Any) -> Any:
    """max over the pitch of cos^2(alpha) (lam_rad cos(alpha) + lam_perp sin(alpha)), P = lam_perp^2.

    With s = sqrt(9 lam_rad^2 + 8 P) and u = s + 3 lam_rad, the optimal pitch has
    tan(alpha*) = 2 lam_perp / u and cos^2(alpha*) = 2 u / (3 (s + lam_rad)), so the maximum is
    (2/3)^(3/2) / 4 u^(3/2) / sqrt(s + lam_rad). On the sunward side u = 8 P / (s - 3 lam_rad) is
    small and s + 3 lam_rad cancels; u = (w^2 + 8 P) / (2 s) with w = s + 3 lam_rad is the same
    number (u (s - 3 lam_rad) = 8 P) to a relative 1e-16 everywhere, in the Taylor coefficients
    too (w enters squared), and s + lam_rad >= 2 |lam_rad| never cancels.
    """
    s = ops.sqrt(9.0 * lam_rad * lam_rad + 8.0 * perp2)
    w = s + 3.0 * lam_rad
    u = (w * w + 8.0 * perp2) / (2.0 * s)
    return _PHOTON_C * u * ops.sqrt(u / (s + lam_rad))


_PHOTON_C = math.sqrt(8.0 / 27.0) / 4.0     # (2/3)^(3/2) / 4


def exit_event(y: Sequence[Any], p: Sequence[Any], ops: Any, perp: bool) -> Any:
    """The exit event g = e_r lam_rad [+ e_p lam_perp] - e_abs |lam_v| of a mode (positive on
    it, zero at its ends); the lam_perp term only where the mode's centre is off the Sun line.

    Parameters
    ----------
    y : sequence
        :data:`STATE_NAMES`.
    p : sequence
        The mode's parameters (the event coefficients are p[4:7]).
    ops : object
        The operations of :mod:`esail.core.propagate`.
    perp : bool
        Whether the event has the lam_perp term.

    Returns
    -------
    Any
        g.
    """
    _r, lam_rad, perp2, lam = primer_split(y, ops)
    g = p[4] * lam_rad - p[6] * lam
    return g + p[5] * ops.sqrt(perp2) if perp else g


def photon_pitch(delta: Any) -> np.ndarray:
    """The ideal sail's optimal pitch [rad] for primer cone angle(s) ``delta`` in [0, pi].

    Parameters
    ----------
    delta : float or array_like
        Primer cone angle [rad].

    Returns
    -------
    numpy.ndarray
        alpha* [rad], from tan(alpha*) = 2 sin(delta)/(3 cos(delta) + sqrt(9 cos^2 + 8 sin^2))
        (the form without the cancellation of the textbook one near delta = 0).
    """
    d = np.asarray(delta, dtype=float)
    c, s = np.cos(d), np.abs(np.sin(d))
    q = 3.0 * c + np.sqrt(9.0 * c * c + 8.0 * s * s)
    return np.arctan2(2.0 * s, q)


@dataclass(frozen=True)
class SpatialMode:
    """One arc of a 3-D law: delta in [centre - half_width, centre + half_width] within [0, pi].

    Parameters
    ----------
    name : str
        The mode's name.
    tau : float
        Throttle (0 or 1).
    k0_r, k0_p, k1 : float
        H' = a_c (r_E/r)^n (k0_r lam_rad + k0_p lam_perp + k1 |lam_v|) on the mode ("linear").
    centre, half_width : float
        The arc of delta [rad].
    kind : str
        The form of H' on the mode (:func:`spatial_hamiltonian`).
    perp_event : bool
        Whether the exit event has a lam_perp term (:func:`exit_event`).
    """

    name: str
    tau: float
    k0_r: float
    k0_p: float
    k1: float
    centre: float
    half_width: float
    kind: str = "axial"
    perp_event: bool = False

    @functools.cached_property
    def event(self) -> tuple[float, float, float]:
        if self.half_width >= math.pi:
            return 0.0, 0.0, -1.0          # never zero: g = |lam_v|
        s = math.sin(self.centre) if self.perp_event else 0.0
        return math.cos(self.centre), s, math.cos(self.half_width)

    @property
    def system(self) -> tuple[str, bool]:
        """The compiled system the mode runs on: (kind, perp_event)."""
        return self.kind, self.perp_event

    def pars(self, a_c_nd: float) -> list[float]:
        return [a_c_nd, self.k0_r, self.k0_p, self.k1, *self.event]


def _fold(m: Any) -> SpatialMode:
    """The 3-D mode of a planar mode with centre in [0, pi]."""
    on_axis = abs(math.sin(m.centre)) < 1e-12
    if m.k1 != 0.0 and m.k0_theta != 0.0:
        raise InputError(f"mode {m.name!r}: a law with both k0_theta and k1 has no 3-D form here")
    kind = "off" if m.tau == 0.0 else "perp" if m.k0_theta != 0.0 else "axial"
    return SpatialMode(m.name.rstrip("+"), m.tau, m.k0_r, abs(m.k0_theta), m.k1, abs(m.centre), m.half_width,
                       kind, not on_axis)


class SpatialLaw:
    """A 3-D minimum-time control law: the folded modes of a planar law, or the photon sail's.

    Parameters
    ----------
    planar : ControlLaw or None
        The planar law folded onto delta in [0, pi] (None: the ideal photon sail).
    name : str
        The law's name.
    """

    def __init__(self, planar: ControlLaw | None, name: str = "") -> None:
        self.planar = planar
        if planar is None:
            self.name = name or "photon"
            self.exponent = 2.0
            self.kind = "photon"
            self.modes: tuple[SpatialMode, ...] = (
                SpatialMode("on", 1.0, 0.0, 0.0, 0.0, 0.0, math.pi - PHOTON_TIP_CONE, "photon"),
                SpatialMode("anti-Sun coast", 0.0, 0.0, 0.0, 0.0, math.pi, _PHOTON_COAST_CONE, "off"))
        else:
            self.name = name or planar.name
            self.exponent = float(planar.exponent)
            folded = sorted((m for m in planar.modes if m.centre >= -1e-12), key=lambda m: m.centre)
            self.modes = tuple(_fold(m) for m in folded)
        self.kind = self.modes[0].kind

    def mode_index(self, delta: float) -> int:
        """The mode whose arc holds ``delta`` [rad] (in [0, pi])."""
        best, best_val = 0, -math.inf
        for i, m in enumerate(self.modes):
            val = math.cos(delta - m.centre) - math.cos(m.half_width)
            if val > best_val:
                best, best_val = i, val
        return best

    def neighbour(self, i: int, upper: bool) -> int:
        """The mode entered when leaving mode ``i`` through its upper (or lower) end."""
        return min(max(i + (1 if upper else -1), 0), len(self.modes) - 1)

    @property
    def thrust_off_angle(self) -> float:
        """delta [rad] above which the thrust is off (pi: never)."""
        return math.pi - PHOTON_TIP_CONE if self.planar is None else self.planar.thrust_off_angle

    @property
    def transverse_max(self) -> float:
        """Largest thrust component across the Sun line, over a_c (r_E/r)^n."""
        return 2.0 / (3.0 * math.sqrt(3.0)) if self.planar is None else self.planar.transverse_max

    def controls(self, delta: Any) -> dict[str, np.ndarray]:
        """Optimal controls at primer cone angle(s) ``delta`` in [0, pi]: tau, alpha (thrust cone
        angle), alpha_n (pitch), a_r, a_p (thrust components along r_hat and across it, towards
        the primer, over a_c (r_E/r)^n).

        Parameters
        ----------
        delta : float or array_like
            Primer cone angle [rad].

        Returns
        -------
        dict
            Arrays of the controls.
        """
        d = np.abs(np.asarray(delta, dtype=float))
        if self.planar is not None:
            c = self.planar.controls(d)
            return {"tau": c["tau"], "alpha": np.abs(c["alpha"]), "alpha_n": np.abs(c["alpha_n"]),
                    "a_r": c["a_r"], "a_p": np.abs(c["a_theta"])}
        a = photon_pitch(d)
        mag = np.cos(a) ** 2
        on = (d < math.pi - PHOTON_TIP_CONE).astype(float)
        return {"tau": on, "alpha": a, "alpha_n": a, "a_r": on * mag * np.cos(a), "a_p": on * mag * np.sin(a)}

    def smoothed(self, eps: float) -> "SpatialLaw":
        """This on-off law with its switch smoothed: one mode of kind "smooth" that never exits
        (:func:`spatial_hamiltonian`), the throttle (1 + S / sqrt(S^2 + eps^2)) / 2 of the switching
        function S; eps -> 0 gives the law back. For continuations across the birth or death of a
        coast arc, where the bang-off shooting function is not differentiable.

        Parameters
        ----------
        eps : float
            The smoothing width, canonical (S is of the order of |lam_v| = 1 at the departure), > 0.

        Returns
        -------
        SpatialLaw
            The smoothed law (same name with " (smoothed)", exponent and planar law).

        Raises
        ------
        InputError
            For a law other than a full-thrust mode and a coast (the classical cone limit, the
            photon sail) or eps <= 0.
        """
        check_range("eps", eps, 0.0, lo_open=True)
        on = [m for m in self.modes if m.kind == "axial" and m.tau == 1.0]
        if len(self.modes) != 2 or len(on) != 1 or not any(m.kind == "off" for m in self.modes):
            raise InputError(f"law = {self.name!r}: only a law of one thrust mode and a coast can be smoothed")
        law = copy.copy(self)
        law.name = f"{self.name} (smoothed)"
        law.modes = (SpatialMode("smooth", 1.0, on[0].k0_r, float(eps), on[0].k1, 0.0, math.pi, "smooth"),)
        law.kind = "smooth"
        return law

    def describe(self) -> str:
        """The law in words."""
        return "ideal photon sail (optimal pitch)" if self.planar is None else self.planar.describe()


def spatial_law(model: Any, alpha_max: float | None = None, a_c: float | None = None) -> tuple[SpatialLaw, float]:
    """The 3-D law of a thrust model and its a_c [m/s^2].

    Parameters
    ----------
    model : str, ThrustModel, ControlLaw or SpatialLaw
        "refined", "circle", "classical", "radial" or "photon", a thrust-model instance, or a law.
    alpha_max : float or None
        The classical law's cone limit [rad] (None: the model's).
    a_c : float or None
        The characteristic acceleration [m/s^2] (needed with a name or a law).

    Returns
    -------
    tuple
        (SpatialLaw, a_c).

    Raises
    ------
    InputError
        For an unknown model.
    """
    if isinstance(model, SpatialLaw):
        return model, a_c
    name = model if isinstance(model, str) else getattr(model, "control_law", None)
    if name == "photon":
        if alpha_max is not None:
            raise InputError(f"alpha_max = {alpha_max!r}: only the classical model takes alpha_max")
        return SpatialLaw(None), (a_c if isinstance(model, str) else model.a_c)
    if name == "radial":   # the planar solver refuses it (no circle-to-circle transfer is reachable)
        return SpatialLaw(RadialLaw(7.0 / 6.0 if isinstance(model, str) else model.exponent)), \
            (a_c if isinstance(model, str) else model.a_c)
    planar, a = law_for(model, alpha_max, a_c)
    return SpatialLaw(planar), a
