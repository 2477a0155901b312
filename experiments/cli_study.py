"""``smclab reproduce``, ``bench`` and ``report``: the studies, the benchmark, the report."""

import os
from pathlib import Path

from smclab.diagrams.io import prepare_set, write_text
from smclab.experiments.cli_args import names, number

__all__ = ["add_study_parsers", "cmd_bench", "cmd_report", "cmd_reproduce"]


def add_study_parsers(sub):
    """Add ``reproduce``, ``bench`` and ``report`` and their options to the subparsers
    ``sub``."""
    reproduce = sub.add_parser(
        "reproduce", help="every paper's comparison and report.md",
        description="Run every study's tier into --out, then render report.md. Tiers: "
        "--quick (the runs flagged quick, short horizons), the default (every run without "
        "`full: true` in its study file: each paper's main comparison), --full (every run). "
        "A run whose row is in --out is not run again; the report renders every tier's rows "
        "that are there and says which tier each section ran and when.")
    tiers = reproduce.add_mutually_exclusive_group()
    tiers.add_argument("--quick", action="store_true",
                       help="the quick tier: a few runs at short horizons, for a smoke run")
    tiers.add_argument("--full", action="store_true",
                       help="the full tier: every run, the heavy studies too (the NAO's "
                       "other TDE variants, carpet-seed walk-quality tables, speed plans and "
                       "period study, the arm on a continuous plant, the exo's PD under the "
                       "heavier model); the default tier is every paper's main comparison")
    reproduce.add_argument("--out", type=Path, default=Path("results"))
    reproduce.add_argument("--quiet", action="store_true")
    reproduce.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                           help="sections run side by side in this many processes (default: "
                                "2, or 1 on a single core)")

    bench = sub.add_parser(
        "bench", help="the robustness benchmark: every law on a robot's perturbation ladders",
        description="Run the robot's ladders (experiments/bench/ROBOT.yaml, or a ladder file) "
                    "on the held-out seeds into OUT/bench-ROBOT/rows.json (resumed where it "
                    "stopped) and render bench.md beside it; usage.json there says where the "
                    "CPU went (this process by thread, each worker, the rows, the tree).")
    bench.add_argument("robot", metavar="ROBOT|FILE.yaml")
    bench.add_argument("--laws", metavar="LAW,LAW", help="default: every registered law")
    bench.add_argument("--categories", metavar="NAME,NAME",
                       help="default: every category of the ladder")
    bench.add_argument("--seeds", type=number("--seeds", int, 1, strict=False), metavar="N",
                       help="the first N held-out seeds (default: all)")
    bench.add_argument("--quick", action="store_true",
                       help="the ladder's quick_duration as the horizon, for a smoke run")
    bench_workers = bench.add_mutually_exclusive_group()
    bench_workers.add_argument("--workers", type=number("--workers", int, 1, strict=False),
                               metavar="N", help="run in N local processes")
    bench_workers.add_argument("--dask", metavar="ADDRESS|local",
                               help="run on a Dask scheduler, or a LocalCluster")
    bench.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                       help="results folder (default results): DIR/bench-ROBOT/")
    bench.add_argument("--quiet", action="store_true", help="no progress lines")

    report = sub.add_parser("report", help="render RESULTS_DIR/report.md from its studies' rows "
                                           "(no simulation)")
    report.add_argument("results", type=Path, metavar="RESULTS_DIR")


def cmd_reproduce(args):
    """Run every study's tier of ``args`` and render the report; returns 0."""
    from smclab.experiments.reproduce import reproduce

    reproduce(args.out, quick=args.quick, full=args.full, workers=args.workers,
              quiet=args.quiet)
    return 0



def cmd_bench(args):
    """Run the robustness benchmark of ``args`` and render its ``bench.md``; returns 0."""
    from smclab.diagrams.io import write_json
    from smclab.experiments.bench import bench_study, ladder_from_text, ladder_text
    from smclab.experiments.bench_usage import run_bench, usage_line
    from smclab.experiments.report_bench import FIGURES, bench_markdown
    from smclab.experiments.study import read_rows

    text, where = ladder_text(args.robot)
    ladder = ladder_from_text(text, where=where)
    study = bench_study(ladder, laws=names(args.laws, "--laws"),
                        categories=names(args.categories, "--categories"), seeds=args.seeds)
    folder = args.out / study.name
    prepare_set(folder, "--out")
    write_text(folder / "ladder.yaml", text)  # the ladder the rows are scored on
    say = None if args.quiet else (lambda line: print(line, flush=True))
    path, usage = run_bench(study, args.out, quick=args.quick, workers=args.workers,
                            dask=args.dask, progress=say)
    write_json(folder / "usage.json", usage)
    figures = [name for name in FIGURES if (folder / name).exists()]
    bench = folder / "bench.md"
    write_text(bench, bench_markdown(read_rows(path)["rows"], ladder, figures=figures,
                                     heading="#") + "\n")
    if not args.quiet:
        print(f"{study.name}: {usage_line(usage)}")
        print(f"wrote {path} and {bench}")
    return 0


def cmd_report(args):
    """Render ``report.md`` from the rows in ``args.results``; returns 0."""
    from smclab.experiments.report import write_report

    print(f"wrote {write_report(args.results)}")
    return 0
