"""The ground markings of a recording: ZMP points and trails, support polygon, forces, floor."""

from __future__ import annotations

import numpy as np


def test_points_vanish_where_undefined(recorded):
    _, _, _, ents = recorded
    pts = ents["/world/zmp/measured/point"]["Points3D:positions"]
    assert [len(p) for p in pts[48:57]] == [1, 1, 0, 0, 0, 0, 0, 1, 1]
    trail = ents["/world/zmp/measured/trail"]["LineStrips3D:strips"]
    assert len(trail[10]) == 1 and len(trail[10][0]) == 16 and len(trail[52]) == 0
    polys = ents["/world/support_polygon"]
    assert [len(p) for p in polys["LineStrips3D:strips"]] == [1, 1, 0]  # logged on change only
    assert len(polys["LineStrips3D:strips"][0][0]) == 5  # closed square
    forces = ents["/world/forces/left"]
    np.testing.assert_allclose(forces["Arrows3D:vectors"][0][0], [0, 0, 0.040], atol=1e-6)


def test_the_floor_reaches_a_metre_beyond_the_base_track_and_the_footsteps(recorded):
    _, _, _, ents = recorded
    quad = np.array(ents["/world/ground"]["Mesh3D:vertex_positions"][0])
    # footsteps from x 0 to 0.30 m, y -0.1 to 0.1 m; the base within them
    np.testing.assert_allclose(quad, [[-1.0, -1.1, 0], [1.3, -1.1, 0], [1.3, 1.1, 0], [-1.0, 1.1, 0]], atol=1e-6)
