"""What the propagation layer's field-for-field tests share: a planar Kepler system (the same
equations under each test file's own name, so that each compiles its own integrator) and the
comparison of two results field by field."""

from __future__ import annotations

import dataclasses

import numpy as np

from esail.core.propagate import Event, OdeSystem, PropagationResult

Y0 = np.array([0.8, 0.0, 0.0, 1.3])


def _kepler(t, y, p, ops):
    x, yy, vx, vy = y
    r3 = ops.sqrt(x * x + yy * yy) ** 3
    return [vx, vy, -p[0] * x / r3, -p[0] * yy / r3]


def kepler(name: str) -> OdeSystem:
    """The planar Kepler problem (states x, y, vx, vy; parameter gm) named ``name``."""
    return OdeSystem(name, ("x", "y", "vx", "vy"), ("gm",), _kepler)


def x_low() -> Event:
    """A terminal event where x falls through -0.5."""
    return Event("x_low", lambda t, y, p, ops: y[0] + 0.5, terminal=True, direction=-1)


def assert_same_fields(a: PropagationResult, b: PropagationResult) -> None:
    """Every field of the two results equal (arrays bit for bit), the dense output left out."""
    for f in dataclasses.fields(PropagationResult):
        va, vb = getattr(a, f.name), getattr(b, f.name)
        if isinstance(va, np.ndarray):
            assert va.shape == vb.shape and np.array_equal(va, vb), f.name
        elif isinstance(va, dict):
            assert list(va) == list(vb) and all(np.array_equal(va[k], vb[k]) for k in va), f.name
        elif f.name != "dense":
            assert va == vb, (f.name, va, vb)
