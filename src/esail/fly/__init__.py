"""Fly the steering law: a transfer's optimal attitude followed by a real spinning E-sail (issue 19).

Joins :mod:`esail.transfer` (the minimum-time transfers of Quarta & Mengali 2016, MT) and
:mod:`esail.attitude` (the spinning sail of Bassetto, Mengali & Quarta 2019, ATT): the orbit is
propagated with the thrust of the sail's actual spin axis, the axis with the spin-averaged dynamics
(:mod:`esail.attitude.averaged`) under the tracking law of :mod:`esail.attitude.steering`, whose
command is the transfer's optimal pitch. SI units.

* :mod:`.schedule` -- :func:`attitude_schedule`: the optimal pitch of a TransferResult per arc.
* :mod:`.coupled` -- :func:`fly_transfer`, :class:`FlightOptions` (coast mode, tolerance, samples);
  :func:`fly_transfers`: several laws on one transfer, a flight shared where it is provably the same.
* :mod:`.guidance` -- :func:`guided_flight`: re-plans of the rest of the schedule that still reach the
  target orbit (point 4 of the issue), with the extra flight time they cost.
* :mod:`.resolve` -- :func:`resolved_flight`: the remaining minimum-time transfer re-solved from the
  flown state at intervals (3-D indirect method from a state), each solve started from the previous
  extremal carried to that time.
* :mod:`.study` -- :func:`flyability`: the modulation a sail needs on a transfer, its flights per bound.
* :mod:`.results` -- :class:`FlightResult`, :class:`FlightStatus`, :class:`FlightHistory`.

Example::

    from esail.constants import AU, MM_S2
    from esail.transfer import min_time_transfer
    from esail.attitude import from_case, with_tether_inertia, SteeringLaw
    from esail.fly import fly_transfer
    tr = min_time_transfer(AU, 1.524 * AU, 1.0 * MM_S2)
    fl = fly_transfer(tr, with_tether_inertia(from_case("att-sail-3")), SteeringLaw(m_max=0.05))
    fl.status, fl.max_pointing_error, fl.tof_penalty, fl.miss_position
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach(__name__, submod_attrs={
    "coupled": ["COAST_MODES", "SPIN_MODES", "FlightOptions", "fly_transfer", "fly_transfers"],
    "guidance": ["GuidanceOptions", "GuidanceStatus", "GuidedFlight", "guided_flight"],
    "resolve": ["ResolveOptions", "ResolveStatus", "ResolvedFlight", "resolved_flight", "carried_guess",
                "planar_arcs"],
    "results": ["FlightHistory", "FlightResult", "FlightStatus", "RECOVERED"],
    "schedule": ["Arc", "AttitudeSchedule", "attitude_schedule"],
    "study": ["FlyabilityRow", "UNCONSTRAINED", "flyability"],
})
