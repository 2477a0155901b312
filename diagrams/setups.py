"""The registry of paper setups that ``smclab list/run/reproduce`` (and ``tune``) drive.

Each setup module (``smclab.diagrams.arm``, ``.exo``, ``.nao``) defines a module-level
``SETUP = Setup(...)``. Modules are imported lazily, so ``smclab list`` stays fast and a setup
that fails to import does not break the others.
"""

import dataclasses
import importlib
import importlib.util
from collections.abc import Callable

__all__ = ["SETUP_MODULES", "Setup", "available_setups", "get_setup"]

#: Setup name -> module defining ``SETUP``.
SETUP_MODULES = {
    "arm": "smclab.diagrams.arm_setup",
    "exo": "smclab.diagrams.exo_setup",
    "nao": "smclab.diagrams.nao_setup",
}


@dataclasses.dataclass(frozen=True)
class Setup:
    """What the command line needs to know about one paper setup.

    Attributes
    ----------
    name : str
        ``arm``, ``exo`` or ``nao``.
    description : str
        One line for ``smclab list``.
    controllers : dict
        Controller name -> its gains dataclass (or ``None`` for a law without tunable gains).
    scenarios : tuple of str
        Valid ``--scenario`` values (empty when the setup has none).
    default_controller, default_scenario : str
    default_duration : float
        Seconds simulated by ``smclab run`` without ``--duration``.
    run : callable
        ``run(controller, *, scenario, duration, gains, disturbance, seed, progress)`` ->
        ``RunResult``; ``gains`` is a ``{name: value}`` dict of overrides.
    metrics : callable
        ``metrics(result) -> dict`` for ``metrics.json``.
    plots : callable
        ``plots(result, out_dir) -> list of paths`` writing the setup's PNG figures.
    reproduce : callable
        ``reproduce(out_dir, *, quick, progress) -> str``, the setup's Markdown section of
        ``report.md``.
    """

    name: str
    description: str
    controllers: dict
    scenarios: tuple
    default_controller: str
    default_scenario: str | None
    default_duration: float
    run: Callable
    metrics: Callable
    plots: Callable
    reproduce: Callable


def available_setups():
    """Names of the setups whose modules exist in this installation, in registry order."""
    return [name for name, module in SETUP_MODULES.items()
            if importlib.util.find_spec(module) is not None]


def get_setup(name):
    """The :class:`Setup` called ``name``.

    Raises
    ------
    ValueError
        For an unknown name, listing the valid ones.
    """
    valid = available_setups()
    if name not in valid:
        raise ValueError(f"unknown setup {name!r}; valid: {', '.join(valid)}")
    return importlib.import_module(SETUP_MODULES[name]).SETUP
