"""`humanoid-walk robots`: list the robot descriptions of models/robots/ (name, DOF, mass, URDF)."""

from __future__ import annotations

import argparse
import xml.etree.ElementTree as ET

from humanoid_walk.errors import UserError
from humanoid_walk.robot.description import load_robot, robot_names

_MOVING = ("revolute", "continuous", "prismatic")


def urdf_summary(text: str) -> tuple[int, float]:
    """(number of moving joints, total mass in kg) of a URDF text."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise UserError(f"URDF is not valid XML: {exc}") from None
    dof = sum(1 for j in root.iter("joint") if j.get("type") in _MOVING)
    mass = sum(float(m.get("value", 0.0)) for link in root.iter("link")
               for m in link.findall("inertial/mass"))
    return dof, mass


def add_arguments(parser: argparse.ArgumentParser) -> None:
    pass


def main(args: argparse.Namespace) -> int:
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
