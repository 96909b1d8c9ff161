"""The dependencies of pyproject.toml with their version bounds, and the versions installed (for
tests/test_dependencies.py and the test run's header)."""

from __future__ import annotations

import re
import tomllib
from importlib import metadata
from pathlib import Path

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"
BOUNDED = ("numpy", "mujoco", "placo", "rerun-sdk", "ray")
"""The dependencies whose next major version could break every install: each needs an upper bound."""


def requirements() -> dict[str, str]:
    """Name -> version specifier ("numpy" -> ">=2.0,<3", "ray[tune]>=2.40,<3" -> ">=2.40,<3") of the
    dependencies and the extras."""
    project = tomllib.loads(PYPROJECT.read_text())["project"]
    specs = list(project["dependencies"])
    specs += [s for extra in project.get("optional-dependencies", {}).values() for s in extra]
    out: dict[str, str] = {}
    for spec in specs:
        m = re.match(r"^\s*([A-Za-z0-9_.-]+)\s*(?:\[[^\]]*\])?\s*(.*)$", spec)  # an extra ("ray[tune]") is not a bound
        out.setdefault(m.group(1).lower(), m.group(2).strip())
    return out


def installed(name: str) -> str | None:
    """The installed version of distribution `name`, None when it is not installed."""
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def satisfies(version: str, specifier: str) -> bool:
    """Whether `version` satisfies `specifier` (packaging's rules when it is installed, else a
    comparison of the release numbers)."""
    try:
        from packaging.specifiers import SpecifierSet
    except ImportError:
        return all(_holds(version, clause.strip()) for clause in specifier.split(",") if clause.strip())
    return SpecifierSet(specifier).contains(version, prereleases=True)


def _release(text: str) -> tuple[int, ...]:
    return tuple(int(p) for p in re.findall(r"\d+", text.split("+")[0])[:3])


def _holds(version: str, clause: str) -> bool:
    op, bound = re.match(r"^(>=|<=|==|!=|<|>|~=)?\s*(.+)$", clause).groups()
    a, b = _release(version), _release(bound)
    n = max(len(a), len(b))
    a, b = a + (0,) * (n - len(a)), b + (0,) * (n - len(b))
    return {">=": a >= b, "<=": a <= b, "<": a < b, ">": a > b, "==": a == b, "!=": a != b,
            "~=": a >= b, None: a == b}[op]


def header_line() -> str:
    """"dependencies: numpy 2.3.5 (>=2.0,<3), ..." for the test run's header."""
    req = requirements()
    return "dependencies: " + ", ".join(f"{n} {installed(n) or 'not installed'} ({req.get(n, '')})" for n in BOUNDED)
