"""`humanoid-walk robots` and `robots init`: the list, the drafts, their errors."""

from __future__ import annotations

import json

import pytest

from humanoid_walk.cli.main import main

SHIPPED = {"talos": "talos_data/robots/talos_reduced.urdf", "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
           "romeo": "romeo_description/urdf/romeo_small.urdf", "icub": "icub_description/robots/icub_reduced.urdf"}


def test_robots_lists_the_four_descriptions(capsys):
    assert main(["robots"]) == 0
    rows = {line.split()[0]: line.split() for line in capsys.readouterr().out.splitlines()[1:]}
    assert {n: rows[n][1:4] for n in ("romeo", "icub")} == {
        "romeo": ["31", "40.53", SHIPPED["romeo"]], "icub": ["29", "28.35", SHIPPED["icub"]]}


def test_init_writes_a_draft_and_says_what_it_derived(tmp_path, capsys):
    out = tmp_path / "icub-draft.toml"
    assert main(["robots", "init", SHIPPED["icub"], "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"wrote {out}" in printed and "the URDF faces yaw 3.142 rad" in printed
    assert 'left_sole = "l_sole"' in out.read_text()
    assert main(["robots", "init", SHIPPED["icub"], "--out", str(out)]) == 2  # never overwrites
    assert "exists: give another --out" in capsys.readouterr().err


def test_a_misspelt_robot_table_exits_2_naming_it(tmp_path, capsys):
    from humanoid_walk.paths import models_dir

    bad = tmp_path / "talos.toml"
    bad.write_text((models_dir() / "robots" / "talos.toml").read_text().replace("[walk]", "[walkk]"))
    out = tmp_path / "run"
    assert main(["run", "--robot", str(bad), "--scenario", "stand", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("humanoid-walk: error: robot description ") and len(err.strip().splitlines()) == 1
    assert "unknown key 'walkk' (did you mean 'walk'?) (known: name, description, urdf, root_link," in err
    assert not out.exists()


def test_init_needs_a_urdf(capsys):
    assert main(["robots", "init"]) == 2
    assert "robots init needs a URDF path" in capsys.readouterr().err
    assert main(["robots", "init", "nowhere.urdf"]) == 2


@pytest.mark.sim
@pytest.mark.slow
@pytest.mark.parametrize("robot", sorted(SHIPPED))
def test_an_unedited_draft_stands_and_walks_a_scaled_forward(tmp_path, robot, capsys):
    draft = tmp_path / f"{robot}-draft.toml"
    assert main(["robots", "init", SHIPPED[robot], "--out", str(draft), "--name", f"{robot}-draft"]) == 0
    for scenario in ("stand", "forward"):
        out = tmp_path / scenario
        argv = ["run", "--robot", str(draft), "--scenario", scenario, "--no-rrd", "--quiet", "--out", str(out)]
        assert main(argv) == 0
        m = json.loads((out / "metrics.json").read_text())
        assert not m["fell"] and not m.get("failed")
    assert m["steps_completed"] == m["steps_planned"] == 16
