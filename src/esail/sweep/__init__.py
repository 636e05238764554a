"""Parameter sweeps and Monte Carlo on Dask: local by default, a cluster when the user has one.

A sweep runs one point function over a :class:`Design` (a cartesian grid, a list of points, or
N Monte Carlo samples) and returns one table with a row per point: the swept parameters, every
output, and ``success``, ``status``, ``message``.

* Where it runs: in-process when ``workers=1`` (for debugging; identical numbers), on an embedded
  ``LocalCluster`` (processes, one per core) by default, or on an existing Dask cluster when a
  scheduler address is given (``scheduler=`` or the ``ESAIL_SCHEDULER`` environment variable).
* Randomness: point ``i`` of a sweep with seed ``s`` draws from
  ``Generator(PCG64(SeedSequence(s, spawn_key=(i,))))`` -- the i-th child of ``SeedSequence(s)`` --
  so its numbers do not depend on workers, scheduling order or restarts.
* Nothing lost: a point that raises or does not converge is a row with its status and message;
  finished tasks are written to ``out/parts/`` as they complete and a re-run into the same
  directory computes only the missing points; a task lost with a killed worker is re-run by
  Dask (each task carries its own slice of the design, so no worker holds data others need),
  then submitted again up to three times, and only then are its points recorded as failed
  (status ``SweepStatus.WORKER_LOST``; such rows are not saved in the parts, so a re-run computes
  them). A damaged part file is deleted, recomputed and named in the result's message.
* Chains: points that form a continuation chain run in order in one task, each receiving the
  previous point's ``carry`` as ``guess``; chains run in parallel.
* Batching: short points are grouped into tasks so per-task overhead stays small.

The point function is called as ``fn(**params, **fixed)`` plus ``rng=`` and/or ``guess=`` when
its signature names them; it returns a mapping of outputs or a :class:`PointResult`. It must be
importable by the workers (a module-level function of an installed module).

Modules
-------
``design``       :class:`Design` and its makers :func:`grid`, :func:`point_list`, :func:`monte_carlo`;
                 :func:`point_rng`, each point's generator
``result``       :class:`PointResult` (what a point function returns), :class:`SweepStatus`,
                 :class:`SweepResult`
``engine``       :func:`run_sweep`; ``task`` runs one task, ``distributed`` the tasks on Dask
``cluster``      the embedded LocalCluster or an existing scheduler; :func:`dask_setup`
``store``        parts, manifest and table on disk; :func:`read_table`
``targets``      what ``esail sweep`` can sweep: :class:`Target`, the registry, distributions
``cli``          the ``esail sweep`` command
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach(
    __name__,
    submod_attrs={
        "design": ["Design", "grid", "point_list", "monte_carlo", "point_rng"],
        "result": ["SweepStatus", "PointResult", "SweepResult", "STATUS_OK", "STATUS_FAILED",
                   "STATUS_EXCEPTION", "STATUS_WORKER_LOST"],
        "engine": ["run_sweep"],
        "cluster": ["SCHEDULER_ENV", "dask_setup"],
        "store": ["read_table"],
        "targets": ["Target", "TARGETS", "register_target", "get_target", "all_targets", "Distribution",
                    "Sampler"],
    },
)
