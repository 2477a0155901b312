"""Same seed, same result whatever the executor: in-process, a process pool, a Dask cluster."""

import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from smclab.tuning import harmony, open_executor, pso
from smclab.tuning.costs import tracking_cost
from smclab.tuning.executors import RestartablePool


def slow_bowl(x):
    """A bowl that takes a little, data-dependent time, so completions come out of order."""
    time.sleep(0.002 * (1 + int(100 * abs(x[0])) % 5))
    if x[1] > 1.5:
        raise RuntimeError("fails here")
    return float(np.sum((np.asarray(x) - 0.25) ** 2))


def search_pair(executor):
    box = ([-2.0, -2.0], [2.0, 2.0])
    a = pso.minimize(slow_bowl, box, seed=9, population=6, iterations=4, vmax=1.0,
                     executor=executor, progress=False)
    b = harmony.minimize(slow_bowl, box, seed=9, memory_size=6, improvisations=18, batch=6,
                         executor=executor, progress=False)
    return a.to_dict(), b.to_dict()


@pytest.fixture(scope="module")
def serial():
    return search_pair(None)


def test_thread_and_process_pools_match_serial(serial):
    assert serial[0]["failed"] > 0  # failures travel back from workers too
    with ThreadPoolExecutor(3) as executor:
        assert search_pair(executor) == serial
    with open_executor(workers=2) as executor:
        assert isinstance(executor, RestartablePool)  # a ProcessPoolExecutor it can replace
        assert search_pair(executor) == serial


def test_dask_local_cluster_matches_serial(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=3, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address="127.0.0.1:0",
                                  scheduler_kwargs={"dashboard": False}) as cluster, \
            distributed.Client(cluster) as client:
        assert search_pair(client.get_executor()) == serial
        # The arm cost, pickled to the cluster and simulated there.
        cost = tracking_cost("arm", "twisting", duration=0.2)
        kw = {"seed": 1, "population": 3, "iterations": 2, "progress": False}
        here = pso.minimize(cost, cost.bounds(), **kw)
        there = pso.minimize(cost, cost.bounds(), executor=client.get_executor(), **kw)
        assert there.to_dict() == here.to_dict()


def test_open_executor_errors_quickly():
    with pytest.raises(ValueError, match="workers must be an integer >= 1"):
        with open_executor(workers=0):
            pass
    with pytest.raises(ValueError, match="not both"):
        with open_executor(workers=2, dask="local"):
            pass
    pytest.importorskip("distributed")
    start = time.perf_counter()
    with pytest.raises(ValueError, match="cannot reach the Dask scheduler"):
        with open_executor(dask="tcp://127.0.0.1:9", connect_timeout=1.0):
            pass
    assert time.perf_counter() - start < 10.0
    with open_executor() as executor:
        assert executor is None


def test_a_local_cluster_beside_one_on_port_8787_does_not_warn():
    import socket
    import warnings

    pytest.importorskip("distributed")
    taken = socket.socket()
    try:
        taken.bind(("127.0.0.1", 8787))
        taken.listen()
    except OSError:
        pass  # another cluster holds it already
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            with open_executor(dask="local", local_workers=1) as executor:
                assert executor.submit(sum, [1, 2]).result() == 3
    finally:
        taken.close()
    assert not [w for w in caught if "already in use" in str(w.message)]
