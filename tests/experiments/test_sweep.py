"""The sweep's progress bar (the sweep itself: tests/cli/test_sweep.py and the engines' tests)."""

from __future__ import annotations

from humanoid_walk.experiments.sweep import Progress


def test_progress_counts_the_runs_not_ok(tmp_path):
    with open(tmp_path / "bar.txt", "w") as f:
        bar = Progress(4, show=True, file=f)
        for status in ("ok", "fell", "zmp_outside", "error"):
            bar.update(status)
        bar.close()
    text = (tmp_path / "bar.txt").read_text()
    assert text.rstrip().endswith("4/4 runs, 3 not ok [00:00<00:00 left]")
