"""``ClosedLoopResult.filled`` (the fields set without the frozen dataclass's ``__init__``) makes the
object the constructor makes, and refuses a missing or unknown field."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from esail.constants import DAY, YEAR
from esail.equilibria import Feedback, aep_at_distance, simulate
from esail.equilibria.results import ClosedLoopResult


def test_filled_is_the_constructed_result():
    r = simulate(aep_at_distance(0.980521), Feedback(5.0), 2 * YEAR, sample_interval=10 * DAY)
    kw = {f.name: getattr(r, f.name) for f in dataclasses.fields(ClosedLoopResult)}
    a, b = ClosedLoopResult(**kw), ClosedLoopResult.filled(**kw)
    assert type(b) is ClosedLoopResult and vars(a).keys() == vars(b).keys()
    for name, value in vars(a).items():
        assert (np.array_equal(value, vars(b)[name]) if isinstance(value, np.ndarray)
                else value is vars(b)[name] or value == vars(b)[name]), name
    assert repr(a) == repr(b)
    with pytest.raises(dataclasses.FrozenInstanceError):
        b.max_distance = 0.0
    with pytest.raises(TypeError, match="missing or unknown"):
        ClosedLoopResult.filled(**{k: v for k, v in kw.items() if k != "t_lost"})
    with pytest.raises(TypeError, match="missing or unknown"):
        ClosedLoopResult.filled(**kw, extra=1)
