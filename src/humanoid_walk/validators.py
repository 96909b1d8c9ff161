"""The checks of every value read from a user: run configurations, plans, scenarios, robot files,
sweeps and suites all go through these, so that the same mistake gives the same one-line error.

Each validator takes the value and `where` (what names it in the message, e.g.
"config.toml: pattern.n_order") and returns the value as the caller uses it (a number as a float)
or raises UserError "WHERE must be ..., got VALUE". `check_keys` is the one unknown-key check
("WHERE: unknown key 'K' (did you mean 'pattern.k'?) (known: a, b, c)"), `did_you_mean` the one
suggestion of the closest known name (for keys, choices, robots, scenarios and metrics), and
`merge_tables` the one merger of nested tables.

A dataclass field declares its own rule beside its default with `checked(default, rule, ...)`;
`check_fields` applies the rules of every field of an instance (nested dataclasses included),
so an allowed-values tuple or a range is written once, next to the field it constrains.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import math
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from humanoid_walk.errors import UserError

Rule = Callable[[Any, str], Any]
"""A validator with its options bound: rule(value, where) -> value, or UserError."""


def number(value: Any, where: str) -> float:
    """A finite int or float (not a bool), as a float."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UserError(f"{where} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise UserError(f"{where} must be finite, got {value!r}")
    return float(value)


def positive(value: Any, where: str) -> float:
    """A finite number > 0."""
    x = number(value, where)
    if not x > 0:
        raise UserError(f"{where} must be > 0, got {value!r}")
    return x


def non_negative(value: Any, where: str) -> float:
    """A finite number >= 0."""
    x = number(value, where)
    if not x >= 0:
        raise UserError(f"{where} must be >= 0, got {value!r}")
    return x


def in_range(value: Any, where: str, low: float, high: float) -> float:
    """A finite number strictly between `low` and `high`."""
    x = number(value, where)
    if not low < x < high:
        raise UserError(f"{where} must be > {low:g} and < {high:g}, got {value!r}")
    return x


def integer(value: Any, where: str, minimum: int | None = None) -> int:
    """An int (not a bool), at least `minimum` when given."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise UserError(f"{where} must be an integer{_at_least(minimum)}, got {value!r}")
    if minimum is not None and value < minimum:
        raise UserError(f"{where} must be an integer{_at_least(minimum)}, got {value!r}")
    return value


def _at_least(minimum: int | None) -> str:
    return "" if minimum is None else f" >= {minimum}"


def one_of(value: Any, where: str, choices: Iterable[Any]) -> Any:
    """One of `choices` (a tuple of allowed values, or the keys of a registry)."""
    allowed = tuple(choices)
    if isinstance(value, bool) or value not in allowed:
        hint = did_you_mean(value, [str(c) for c in allowed]) if isinstance(value, str) else ""
        raise UserError(f"{where} must be one of {', '.join(map(str, allowed))}, got {value!r}{hint}")
    return value


def closest(name: str, known: Iterable[str]) -> str | None:
    """The known name closest to `name` (difflib's ratio, case aside), None when none is close."""
    by_lower: dict[str, str] = {}
    for k in known:
        by_lower.setdefault(str(k).lower(), str(k))
    if name.lower() in by_lower:
        return by_lower[name.lower()]
    cutoff = 0.5 if len(name) <= 3 else 0.6  # "g2" is 0.5 from "g1"
    match = difflib.get_close_matches(name.lower(), list(by_lower), n=1, cutoff=cutoff)
    return by_lower[match[0]] if match else None


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """" (did you mean 'X'?)" with the closest known name, or "" when none is close."""
    match = closest(name, known)
    return f" (did you mean {match!r}?)" if match is not None else ""


def closest_key(key: str, known: Iterable[str], section: str = "", elsewhere: Iterable[str] = ()) -> str | None:
    """The key a misspelt or misplaced `key` of the table `section` (a dotted path, "" at the
    top) most likely means, section-qualified: a close known key of this table, else a dotted
    name of `elsewhere` (the keys of other tables) whose last part is `key` or close to it
    ("method" -> "pattern.method")."""
    qualify = (lambda k: f"{section}.{k}") if section else (lambda k: k)
    here = closest(key, known)
    others = [e for e in elsewhere if e.rsplit(".", 1)[0] != section]
    same_leaf = [e for e in others if e.rsplit(".", 1)[-1].lower() == key.lower()]
    if same_leaf and (here is None or here.lower() != key.lower()):
        return same_leaf[0]
    if here is not None:
        return qualify(here)
    by_leaf = {e.rsplit(".", 1)[-1]: e for e in reversed(others)}
    leaf = closest(key, by_leaf)
    return by_leaf[leaf] if leaf is not None else closest(key, others)


def boolean(value: Any, where: str) -> bool:
    """true or false (not 0 or 1)."""
    if not isinstance(value, bool):
        raise UserError(f"{where} must be true or false, got {value!r}")
    return value


def string(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise UserError(f"{where} must be a string, got {value!r}")
    return value


def numbers(value: Any, where: str, count: int | None = None) -> tuple[float, ...]:
    """A list of finite numbers (exactly `count` of them when given), as a tuple of floats."""
    if not isinstance(value, (list, tuple)) or (count is not None and len(value) != count):
        size = "" if count is None else f"{count} "
        raise UserError(f"{where} must be a list of {size}numbers, got {value!r}")
    return tuple(number(v, f"{where}[{i}]") for i, v in enumerate(value))


def strings(value: Any, where: str) -> tuple[str, ...]:
    """A list of strings (names, patterns), as a tuple."""
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
        raise UserError(f"{where} must be a list of strings, got {value!r}")
    return tuple(value)


def table(value: Any, where: str) -> dict:
    """A TOML table (a dict)."""
    if not isinstance(value, dict):
        raise UserError(f"{where} must be a table, got {value!r}")
    return value


def check_keys(data: Any, known: Iterable[str], where: str, section: str = "",
               elsewhere: Iterable[str] = ()) -> dict:
    """`data` if it is a table whose keys are all in `known` (UserError naming the first other
    key, in sorted order, the closest known key (`closest_key`: `section` is this table's dotted
    path, `elsewhere` the dotted keys of other tables) and the known ones in the order given)."""
    known = tuple(known)
    bad = sorted(set(table(data, where)) - set(known), key=str)
    if bad:
        match = closest_key(str(bad[0]), known, section, elsewhere)
        hint = f" (did you mean {match!r}?)" if match is not None else ""
        raise UserError(f"{where}: unknown key {bad[0]!r}{hint} (known: {', '.join(known)})")
    return data


def require(data: Mapping[str, Any], keys: Iterable[str], where: str) -> None:
    """UserError naming the first of `keys` missing from `data`."""
    for key in keys:
        if key not in data:
            raise UserError(f"{where}: missing key {key!r}")


def merge_tables(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """`base` with `over` on top, table by table (values of `over` win; arrays replace)."""
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = value
    return out


# ---- rules declared on dataclass fields ---------------------------------------------------------

def checked(default: Any, rule: Callable[..., Any], **options: Any) -> Any:
    """A dataclass field with `default` whose value `check_fields` checks with `rule(value, where,
    **options)` (None passes: an optional value left out; a tuple or list is checked element by
    element)."""
    return dataclasses.field(default=default, metadata={"rule": functools.partial(rule, **options)})


def field_rule(cls: type, name: str) -> Rule | None:
    """The rule `checked` declared on field `name` of dataclass `cls` (None: no rule)."""
    return next(f.metadata.get("rule") for f in dataclasses.fields(cls) if f.name == name)


def allowed_values(cls: type, name: str) -> tuple[Any, ...]:
    """The choices of a field declared with `checked(default, one_of, choices=...)`."""
    rule = field_rule(cls, name)
    if rule is None or rule.func is not one_of:  # type: ignore[attr-defined]
        raise ValueError(f"{cls.__name__}.{name} is not declared with one_of")
    return tuple(rule.keywords["choices"])  # type: ignore[attr-defined]


def check_fields(obj: Any, where: str = "") -> None:
    """Apply every field's declared rule, in field order, nested dataclasses included (`where`
    prefixes the dotted field names: "push" -> "push.force_n")."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        name = f"{where}.{f.name}" if where else f.name
        if dataclasses.is_dataclass(value):
            check_fields(value, name)
            continue
        rule = f.metadata.get("rule")
        if rule is None or value is None:
            continue
        if isinstance(value, (tuple, list)):
            for i, v in enumerate(value):
                rule(v, f"{name}[{i}]")
        else:
            rule(value, name)
