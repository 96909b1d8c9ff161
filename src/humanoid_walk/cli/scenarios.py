"""`humanoid-walk scenarios [--robot NAME]`: the built-in scenarios, as planned for a robot.

Every scenario is listed, each with whether its plan fits the robot and, when not, why (the
plan check's message, or the joints the whole-body IK found at their limits on the plan:
`runner.kinematic_fit`), so one scenario out of reach does not hide the others.
"""

from __future__ import annotations

import argparse
import sys

from humanoid_walk.config import RunConfig


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default=RunConfig.robot,
                        help="robot the plans are scaled to and checked against (default: %(default)s)")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.plan.scenarios import list_scenarios
    from humanoid_walk.robot.body_size import REFERENCE_ROBOT, size_ratio
    from humanoid_walk.robot.description import load_robot
    from humanoid_walk.runner.kinematic_fit import scenario_fit
    from humanoid_walk.runner.one_run import Robots

    robot = load_robot(args.robot)
    robots = Robots()
    rows = []
    print(f"checking each plan on {robot.name}: its limits, then the whole-body IK over it (about a second each)",
          file=sys.stderr)
    for name, description in list_scenarios():
        sc, why = scenario_fit(name, args.robot, robot, robots)
        if sc is None:
            rows.append((name, "no", "-", "-", f"does not fit: {why}"))
            continue
        extra = f", replans at {', '.join(f'{t:g} s' for t, _ in sc.replans)}" if sc.replans else ""
        extra += "".join(f", push {p.describe()} at {p.time_s:g} s" for p in sc.pushes)
        rows.append((name, "yes", str(len(sc.final_plan.steps)), f"{sc.duration_hint_s:.1f}",
                     description + extra))
    scaled = "" if robot.name == REFERENCE_ROBOT else f"; unnamed scenarios scaled x{size_ratio(robot):.3f}"
    header = ("scenario", "fits", "steps", "duration_s", f"description (robot {robot.name}{scaled})")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(4)]
    for r in [header] + rows:
        print(f"{r[0]:<{widths[0]}}  {r[1]:<{widths[1]}}  {r[2]:>{widths[2]}}  {r[3]:>{widths[3]}}  {r[4]}")
    return 0
