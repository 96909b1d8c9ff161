"""Several runs combined into one recording, read back: every run under its label, each plot
showing every run, each run's cameras following its own robot."""

from __future__ import annotations

import numpy as np
import pytest
from rerun.chunk import RrdReader

from humanoid_walk.output.compare import COMPARE_APPLICATION_ID, combined_recording, run_labels
from humanoid_walk.output.recording import write_recording
from tests.output.small_scene import (
    fabricated_log,
    in_view,
    read_blueprint,
    read_entities,
    small_model,
    views,
    with_stepping,
)

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def combined(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("compare")
    model = small_model()
    a, b = fabricated_log(model), fabricated_log(model)
    b.series["zmp_measured_y"] = b.series["zmp_measured_y"] + 0.01  # another run, the same plan
    b.series["zmp_ref_y"] = b.series["zmp_ref_y"] * 0.9  # ...and another pattern
    (tmp / "on").mkdir()
    (tmp / "off").mkdir()
    write_recording(tmp / "on" / "recording.rrd", model, a)
    write_recording(tmp / "off" / "recording.rrd", model, b)
    out = combined_recording([tmp / "on" / "recording.rrd", tmp / "off" / "recording.rrd"], tmp / "both.rrd")
    return a, b, out, read_entities(out)


def test_each_run_is_under_its_label_with_its_own_values(combined):
    a, b, out, ents = combined
    assert [s.application_id for s in RrdReader(out).recordings()] == [COMPARE_APPLICATION_ID]
    for label, log in (("on", a), ("off", b)):
        got = np.array([r[0] for r in ents[f"/{label}/plots/zmp_y/sim/measured"]["Scalars:scalars"]])
        np.testing.assert_allclose(got, log.series["zmp_measured_y"], atol=1e-12)
        assert ents[f"/{label}/plots/zmp_y/sim/measured"]["SeriesLines:names"][-1] == [f"{label} measured"]
        assert f"/{label}/world/robot/base" in ents
    on = ents["/on/plots/zmp_y/sim/measured"]["SeriesLines:colors"][-1]
    off = ents["/off/plots/zmp_y/sim/measured"]["SeriesLines:colors"][-1]
    assert on != off


def test_planned_lines_equal_to_the_first_runs_are_shown_once(combined):
    _, _, _, ents = combined
    assert "/on/plots/zmp_y/plan/desired" in ents and "/off/plots/zmp_y/plan/desired" not in ents
    assert "/off/plots/zmp_y/plan/reference" in ents  # another pattern: kept
    assert "/off/plots/zmp_x/plan/reference" not in ents  # the same x reference: shown once
    assert "/on/plots/margin/axis/zero" in ents and "/off/plots/margin/axis/zero" not in ents


def test_every_plot_shows_every_run_and_each_run_has_its_cameras(combined):
    _, _, out, ents = combined
    v = views(read_blueprint(out))
    for entity in (e for e in ents if "/plots/" in e):
        assert any(in_view(entity, view) for view in v.values()), entity
    (error,) = [x for name, x in v.items() if name.startswith("ZMP tracking error")]
    assert in_view("/on/plots/zmp_error/sim/x", error) and in_view("/off/plots/zmp_error/sim/x", error)
    for label in ("on", "off"):
        view = v[f"3D ({label})"]
        tracked = "/" + view["eye"]["EyeControls3D:tracking_entity"][0].lstrip("/")
        assert tracked.startswith(f"/{label}/world/robot/base/") and "Mesh3D:vertex_positions" in ents[tracked]
        assert in_view(tracked, view)
        (top,) = [x for name, x in v.items() if name.startswith("Feet from above") and name.endswith(f"({label})")]
        assert in_view(f"/{label}/world/zmp/measured/point", top) and not in_view("/on/world/robot/foot/box", top)


def test_runs_with_and_without_footstep_adaptation_combine(tmp_path):
    model = small_model()
    write_recording(tmp_path / "stepping.rrd", model, with_stepping(fabricated_log(model)))
    write_recording(tmp_path / "plain.rrd", model, fabricated_log(model))
    out = combined_recording([tmp_path / "plain.rrd", tmp_path / "stepping.rrd"], tmp_path / "both.rrd")
    ents = read_entities(out)
    v = views(read_blueprint(out))
    assert "/stepping/world/capture/checked" in ents and "/stepping/world/footsteps/adapted" in ents
    assert not [e for e in ents if e.startswith("/plain/") and ("capture" in e or "adapted" in e)]
    assert "3D (plain)" in v  # a run without stepping keeps the plain title
    (stepping_3d,) = [name for name in v if name.startswith("3D") and name.endswith("(stepping)")]
    assert "DCM" in stepping_3d and "adapted" in stepping_3d
    (top,) = [x for name, x in v.items() if name.startswith("Feet from above") and name.endswith("(stepping)")]
    assert in_view("/stepping/world/capture/region", top) and in_view("/stepping/world/footsteps/original", top)
    (margin,) = [x for x in v.values() if x["origin"] == "/" and any("cp_margin" in q for q in x["contents"])]
    assert in_view("/stepping/plots/cp_margin/sim/margin", margin)
    assert margin["y_range"][0] < 0 < margin["y_range"][1]
    # the plot only the second run has keeps its zero line; the others' come from the first run only
    assert "/stepping/plots/cp_margin/axis/zero" in ents and in_view("/stepping/plots/cp_margin/axis/zero", margin)
    assert "/plain/plots/margin/axis/zero" in ents and "/stepping/plots/margin/axis/zero" not in ents


def test_a_terrain_run_and_a_flat_one_combine_each_with_its_own_top_view(tmp_path):
    write_recording(tmp_path / "stairs.rrd", small_model(terrain=True), fabricated_log(small_model(terrain=True)))
    write_recording(tmp_path / "flat.rrd", small_model(), fabricated_log(small_model()))
    out = combined_recording([tmp_path / "flat.rrd", tmp_path / "stairs.rrd"], tmp_path / "both.rrd")
    ents = read_entities(out)
    assert "/stairs/world/terrain/solids" in ents and not [e for e in ents if e.startswith("/flat/world/terrain")]
    v = views(read_blueprint(out))
    (stairs_top,) = [x for name, x in v.items() if name.startswith("Feet from above") and name.endswith("(stairs)")]
    (flat_name,) = [name for name in v if name.startswith("Feet from above") and name.endswith("(flat)")]
    assert in_view("/stairs/world/terrain/map", stairs_top) and not in_view("/stairs/world/terrain/solids", stairs_top)
    assert "treads" in next(name for name, x in v.items() if x is stairs_top) and "treads" not in flat_name
    assert not [q for q in v[flat_name]["contents"] if "terrain" in q]


def test_labels_come_from_run_folders_and_stay_distinct(tmp_path):
    paths = [tmp_path / "stab on" / "recording.rrd", tmp_path / "x" / "stab on" / "recording.rrd", tmp_path / "b.rrd"]
    assert run_labels(paths) == ["stab_on", "stab_on_2", "b"]
