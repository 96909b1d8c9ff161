"""The whole reproduction: the figures and the tracking table written, every case with every method."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments import paper

pytestmark = pytest.mark.sim


def test_reproduce_writes_the_figures_and_table(tmp_path):
    out = tmp_path / "paper"
    rep = paper.reproduce(out)
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(list(paper.FIGURE_FILES.values()) + ["tracking.md"])
    for f in paper.FIGURE_FILES.values():
        assert (out / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = (out / "tracking.md").read_text()
    assert text.count("| paper-fig") == 12
    assert "advanced PZCSA" in text and "p2 = 0.9" in text
    assert len(rep.rows) == 12 and len(rep.pole_sweep) == len(paper.SWEEP_POLES)
