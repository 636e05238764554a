""":func:`esail.core.propagate.shared_propagator`: one Propagator per thread and set of arguments,
giving the runs a fresh Propagator gives."""

from __future__ import annotations

import threading

import numpy as np

from esail.core.propagate import Event, OdeSystem, Propagator, shared_propagator


def _rhs(t, y, p, ops):
    return [y[1], -y[0]]


def _up(t, y, p, ops):
    return y[0]


SYSTEM = OdeSystem("shared_test_osc", ("x", "v"), (), _rhs)


def test_same_arguments_same_propagator_and_same_runs():
    ev = [Event("up", _up, direction=1)]
    a = shared_propagator(SYSTEM, events=ev)
    assert shared_propagator(OdeSystem("shared_test_osc", ("x", "v"), (), _rhs), events=[Event("up", _up, direction=1)]) is a
    assert shared_propagator(SYSTEM, events=ev, rtol=1e-10) is not a
    assert shared_propagator(SYSTEM) is not a
    t = np.linspace(0.0, 10.0, 11)
    r1, r2 = a.propagate([1.0, 0.0], 0.0, 10.0, t_eval=t), Propagator(SYSTEM, events=ev).propagate(
        [1.0, 0.0], 0.0, 10.0, t_eval=t)
    assert np.array_equal(r1.y, r2.y) and np.array_equal(r1.t_events["up"], r2.t_events["up"])
    other = []
    th = threading.Thread(target=lambda: other.append(shared_propagator(SYSTEM, events=ev)))
    th.start()
    th.join()
    assert other[0] is not a           # one per thread
