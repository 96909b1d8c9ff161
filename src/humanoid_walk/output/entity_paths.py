"""Entity path parts made from names (bodies, geoms, columns, event kinds, run labels): what Rerun
accepts in a path, and distinct where two names would be the same."""

from __future__ import annotations

from collections.abc import Container


def path_part(name: str) -> str:
    """An entity path part: characters other than letters, digits, `_`, `-` and `.` become `_`."""
    return "".join(c if c.isascii() and (c.isalnum() or c in "_-.") else "_" for c in name) or "_"


def numbered(base: str, taken: Container[str]) -> str:
    """`base`, else the first of `base_2`, `base_3`, ... not in `taken`."""
    name, k = base, 2
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    return name
