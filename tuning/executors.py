"""Executors for a search: this process, a local process pool, or a Dask cluster.

:func:`open_executor` is a context manager yielding the ``concurrent.futures.Executor`` (or
``None`` for in-process evaluation) and shutting it down afterwards. The process pool is a
:class:`RestartablePool`: a worker killed mid-batch breaks the pool, which
:func:`~smclab.tuning.evaluate.evaluate_batch` replaces before re-running the batch's missing
candidates. Its workers die with the process that started them (Linux ``PR_SET_PDEATHSIG``), and
an exception or signal leaving the block (``KeyboardInterrupt``, the CLI's SIGTERM) kills them
instead of waiting for them. Dask is an optional extra (``pip install smclab[dask]``) imported
only when asked for; an address is probed for the Dask handshake first, so one that does not
speak Dask fails within ``connect_timeout``.
"""

import contextlib
import ctypes
import multiprocessing
import os
import signal
import socket
import struct
from concurrent.futures import Executor, ProcessPoolExecutor

__all__ = ["RestartablePool", "open_executor", "probe_dask"]


def _die_with_parent(parent):
    """Worker initializer: SIGKILL this worker when its parent dies (Linux); exit now if the
    parent is already gone."""
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    if os.getppid() != parent:
        os._exit(1)


class RestartablePool(Executor):
    """A spawned ``ProcessPoolExecutor`` of ``workers`` processes that can be replaced whole.

    Parameters
    ----------
    workers : int
        Worker processes.
    """

    def __init__(self, workers):
        self.workers = workers
        self.restarts = 0
        self._pool = self._new()

    def _new(self):
        return ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_die_with_parent, initargs=(os.getpid(),))

    def submit(self, fn, /, *args, **kwargs):
        return self._pool.submit(fn, *args, **kwargs)

    def pids(self):
        """Process ids of the current workers."""
        return [p.pid for p in list((self._pool._processes or {}).values())]

    def restart(self):
        """Replace the (broken) pool by a fresh one."""
        self.terminate()
        self._pool = self._new()
        self.restarts += 1

    def terminate(self):
        """Kill every worker now and drop what is queued."""
        processes = list((self._pool._processes or {}).values())
        # Shut down first: the pool's manager then forgets the cancelled futures before it sees
        # its workers die (Python 3.11 fails on a cancelled one and leaks the pool's queues).
        self._pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            with contextlib.suppress(OSError, ValueError, AttributeError):
                process.kill()
        for process in processes:
            with contextlib.suppress(OSError, ValueError, AttributeError):
                process.join(5.0)
        manager = getattr(self._pool, "_executor_manager_thread", None)
        if manager is not None:
            manager.join(5.0)

    def shutdown(self, wait=True, *, cancel_futures=False):
        self._pool.shutdown(wait=wait, cancel_futures=cancel_futures)


@contextlib.contextmanager
def open_executor(workers=None, dask=None, *, connect_timeout=3.0, local_workers=None):
    """Yield an executor for ``workers`` local processes or the Dask scheduler ``dask``.

    Parameters
    ----------
    workers : int, optional
        Size of a :class:`RestartablePool` (spawned processes, so nothing of this process's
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
        For ``workers < 1``, both options at once, Dask not installed, or an address that is
        not a Dask scheduler answering within ``connect_timeout``.
    """
    if workers is not None and dask is not None:
        raise ValueError("give either workers or a Dask address, not both")
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
        pool = RestartablePool(workers)
        try:
            yield pool
        except BaseException:
            pool.terminate()  # interrupted: do not wait for the running evaluations
            raise
        pool.shutdown(wait=True, cancel_futures=True)
        return
    if dask is None:
        yield None
        return
    with _dask_client(str(dask), connect_timeout, local_workers) as client:
        yield client.get_executor()


def probe_dask(address, timeout):
    """Check that ``address`` (``tcp://host:port`` or ``host:port``) speaks Dask's protocol.

    A Dask scheduler sends its handshake as soon as a connection opens: an 8-byte message
    length, then a frame count and lengths. A silent listener (an HTTP server, a bare socket)
    or a server sending something else fails here within ``timeout`` seconds, instead of
    hanging the client or making it allocate what a stranger's bytes announce. Other schemes
    (``tls://``, ``ucx://``) are left to the client.

    Raises
    ------
    ValueError
        Naming the address and what was wrong.
    """
    scheme, _, rest = address.rpartition("://")
    if scheme not in ("", "tcp"):
        return
    host, _, port = rest.rpartition(":")
    try:
        port = int(port)
    except ValueError:
        raise ValueError(f"--dask {address!r} is not an address HOST:PORT") from None
    try:
        conn = socket.create_connection((host.strip("[]") or "127.0.0.1", port),
                                        timeout=timeout)
    except OSError as error:
        raise ValueError(f"cannot reach the Dask scheduler at {address!r} within {timeout:g} "
                         f"s ({error.strerror or error})") from None
    try:
        with conn:
            conn.settimeout(timeout)
            header = _receive(conn, 16)
    except TimeoutError:
        raise ValueError(f"--dask {address!r} is not a Dask scheduler: it sent no handshake "
                         f"within {timeout:g} s") from None
    except OSError as error:
        raise ValueError(f"cannot reach the Dask scheduler at {address!r} "
                         f"({error.strerror or error})") from None
    length, frames = struct.unpack("<QQ", header) if len(header) == 16 else (0, 0)
    if not (16 <= length < 1 << 20 and 1 <= frames <= 64):
        raise ValueError(f"--dask {address!r} is not a Dask scheduler: its first bytes "
                         f"{header[:16]!r} are not a Dask handshake")


def _receive(conn, count):
    data = b""
    while len(data) < count:
        chunk = conn.recv(count - len(data))
        if not chunk:
            break
        data += chunk
    return data


@contextlib.contextmanager
def _dask_client(address, connect_timeout, local_workers):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ValueError("--dask needs the optional extra: pip install 'smclab[dask]'") from None
    if address == "local":
        import dask

        # The scheduler serves HTTP (health, metrics) even without a dashboard, at 8787 when
        # given no address: port 0 takes a free one, so a second cluster does not warn. The
        # workers' statistical profiler (a stack sample every 10 ms) and GIL monitor feed only
        # the dashboard, and cost CPU inside every task: off (the nannies pass the config on).
        quiet = {"distributed.worker.profile.enabled": False,
                 "distributed.admin.system-monitor.gil.enabled": False}
        with dask.config.set(quiet):
            cluster = LocalCluster(n_workers=local_workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address="127.0.0.1:0",
                                   scheduler_kwargs={"dashboard": False})
            try:
                with Client(cluster) as client:
                    yield client
            finally:
                cluster.close()
        return
    probe_dask(address, connect_timeout)
    try:
        client = Client(address, timeout=connect_timeout)
    except (OSError, TimeoutError, ValueError) as error:
        raise ValueError(f"cannot reach the Dask scheduler at {address!r} within "
                         f"{connect_timeout:g} s ({type(error).__name__}: {error})") from None
    with client:
        yield client
