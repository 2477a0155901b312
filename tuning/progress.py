"""A tqdm progress bar per cost evaluation, showing the best cost so far."""

import math

from tqdm.auto import tqdm

__all__ = ["SearchProgress"]


class SearchProgress:
    """Progress of a search over ``total`` evaluations, ``done`` of them already made.

    Parameters
    ----------
    total, done : int
    best : float
        Best cost so far (``inf`` before any).
    enabled : bool
        ``False`` draws nothing; ``True`` draws only when stderr is a terminal.
    description : str
    """

    def __init__(self, total, done=0, best=math.inf, enabled=True, description="tuning"):
        self.best = float(best)
        self._bar = tqdm(total=int(total), initial=int(done), desc=description, unit="eval",
                         disable=None if enabled else True, dynamic_ncols=True)
        self._show()

    def _show(self):
        if math.isfinite(self.best):
            self._bar.set_postfix_str(f"best {self.best:.6g}", refresh=False)

    def update(self, cost):
        """One evaluation finished with ``cost``."""
        if cost < self.best:
            self.best = float(cost)
            self._show()
        self._bar.update(1)

    def close(self):
        """Finish the bar."""
        self._bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
