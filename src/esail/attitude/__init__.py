"""Attitude dynamics of a spinning E-sail with curved tethers, and torque removal by voltage modulation.

Bassetto, Mengali & Quarta (2019), "Attitude dynamics of an electric sail model with a realistic
shape", Acta Astronautica 159, 250-257 (ATT). SI units throughout (rad, rad/s, s, m, V, N, N m).

Map of the package
------------------
* :mod:`.sail` -- :class:`SpinningSail` (N even >= 4, L, omega, V, inertias; sigma, b_l of Eq. 35,
  M of Eq. 8, h and lambda of Eq. 17) and :func:`from_case` for the ``att-sail-1..5`` presets (Table 1).
* :mod:`.shape` -- :class:`TetherShape`: the logarithmic arc of Eqs. (34)-(35) (exact tip or the
  paper's x_t = L), a user shape f(x), or flat; its quadrature and the exact shape integrals
  (:class:`ShapeIntegrals`, giving P and M for that shape).
* :mod:`.loads` -- the compact thrust and torque of Eqs. (4), (6) (and 8-10), and the
  tether-by-tether model of the appendix (Eqs. 43-51): :func:`tether_loads`, vectorised over
  tethers and quadrature nodes, per-tether sigma_k and shapes; :func:`half_sail_sigma` (Sec. 4).
* :mod:`.dynamics` -- :func:`simulate_attitude` (Eqs. 11-20, quaternion or 3-1-2 Euler form, thrust
  in the inertial frame); :mod:`.periods` -- :func:`linear_periods`, :func:`heavy_top_periods` (exact),
  :func:`measure_periods`.
* :mod:`.control` -- torque removal: :func:`torque_removal` (Eq. 40 and two variants),
  :func:`torque_balance_root` (numerical root of the tether-by-tether balance), :func:`toivanen_janhunen`
  (Eq. 42), :func:`removal_curves` (Fig. 9), :func:`partition_average` (residual over the switching
  cycle); :mod:`.closed_loop` -- :func:`simulate_torque_removal` (closed loop with the voltages
  switching tether by tether), :func:`zero_drift_clock_angle`.
* :mod:`.averaged` -- spin-averaged dynamics dH/dt = T for months (:func:`averaged_sail`, refusing a spin
  too slow for it; :func:`with_tether_inertia`; :func:`compare_averaging` against the full model);
  :mod:`.steering` -- the generalised Eq. (40) (:func:`commanded_modulation`) and the tracking
  controller (:class:`SteeringLaw`, :func:`simulate_steering` on the averaged or the full dynamics).
* :mod:`.kernels` -- the float kernels (loads, equations of motion written once for heyoka and
  numpy); :mod:`.frames` -- pitch/clock angles, Euler angles, quaternions.
* :mod:`.quantities` -- the inputs, each declared once (range, unit, help); :mod:`.scenario`, :mod:`.cli`,
  :mod:`.targets` -- scenario files, ``esail attitude``, sweep targets (imported by esail's plugin hooks);
  :mod:`.analysis` -- ``run(spec)`` and ``write_outputs`` of the command.

Example::

    import math
    from esail.attitude import from_case, simulate_attitude, torque_removal
    sail = from_case("att-sail-5")                       # L = 10 km, N = 100, 8.69 rph
    torque_removal(sail, math.radians(10)).sigma1_ratio  # 0.99379 (ATT: 0.9938)
    hist = simulate_attitude(sail, 300.0)                # Figs. 6-7
"""

import lazy_loader

# Names are loaded on first use (SPEC 1), so that ``esail.attitude.cli`` and ``.scenario``, which the
# ``esail`` command imports at start-up, do not pull in the numerical modules.
__getattr__, __dir__, __all__ = lazy_loader.attach(__name__, submod_attrs={
    "control": ["LAWS", "PartitionAverage", "RemovalCurves", "RemovalStatus", "RootResult", "RootStatus",
                "TorqueRemoval", "partition_average", "removal_curves", "symmetric_clock_angle", "toivanen_janhunen",
                "torque_balance_root", "torque_removal"],
    "closed_loop": ["ClosedLoopHistory", "TorqueRemovalStatus", "simulate_torque_removal", "zero_drift_clock_angle"],
    "dynamics": ["AttitudeHistory", "AttitudeStatus", "SimulationOptions", "simulate_attitude"],
    "periods": ["HeavyTopPeriods", "LinearPeriods", "PeriodMeasurement", "PeriodStatus", "heavy_top_periods",
                "linear_periods", "measure_periods"],
    "loads": ["TetherLoads", "compact_loads", "half_sail_sigma", "tether_azimuths", "tether_loads"],
    "sail": ["SpinningSail", "from_case"],
    "averaged": ["AveragedSail", "AveragedHistory", "AveragingCheck", "averaged_sail", "compare_averaging",
                 "simulate_averaged", "with_tether_inertia"],
    "steering": ["SteeringLaw", "SteeringHistory", "SteeringStatus", "commanded_modulation", "simulate_steering"],
    "shape": ["ShapeIntegrals", "TetherShape"],
})
