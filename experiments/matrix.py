"""The law x robot matrix: every registered law on every robot at its default gains."""

import numpy as np

from smclab.diagrams import SimulationDiverged, get_robot, run
from smclab.experiments.setups import available_setups, run_metrics
from smclab.systems.controllers.registry import laws as registered_laws

__all__ = ["matrix_rows", "matrix_section"]

#: Quick-mode horizons (s); the full matrix runs each robot's default duration.
QUICK = {"arm": 2.0, "exo": 2.0, "nao": 2.0}


def matrix_rows(*, quick=False, progress=None, laws=None, robots=None):
    """One dict per (robot, law): RMS, chattering, fell, distance (walkers), or the failure."""
    rows = []
    for name in robots or available_setups():
        robot = get_robot(name)
        duration = QUICK.get(name, 2.0) if quick else robot.default_duration
        for law in laws or registered_laws():
            row = {"robot": name, "law": law, "duration": duration}
            try:
                result = run(robot, law, duration=duration, progress=progress)
            except (SimulationDiverged, ValueError) as error:
                row["failure"] = str(error).splitlines()[0]
                rows.append(row)
                continue
            m = run_metrics(result, 1.0 if duration > 2.0 else 0.0)
            row.update(rms=float(np.mean(list(m["rms"].values()))), chattering=m["chattering"],
                       fell=result.fell, fall_time=result.fall_time,
                       distance=m.get("distance"))
            rows.append(row)
    return rows


def matrix_section(out_dir, *, quick=False, progress=None):
    """The report's robot x law table at each robot's documented default gains."""
    lines = [
        "## Any law on any robot: the law x robot matrix",
        "",
        "Every registered law on every robot, at the robot's documented default gains "
        "(`smclab.diagrams.robots`), no tuning, the robot's default disturbance and scenario. "
        "A law that cannot hold a robot is a result: the table says when it fell.",
        "",
        "| robot | law | horizon (s) | mean joint RMS (rad) | chattering (N m/s) | fell | "
        "distance (m) |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in matrix_rows(quick=quick, progress=progress):
        if "failure" in row:
            lines.append(f"| {row['robot']} | {row['law']} | {row['duration']:g} | "
                         f"failed: {row['failure']} | | | |")
            continue
        fell = f"yes, at {row['fall_time']:.2f} s" if row["fell"] else "no"
        distance = "-" if row["distance"] is None else f"{row['distance']:.3f}"
        lines.append(f"| {row['robot']} | {row['law']} | {row['duration']:g} | "
                     f"{row['rms']:.4f} | {row['chattering']:.0f} | {fell} | {distance} |")
    return "\n".join(lines)
