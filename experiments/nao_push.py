"""The NAO's push-recovery curve: the largest ball kick survived, per side, law and step
adjustment.

``python -m smclab.experiments.nao_push [--quick] [--laws L,..] [--sides S,..] [--out RESULTS]
[--workers N]`` walks the
``kicks`` plan (carpet :data:`SEED`) with one ball hit at :data:`HIT` s from each side of
:data:`~smclab.diagrams.robots.nao_kicks.KICK_FROM`, and finds by bisection the largest ball
speed, in steps of :data:`LEVEL` of the paper's 3 m/s ball (its impulse ``0.45 x 1.5 x 3 =
2.025`` N s), that the robot survives (no fall up to :data:`DURATION` s), up to
:data:`MAX_LEVEL` steps; per law of :data:`LAWS` (:data:`~smclab.experiments.nao_tde.
VARIANTS`' ids), with and without the step adjustment (:data:`ADJUSTMENT`). The bisection
takes survival to be monotone in the speed. Every probe runs on one executor
(:func:`~smclab.tuning.executors.open_executor`), each round one probe per curve. It writes
``RESULTS/nao/push_recovery.json`` (the probes and the curves) and ``RESULTS/nao/
push_recovery.png``; :func:`push_section` renders them in the report. It is a heavy study
(about 6 probes per curve) and not part of ``smclab reproduce``; ``--quick`` probes the stock
PD from behind only, up to the paper's kick, on a shorter walk.
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np

from smclab.analysis.plots import save_figure, subplots
from smclab.analysis.walk_quality import torso_roll_pitch
from smclab.diagrams import make_scenario, run
from smclab.diagrams.io import write_json
from smclab.diagrams.robots.nao_kicks import KICK, KICK_FROM, PAPER_SPEED, kick_from
from smclab.experiments.nao_tde import LABELS, VARIANT_PERIODS, VARIANTS, variant_gains
from smclab.planning.nao.step_adjustment import StepAdjustment
from smclab.tuning.executors import open_executor

__all__ = ["ADJUSTMENT", "LAWS", "LEVEL", "MAX_LEVEL", "probe", "push_curves", "push_figure",
           "push_section"]

#: The hit's time (s, the paper's first kick) and the walk's end (s).
HIT, DURATION = 4.0, 7.0
SEED = 0
#: One level: this share of the paper's ball speed.
LEVEL = 0.1
#: The highest level probed (3 x the paper's kick).
MAX_LEVEL = 30
#: The laws: the stock servo and the best TDE variant (the only two that walk the NAO).
LAWS = ("pd", "tde_stiff")
#: The step adjustment of the ``adjusted`` curves.
ADJUSTMENT = StepAdjustment()
FILE = "push_recovery"


def impulse(speed):
    """The ball's impulse (N s) at ``speed`` (m/s): ``m (1 + e) v``."""
    return KICK["ball_mass"] * (1.0 + KICK["restitution"]) * speed


def _scenario(law_id, side, level, adjusted, duration):
    law, gains = variant_gains(law_id)
    gains = {k: list(np.atleast_1d(v).tolist()) for k, v in (gains or {}).items()} or None
    options = {"step_adjustment": ADJUSTMENT} if adjusted else None
    fields = dict(plan="kicks", seed=SEED, duration=duration, options=options,
                  disturbance=kick_from(side, level * LEVEL * PAPER_SPEED, times=(HIT,)))
    if law_id in VARIANT_PERIODS:
        fields["period"] = VARIANT_PERIODS[law_id]
    return make_scenario("nao", law, gains, **fields)


def probe(request):
    """One walk: ``request`` ``{law, side, level, adjusted, duration}``; returns it with the
    speed (m/s), impulse (N s), ``survived``, the fall time and the torso's largest tilts
    (deg), and the CPU seconds."""
    start = time.process_time()
    result = run(_scenario(request["law"], request["side"], request["level"],
                           request["adjusted"], request["duration"]), progress=False)
    roll, pitch = torso_roll_pitch(result.plant_q)
    speed = request["level"] * LEVEL * PAPER_SPEED
    return dict(request, speed=speed, impulse=impulse(speed), survived=not result.fell,
                fall_time=float(result.fall_time) if result.fell else None,
                torso_roll_max=float(np.degrees(np.max(np.abs(roll)))),
                torso_pitch_max=float(np.degrees(np.max(np.abs(pitch)))),
                cpu_s=time.process_time() - start)


def push_curves(executor=None, laws=LAWS, sides=tuple(KICK_FROM), adjusted=(False, True),
                max_level=MAX_LEVEL, duration=DURATION, on_round=None):
    """Bisect every curve ``(law, side, adjusted)`` at once (module doc).

    Returns ``(probes, curves)``: every probe's row (:func:`probe`) and per curve its
    largest survived level (0: not even the smallest), speed and impulse, and its first
    fallen level (``None``: none up to ``max_level``).
    """
    brackets = {(law, side, adj): [0, max_level + 1] for law in laws for side in sides
                for adj in adjusted}
    probes = []
    while any(hi - lo > 1 for lo, hi in brackets.values()):
        requests = [dict(law=law, side=side, adjusted=adj, level=(lo + hi) // 2,
                         duration=duration)
                    for (law, side, adj), (lo, hi) in brackets.items() if hi - lo > 1]
        rows = (list(map(probe, requests)) if executor is None
                else [f.result() for f in [executor.submit(probe, r) for r in requests]])
        for row in rows:
            bracket = brackets[row["law"], row["side"], row["adjusted"]]
            bracket[0 if row["survived"] else 1] = row["level"]
        probes += rows
        if on_round is not None:
            on_round(probes)
    curves = [dict(law=law, side=side, adjusted=adj, level=lo, speed=lo * LEVEL * PAPER_SPEED,
                   impulse=impulse(lo * LEVEL * PAPER_SPEED),
                   fell_at=None if hi > max_level else hi)
              for (law, side, adj), (lo, hi) in brackets.items()]
    return probes, curves


def push_figure(curves, path):
    """Survived impulse per side, one bar per law and step adjustment, with the paper's
    kick and the 2x target; saved at ``path``."""
    sides = list(dict.fromkeys(c["side"] for c in curves))
    groups = list(dict.fromkeys((c["law"], c["adjusted"]) for c in curves))
    fig, ax = subplots(1, 1, figsize=(8, 4.5))
    width = 0.8 / len(groups)
    for k, (law, adj) in enumerate(groups):
        values = [next((c["impulse"] for c in curves if (c["law"], c["adjusted"], c["side"])
                        == (law, adj, side)), np.nan) for side in sides]
        ax.bar(np.arange(len(sides)) + (k - (len(groups) - 1) / 2) * width, values, width,
               label=f"{law}, {'step adjustment' if adj else 'plan steps'}",
               color=f"C{k}")
    paper = impulse(PAPER_SPEED)
    ax.axhline(paper, color="k", ls=":", lw=1, label=f"paper's kick ({paper:.3g} N s)")
    ax.axhline(2 * paper, color="k", ls="--", lw=1.2, label="target: 2x the paper's kick")
    ax.set_xticks(np.arange(len(sides)), [f"from {s}" for s in sides])
    ax.set_ylabel("largest impulse survived (N s)")
    ax.set_title(f"nao/kicks: push recovery, one ball hit at {HIT:g} s (carpet seed {SEED})")
    ax.legend(fontsize=7)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)


def push_section(links):
    """The report's push-recovery lines from ``links.root / "nao" / FILE.json`` (``[]`` when
    the study has not been run)."""
    path = Path(links.root) / "nao" / f"{FILE}.json"
    if not path.exists():
        return []
    data = json.loads(path.read_text())
    curves = data["curves"]
    paper = impulse(PAPER_SPEED)
    lines = ["### Push recovery", "",
             f"One ball hit at {HIT:g} s of the `kicks` walk (carpet seed {SEED}), from each "
             f"side; the largest speed survived (no fall up to {data['duration']:g} s) by "
             f"bisection in steps of {LEVEL:.0%} of the paper's 3 m/s ball "
             f"({impulse(LEVEL * PAPER_SPEED):.4g} N s), up to {data['max_level']} steps. "
             "`python -m smclab.experiments.nao_push`.", "",
             "| law | step adjustment | side | survived (m/s) | impulse (N s) | x paper |",
             "|---|---|---|---|---|---|"]
    for c in curves:
        lines.append(f"| {LABELS.get(c['law'], c['law'])} | {'on' if c['adjusted'] else 'off'} "
                     f"| {c['side']} | {c['speed']:.2f} | {c['impulse']:.3f} | "
                     f"{c['impulse'] / paper:.1f} |")
    behind = [c for c in curves if c["side"] == "behind"]
    met = [f"{LABELS.get(c['law'], c['law'])} {'with' if c['adjusted'] else 'without'} step "
           "adjustment" for c in behind if c["impulse"] >= 2 * paper]
    lines += ["", f"Target (at least twice the paper's kick, {2 * paper:.3g} N s, from "
              f"behind): met by {len(met)} of {len(behind)} curves"
              + (f" ({'; '.join(met)})." if met else ".")]
    if (path.parent / f"{FILE}.png").exists():
        lines += ["", f"![push recovery per side](nao/{FILE}.png)"]
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="the stock PD from behind, up to the paper's kick, 5.5 s walks")
    parser.add_argument("--out", type=Path, default=Path("results"))
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--laws", default=",".join(LAWS))
    parser.add_argument("--sides", default=",".join(KICK_FROM))
    args = parser.parse_args(argv)
    laws = ("pd",) if args.quick else tuple(args.laws.split(","))
    unknown = [law for law in laws if law not in VARIANTS]
    if unknown:
        parser.exit(2, f"nao_push: unknown law {unknown[0]!r}; one of {', '.join(VARIANTS)}\n")
    sides = tuple(args.sides.split(","))
    if any(side not in KICK_FROM for side in sides):
        side = next(side for side in sides if side not in KICK_FROM)
        parser.exit(2, f"nao_push: unknown side {side!r}; one of {', '.join(KICK_FROM)}\n")
    if args.workers is not None and args.workers < 1:
        parser.exit(2, f"nao_push: --workers must be >= 1, got {args.workers}\n")
    settings = (dict(laws=laws, sides=("behind",), max_level=10, duration=5.5) if args.quick
                else dict(laws=laws, sides=sides, max_level=MAX_LEVEL, duration=DURATION))
    folder = args.out / "nao"
    folder.mkdir(parents=True, exist_ok=True)
    start = time.time()

    def save(probes, curves=()):
        write_json(folder / f"{FILE}.json", dict(
            duration=settings["duration"], max_level=settings["max_level"], seed=SEED,
            hit=HIT, elapsed_s=time.time() - start, probes=probes, curves=list(curves)))

    with open_executor(workers=args.workers) as executor:
        probes, curves = push_curves(executor, on_round=save, **settings)
    save(probes, curves)
    print(push_figure(curves, folder / f"{FILE}.png"))
    for c in curves:
        print(f"{c['law']} {c['side']} adjusted={c['adjusted']}: {c['speed']:.2f} m/s, "
              f"{c['impulse']:.3f} N s")


if __name__ == "__main__":
    main()
