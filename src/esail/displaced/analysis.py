"""The displaced-orbit analysis as the command and the registry run it: ``run(spec)`` and ``write_outputs``.

:func:`run` takes a validated :class:`~esail.displaced.scenario.DisplacedScenario` and returns a
:class:`DisplacedRun` (the designed orbit and/or the stability map with its tips);
:func:`write_outputs` writes its files. The numerical modules are imported when :func:`run` is
called, so importing this module (as the registry does) stays cheap.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..registry import Analysis

__all__ = ["ANALYSIS", "DisplacedRun", "run", "summary", "write_outputs"]

ANALYSIS = Analysis(name="displaced", package="esail.displaced",
                    title="Circular displaced non-Keplerian orbits: design, feasibility and stability",
                    aliases=("dnko",), papers=("DNKO",))

VARIANTS = ("paper", "corrected")


@dataclass(frozen=True, kw_only=True)
class DisplacedRun:
    """What :func:`run` computed for a displaced-orbit scenario.

    Parameters
    ----------
    spec : DisplacedScenario
        The validated scenario.
    model : ThrustModel
        The thrust model built from ``[model]``.
    orbit : DisplacedOrbit or None
        The designed orbit of ``[orbit]`` (feasible), when the scenario has one.
    map : StabilityMap or None
        The stability/feasibility map of ``[map]``, when the scenario has one.
    tips : dict of str to tuple of float
        Per coefficient variant, the critical elevation [rad] and the w [-] where it occurs.
    """

    spec: Any
    model: Any
    orbit: Any = None
    map: Any = None
    tips: dict[str, tuple[float, float]] = field(default_factory=dict)


def _design(spec: Any, model: Any) -> Any:
    from ..constants import AU, DAY, DEG
    from ..errors import EsailError
    from .design import design_orbit, type2_orbit

    o = spec.orbit
    r, psi = o.r_au * AU, o.psi_deg * DEG
    if o.type2:
        orbit = type2_orbit(r, psi, model)
    elif o.period_days is not None:
        orbit = design_orbit(r, psi, period=o.period_days * DAY, model=model, branch=o.branch)
    else:
        orbit = design_orbit(r, psi, omega=o.omega_deg_day * DEG / DAY, model=model, branch=o.branch)
    if not orbit.success:
        raise EsailError(f"orbit r = {o.r_au:g} au, psi = {o.psi_deg:g} deg: {orbit.message}")
    return orbit


def run(spec: Any) -> DisplacedRun:
    """Design the orbit and/or compute the map a scenario describes.

    Parameters
    ----------
    spec : DisplacedScenario
        The validated scenario (``[model]``, and ``[orbit]`` and/or ``[map]``).

    Returns
    -------
    DisplacedRun
        The orbit, the map and the critical elevation of each coefficient variant.

    Raises
    ------
    EsailError
        When the orbit of ``[orbit]`` is infeasible for the model (the message says why).
    """
    model = spec.model.build()
    orbit = _design(spec, model) if spec.orbit is not None else None
    if spec.map is None:
        return DisplacedRun(spec=spec, model=model, orbit=orbit)
    import numpy as np

    from ..constants import DEG
    from .stability import critical_elevation, stability_map

    psi = np.asarray(spec.map.psi_deg.values()) * DEG
    w = np.asarray(spec.map.w.values())
    m = stability_map(psi, w, model)
    tips = {v: critical_elevation(model, v, w_max=max(float(w.max()), 1.0)) for v in VARIANTS}
    return DisplacedRun(spec=spec, model=model, orbit=orbit, map=m, tips=tips)


def summary(run_: DisplacedRun) -> dict[str, Any]:
    """The ``result.json`` content of a run.

    Parameters
    ----------
    run_ : DisplacedRun
        What :func:`run` returned.

    Returns
    -------
    dict
        ``orbit`` (r_au, psi_deg, period_days, w, alpha_deg, model, branches) and ``map``
        (per variant: critical_elevation_deg, w_at_tip), each where computed.
    """
    from ..constants import DAY, DEG, MM_S2

    out: dict[str, Any] = {}
    if run_.orbit is not None:
        o, orbit = run_.spec.orbit, run_.orbit
        out["orbit"] = {"r_au": o.r_au, "psi_deg": o.psi_deg, "period_days": orbit.period / DAY, "w": orbit.w,
                        "alpha_deg": orbit.alpha / DEG, "model": run_.model.name,
                        "branches": [{"branch": b.branch, "alpha_n_deg": b.alpha_n / DEG, "gamma": b.gamma,
                                      "a_c_mm_s2": b.a_c / MM_S2} for b in orbit.branches]}
    if run_.map is not None:
        out["map"] = {v: {"critical_elevation_deg": tip / DEG, "w_at_tip": w_tip}
                      for v, (tip, w_tip) in run_.tips.items()}
    return out


def write_outputs(run_: DisplacedRun, directory: Path) -> list[Path]:
    """Write the files of a run into ``directory``.

    result.json (:func:`summary`) and, with a map, map.npz (every array of the map, the
    per-variant ones named ``<field>_<variant>``), map.png (both variants) and admissible.png.

    Parameters
    ----------
    run_ : DisplacedRun
        What :func:`run` returned.
    directory : pathlib.Path
        An existing directory (the command writes into a temporary one and renames it).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    import json

    files = [directory / "result.json"]
    files[0].write_text(json.dumps(summary(run_), indent=2))
    m = run_.map
    if m is None:
        return files
    import matplotlib
    import numpy as np

    matplotlib.use("Agg")
    from ..plotting import new_axes
    from ..plotting.displaced import plot_admissible, plot_stability_map

    files += [directory / n for n in ("map.npz", "map.png", "admissible.png")]
    np.savez_compressed(files[1], psi=m.psi, w=m.w, alpha=m.alpha, status=m.status,
                        **{f"{k}_{v}": getattr(m, k)[v] for k in ("b", "c", "stable", "growth") for v in VARIANTS})
    fig, (a, b) = new_axes(2)
    plot_stability_map(m, "paper", ax=a)
    plot_stability_map(m, "corrected", ax=b)
    fig.savefig(files[2], dpi=110)
    fig, (a,) = new_axes(1)
    plot_admissible(m, ax=a)
    fig.savefig(files[3], dpi=110)
    return files
