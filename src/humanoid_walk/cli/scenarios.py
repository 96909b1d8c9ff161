"""`humanoid-walk scenarios [--robot NAME]`: the built-in scenarios, as planned for a robot."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default="talos",
                        help="robot the plans are scaled to and checked against (default: talos)")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.plan.scenarios import list_scenarios, load_scenario
    from humanoid_walk.robot.description import load_robot

    robot = load_robot(args.robot)
    rows = []
    for name, description in list_scenarios():
        sc = load_scenario(name, robot)
        extra = f", replans at {', '.join(f'{t:g} s' for t, _ in sc.replans)}" if sc.replans else ""
        extra += f", push {sc.push.force_n:g} N at {sc.push.time_s:g} s" if sc.push else ""
        rows.append((name, str(len(sc.final_plan.steps)), f"{sc.duration_hint_s:.1f}",
                     description + extra))
    header = ("scenario", "steps", "duration_s", f"description (robot {robot.name})")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(3)]
    for r in [header] + rows:
        print(f"{r[0]:<{widths[0]}}  {r[1]:>{widths[1]}}  {r[2]:>{widths[2]}}  {r[3]}")
    return 0
