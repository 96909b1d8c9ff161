"""The documentation site builds with warnings as errors, and its generated reference pages say
what the code defines (every command, option, config key, column and metric)."""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))

import docs_reference  # noqa: E402


def _sub_parsers():
    from humanoid_walk.cli.main import build_parser

    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices


def test_cli_page_has_every_command_and_option():
    page = docs_reference.cli_markdown()
    commands = _sub_parsers()
    assert {"run", "sweep", "check", "robots", "view", "pattern"} <= set(commands)
    for name, sub in commands.items():
        assert f"## `humanoid-walk {name}`" in page
        for action in sub._actions:
            for option in action.option_strings:
                if option not in ("-h", "--help"):
                    assert f"`{option}`" in page, (name, option)


def test_config_page_has_every_key_with_its_default_and_docstring():
    from humanoid_walk.config import RunConfig, dotted_keys

    page = docs_reference.config_markdown()
    for table, _ in docs_reference.config_tables():
        assert (f"## `[{table}]`" if table else "## top level") in page
    keys = dotted_keys()
    assert "pattern.n_order" in keys and len(keys) > 50
    for key in keys:
        assert f"| `{key.split('.')[-1]}` |" in page, key
    assert "| `n_order` | `int` | `320` | integer >= 1 |" in page
    assert "| `com_height_m` | `float or None` | none | > 0 | m |" in page
    assert RunConfig().sim.control_dt_s == 0.005 and "| `control_dt_s` | `float` | `0.005` | > 0 | s |" in page


def test_every_config_key_has_an_attribute_docstring():
    tables = docs_reference.config_tables()
    missing = [f"{table}.{f.name}" for table, cls in tables for f in dataclasses.fields(cls)
               if f.name not in docs_reference.attribute_docstrings(cls) and f.name not in dict(tables)]
    assert missing == []


def test_columns_and_metrics_pages_name_what_the_code_defines():
    from humanoid_walk.experiments.check_suite import KNOWN
    from humanoid_walk.runner.columns import EXTRA_COLUMNS, TRACE_COLUMNS

    columns, metrics = docs_reference.columns_markdown(), docs_reference.metrics_markdown()
    for name in (*TRACE_COLUMNS, *EXTRA_COLUMNS):
        assert f"| `{name}` |" in columns
    assert "| `zmp_margin_m` | m | signed distance" in columns
    for name in KNOWN:
        assert f"| `{name}` |" in metrics
    assert "| `com_jerk_rms_mps3` | m/s³ |" in metrics


def test_files_page_has_every_robot_table_plan_key_and_generator():
    from humanoid_walk.plan import plan_file
    from humanoid_walk.plan.generators import GENERATORS
    from humanoid_walk.robot import description

    page = docs_reference.files_markdown()
    for table in (*description._TABLES, "servo.GROUP", "frames.NAME"):
        assert f"### `[{table}]`" in page
    for key in (*plan_file._PLAN_KEYS, *plan_file._STEP_KEYS, *description._SERVO_KEYS):
        assert f"| `{key}` |" in page, key
    for kind in GENERATORS:
        assert f'### `kind = "{kind}"`' in page
    assert "| `step_length_m` | required | m |" in page
    assert "| `offset_x_m` | `float` | `0.0` | m | Rectangle centre" in page


def test_a_name_without_a_description_fails_the_page(monkeypatch):
    monkeypatch.delitem(docs_reference.COLUMNS, "zmp_ref_x")
    monkeypatch.setitem(docs_reference.METRICS, "no_such_metric", "gone")
    with pytest.raises(ValueError, match=r"undocumented \['zmp_ref_x'\]"):
        docs_reference.columns_markdown()
    with pytest.raises(ValueError, match=r"documented but gone \['no_such_metric'\]"):
        docs_reference.metrics_markdown()


def test_results_page_has_the_readme_table_and_every_figure():
    page = docs_reference.results_markdown()
    assert "| `results/bench.md`" in page or "[`results/bench.md`](results/bench.md)" in page
    assert "humanoid-walk paper" in page
    for png in (ROOT / "results").rglob("*.png"):
        assert f"]({png.relative_to(ROOT).as_posix()})" in page


@pytest.mark.sim
@pytest.mark.skipif(importlib.util.find_spec("mkdocs") is None or importlib.util.find_spec("mkdocstrings") is None,
                    reason="the docs extra is not installed: pip install -e '.[docs]' to build the site")
def test_site_builds_strict(tmp_path):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]),
           "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    site = tmp_path / "site"
    api = (site / "reference" / "api" / "index.html").read_text()
    assert "load_run" in api and "A finished run" in api  # rendered from the docstrings
    cli = (site / "reference" / "cli" / "index.html").read_text()
    assert "humanoid-walk sweep" in cli and "--junit" in cli
    assert (site / "results" / "readme" / "talos_walking.png").is_file()
    assert (site / "results" / "walking" / "index.html").is_file()
