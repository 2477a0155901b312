"""The ``smclab`` process's heap: the cyclic collector kept off the long-lived objects."""

import atexit
import contextlib
import functools
import gc

__all__ = ["long_lived_heap", "skip_final_collection"]


@functools.cache
def skip_final_collection():
    """Freeze the heap at interpreter exit (registered once): the exit then skips its last
    cyclic collection over every object of Drake, NumPy and matplotlib, memory the operating
    system reclaims anyway. smclab closes every file it writes, and the interpreter still
    flushes stdout and stderr."""
    atexit.register(gc.freeze)


@contextlib.contextmanager
def long_lived_heap():
    """Within the block, the objects alive at its start (modules, the built diagram) are left
    out of the cyclic collector's passes (``gc.freeze``); they rejoin them after it. A heap
    the caller froze stays as the caller left it."""
    if gc.get_freeze_count():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()
