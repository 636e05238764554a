"""Circular heliocentric displaced non-Keplerian orbits: design, feasibility and stability.

Niccolai, Quarta & Mengali (2018), "Electric sail-based displaced orbits with a refined thrust
model" (DNKO). An orbit is given by its Sun distance ``r`` [m], elevation ``psi`` [rad] (the angle
between the Sun line and the orbit plane, DNKO Eq. 6) and angular rate ``omega`` [rad/s] or period.
``w = (omega / omega_tilde)^2`` with omega_tilde = sqrt(mu / r^3) throughout.

Map of the package
------------------
* :mod:`.design` -- :func:`design_orbit`: the cone angle (Eq. 9), both pitch angles, gamma and
  the required a_c (Eqs. 10-12) per pitch branch; infeasible requests are results with the reason
  (:class:`OrbitStatus`). Families: :func:`type2_orbit` (Eq. 13), :func:`ecliptic_radius` (Eq. 14),
  :func:`heliostationary_distance` (Eq. 15).
* :mod:`.families` -- the families as curves (Figs. 3-6).
* :mod:`.stability` -- :func:`stability_map`: the a_ij, b, c, stability and feasibility over
  (psi, w) (Figs. 7-8), with the paper's coefficients and corrected ones (see :mod:`.kernels`);
  :func:`critical_elevation`.
* :mod:`.nonlinear` -- :func:`nonlinear_growth`: full 3-D propagation from a perturbed nominal
  orbit, for comparison with the linear growth rates (:class:`GrowthStatus`).
* :mod:`.kernels` -- the float kernels (the numba-compiled map pass).
* :mod:`.scenario`, :mod:`.targets`, :mod:`.cli`, :mod:`.analysis` -- the ``[orbit]`` and ``[map]``
  tables of a scenario file, the growth sweep target, ``esail displaced`` (alias
  ``esail dnko``) and its ``run`` / ``write_outputs``.

Example::

    from esail.constants import AU, DEG
    from esail.displaced import type2_orbit
    o = type2_orbit(1.0 * AU, 80 * DEG)       # cone angle 10 deg, two pitch branches
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach(__name__, submod_attrs={
    "design": ["OrbitStatus", "PitchBranch", "DisplacedOrbit", "design_orbit", "type2_orbit", "ecliptic_radius",
               "heliostationary_distance", "branches_of", "default_model", "original_model"],
    "families": ["Type2Curves", "type2_curves", "EclipticCurves", "ecliptic_curves", "HeliostationaryCurve",
                 "heliostationary_curve"],
    "stability": ["StabilityMap", "stability_map", "critical_elevation", "characteristic_roots", "linear_growth"],
    "nonlinear": ["GrowthStatus", "NonlinearGrowth", "nonlinear_growth", "hz_drift", "GrowthComparison",
                  "growth_point", "growth_comparison"],
})
