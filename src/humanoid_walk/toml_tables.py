"""Reading TOML files into tables, with errors that name the file and the bad key (robot descriptions,
scenarios, plans and run configurations all go through it).
"""

from __future__ import annotations

from collections.abc import Sequence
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


def check_keys(table: object, known: Sequence[str], where: str) -> None:
    """UserError unless `table` is a dict whose keys are all in `known` (names the first bad one)."""
    if not isinstance(table, dict):
        raise UserError(f"{where} must be a table, got {table!r}")
    bad = sorted(set(table) - set(known))
    if bad:
        raise UserError(f"{where}: unknown key {bad[0]!r} (known: {', '.join(known)})")
