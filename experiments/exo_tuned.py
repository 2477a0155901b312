"""Tuned exo laws with their provenance: the gains and trunk pitch reference a ``smclab tune
exo`` search found, read back so a comparison walks exactly what the search scored.

Two file shapes are read. A ``result.json`` of ``smclab tune exo`` holds one law. A tuned-set
file (:func:`tuned_set`, e.g. ``exo_tuned_huang.json`` or ``exo_tuned_huang_d30.json`` beside
this module) holds several, each the part of its ``result.json`` that rebuilds and describes it
(the searched vector, the cost's setup with its disturbance, the tuned and default eq. 6 costs,
the search's counts), plus the command that ran the search and its wall time. A tuned set is a
search's output with the means to rerun it, not a value picked by hand.
"""

import dataclasses
import json
from pathlib import Path

from smclab.tuning.costs import exo_cost

__all__ = ["HUANG_ROBUST", "HUANG_SEEDS", "HUANG_TUNED", "TunedLaw", "load_tuned",
           "read_json_object", "tuned_set"]

#: The tuned set of the Huang gait (both laws, the default budget, model 20 % heavier), each
#: search scoring the undisturbed walk.
HUANG_TUNED = Path(__file__).with_name("exo_tuned_huang.json")
#: The same searches scoring the walk under the 30 % disturbance of seed 0 (``smclab tune exo
#: --disturbance 30``); the disturbance's other seeds are held out. Measured: both walk seed 0
#: at 30 %, but SMC falls at 0 and 10 % and ASTSMC at 20 %, and on held-out seeds 1-8 at 30 %
#: each walks one of eight (SMC seed 6, ASTSMC seed 2): one disturbed walk does not score
#: robustness to the disturbance, only to that walk of it.
HUANG_ROBUST = Path(__file__).with_name("exo_tuned_huang_d30.json")
#: The same laws tuned over seeds (``smclab tune exo --disturbance 30 --seeds 3 --robust
#: worst``): each candidate scored by its worst walk of disturbance seeds 0-2, the result walked
#: on the held-out seeds 100-107 (each law's ``robust`` record; the commands are in the file).
HUANG_SEEDS = Path(__file__).with_name("exo_tuned_huang_d30_seeds.json")
#: The keys of ``result.json`` a tuned set keeps per law.
KEPT = ("controller", "x", "gains", "cost", "history", "evaluations", "failed", "seed",
        "optimizer", "parameters", "cost_setup", "reference", "failure_kinds", "robust")


@dataclasses.dataclass(frozen=True)
class TunedLaw:
    """One tuned law: what to walk it with, and where it came from.

    Attributes
    ----------
    controller : str
    gains : gains dataclass
        The law's gains as the search set them (a per-joint default scaled to its mean).
    torso : TorsoTrajectory
        The tuned trunk pitch reference.
    scenario : str or None
        The exo scenario it was tuned on (``None``: the flat-footed gait).
    cost, default_cost : float or None
        Eq. 6 of the tuned walk and of the defaults' walk (``None``: infinite).
    record : dict
        The law's record (:data:`KEPT` keys, plus ``command`` and ``wall_s`` in a tuned set).
    source : str
        The file it was read from.
    """

    controller: str
    gains: object
    torso: object
    scenario: str | None
    cost: float | None
    default_cost: float | None
    record: dict
    source: str



def read_json_object(path, option, what):
    """The JSON object in ``path``, given on the command line as ``option``; ``ValueError``
    naming the option and file for an unreadable file or one that holds no object (``what``
    says what it should be)."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{option} {path}: not a readable JSON file: {error}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{option} {path}: not {what}")
    return data

def _law(record, source, label=None):
    """A :class:`TunedLaw` from one law's record (``ValueError`` naming a missing field,
    after ``label``, default ``--tuned SOURCE``)."""
    label = f"--tuned {source}" if label is None else label
    missing = [k for k in ("controller", "x", "cost", "cost_setup", "reference")
               if k not in record]
    if missing:
        raise ValueError(f"{label}: not a tuned exo law: no {', '.join(missing)}")
    setup = record["cost_setup"]
    if setup.get("setup") != "exo":
        raise ValueError(f"{label}: cost_setup.setup is {setup.get('setup')!r}, not 'exo'")
    try:
        cost = exo_cost(record["controller"], setup["gains"], duration=setup["duration"],
                        torso=setup["torso"], disturbance=setup["disturbance"],
                        model_mass_error=setup["model_mass_error"],
                        seed=setup["seed"] if "seed" in setup else setup["seeds"][0],
                        backend=setup.get("backend"), scenario=setup.get("scenario"))
        gains, torso = cost.split([record["x"][n] for n in cost.all_names])
    except KeyError as error:
        raise ValueError(f"{label}: missing field {error.args[0]!r}") from None
    return TunedLaw(record["controller"], gains, torso, cost.scenario, record["cost"],
                    record["reference"].get("cost"), record, str(source))


def load_tuned(path):
    """The tuned laws in ``path`` (a ``result.json`` or a tuned set), as ``{law: TunedLaw}``.

    Raises
    ------
    ValueError
        For an unreadable file or a record that does not rebuild (naming the field).
    """
    path = Path(path)
    data = read_json_object(path, "--tuned", "a tuned exo result")
    records = data["laws"].values() if isinstance(data.get("laws"), dict) else [data]
    laws = {}
    for record in records:
        if not isinstance(record, dict):
            raise ValueError(f"--tuned {path}: a law's record is not an object")
        law = _law(record, path)
        laws[law.controller] = law
    return laws


def tuned_set(results, commands, walls=None):
    """A tuned-set dictionary from ``smclab tune exo`` results (write it with ``json``).

    Parameters
    ----------
    results : sequence of dict
        ``result.json`` dictionaries, one per law.
    commands : sequence of str
        The command line that produced each.
    walls : sequence of float, optional
        Each search's wall time (s), as its command printed it.
    """
    walls = [None] * len(results) if walls is None else walls
    if not len(results) == len(commands) == len(walls):
        raise ValueError("results, commands and walls must have one entry per law")
    laws = {}
    for result, command, wall in zip(results, commands, walls):
        _law(result, command, label=f"the result of {command!r}")  # refuse a broken one
        laws[result["controller"]] = {**{k: result[k] for k in KEPT if k in result},
                                      "command": command, "wall_s": wall}
    return {"format": "smclab-exo-tuned/1", "laws": laws}
