"""The package's layout: no module imports from a later stage than its own (the order is the one
written in the package docstring), and the shared modules import no stage."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import humanoid_walk

PACKAGE = Path(humanoid_walk.__file__).parent


def stage_order() -> list[str]:
    line = next(ln for ln in humanoid_walk.__doc__.splitlines() if "->" in ln and "robot" in ln)
    return [s.strip() for s in line.split("->")]


def shared_modules() -> list[str]:
    text = humanoid_walk.__doc__.split("Shared modules")[1]
    return re.findall(r"[a-z_]+(?=[,.])", text.split(":", 1)[1])


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported_modules(path: Path) -> set[str]:
    """Every humanoid_walk module that `path` imports, at any depth (lazy imports included)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{path}: relative import"
            if node.module == "humanoid_walk":
                out.update(f"humanoid_walk.{a.name}" for a in node.names)
            elif node.module and node.module.startswith("humanoid_walk."):
                out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("humanoid_walk"))
    return out


def stage_of(module: str, order: list[str]) -> int | None:
    """Index of the module's stage in `order`; None for the package and the shared modules."""
    parts = module.split(".")
    return order.index(parts[1]) if len(parts) > 1 and parts[1] in order else None


def test_the_docstring_names_every_subpackage_and_shared_module():
    subpackages = sorted(p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists())
    assert sorted(stage_order()) == subpackages
    modules = sorted(p.stem for p in PACKAGE.glob("*.py") if p.stem not in ("__init__", "__main__"))
    assert sorted(shared_modules()) == modules


def test_no_module_imports_a_later_stage():
    order = stage_order()
    shared = {f"humanoid_walk.{m}" for m in shared_modules()}
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        me = module_name(path)
        mine = stage_of(me, order)
        for other in sorted(imported_modules(path)):
            theirs = stage_of(other, order)
            if mine is None and me in shared and theirs is not None:
                bad.append(f"{me} (shared) imports {other}")
            elif mine is not None and theirs is not None and theirs > mine:
                bad.append(f"{me} ({order[mine]}) imports {other} ({order[theirs]})")
    assert not bad, "\n".join(bad)


def test_the_check_sees_a_violation(tmp_path):
    """The walker finds lazy imports inside functions too."""
    f = tmp_path / "m.py"
    f.write_text("def f():\n    from humanoid_walk.runner.walk import run_walk\n")
    assert imported_modules(f) == {"humanoid_walk.runner.walk"}
    order = stage_order()
    assert stage_of("humanoid_walk.runner.walk", order) > stage_of("humanoid_walk.plan.footsteps", order)
