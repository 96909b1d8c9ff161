"""The CI examples of the documentation (examples/ci/: a GitHub Actions workflow, a GitLab CI job
and the suite they run) are well-formed: the YAML parses, the suite loads, and the command they
run is one the command line accepts, with a JUnit report that the job uploads."""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest

from humanoid_walk.cli.main import build_parser
from humanoid_walk.experiments.check_suite import read_suite

ROOT = Path(__file__).resolve().parents[2]
CI = ROOT / "examples" / "ci"
yaml = pytest.importorskip("yaml", reason="PyYAML comes with the docs extra (mkdocs)")


def _commands(node) -> list[str]:
    """Every `run:` / `script:` line of a CI file."""
    if isinstance(node, dict):
        return [c for k, v in node.items() for c in ([v] if k == "run" and isinstance(v, str) else
                                                     v if k == "script" else _commands(v))]
    if isinstance(node, list):
        return [c for item in node for c in _commands(item)]
    return []


def test_the_suite_loads():
    checks = read_suite(CI / "stability.toml")
    assert [c.name for c in checks] == ["flat walking", "standing"]


@pytest.mark.parametrize("name, report_key", [("github-actions.yml", "path"), ("gitlab-ci.yml", "junit")])
def test_ci_file_runs_the_suite_and_uploads_its_junit(name, report_key):
    data = yaml.safe_load((CI / name).read_text())
    checks = [c for c in _commands(data) if c.startswith("humanoid-walk check")]
    assert len(checks) == 1, _commands(data)
    argv = shlex.split(checks[0])[1:]
    args = build_parser().parse_args(argv)
    assert args.command == "check" and (ROOT / args.file).is_file()
    assert args.junit == "reports/stability.xml"
    assert f"{report_key}: {args.junit}" in (CI / name).read_text()  # the report the job keeps
