"""The shared validators: what each accepts and returns, and the one-line error naming the value."""

from __future__ import annotations

import math
from dataclasses import dataclass

import pytest

from humanoid_walk import validators as v
from humanoid_walk.errors import UserError


def test_numbers_are_finite_floats():
    assert v.number(3, "x") == 3.0 and isinstance(v.number(3, "x"), float)
    assert v.number(-0.25, "x") == -0.25
    assert v.positive(0.005, "x") == 0.005
    assert v.non_negative(0, "x") == 0.0
    assert v.in_range(0.9, "p", -1.0, 1.0) == 0.9


@pytest.mark.parametrize("check, value, message", [
    (v.number, "1", r"^a.b must be a number, got '1'$"),
    (v.number, True, r"^a.b must be a number, got True$"),
    (v.number, math.nan, r"^a.b must be finite, got nan$"),
    (v.number, -math.inf, r"^a.b must be finite, got -inf$"),
    (v.positive, 0, r"^a.b must be > 0, got 0$"),
    (v.positive, -0.1, r"^a.b must be > 0, got -0.1$"),
    (v.non_negative, -1e-9, r"^a.b must be >= 0, got -1e-09$"),
    (v.boolean, 1, r"^a.b must be true or false, got 1$"),
    (v.string, 3, r"^a.b must be a string, got 3$"),
    (v.table, [1], r"^a.b must be a table, got \[1\]$"),
])
def test_a_bad_value_is_one_line_naming_where_and_the_value(check, value, message):
    with pytest.raises(UserError, match=message):
        check(value, "a.b")


def test_a_range_is_open_at_both_ends():
    for bad in (1.0, -1.0, 1.5):
        with pytest.raises(UserError, match=rf"^pole must be > -1 and < 1, got {bad}$"):
            v.in_range(bad, "pole", -1.0, 1.0)


def test_integers_are_ints_not_bools_or_floats():
    assert v.integer(320, "n") == 320
    assert v.integer(1, "n", minimum=1) == 1
    for bad in (3.0, True, "3"):
        with pytest.raises(UserError, match=r"^n must be an integer, got "):
            v.integer(bad, "n")
    with pytest.raises(UserError, match=r"^n must be an integer >= 1, got 0$"):
        v.integer(0, "n", minimum=1)


def test_lists_of_numbers_and_of_names():
    assert v.numbers([1, 0.5, -2], "xyz", 3) == (1.0, 0.5, -2.0)
    assert v.numbers([], "any") == ()
    with pytest.raises(UserError, match=r"^xyz must be a list of 3 numbers, got \[1, 2\]$"):
        v.numbers([1, 2], "xyz", 3)
    with pytest.raises(UserError, match=r"^xyz\[1\] must be finite, got nan$"):
        v.numbers([1, math.nan, 2], "xyz", 3)
    assert v.strings(["leg_*", "arm_*"], "joints") == ("leg_*", "arm_*")
    with pytest.raises(UserError, match=r"^joints must be a list of strings, got 'leg_\*'$"):
        v.strings("leg_*", "joints")


def test_one_of_takes_a_tuple_or_a_registry_s_keys():
    assert v.one_of("left", "side", ("left", "right")) == "left"
    assert v.one_of("b", "kind", {"a": 1, "b": 2}) == "b"
    with pytest.raises(UserError, match=r"^side must be one of left, right, got 'up'$"):
        v.one_of("up", "side", ("left", "right"))
    with pytest.raises(UserError, match=r"^condim must be one of 1, 3, 4, 6, got True$"):
        v.one_of(True, "condim", (1, 3, 4, 6))  # True == 1, but a bool is not a number here


def test_the_unknown_key_check_names_the_first_bad_key_and_the_known_ones():
    assert v.check_keys({"a": 1}, ("a", "b"), "f.toml: t") == {"a": 1}
    with pytest.raises(UserError, match=r"^f.toml: t: unknown key 'ab' \(did you mean 'b'\?\) \(known: b, a\)$"):
        v.check_keys({"zz": 1, "ab": 2}, ("b", "a"), "f.toml: t")
    with pytest.raises(UserError, match=r"^t: unknown key 'zzz' \(known: speed, height\)$"):  # nothing close
        v.check_keys({"zzz": 1}, ("speed", "height"), "t")


@pytest.mark.parametrize("key, section, expected", [
    ("metod", "pattern", "pattern.method"),        # misspelt in its table: qualified
    ("method", "", "pattern.method"),              # put at the top: the table that has it
    ("zmp_gain", "pattern", "stabilizer.zmp_gain"),  # in the wrong table
    ("Robot", "", "robot"),                        # case aside
    ("duraton", "sim", "sim.duration_s"),
    ("colour", "", None),                          # nothing close: no suggestion
])
def test_the_closest_key_is_section_qualified(key, section, expected):
    known = {"": ("robot", "scenario", "pattern", "stabilizer", "sim"), "pattern": ("method", "n_order"),
             "sim": ("duration_s", "settle_s")}[section]
    elsewhere = ("robot", "pattern.method", "pattern.n_order", "stabilizer.zmp_gain", "sim.duration_s")
    assert v.closest_key(key, known, section, elsewhere) == expected


def test_a_bad_choice_names_the_closest_one():
    with pytest.raises(UserError, match=r"^m must be one of pzcsa, preview, got 'prevew' \(did you mean 'preview'\?\)"):
        v.one_of("prevew", "m", ("pzcsa", "preview"))
    assert v.did_you_mean("xyz", ("pzcsa", "preview")) == ""
    with pytest.raises(UserError, match=r"^f.toml: t must be a table, got 3$"):
        v.check_keys(3, ("a",), "f.toml: t")
    with pytest.raises(UserError, match=r"^t: missing key 'b'$"):
        v.require({"a": 1}, ("a", "b"), "t")


def test_tables_merge_key_by_key_and_arrays_replace():
    base = {"a": {"x": 1, "y": 2}, "l": [1, 2], "v": 1}
    assert v.merge_tables(base, {"a": {"y": 3}, "l": [9], "n": {"z": 0}}) == \
        {"a": {"x": 1, "y": 3}, "l": [9], "v": 1, "n": {"z": 0}}
    assert base == {"a": {"x": 1, "y": 2}, "l": [1, 2], "v": 1}  # not changed
    assert v.merge_tables({"a": 1}, {"a": {"b": 2}}) == {"a": {"b": 2}}


MODES = ("slow", "fast")


@dataclass
class _Inner:
    gain: float = v.checked(0.5, v.non_negative)


@dataclass
class _Outer:
    mode: str = v.checked("slow", v.one_of, choices=MODES)
    poles: tuple[float, float] = v.checked((0.9, 0.9), v.in_range, low=-1.0, high=1.0)
    height_m: float | None = v.checked(None, v.positive)
    inner: _Inner = None  # type: ignore[assignment]
    free: int = 3


def test_declared_rules_are_checked_field_by_field_with_dotted_names():
    assert _Outer.mode == "slow" and _Outer.poles == (0.9, 0.9)  # the defaults stay class attributes
    assert v.allowed_values(_Outer, "mode") == MODES
    v.check_fields(_Outer(inner=_Inner()))  # None (left out) passes
    with pytest.raises(UserError, match=r"^cfg.mode must be one of slow, fast, got 'medium'$"):
        v.check_fields(_Outer(mode="medium", inner=_Inner()), "cfg")
    with pytest.raises(UserError, match=r"^poles\[1\] must be > -1 and < 1, got 1.5$"):
        v.check_fields(_Outer(poles=(0.9, 1.5), inner=_Inner()))
    with pytest.raises(UserError, match=r"^inner.gain must be >= 0, got -1$"):
        v.check_fields(_Outer(inner=_Inner(gain=-1)))
    with pytest.raises(UserError, match=r"^height_m must be > 0, got 0.0$"):
        v.check_fields(_Outer(height_m=0.0, inner=_Inner()))
    with pytest.raises(ValueError, match="not declared with one_of"):
        v.allowed_values(_Outer, "height_m")
