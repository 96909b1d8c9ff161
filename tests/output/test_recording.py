"""The Rerun recording as a whole, read back with rerun.chunk.RrdReader: file order, entities."""

from __future__ import annotations

import numpy as np
import pytest
from rerun.chunk import RrdReader

from humanoid_walk.output.recording import write_recording
from tests.output.small_scene import fabricated_log, read_blueprint, read_entities, small_model, views


def test_the_first_frame_comes_before_the_meshes_in_the_file(recorded):
    """A viewer loading the file shows the first tick with every mesh where it belongs: each body's
    pose at the first tick is written before any mesh, and the static scene before the run."""
    _, log, path, _ = recorded
    order = [(c.entity_path, c.is_static, c.num_rows) for c in RrdReader(path).stream()]
    first_mesh = min(i for i, (e, static, _) in enumerate(order) if static and e.count("/") == 4
                     and e.startswith("/world/robot/"))
    bodies = {"/world/robot/base", "/world/robot/leg", "/world/robot/foot"}
    first_pose = {e: i for i, (e, static, _) in reversed(list(enumerate(order))) if e in bodies and not static}
    assert set(first_pose) == bodies and max(first_pose.values()) < first_mesh
    ground = next(i for i, (e, *_) in enumerate(order) if e == "/world/ground")
    plots = min(i for i, (e, *_) in enumerate(order) if e.startswith("/plots/"))
    assert ground < plots
    ents = read_entities(path)
    t0_ns = round(log.t_s[0] * 1e9)
    for body in bodies:
        assert ents[body]["sim_time"][0] == t0_ns


def test_entities_are_there(recorded):
    _, _, _, ents = recorded
    expected = {
        "/world/robot/base", "/world/robot/leg", "/world/robot/foot", "/world/ground",
        "/world/footsteps/left", "/world/footsteps/right", "/world/support_polygon",
        "/world/support_polygon/fill",
        "/world/zmp/desired/point", "/world/zmp/reference/trail", "/world/zmp/measured/point",
        "/world/com/simulated/point", "/world/com/simulated/ground", "/world/forces/left", "/world/forces/right",
        "/plots/zmp_x/plan/desired", "/plots/zmp_x/plan/reference", "/plots/zmp_x/sim/measured",
        "/plots/zmp_y/sim/measured", "/plots/zmp_error/sim/x", "/plots/zmp_error/sim/y",
        "/plots/zmp_x_foot/sim/measured", "/plots/com_error/sim/x", "/plots/com_y/plan/reference",
        "/plots/com_y/sim/simulated", "/plots/forces/sim/fz_left", "/plots/forces/sim/fz_right",
        "/plots/margin/sim/margin", "/plots/margin/axis/zero", "/plots/support/sim/measured",
        "/plots/support/plan/planned", "/plots/feet_z/sim/right", "/plots/trunk/sim/tilt",
        "/plots/other/sim/lateral_gain", "/events", "/metadata", "/__properties/metadata", "/__properties/framing",
        "/plots/forces/events/liftoff", "/plots/forces/events/replan",
    }
    assert expected <= set(ents)
    assert "/plots/com_error/plan/commanded_x" not in ents  # not in the log: not invented
    assert not [e for e in ents if e.startswith("/plots/other/") and e.split("/")[-1] in ("base_z", "left_sole_x")]


@pytest.mark.sim
def test_a_run_without_stepping_records_as_before(recorded, tmp_path):
    _, _, path, ents = recorded
    assert not [e for e in ents if e.startswith(("/world/capture", "/world/footsteps/adapted",
                                                 "/world/footsteps/original", "/plots/cp_margin"))]
    assert "3D" in views(read_blueprint(path))
    model = small_model()  # stepping off: the columns are there, NaN, and no regions
    log = fabricated_log(model, n=40)
    log.series.update({c: np.full(40, np.nan) for c in ("dcm_x", "dcm_y", "cp_check_x", "cp_check_y", "cp_margin_m")})
    write_recording(tmp_path / "off.rrd", model, log)
    assert not [e for e in read_entities(tmp_path / "off.rrd") if "capture" in e or "cp_margin" in e]


def test_stand_without_desired_zmp_and_two_runs_do_not_mix(tmp_path):
    model = small_model()
    a, b = tmp_path / "a.rrd", tmp_path / "b.rrd"
    write_recording(a, model, fabricated_log(model, n=60, with_desired=False))
    write_recording(b, model, fabricated_log(model, n=90))
    ea, eb = read_entities(a), read_entities(b)
    assert "/plots/zmp_x/plan/desired" not in ea and "/world/zmp/desired/point" not in ea
    assert len(ea["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 60
    assert len(eb["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 90
    ids = {RrdReader(p).recordings()[0].recording_id for p in (a, b)}
    assert len(ids) == 2
