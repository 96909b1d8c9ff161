"""Reading TOML files into tables, with errors that name the file (robot descriptions, scenarios,
plans, sweeps, suites and run configurations all go through it; `validators` checks their keys
and values).
"""

from __future__ import annotations

from pathlib import Path

from humanoid_walk.errors import UserError


def read_toml(path: Path | str, what: str = "file") -> dict:
    """Parse a TOML file; a missing, unreadable or invalid file is a UserError naming it."""
    import tomllib

    path = Path(path)
    try:
        return tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise UserError(f"{what} not found: {str(path)!r}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"cannot read {what} {str(path)!r}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{what} {str(path)!r} is not valid TOML: {exc}") from None
