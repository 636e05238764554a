"""Fixtures shared across the test suite."""

import pytest


@pytest.fixture(scope="session")
def client():
    """A real two-worker Dask LocalCluster (processes), shared by the sweep and Monte Carlo tests."""
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=50)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


# No test has a wall-clock deadline (hypothesis' deadlines are off): what the code does depends on
# its inputs only, and a slow busy machine must not fail a test. A real hang is caught here
# instead: a test still running after HANG_GUARD_S dumps every thread's stack and ends the run. A
# test known to run longer says so with @pytest.mark.hang_guard_s(seconds).
HANG_GUARD_S = 1200


@pytest.fixture(autouse=True)
def _hang_guard(request):
    import faulthandler

    mark = request.node.get_closest_marker("hang_guard_s")
    faulthandler.dump_traceback_later(mark.args[0] if mark else HANG_GUARD_S, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()
