"""``smclab list``: the robots, their plans and which law runs on which."""

from smclab.diagrams import get_robot
from smclab.experiments.setups import available_setups
from smclab.systems.controllers.registry import laws

__all__ = ["cmd_list"]


def cmd_list(args):
    """Print the robots, their plans and the law x robot table; returns 0."""
    names = available_setups()
    robots = [get_robot(name) for name in names]
    for robot in robots:
        line = f"{robot.name:4s} {robot.description}"
        if robot.scenarios:
            line += f"\n     scenarios: {', '.join(robot.scenarios)}"
        print(line)
    print("\ncontrollers (any law on any robot):")
    registered = laws()
    width = max(len(law) for law in registered)
    print(f"  {'':{width}s}  " + "  ".join(f"{r.name:11s}" for r in robots) + "  description")
    for name, law in registered.items():
        marks = "  ".join(f"{_mark(robot, law):11s}" for robot in robots)
        print(f"  {name:{width}s}  {marks}  {law.description}")
    print("\n  paper: the paper's own comparison; yes: runs; needs model: the robot has no "
          "nominal model")
    return 0


def _mark(robot, law):
    if law.name in robot.paper_laws:
        return "paper"
    if law.model == "required" and robot.nominal_model() is None:
        return "needs model"
    return "yes"
