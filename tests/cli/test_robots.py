"""`humanoid-walk robots` and `robots init`: the list, the drafts, their errors."""

from __future__ import annotations

import json

import pytest

from humanoid_walk.cli.main import main

SHIPPED = {"talos": "talos_data/robots/talos_reduced.urdf", "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
           "romeo": "romeo_description/urdf/romeo_small.urdf", "icub": "icub_description/robots/icub_reduced.urdf"}
OTHERS = {"talos_full_v2": "talos_data/robots/talos_full_v2.urdf",
          "g1_with_hand": "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf"}
"""Humanoid URDFs of example-robot-data that no shipped robot uses (package:/// paths, hands)."""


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


def test_a_urdf_without_any_collision_geometry_gets_a_draft_listing_its_guesses(tmp_path, capsys):
    out = tmp_path / "simple.toml"
    assert main(["robots", "init", "simple_humanoid_description/urdf/simple_humanoid.urdf", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    guesses = [line.strip() for line in printed.splitlines() if line.strip().startswith("GUESS:")]
    assert len(guesses) == 6 and "sole frame 'l_ankle_sole' put at its origin (the ankle)" in guesses[1]
    assert 'left_sole = "l_ankle_sole"' in out.read_text() and "# GUESS: no geometry under 'l_ankle'" in out.read_text()
    # its right leg's limits (knee and ankle pitch both >= 0) keep the sole ahead of the hip whenever the knee bends
    assert guesses[2].startswith("GUESS: RLEG_HIP_P in [-0.52, +0.52], RLEG_KNEE in [+0.00, +2.62], RLEG_ANKLE_P in "
                                 "[+0.00, +2.62] leave no bent knee with the sole flat under the hip: the legs are "
                                 "straight, so the draft stands but cannot walk")
    assert guesses[3] == ("GUESS: WAIST_P turned from +0.00 to -0.31 rad: holding the body beyond it there needs "
                          "42.1 N m, above its 30 N m effort limit (0.6 N m now)")
    assert guesses[5] == ("GUESS: RLEG_ANKLE_P's 30 N m effort limit moves the ZMP at most 23 mm from the ankle "
                          "under the robot's 130.8 kg (the foot reaches 82 mm each way): walking will saturate it; "
                          "check the URDF's effort limits")
    assert "posture legs straight" in printed


def test_the_human_body_model_is_a_biped_the_project_cannot_walk_said_in_one_line(tmp_path, capsys):
    out = tmp_path / "human.toml"
    assert main(["robots", "init", "human_description/robots/human.urdf", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == ("humanoid-walk: error: a biped (legs down to 'left_foot' and 'right_foot') whose legs hang "
                           "along -y at zero angles, not -z: the project needs a z-up URDF (rotate its root link)")
    assert not out.exists()


@pytest.mark.sim
@pytest.mark.slow
@pytest.mark.parametrize("robot", sorted(SHIPPED) + sorted(OTHERS))
def test_an_unedited_draft_stands_and_walks_a_scaled_forward(tmp_path, robot, capsys):
    draft = tmp_path / f"{robot}-draft.toml"
    urdf = {**SHIPPED, **OTHERS}[robot]
    assert main(["robots", "init", urdf, "--out", str(draft), "--name", f"{robot}-draft"]) == 0
    for scenario in ("stand", "forward"):
        out = tmp_path / scenario
        argv = ["run", "--robot", str(draft), "--scenario", scenario, "--no-rrd", "--quiet", "--out", str(out)]
        assert main(argv) == 0
        m = json.loads((out / "metrics.json").read_text())
        assert not m["fell"] and not m.get("failed")
    assert m["steps_completed"] == m["steps_planned"] == 16


SIMPLE = {"simple_humanoid": "simple_humanoid_description/urdf/simple_humanoid.urdf",
          "simple_humanoid_classical": "simple_humanoid_description/urdf/simple_humanoid_classical.urdf"}
"""pinocchio's test humanoids: their right knee and ankle pitch both bend only one way (the draft
stands them with straight legs and says they cannot walk), and their waist cannot hold the upper
body upright."""


@pytest.mark.sim
@pytest.mark.slow
@pytest.mark.parametrize("robot", sorted(SIMPLE))
def test_an_unedited_draft_of_a_test_humanoid_stands_5_s(tmp_path, robot, capsys):
    draft = tmp_path / f"{robot}-draft.toml"
    assert main(["robots", "init", SIMPLE[robot], "--out", str(draft), "--name", f"{robot}-draft"]) == 0
    out = tmp_path / "stand"
    argv = ["run", "--robot", str(draft), "--scenario", "stand", "--duration", "5", "--no-rrd", "--quiet",
            "--out", str(out)]
    assert main(argv) == 0
    m = json.loads((out / "metrics.json").read_text())
    assert not m["fell"] and m["com_drift_after_settle_m"] < 0.01 and m["zmp_margin_min_m"] > 0.05


@pytest.mark.sim
@pytest.mark.slow
def test_init_with_tune_writes_the_draft_and_its_tuned_file(tmp_path, capsys):
    suite = tmp_path / "short.toml"
    suite.write_text('[base]\n"sim.duration_s" = 1.0\n[[check]]\nname = "s"\nscenario = "stand"\n'
                     'expect = { fell = false }\n')
    draft = tmp_path / "g1h.toml"
    argv = ["robots", "init", OTHERS["g1_with_hand"], "--out", str(draft), "--tune", "--trials", "1",
            "--suite", str(suite), "--workers", "1"]
    assert main(argv) == 0
    assert f"wrote {tmp_path / 'g1h.tuned.toml'}: trial 0 passes the suite" in capsys.readouterr().out
    assert draft.is_file() and "1 trials (1 in the last session" in (tmp_path / "g1h.tuned.toml").read_text()
    assert main(argv) == 2  # the draft exists: nothing overwritten
