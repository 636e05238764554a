"""The embedded cluster's worker configuration: Dask's statistical profiler off, the rest of this
process's configuration whole (a nanny replaces each top-level section it is given)."""

from __future__ import annotations

import dask
import distributed  # noqa: F401  (registers Dask's distributed configuration)

from esail.sweep.cluster import WORKER_CONFIG, _worker_config


def test_worker_config_turns_the_profiler_off_and_keeps_the_rest():
    cfg = _worker_config()
    assert WORKER_CONFIG["distributed"]["worker"]["profile"]["enabled"] is False
    with dask.config.set(cfg):
        assert dask.config.get("distributed.worker.profile.enabled") is False
    d, ref = cfg["distributed"], dask.config.config["distributed"]
    assert set(d) == set(ref) and d["admin"] == ref["admin"] and d["scheduler"] == ref["scheduler"]
    assert d["worker"]["profile"]["interval"] == ref["worker"]["profile"]["interval"]
    assert set(cfg) == set(dask.config.config)
