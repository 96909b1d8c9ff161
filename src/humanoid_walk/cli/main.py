"""The `humanoid-walk` command: a thin dispatcher over `humanoid_walk.cli.*`.

Each sub-command module defines `add_arguments(parser)` and `main(args) -> int`.
User errors (UserError) print one line and exit 2; failed runs (RunFailed) exit 3.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from humanoid_walk import __version__
from humanoid_walk.errors import IgnoredSetting, LoadWarning, RunFailed, UserError

COMMANDS = {
    "run": "simulate a humanoid (default: Talos walking forward) and record it",
    "pattern": "generate a CoM/ZMP pattern from a desired ZMP (the paper's generator)",
    "paper": "reproduce the paper's figures and tracking table in results/paper/",
    "scenarios": "list the built-in scenarios and which fit a robot (plan checks, then the IK over each plan)",
    "robots": "list the robot descriptions",
    "view": "open one or several runs' recordings in the Rerun viewer (--web: in a browser)",
    "bench": "measure the cost of each stage per control tick",
    "sweep": "run many configurations from a sweep file into one results table",
    "check": "run a stability suite (thresholds on metrics) for CI; exit 1 when a threshold fails",
    "tune": "search a robot's walking timing, CoM height, servo and stabilizer gains for the smallest ZMP error",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2, as for every user error
        raise UserError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="humanoid-walk", description="Headless humanoid walking experiments: LIPM pattern "
                     "generation (pole placement + advanced PZCSA), PlaCo whole-body IK, MuJoCo physics, ZMP "
                     "measured from contact forces, Rerun recordings. `humanoid-walk run` is the default walk.")
    parser.add_argument("--version", action="version", version=f"humanoid-walk {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, help_text in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        module = _module(name)
        if module is not None:
            module.add_arguments(p)
    return parser


def _module(name: str):
    try:
        return importlib.import_module(f"humanoid_walk.cli.{name}")
    except ModuleNotFoundError as exc:
        if exc.name == f"humanoid_walk.cli.{name}":
            return None
        raise


def _one_line_load_warnings() -> None:
    """Load warnings (meshes skipped, inertias fixed, joints locked) and settings without effect
    as one line each on stderr."""
    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, (LoadWarning, IgnoredSetting)):
            print(f"humanoid-walk: warning: {message}", file=sys.stderr)
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show


def main(argv: list[str] | None = None) -> int:
    _one_line_load_warnings()
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        module = _module(args.command)
        if module is None:
            raise UserError(f"command {args.command!r} is not available in this build")
        return int(module.main(args) or 0)
    except UserError as exc:
        print(f"humanoid-walk: error: {exc}", file=sys.stderr)
        return 2
    except RunFailed as exc:
        print(f"humanoid-walk: run failed: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("humanoid-walk: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
