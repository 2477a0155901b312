"""``smclab run`` end to end, this tree against an earlier commit's (default: where it left main).

It answers whether a change slows down a run without ``--meshcat``. Each timing is one fresh
``python -m smclab.experiments.cli run SETUP --quiet`` process (imports, build, simulation,
``run.npz``, metrics, figures), so whatever a change adds at import or per run is counted. The
earlier commit's tree is exported with ``git archive`` into a temporary folder and imported from
there (a ``smclab`` namespace of links to its layer folders, first on ``PYTHONPATH``, so it shadows
this editable install). Runs alternate between the two trees, so machine noise affects both alike;
the ratio of medians is printed, and the same run with ``--meshcat`` for comparison (live view,
paced to at most real time so it can be watched, and ``replay.html``).

Usage::

    python benchmarks/bench_cli_run.py [--baseline REV] [--setup arm] [--duration 10]
                                       [--repeats 5]
"""

import argparse
import io
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("systems", "planning", "tuning", "diagrams", "analysis", "experiments", "models")


def export_tree(rev, folder):
    """``rev``'s files under ``folder/tree`` and a ``folder/path/smclab`` namespace of links to
    its layers; returns the folder to put first on ``PYTHONPATH``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True,
                             capture_output=True).stdout
    tree = folder / "tree"
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(tree, filter="data")
    package = folder / "path" / "smclab"
    package.mkdir(parents=True)
    for layer in LAYERS:
        (package / layer).symlink_to(tree / layer)
    return folder / "path"


def time_run(argv, out, pythonpath=None):
    """Wall seconds of one ``smclab run`` process."""
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = f"{pythonpath}{os.pathsep}{env.get('PYTHONPATH', '')}"
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "smclab.experiments.cli", "run", *argv, "--quiet",
                    "--out", str(out)], check=True, env=env, cwd=out.parent,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=None,
                        help="the commit to compare with (default: where this branch left main)")
    parser.add_argument("--setup", default="arm")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    if args.baseline is None:
        args.baseline = subprocess.run(["git", "-C", str(ROOT), "merge-base", "HEAD", "main"],
                                       check=True, capture_output=True,
                                       text=True).stdout.strip()[:10]
    run = [args.setup, "--duration", f"{args.duration:g}"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        before = export_tree(args.baseline, tmp / "baseline")
        check = subprocess.run([sys.executable, "-c", "import smclab.diagrams as d; "
                                "print(d.__file__)"], env={**os.environ, "PYTHONPATH": str(
                                    before)}, capture_output=True, text=True, check=True)
        assert str(tmp) in check.stdout, "the baseline tree did not shadow this install"
        times = {"before": [], "now": [], "now --meshcat": []}
        for i in range(args.repeats):
            times["before"].append(time_run(run, tmp / f"before{i}", before))
            times["now"].append(time_run(run, tmp / f"now{i}"))
            times["now --meshcat"].append(time_run([*run, "--meshcat"], tmp / f"meshcat{i}"))
    base = statistics.median(times["before"])
    print(f"smclab run {' '.join(run)} --quiet, median of {args.repeats} fresh processes; "
          f"before = {args.baseline}")
    for name, values in times.items():
        wall = statistics.median(values)
        print(f"{name:14s} {wall:7.2f} s  ratio {wall / base:5.2f}  "
              f"(min {min(values):.2f}, max {max(values):.2f})")


if __name__ == "__main__":
    main()
