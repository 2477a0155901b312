"""The law x robot matrix's section of the report."""

__all__ = ["render_matrix"]


def render_matrix(rows, links):
    """The law x robot matrix from the matrix study's rows."""
    lines = [
        "## Any law on any robot: the law x robot matrix",
        "",
        "Every registered law on every robot, at the robot's documented default gains "
        "(`smclab.diagrams.robots`), no tuning, the robot's default disturbance and scenario. "
        "A law that cannot hold a robot is a result: the table says when it fell and what was "
        "measured up to the fall (`experiments/matrix.py`: the joint longest at its effort "
        "limit, the first to leave its reference). A row `LAW_PRESET` runs the law at the "
        "robot's named gain preset (`robot.yaml` `presets`; `tde_paper`: the NAO paper's own "
        "gains), a row `LAW-PLAN` the law on another of the robot's plans (the NAO's kicks "
        "where a law walks its default plan and falls under them). Beside a fall, the joint "
        "whose time at its limit rose most in the last second before it says what gave out.",
        "",
        "| robot | law | horizon (s) | mean joint RMS (rad) | chattering (N m/s) | fell | "
        "distance (m) |",
        "|---|---|---|---|---|---|---|",
    ]
    robots = {}  # a robot's rows together (a preset's row beside its grid's), in study order
    for row in rows:
        robots.setdefault(row["id"].split("-", 1)[0], len(robots))
    for row in sorted(rows, key=lambda row: robots[row["id"].split("-", 1)[0]]):
        robot, law = row["id"].split("-", 1)
        m = row["measures"]
        if m is None:
            reason = row["failure"] or (row["diverged"] or {}).get("message", "no measures")
            lines.append(f"| {robot} | {law} | {_duration(row):g} | failed: {reason} | | | |")
            continue
        if row["diverged"]:
            lines.append(f"| {robot} | {law} | {m['duration']:g} | failed: "
                         f"{row['diverged']['message'].splitlines()[0]} | | | |")
            continue
        fell = f"yes, at {m['fall_time']:.2f} s" if m["fell"] else "no"
        if m["fell"] and m.get("limit"):
            fell += f": {m['limit']}"
        distance = "-" if m["distance"] is None else f"{m['distance']:.3f}"
        lines.append(f"| {robot} | {law} | {m['duration']:g} | {m['rms']:.4f} | "
                     f"{m['chattering']:.0f} | {fell} | {distance} |")
    return "\n".join(lines)


def _duration(row):
    from pydrake.common.yaml import yaml_load_data

    return float(yaml_load_data(row["request"]).get("duration") or 0.0)
