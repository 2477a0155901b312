"""The ``smclab`` command line.

Bad arguments exit with status 2 and one line on stderr; results are written atomically.
"""

import argparse
import os
import sys
from pathlib import Path

from smclab.diagrams import SimulationDiverged
from smclab.experiments.cli_args import Parser, UsageError, number, parse_gain_overrides
from smclab.experiments.cli_heap import long_lived_heap, skip_final_collection
from smclab.experiments.cli_list import cmd_list
from smclab.experiments.cli_run import add_run_parser, cmd_run, run_scenario
from smclab.experiments.cli_study import (
    add_study_parsers,
    cmd_bench,
    cmd_report,
    cmd_reproduce,
)

__all__ = ["UsageError", "build_parser", "main", "parse_gain_overrides", "run_scenario"]

#: ``smclab run``'s heap guard, under the name the command line's tests use.
_long_lived_heap = long_lived_heap


def build_parser():
    """The argument parser of the ``smclab`` command."""
    parser = Parser(prog="smclab", description="Sliding-mode-family robust control on Drake.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    sub.add_parser("list", help="list setups, their controllers and scenarios")

    add_run_parser(sub)

    tune = sub.add_parser("tune", help="tune a controller's gains with PSO or Harmony Search")
    tune.add_argument("setup")
    tune.add_argument("--controller", required=True)
    tune.add_argument("--optimizer", required=True)
    tune.add_argument("--population", type=number("--population", int, 1, strict=False),
                      help="PSO particles, or HS memory size and batch (default 20; exo 10; "
                           ">= 2)")
    tune.add_argument("--iterations", type=number("--iterations", int, 1, strict=False),
                      help="PSO swarm evaluations, or HS batches counting the initial memory "
                           "(default 50; exo 11)")
    tune.add_argument("--seed", type=number("--seed", int, 0, strict=False), default=0)
    tune.add_argument("--duration", type=number("--duration"),
                      help="simulated seconds per evaluation (default 10)")
    tune.add_argument("--gains", metavar="NAME,NAME", help="gains to tune (default: the paper's)")
    tune.add_argument("--start-at-defaults", action=argparse.BooleanOptionalAction,
                      help="put the untuned defaults into the first batch, so the result is "
                           "never worse than them (default: on for exo, off for arm, whose "
                           "Table-2 PSO starts at random)")
    tune.add_argument("--start", type=Path, metavar="FILE",
                      help="start at the law's point in FILE (a result.json or a tuned set) "
                           "in place of the defaults")
    tune.add_argument("--spread", type=number("--spread"), metavar="S",
                      help="hs with a start: draw the rest of the initial memory around it, "
                           "each value scaled by 1 + S U(-1, 1), S in (0, 1]")
    tune.add_argument("--backend", choices=("cpp", "python"),
                      help="exo: how the law runs in every walk (default: cpp where it can)")
    tune.add_argument("--scenario",
                      help="exo: the gait every walk follows (default: the flat-footed one; "
                           "huang: the paper's Fig. 1 gait)")
    tune.add_argument("--disturbance", type=number("--disturbance", minimum=0.0, strict=False),
                      metavar="PERCENT",
                      help="exo: the disturbance every walk is scored under, in percent of "
                           "the exo's torque scale (default 0)")
    tune.add_argument("--torso", metavar="none|NAME,NAME",
                      help="exo: the trunk pitch parameters searched with the gains (default "
                           "offset,amplitude,phase; none: every walk at the gait's own pitch, "
                           "as the law x robot matrix walks)")
    tune.add_argument("--seeds", type=number("--seeds", int, 1, strict=False), metavar="K",
                      help="score each candidate over scenario seeds 0..K-1 (disturbance, "
                           "terrain, noise), then walk the result on held-out seeds 100..")
    tune.add_argument("--robust", metavar="mean|worst|cvar",
                      help="how --seeds and --jitter-points aggregate a candidate's walks "
                           "(default mean; cvar: the mean of the worst ceil(alpha K))")
    tune.add_argument("--cvar-alpha", type=number("--cvar-alpha"),
                      metavar="A", help="the CVaR's share of the worst seeds, in (0, 1] "
                                        "(default 0.5)")
    tune.add_argument("--held-out", type=number("--held-out", int, 0, strict=False),
                      metavar="N", help="with --seeds: held-out seeds 100..100+N-1 the result "
                                        "is walked on (default 8)")
    tune.add_argument("--figures", type=number("--figures", int, 1, strict=False), metavar="N",
                      help="round every candidate's gains to N significant figures before it "
                           "runs, so the best point is scored as it ships (default: full "
                           "precision)")
    tune.add_argument("--jitter", type=number("--jitter"), metavar="REL",
                      help="with --jitter-points: score each candidate also at relative "
                           "perturbations of its gains of up to REL, in (0, 1)")
    tune.add_argument("--jitter-points", type=number("--jitter-points", int, 1, strict=False),
                      metavar="K", help="the K seeded neighbours of --jitter, aggregated with "
                                        "every seed's walk by --robust")
    tune.add_argument("--jitter-seed", type=number("--jitter-seed", int, 0, strict=False),
                      metavar="S", help="seeds the neighbours' perturbations (default 0)")
    workers = tune.add_mutually_exclusive_group()
    workers.add_argument("--workers", type=number("--workers", int, 1, strict=False),
                         help="evaluate each batch in N local processes")
    workers.add_argument("--dask", metavar="ADDRESS|local",
                         help="evaluate on a Dask scheduler, or a LocalCluster started for the run")
    tune.add_argument("--checkpoint", type=Path,
                      help="resume from FILE if it exists; rewritten after every iteration")
    tune.add_argument("--out", type=Path,
                      help="output folder (default results/tune-SETUP-CONTROLLER-OPTIMIZER)")
    tune.add_argument("--quiet", action="store_true")

    add_study_parsers(sub)
    return parser


def cmd_tune(args):
    """Tune the gains of ``args`` (:func:`~smclab.experiments.cli_tune.run_tune`)."""
    from smclab.experiments.cli_tune import run_tune

    return run_tune(args)


COMMANDS = {"list": cmd_list, "run": cmd_run, "tune": cmd_tune, "reproduce": cmd_reproduce,
            "report": cmd_report, "bench": cmd_bench}


def main(argv=None):
    """Entry point of the ``smclab`` console script; returns the exit status."""
    skip_final_collection()
    try:
        args = build_parser().parse_args(argv)
        return COMMANDS[args.command](args)
    except (UsageError, ValueError) as error:
        print(f"smclab: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (smclab list | head): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as error:  # e.g. --out names a file or an unwritable folder
        print(f"smclab: error: {error.strerror or error}: {error.filename or ''}",
              file=sys.stderr)
        return 2
    except SimulationDiverged as error:
        print(f"smclab: simulation failed: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("smclab: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

