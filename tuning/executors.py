"""Executors for a search: this process, a local process pool, or a Dask cluster.

:func:`open_executor` is a context manager yielding the ``concurrent.futures.Executor`` (or
``None`` for in-process evaluation) and shutting it down afterwards. Dask is an optional extra
(``pip install smclab[dask]``) imported only when asked for.
"""

import contextlib
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

__all__ = ["open_executor"]


@contextlib.contextmanager
def open_executor(workers=None, dask=None, *, connect_timeout=3.0, local_workers=None):
    """Yield an executor for ``workers`` local processes or the Dask scheduler ``dask``.

    Parameters
    ----------
    workers : int, optional
        Size of a ``ProcessPoolExecutor`` (spawned processes, so nothing of this process's
        threads or Drake state is forked).
    dask : str, optional
        A scheduler address (``tcp://host:8786``), or ``"local"`` to start a ``LocalCluster``
        on the loopback interface for the duration of the block.
    connect_timeout : float
        Seconds to wait for a Dask scheduler before giving up.
    local_workers : int, optional
        Worker processes of ``dask="local"`` (default: the CPU count).

    Yields
    ------
    concurrent.futures.Executor or None
        ``None`` when neither is given: evaluate in this process.

    Raises
    ------
    ValueError
        For ``workers < 1``, both options at once, Dask not installed, or a scheduler that
        cannot be reached within ``connect_timeout``.
    """
    if workers is not None and dask is not None:
        raise ValueError("give either workers or a Dask address, not both")
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))
        try:
            yield pool
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
        return
    if dask is None:
        yield None
        return
    with _dask_client(str(dask), connect_timeout, local_workers) as client:
        yield client.get_executor()


@contextlib.contextmanager
def _dask_client(address, connect_timeout, local_workers):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ValueError("--dask needs the optional extra: pip install 'smclab[dask]'") from None
    if address == "local":
        cluster = LocalCluster(n_workers=local_workers or os.cpu_count() or 1,
                               threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None)
        try:
            with Client(cluster) as client:
                yield client
        finally:
            cluster.close()
        return
    try:
        client = Client(address, timeout=connect_timeout)
    except (OSError, TimeoutError, ValueError) as error:
        raise ValueError(f"cannot reach the Dask scheduler at {address!r} within "
                         f"{connect_timeout:g} s ({type(error).__name__}: {error})") from None
    with client:
        yield client
