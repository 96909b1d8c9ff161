"""Exceptions that the command line turns into one clear line and an exit code."""

from __future__ import annotations

import sys
from collections.abc import Callable


class UserError(Exception):
    """Bad input from the user (file, flag, value). The CLI prints it and exits with code 2."""


class RunFailed(Exception):
    """A run that could not finish (fall, infeasible IK, numerical failure). Exit code 3."""


class LoadWarning(UserWarning):
    """Something a robot's files needed fixing or skipping on load (the CLI prints one line)."""


class IgnoredSetting(UserWarning):
    """A setting that has no effect in the configuration given (the CLI prints one line)."""


def run_script(main: Callable[[], int], prog: str) -> int:
    """`main()` of a study script, with a UserError turned into one line on stderr and exit 2 (as
    the CLI does), instead of a traceback."""
    try:
        return main()
    except UserError as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
