"""The capture-point check's marks in a recording of a run with footstep adaptation."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.geometry import placed_rectangle_xy
from humanoid_walk.output.capture_marks import has_capture_checks
from humanoid_walk.output.plot_series import TEAL
from tests.output.small_scene import CHECKED_TICKS, rgba_u32, strip_centres


@pytest.mark.sim
def test_capture_point_check_is_drawn_per_tick_and_vanishes_where_no_check_ran(stepped):
    log, _, ents = stepped
    checked = np.zeros(len(log.t_s), dtype=bool)
    checked[CHECKED_TICKS] = True
    region = ents["/world/capture/region"]["LineStrips3D:strips"]
    ring = ents["/world/capture/checked"]["LineStrips3D:strips"]
    dcm = ents["/world/capture/dcm"]["Points3D:positions"]
    for rows in (region, ring, dcm):
        assert [len(r) for r in rows] == checked.astype(int).tolist()
    k = CHECKED_TICKS.start + 60  # the checked point out of the sole
    closed = np.array(region[k][0])
    np.testing.assert_allclose(closed[:4, :2], placed_rectangle_xy(0.0, 0.1, 0.0, 0.2, 0.1), atol=1e-6)
    np.testing.assert_allclose(closed[4], closed[0], atol=0)  # a closed outline
    s = log.series
    np.testing.assert_allclose(strip_centres(ring[k]), [[s["cp_check_x"][k], s["cp_check_y"][k]]], atol=1e-6)
    np.testing.assert_allclose(dcm[k][0][:2], [s["dcm_x"][k], s["dcm_y"][k]], atol=1e-6)
    assert 0.0 < dcm[k][0][2] < 0.02 and 0.0 < closed[0][2] < 0.02  # on the ground
    for entity in ("region", "checked", "dcm"):
        kind = "Points3D" if entity == "dcm" else "LineStrips3D"
        assert ents[f"/world/capture/{entity}"][f"{kind}:colors"] == [[rgba_u32(TEAL)]]


def test_a_run_has_capture_checks_only_with_a_finite_region():
    assert not has_capture_checks(None)
    assert not has_capture_checks(np.zeros((0, 4, 2)))
    regions = np.full((5, 4, 2), np.nan)
    assert not has_capture_checks(regions)
    regions[2] = placed_rectangle_xy(0.0, 0.1, 0.0, 0.2, 0.1)
    assert has_capture_checks(regions)
