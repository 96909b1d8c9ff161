"""pyproject.toml bounds the dependencies whose next major version is untested, and the installed
versions (named in the test run's header) satisfy every bound."""

from __future__ import annotations

import pytest

from tests.dependencies import BOUNDED, header_line, installed, requirements, satisfies


@pytest.mark.parametrize("name", BOUNDED)
def test_each_dependency_has_an_upper_bound(name):
    spec = requirements()[name]
    assert ">=" in spec and "<" in spec.replace("<=", ""), f"{name} {spec!r} has no upper bound"


def test_the_installed_versions_satisfy_the_bounds():
    req = requirements()
    print(header_line())
    missing = [n for n in ("numpy", "mujoco", "placo", "rerun-sdk", "scipy", "pyarrow") if installed(n) is None]
    assert not missing
    bad = [f"{n} {installed(n)} (wants {spec})" for n, spec in req.items()
           if installed(n) is not None and not satisfies(installed(n), spec)]
    assert not bad, bad


@pytest.mark.parametrize("version, spec, ok", [
    ("4.2.0", ">=3.3,<5", True), ("5.0.0", ">=3.3,<5", False), ("3.2.9", ">=3.3,<5", False),
    ("0.10.2", ">=0.10,<0.11", True), ("0.11.0", ">=0.10,<0.11", False), ("0.41.0", ">=0.41,<0.42", True),
])
def test_bounds_are_read_as_pip_reads_them(version, spec, ok):
    assert satisfies(version, spec) is ok
