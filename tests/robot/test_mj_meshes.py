"""The skipped-mesh warning stays one readable line however many meshes are skipped."""

from __future__ import annotations

from humanoid_walk.robot.mj_meshes import shown_list


def test_the_skipped_list_names_three_and_counts_the_rest():
    names = [f"m{k}.STL (file not found)" for k in range(38)]
    assert shown_list(names) == "m0.STL (file not found); m1.STL (file not found); m2.STL (file not found); and 35 more"
    assert shown_list(names[:2]) == "m0.STL (file not found); m1.STL (file not found)"
