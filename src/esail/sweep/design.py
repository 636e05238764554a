"""The points of a sweep: a cartesian grid, a list of points, or Monte Carlo samples.

Point ``i`` of a sweep with seed ``s`` draws its random numbers from
``Generator(PCG64(SeedSequence(s, spawn_key=(i,))))`` -- the i-th child of ``SeedSequence(s)`` --
so they do not depend on workers, scheduling order or restarts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ..errors import InputError

__all__ = ["Design", "grid", "point_list", "monte_carlo", "point_rng"]


@dataclass(frozen=True)
class Design:
    """The points of a sweep: a column per swept parameter (SI), optional chains and sampler.

    Parameters
    ----------
    params : mapping of str to numpy.ndarray
        One 1-D column per swept parameter, in SI units, each of length ``n``.
    n : int
        Number of points.
    chains : tuple of tuple of int, optional
        Continuation chains: each a sequence of point indices run in order in one task, each
        point receiving the previous point's ``carry`` as ``guess``; every point in one chain.
    sampler : callable, optional
        ``sampler(rng) -> {name: value}``: the random parameters of a point, drawn from the
        point's generator (recorded in the table and passed to the point function).
    seed : int, optional
        Seed of the points' generators (None: 0).
    labels : tuple of str
        Columns recorded in the table but not passed to the point function.
    """

    params: Mapping[str, np.ndarray]
    n: int
    chains: tuple[tuple[int, ...], ...] | None = None
    sampler: Callable[[np.random.Generator], Mapping[str, float]] | None = None
    seed: int | None = None
    labels: tuple[str, ...] = ()

    def point(self, i: int) -> dict[str, Any]:
        """The swept values of point ``i``.

        Parameters
        ----------
        i : int
            Row of the point in ``params``.

        Returns
        -------
        dict
            Parameter name -> value (a Python scalar, SI units).
        """
        return {k: _py(v[i]) for k, v in self.params.items()}


def _py(x: Any) -> Any:
    """A numpy scalar as the Python scalar it holds; anything else unchanged."""
    return x.item() if isinstance(x, np.generic) else x


def _values(name: str, values: Any) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values))
    if arr.ndim != 1:
        raise InputError(f"{name}: the values of a swept parameter must be a 1-D list; got shape {arr.shape}")
    if arr.size == 0:
        raise InputError(f"{name} = []: empty range; a swept parameter needs at least one value")
    if arr.dtype.kind in "fc" and not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: values must be finite (not NaN or infinity)")
    return arr


def grid(chain: str | None = None, seed: int | None = None, **axes: Any) -> Design:
    """Cartesian product of ``axes`` (name -> values); the first axis varies slowest.

    Parameters
    ----------
    chain : str, optional
        Name of an axis: the points that differ only in that axis form a continuation chain,
        run in the order the axis lists its values.
    seed : int, optional
        Seed of the points' generators (a whole number >= 0).
    **axes : array_like
        Swept parameter name -> 1-D list of finite values (SI units).

    Returns
    -------
    Design
        The grid's points.

    Raises
    ------
    InputError
        When no axis is given, an axis is empty, not 1-D or not finite, ``chain`` is not an
        axis, or ``seed`` is not a whole number >= 0.
    """
    if not axes:
        raise InputError("grid: at least one swept parameter is needed")
    names = list(axes)
    vals = [_values(n, axes[n]) for n in names]
    shape = tuple(v.size for v in vals)
    idx = np.indices(shape).reshape(len(shape), -1)
    params = {n: v[i] for n, v, i in zip(names, vals, idx)}
    n = int(np.prod(shape))
    chains = None
    if chain is not None:
        if chain not in axes:
            raise InputError(f"chain = {chain!r}: not a swept parameter; valid names are {', '.join(names)}")
        k = names.index(chain)
        flat = np.arange(n).reshape(shape)
        chains = tuple(tuple(int(i) for i in np.moveaxis(flat, k, -1).reshape(-1, shape[k])[j])
                       for j in range(n // shape[k]))
    return Design(params, n, chains, None, _seed(seed))


def point_list(rows: Sequence[Mapping[str, Any]], chains: Sequence[Sequence[int]] | None = None,
               seed: int | None = None) -> Design:
    """An explicit list of points, with optional continuation chains of row indices.

    Parameters
    ----------
    rows : sequence of mapping
        One mapping per point, parameter name -> value (SI units), all with the same keys in
        the same order.
    chains : sequence of sequence of int, optional
        Continuation chains; every row index must appear in exactly one chain.
    seed : int, optional
        Seed of the points' generators (a whole number >= 0).

    Returns
    -------
    Design
        The listed points.

    Raises
    ------
    InputError
        When ``rows`` is empty, rows have different keys, values are not finite, the chains
        do not cover every row exactly once, or ``seed`` is invalid.
    """
    if len(rows) == 0:
        raise InputError("points = []: a sweep needs at least one point")
    keys = list(rows[0])
    for i, r in enumerate(rows):
        if list(r) != keys:
            raise InputError(f"points[{i}]: keys {sorted(r)} differ from those of points[0] {sorted(keys)}")
    params = {k: _values(k, [r[k] for r in rows]) for k in keys}
    ch = None
    if chains is not None:
        ch = tuple(tuple(int(i) for i in c) for c in chains)
        flat = sorted(i for c in ch for i in c)
        if flat != list(range(len(rows))):
            raise InputError("chains: every point index must appear in exactly one chain")
    return Design(params, len(rows), ch, None, _seed(seed))


def monte_carlo(samples: int, sampler: Callable[[np.random.Generator], Mapping[str, float]] | None = None,
                seed: int = 0) -> Design:
    """``samples`` Monte Carlo points.

    Point i's parameters are ``sampler(rng_i)`` (recorded in the table) and the point function
    receives the same ``rng_i`` for any further draws.

    Parameters
    ----------
    samples : int
        Number of points (>= 1).
    sampler : callable, optional
        ``sampler(rng) -> {name: value}`` (SI units); None: the point function draws everything.
    seed : int
        Seed of the points' generators (a whole number >= 0).

    Returns
    -------
    Design
        The Monte Carlo points.

    Raises
    ------
    InputError
        When ``samples`` is not a whole number >= 1 or ``seed`` is invalid.
    """
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        raise InputError(f"samples = {samples!r}: must be a whole number >= 1")
    if samples < 1:
        raise InputError(f"samples = {samples}: must be >= 1")
    return Design({}, int(samples), None, sampler, _seed(seed))


def _seed(seed: Any) -> int | None:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed = {seed!r}: must be a whole number >= 0")
    return int(seed)


def point_rng(seed: int, i: int) -> np.random.Generator:
    """The generator of point ``i``: the i-th child of ``SeedSequence(seed)``.

    Parameters
    ----------
    seed : int
        Seed of the sweep.
    i : int
        Index of the point.

    Returns
    -------
    numpy.random.Generator
        ``Generator(PCG64(SeedSequence(seed, spawn_key=(i,))))``.
    """
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(i,))))


def _point_params(design: Design, i: int, row: int | None = None) -> tuple[dict[str, Any], np.random.Generator]:
    """Point i's parameters (swept and sampled) and its generator, after the sampler's draws.

    ``row`` is where point i's swept values sit in ``design.params`` (default i; a task's own
    slice of the design holds them at 0, 1, ...)."""
    params = design.point(i if row is None else row)
    rng = point_rng(design.seed if design.seed is not None else 0, i)
    if design.sampler is not None:
        params.update({k: _py(v) for k, v in dict(design.sampler(rng)).items()})
    return params, rng


def _task_design(design: Design, ids: Sequence[int]) -> Design:
    """The part of ``design`` that points ``ids`` need: their swept values only, in that order.

    A task carries it by value, so it depends on no data held by a worker that may be killed."""
    sel = np.asarray(ids, dtype=np.int64)
    return Design({k: v[sel] for k, v in design.params.items()}, len(ids), None, design.sampler, design.seed,
                  design.labels)
