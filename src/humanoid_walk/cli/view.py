"""`humanoid-walk view RUN_DIR_OR_RRD`: open a recording in the Rerun viewer.

Where there is no display (a headless machine), say how to open the file elsewhere instead.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

from humanoid_walk.errors import UserError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("target", metavar="RUN_DIR_OR_RRD", help="a run folder or a .rrd file")


def recording_path(target: str) -> Path:
    path = Path(target)
    if path.is_dir():
        path = path / "recording.rrd"
    if not path.is_file():
        raise UserError(f"no recording at {str(path)!r} (was the run made with --no-rrd?)")
    return path


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.output.recording import has_display

    path = recording_path(args.target)
    viewer = shutil.which("rerun")
    if not has_display() or viewer is None:
        print(f"No display here: copy {path} to a machine with a screen and run `rerun {path.name}` "
              f"(pip install rerun-sdk==0.41.*).")
        return 0
    return subprocess.call([viewer, str(path)], stdout=sys.stdout, stderr=sys.stderr)
