"""`humanoid-walk robots`: list the robot descriptions of models/robots/ (name, DOF, mass, URDF);
`humanoid-walk robots init URDF [--out FILE.toml] [--tune ...]`: draft a description from a URDF
(`robot.draft`), and with --tune tune the draft (`cli.tune`) into FILE.tuned.toml."""

from __future__ import annotations

import argparse
import xml.etree.ElementTree as ET

from humanoid_walk.errors import UserError
from humanoid_walk.robot.description import load_robot, robot_names
from humanoid_walk.robot.urdf_model import ONE_DOF_TYPES, parse_urdf


def urdf_summary(text: str) -> tuple[int, float]:
    """(number of moving joints, total mass in kg) of a URDF text."""
    try:
        model = parse_urdf(text)
    except ET.ParseError as exc:
        raise UserError(f"URDF is not valid XML: {exc}") from None
    dof = sum(1 for j in model.joints if j.type in ONE_DOF_TYPES)
    mass = sum(link.inertial.mass_kg for link in model.links.values() if link.inertial is not None)
    return dof, mass


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("action", nargs="?", choices=["init"], help="init: draft a description from URDF")
    parser.add_argument("urdf", nargs="?", help="the URDF (absolute, relative, or inside example-robot-data)")
    parser.add_argument("--out", metavar="FILE.toml", help="where the draft goes (default: NAME.toml here)")
    parser.add_argument("--name", help="the robot's name (default: the URDF's file name)")
    parser.add_argument("--tune", action="store_true",
                        help="then tune the draft (humanoid-walk tune) into FILE.tuned.toml; the tune options apply")
    from humanoid_walk.cli.tune import add_tune_arguments

    add_tune_arguments(parser, prefix="init")


def init(args: argparse.Namespace) -> int:
    """Write the draft description and print what was derived and what to check."""
    from pathlib import Path

    from humanoid_walk.robot.description import resolve_urdf_path
    from humanoid_walk.robot.draft import draft_description
    from humanoid_walk.robot.draft_toml import draft_toml

    if not args.urdf:
        raise UserError("robots init needs a URDF path")
    path = resolve_urdf_path(args.urdf)
    name = args.name or path.stem
    out = Path(args.out or f"{name}.toml")
    if out.exists():
        raise UserError(f"{str(out)!r} exists: give another --out")
    tuned = out.with_name(f"{out.stem}.tuned.toml")
    if args.tune and tuned.exists():
        raise UserError(f"{str(tuned)!r} exists: give another --out")
    draft = draft_description(path, name)
    out.write_text(draft_toml(draft, str(path)))
    print(f"wrote {out}")
    for note in draft.notes:
        print(f"  {note}")
    if not args.tune:
        print(f"  check: humanoid-walk run --robot {out} --scenario stand, then --scenario forward")
        return 0
    from humanoid_walk.cli.tune import tune

    return tune(out, args, None)


def main(args: argparse.Namespace) -> int:
    if getattr(args, "action", None) == "init":
        return init(args)
    rows = []
    for name in robot_names():
        desc = load_robot(name)
        dof, mass = urdf_summary(desc.urdf_path().read_text())
        rows.append((name, str(dof), f"{mass:.2f}", desc.urdf, desc.description))
    header = ("robot", "DOF", "mass_kg", "urdf", "description")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(4)]
    for r in [header] + rows:
        print("  ".join(c.ljust(w) for c, w in zip(r[:4], widths)) + "  " + r[4])
    return 0
