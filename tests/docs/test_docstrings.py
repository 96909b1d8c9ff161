"""Every public API name has a docstring, and what takes or gives a physical quantity states its unit.

The public API is what `import humanoid_walk as hw` offers (`hw.run`, `hw.load_run`, `hw.Run`,
`hw.RunConfig`, `hw.UserError`), the public members of its classes, every key of a run's
config.toml (the dataclass fields behind `hw.RunConfig` and the dotted options of `hw.run`), and
the pattern generator API the documentation site documents (`pattern.lipm.LipmParams`,
`pattern.offline.generate` / `PatternResult`, `experiments.paper_cases.paper_case`).

The unit rule, kept simple: a name is *physical* when one of its words (split at "_") names a
physical quantity (`PHYSICAL_WORDS`: height, time, force, yaw, ...). A physical name states its
unit when it ends in a unit suffix (`_m`, `_s`, `_n`, `_rad`, `_deg`, `_mps`, ...: the project's
convention) or when its docstring (the attribute's, or the function's for a parameter) names a
unit (`UNIT_IN_TEXT`: "metres", "seconds", "(m)", ", s", "m/s", "1/s", "N m", ...). Names that
end in a dimensionless word (`_scale`, `_gain`, `_fraction`, `_ratio`), switches (bool fields),
counts and names need no unit.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import sys
from pathlib import Path

import pytest

import humanoid_walk as hw

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

import docs_reference  # noqa: E402

PHYSICAL_WORDS = frozenset((
    "height", "length", "width", "spacing", "distance", "position", "offset", "time", "duration", "period",
    "dt", "delay", "speed", "velocity", "acceleration", "jerk", "force", "torque", "mass", "gravity", "yaw",
    "roll", "pitch", "angle", "tilt", "margin", "omega", "rate", "frequency"))
"""Words that make a name a physical quantity."""

UNIT_SUFFIXES = ("_m", "_s", "_n", "_rad", "_deg", "_mps", "_mps2", "_mps3", "_kg", "_hz", "_us", "_nm")
"""Name endings that state a unit."""

DIMENSIONLESS_ENDINGS = ("_scale", "_gain", "_fraction", "_ratio", "_rel")
"""Name endings of pure numbers."""

UNIT_IN_TEXT = re.compile(
    r"\b(metres?|meters?|seconds?|radians?|degrees?|newtons?|kg|hertz|Hz)\b"
    r"|[(,]\s*(m|s|N|rad|deg|kg|Hz)\b|\bm/s\b|\b1/s\b|\bN m\b|m / \(N s\)|\bN s\b")
"""A unit named in a docstring."""

API_MODULES = {"run": "humanoid_walk.runner.python_api", "load_run": "humanoid_walk.runner.python_api",
               "Run": "humanoid_walk.runner.python_api", "RunConfig": "humanoid_walk.config",
               "UserError": "humanoid_walk.errors"}


def is_physical(name: str) -> bool:
    return (bool(PHYSICAL_WORDS & set(name.lower().split("_")))
            and not name.lower().endswith(DIMENSIONLESS_ENDINGS))


def states_unit(name: str, doc: str | None) -> bool:
    """True when `name` needs no unit or states one, by its ending or in `doc`."""
    return (not is_physical(name) or name.lower().endswith(UNIT_SUFFIXES)
            or bool(doc and UNIT_IN_TEXT.search(doc)))


def public_names() -> list[str]:
    names = sorted(getattr(hw, "__all__", None) or hw._API)
    assert names == sorted(API_MODULES)  # a new top-level name is added here, with its docstrings
    return names


def _own_doc(obj) -> str:
    doc = inspect.getdoc(obj) or ""
    auto = inspect.isclass(obj) and doc.startswith(obj.__name__ + "(")  # the dataclass's generated one
    return "" if auto else doc


def _members(cls: type) -> list[tuple[str, object]]:
    return [(n, m) for n, m in vars(cls).items() if not n.startswith("_")
            and (inspect.isfunction(m) or isinstance(m, (property, classmethod, staticmethod)))]


def _config_classes() -> list[type]:
    return [cls for _, cls in docs_reference.config_tables()]


def _field_docs() -> list[tuple[str, str, str]]:
    """(where, field name, its docstring) of every config key and of the documented pattern API's fields."""
    from humanoid_walk.pattern.lipm import LipmParams
    from humanoid_walk.pattern.offline import PatternResult

    out = []
    for cls in (*_config_classes(), LipmParams, PatternResult):
        docs = docs_reference.attribute_docstrings(cls)
        out += [(cls.__name__, f.name, docs.get(f.name, "")) for f in dataclasses.fields(cls)
                if not isinstance(f.default, bool)]  # a switch
    return out


def _callables():
    from humanoid_walk.experiments.paper_cases import paper_case
    from humanoid_walk.pattern.lipm import LipmParams
    from humanoid_walk.pattern.offline import generate

    funcs = [hw.run, hw.load_run, paper_case, generate]
    for cls in (hw.Run, hw.RunConfig, LipmParams):
        funcs += [getattr(m, "__func__", getattr(m, "fget", m)) for _, m in _members(cls)]
    return funcs


@pytest.mark.parametrize("name", public_names())
def test_every_public_name_has_a_docstring(name):
    obj = getattr(hw, name)
    assert obj.__module__ == API_MODULES[name]
    assert len(_own_doc(obj)) > 20, f"hw.{name} has no docstring"


@pytest.mark.parametrize("cls", [hw.Run, hw.RunConfig, *_config_classes()[1:]], ids=lambda c: c.__name__)
def test_public_classes_and_their_members_have_docstrings(cls):
    assert _own_doc(cls), f"{cls.__name__} has no docstring"
    missing = [n for n, m in _members(cls) if not inspect.getdoc(getattr(m, "__func__", m))]
    assert missing == [], f"{cls.__name__}: members without a docstring"


def test_every_field_and_parameter_states_its_unit():
    bad = [f"{where}.{name}: {doc!r}" for where, name, doc in _field_docs() if not states_unit(name, doc)]
    for func in _callables():
        doc = inspect.getdoc(func) or ""
        bad += [f"{func.__qualname__}({p})" for p in inspect.signature(func).parameters
                if p not in ("self", "cls") and not states_unit(p, doc)]
        if not states_unit(func.__name__, doc):
            bad.append(f"{func.__qualname__} (returns a physical quantity)")
    assert bad == []


@pytest.mark.parametrize("name, doc, ok", [
    ("com_height_m", "", True),                          # unit by name
    ("zmp_gain", "", True),                              # a gain: not physical
    ("n_order", "Forthcoming samples", True),
    ("settle_time", "Time after the plan.", False),       # physical, no unit anywhere
    ("settle_time", "Time after the plan, seconds.", True),
    ("max_offset", "Largest CoM offset (m).", True),
    ("max_offset", "Largest CoM offset of the robot's trunk.", False),  # "'s" is no unit
    ("omega", "sqrt(g / z_c), 1/s.", True),
    ("push_force", "How hard.", False),
    ("mass_scale", "Factor on every mass.", True),      # a pure number
])
def test_the_unit_rule(name, doc, ok):
    assert states_unit(name, doc) is ok
