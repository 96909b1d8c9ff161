"""Exceptions that the command line turns into one clear line and an exit code."""


class UserError(Exception):
    """Bad input from the user (file, flag, value). The CLI prints it and exits with code 2."""


class RunFailed(Exception):
    """A run that could not finish (fall, infeasible IK, numerical failure). Exit code 3."""


class LoadWarning(UserWarning):
    """Something a robot's files needed fixing or skipping on load (the CLI prints one line)."""
