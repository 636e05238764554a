"""The attitude analysis as the command and the registry run it: ``run(spec)`` and ``write_outputs``.

:func:`run` takes a validated :class:`~esail.attitude.scenario.AttitudeScenario` and returns an
:class:`AttitudeRun`: the free motion (ATT Eqs. 11-20) with its periods, the torque-removal table
(Eq. 40, Fig. 9) and, when the scenario asks for it, the closed loop that holds the pitch angle;
:func:`write_outputs` writes its tables, figures and ``summary.json``. The numerical modules are
imported when :func:`run` is called, so importing this module (as the registry does) stays cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..registry import Analysis

__all__ = ["ANALYSIS", "AttitudeRun", "run", "write_outputs"]

ANALYSIS = Analysis(name="attitude", package="esail.attitude",
                    title="Attitude of a spinning E-sail with curved tethers; torque removal",
                    aliases=(), papers=("ATT",))


@dataclass(frozen=True, kw_only=True)
class AttitudeRun:
    """What :func:`run` computed for an attitude scenario.

    Parameters
    ----------
    spec : AttitudeScenario
        The validated scenario.
    source : str
        Where the scenario came from (a file, ``command line``), for the file headers.
    sail : SpinningSail
        The sail.
    label : str
        The sail's name in tables and figures (the case, or N and L).
    history : AttitudeHistory
        The free motion.
    periods : dict
        ``linear`` (:class:`~esail.attitude.LinearPeriods`), ``measured``
        (:class:`~esail.attitude.PeriodMeasurement`) and ``exact``
        (:class:`~esail.attitude.HeavyTopPeriods` or None).
    alphas : numpy.ndarray
        Pitch angles of the removal table [rad].
    roots : numpy.ndarray
        The pitch angles at which the tether-by-tether root is solved [rad] (at most 50).
    curves : RemovalCurves
        sigma1/sigma against pitch angle.
    closed : ClosedLoopHistory or None
        The closed loop, when the scenario has ``[control]``.
    summary : dict
        The content of ``summary.json``.
    """

    spec: Any
    source: str
    sail: Any
    label: str
    history: Any
    periods: dict[str, Any]
    alphas: Any
    roots: Any
    curves: Any
    closed: Any
    summary: dict[str, Any]

    @property
    def success(self) -> bool:
        """Whether the free motion (and the closed loop, if any) was integrated over its span."""
        return bool(self.history.success and (self.closed is None or self.closed.success))

    @property
    def status(self) -> Any:
        """The status of the free motion, or of the closed loop when the free motion succeeded."""
        if not self.history.success or self.closed is None:
            return self.history.status
        return self.closed.status

    @property
    def message(self) -> str:
        """How the run ended (the free motion's message, then the closed loop's)."""
        return self.history.message if self.closed is None else f"{self.history.message}; {self.closed.message}"


def _free_motion(spec: Any, sail: Any) -> tuple[Any, dict[str, Any]]:
    """The uncontrolled history and its periods (linear, measured and, from rest, exact)."""
    from ..errors import EsailError
    from .dynamics import simulate_attitude
    from .periods import heavy_top_periods, linear_periods, measure_periods

    init = spec.initial_si()
    hist = simulate_attitude(sail, spec.duration(), num=spec.run.num, form=spec.run.form, torque=spec.run.torque,
                             rtol=spec.run.rtol, **init)
    if not hist.success and len(hist.t) < 2:
        raise EsailError(f"attitude simulation failed: {hist.message}")
    exact = None
    if init["alpha_n0"] > 0 and init["Omega0"] == (0.0, 0.0) and init["alpha_n0"] < math.pi:
        exact = heavy_top_periods(hist.h, sail.lam, sail.omega, init["alpha_n0"])
    return hist, {"linear": linear_periods(hist.h, sail.lam, sail.omega), "measured": measure_periods(hist),
                  "exact": exact}


def _closed_loop(spec: Any, sail: Any) -> Any:
    """The closed loop of ``[control]`` (None without it); the pitch to hold is checked by the scenario."""
    from ..constants import HOUR
    from . import closed_loop as ctl

    c = spec.control
    if c is None:
        return None
    init = spec.initial_si()
    d0 = ctl.zero_drift_clock_angle(sail.N, init["delta_n0"]) if c.start == "zero-drift" else init["delta_n0"]
    return ctl.simulate_torque_removal(sail, None if c.duration_h is None else c.duration_h * HOUR,
                                       alpha_n=spec.hold_pitch(), delta_n0=d0, law=c.law, num=c.num, label=c.law)


def run(spec: Any, *, source: str = "command line") -> AttitudeRun:
    """Run an attitude scenario: free motion, removal table and the optional closed loop.

    Parameters
    ----------
    spec : AttitudeScenario
        The validated scenario.
    source : str
        Where it came from, for the headers of the written files.

    Returns
    -------
    AttitudeRun
        Everything :func:`write_outputs` writes and the command prints.

    Raises
    ------
    EsailError
        When the free motion could not be integrated at all (fewer than two samples).
    """
    import numpy as np

    from ..constants import DEG
    from . import control as ctl

    sail = spec.sail.build()
    hist, periods = _free_motion(spec, sail)
    alphas = np.linspace(0.0, spec.removal.alpha_max_deg, spec.removal.num) * DEG
    label = spec.sail.case or f"N={sail.N}, L={sail.L / 1e3:g} km"
    roots = alphas[1:] if len(alphas) <= 51 else alphas[np.unique(np.linspace(1, len(alphas) - 1, 50).astype(int))]
    curves = ctl.removal_curves({label: sail}, alphas, roots)
    closed = _closed_loop(spec, sail)
    return AttitudeRun(spec=spec, source=source, sail=sail, label=label, history=hist, periods=periods,
                       alphas=alphas, roots=roots, curves=curves, closed=closed,
                       summary=_summary(spec, sail, hist, periods, closed))


def _summary(spec: Any, sail: Any, hist: Any, periods: dict[str, Any], closed: Any) -> dict[str, Any]:
    """The content of summary.json."""
    import numpy as np

    from .. import __version__
    from ..constants import DEG, HOUR
    from . import control as ctl

    lin, meas, exact = periods["linear"], periods["measured"], periods["exact"]
    summary: dict[str, Any] = {
        "esail": __version__, "sail": sail.summary(), "warnings": list(hist.warnings),
        "free": {"success": hist.success, "message": hist.message, "form": hist.form, "torque": hist.torque_model,
                 "duration_s": float(hist.t[-1]), "h": hist.h,
                 "alpha_n_min_deg": float(np.min(hist.alpha_n) / DEG),
                 "alpha_n_max_deg": float(np.max(hist.alpha_n) / DEG),
                 "pitch_period_s": {"measured": meas.nutation, "linear": lin.pitch,
                                    "exact": exact.nutation if exact else None},
                 "precession_period_s": {"measured": meas.precession, "linear": lin.precession,
                                         "exact": exact.precession if exact else None},
                 "nutation_inertial_period_s": lin.nutation_inertial, "period_message": meas.message,
                 "invariant_drift": {"sun_line_momentum": hist.sun_line_momentum_drift, "energy": hist.energy_drift,
                                     "spin_rate": hist.spin_drift}},
    }
    a0 = spec.initial_si()["alpha_n0"]
    if 0.0 < a0 < 0.5 * math.pi:
        rem = ctl.torque_removal(sail, a0)
        root = ctl.torque_balance_root(sail, a0)
        summary["removal_at_alpha_n0"] = {"sigma1_ratio_eq40": rem.sigma1_ratio, "sigma2_ratio_eq40": rem.sigma2_ratio,
                                          "V1_kv": rem.V1 / 1e3, "V2_kv": rem.V2 / 1e3,
                                          "sigma1_ratio_root": root.sigma1_ratio, "warning": rem.warning}
    if closed is not None:
        summary["closed_loop"] = {
            "success": closed.success, "message": closed.message, "law": closed.law,
            "sigma1_ratio": closed.sigma1_ratio, "start_phase_pi_over_N": closed.start_phase * sail.N / math.pi,
            "pitch_offset_deg": closed.pitch_offset / DEG, "pitch_range_deg": closed.pitch_range / DEG,
            "drift_deg_h": closed.drift_rate / DEG * HOUR, "predicted_drift_deg_h": closed.predicted_drift_rate / DEG * HOUR,
            "thrust_change": closed.thrust_change, "spin_change": closed.spin_change,
            "residual_fraction": closed.residual_fraction, "warnings": list(closed.warnings)}
    return summary


def write_outputs(run_: AttitudeRun, directory: Path) -> list[Path]:
    """Write the tables, figures and summary of a run into ``directory``.

    Parameters
    ----------
    run_ : AttitudeRun
        What :func:`run` returned.
    directory : pathlib.Path
        An existing (empty) directory; the command makes it atomically.

    Returns
    -------
    list of pathlib.Path
        history.csv, attitude.png, thrust.png, removal.csv, removal.png, summary.json and, with a
        closed loop, closed_loop.csv and closed_loop.png (in the order the command lists them).
    """
    import json

    import numpy as np

    from .. import __version__
    from ..constants import DEG, RPH
    from ..io import write_csv

    sail, hist, curves, closed = run_.sail, run_.history, run_.curves, run_.closed
    alphas, roots = run_.alphas, run_.roots
    head = [f"esail {__version__} attitude ({run_.source})",
            f"sail: N = {sail.N}, L = {sail.L:g} m, omega = {sail.omega / RPH:.6g} rph, V = {sail.V:g} V, "
            f"I_t = {sail.I_t:g} kg m^2, lambda = {sail.lam:g}; h = {hist.h:.6g}, form {hist.form}, torque {hist.torque_model}",
            hist.message]
    write_csv(directory / "history.csv", hist.columns(), head)
    root_col = np.full(len(alphas), np.nan)
    root_col[np.searchsorted(alphas, roots)] = curves.root[0]
    root_col[0] = 1.0
    write_csv(directory / "removal.csv", {"alpha_n_deg": curves.alpha_n / DEG, "sigma1_ratio_eq40": curves.eq40[0],
                                          "sigma1_ratio_root": root_col, "sigma1_ratio_eq42": curves.toivanen[0]},
              head[:2] + ["eq40: ATT Eq. (40); root: tether-by-tether balance at Eq. (33) (at most 50 rows, "
                          "nan elsewhere); eq42: Toivanen-Janhunen scaled to Eq. (40)'s small-angle slope"])
    _figures(directory, hist, curves, closed)
    if closed is not None:
        write_csv(directory / "closed_loop.csv", closed.columns(), head[:2] + [closed.message])
    (directory / "summary.json").write_text(json.dumps(run_.summary, indent=2, default=float))
    names = ["history.csv", "attitude.png", "thrust.png", "removal.csv", "removal.png", "summary.json"]
    if closed is not None:
        names += ["closed_loop.csv", "closed_loop.png"]
    return [directory / n for n in names]


def _figures(tmp: Path, hist: Any, curves: Any, closed: Any) -> None:
    """attitude.png, thrust.png, removal.png and, with a closed loop, closed_loop.png."""
    import matplotlib

    matplotlib.use("Agg")
    from ..plotting import new_axes
    from ..plotting.attitude import (
        plot_axis, plot_closed_loop_azimuth, plot_closed_loop_pitch, plot_pitch, plot_removal, plot_thrust,
    )

    fig, (a, b) = new_axes(2)
    plot_pitch(hist, ax=a)
    plot_axis(hist, ax=b)
    fig.savefig(tmp / "attitude.png", dpi=110)
    fig, (a,) = new_axes(1)
    plot_thrust(hist, ax=a)
    fig.savefig(tmp / "thrust.png", dpi=110)
    fig, (a,) = new_axes(1)
    plot_removal(curves, ax=a)
    fig.savefig(tmp / "removal.png", dpi=110)
    if closed is not None:
        fig, (a, b) = new_axes(2)
        plot_closed_loop_pitch([closed], ax=a)
        plot_closed_loop_azimuth([closed], ax=b)
        fig.savefig(tmp / "closed_loop.png", dpi=110)
