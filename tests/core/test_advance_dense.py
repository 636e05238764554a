"""``Propagator.advance(..., dense=True)``: the checked call's run with dense output, field for
field (a long grid: also ``advance``'s own without it); on heyoka a long grid's single call gives
the steps it recorded for the grid (one :class:`~esail.core.propagate.taylor.TaylorSegment`
piece)."""

from __future__ import annotations

import numpy as np
import pytest

from esail.core.propagate import BACKENDS, Propagator
from esail.core.propagate.heyoka_backend import TAYLOR_GRID_MIN
from esail.core.propagate.taylor import TaylorSegment
from kepler_cases import Y0, assert_same_fields, kepler, x_low

KEPLER = kepler("kepler_advance_dense")
LOW = x_low()
_same_but_dense = assert_same_fields


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("events", [(), (LOW,)])
@pytest.mark.parametrize("n_grid", [40, TAYLOR_GRID_MIN + 10])
def test_advance_with_dense_is_advance_plus_the_continuous_output(backend, events, n_grid):
    prop = Propagator(KEPLER, events=events, backend=backend)
    grid = np.linspace(0.0, 6.0, n_grid)
    pars = np.array([1.0])
    got = prop.advance(Y0, 0.0, 6.0, pars, grid, dense=True)
    ref = prop.propagate(Y0, 0.0, 6.0, pars, t_eval=grid, dense=True)
    _same_but_dense(got, ref)
    if n_grid > TAYLOR_GRID_MIN:        # the grid from the recorded steps either way
        _same_but_dense(got, prop.advance(Y0, 0.0, 6.0, pars, grid))
    assert got.dense is not None and got.dense.t_max == ref.dense.t_max == got.t_final
    ts = np.linspace(0.0, got.t_final, 301)
    assert np.array_equal(got.dense(ts), ref.dense(ts))
    if backend == "heyoka" and n_grid > TAYLOR_GRID_MIN:
        (piece,) = got.dense.pieces
        assert isinstance(piece, TaylorSegment) and len(piece.tcs) == got.n_steps
    no_grid = prop.advance(Y0, 0.0, 6.0, pars, dense=True)
    assert no_grid.dense is not None and no_grid.t_final == got.t_final


def test_single_piece_dense_output_is_the_general_one():
    from esail.core.propagate.results import DenseOutput

    def f(ts):
        return np.outer(ts, [1.0, 2.0])

    for a, b in ((0.0, 2.0), (3.0, -1.0)):
        one, ref = DenseOutput.single(a, b, f, 2), DenseOutput([(a, b, f)], 2)
        assert vars(one).keys() == vars(ref).keys()
        assert one.t_min == ref.t_min and one.t_max == ref.t_max and one.pieces == ref.pieces
        ts = np.linspace(min(a, b), max(a, b), 7)
        assert np.array_equal(one(ts), ref(ts)) and np.array_equal(one(0.5), ref(0.5))
