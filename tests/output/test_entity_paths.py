"""Entity path parts from names, made distinct by numbering."""

from __future__ import annotations

from humanoid_walk.output.entity_paths import numbered, path_part


def test_path_parts_keep_letters_digits_and_a_few_marks():
    assert path_part("left_hip-pitch.001") == "left_hip-pitch.001"
    assert path_part("zmp x (mm)/é") == "zmp_x__mm___"
    assert path_part("") == "_"


def test_numbered_names_are_the_first_free_ones():
    assert numbered("box", set()) == "box"
    assert numbered("box", {"box"}) == "box_2"
    assert numbered("box", ["box", "box_2", "box_3"]) == "box_4"
