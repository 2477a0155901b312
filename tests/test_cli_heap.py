"""`smclab run` leaves the long-lived heap out of the collector's passes while it runs."""

import gc
import subprocess
import sys

from smclab.experiments import cli


def test_the_heap_is_frozen_within_the_run_and_released_after():
    gc.collect()
    assert gc.get_freeze_count() == 0
    with cli._long_lived_heap():
        assert gc.get_freeze_count() > 0
    assert gc.get_freeze_count() == 0
    gc.freeze()  # a caller's own frozen heap stays frozen, and nothing joins it
    try:
        frozen = gc.get_freeze_count()
        young = [[i] for i in range(10_000)]  # what a second freeze would take in
        with cli._long_lived_heap():
            pass
        # A frozen object a background thread (an earlier test's Dask or pool thread) frees
        # leaves the count, so it is compared within a few objects: unfreezing would drop it
        # to 0, freezing again would add the 10,000 lists.
        assert abs(gc.get_freeze_count() - frozen) < 100
        del young
    finally:
        gc.unfreeze()


def test_main_freezes_the_heap_at_exit_only():
    # atexit runs its callbacks last in first out: one registered before main() runs after
    # the freeze main() registers, and sees the heap frozen; main() itself leaves it as it was
    code = ("import atexit, gc\n"
            "atexit.register(lambda: print('frozen at exit', gc.get_freeze_count() > 0))\n"
            "from smclab.experiments import cli\n"
            "assert cli.main(['list']) == 0 and cli.main(['list']) == 0\n"
            "print('frozen after main', gc.get_freeze_count() > 0)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert "frozen after main False" in done.stdout
    assert done.stdout.rstrip().endswith("frozen at exit True")
