"""The Ray Tune study's progress bar: this session's settings read when the experiment starts, the
bar at the experiment's finished trials, nothing kept with the experiment but the settings-free
callback."""

from __future__ import annotations

import os
import pickle
from types import SimpleNamespace

import pytest


def _trials(*statuses):
    return [SimpleNamespace(status=s) for s in statuses]


def test_the_bar_counts_the_studys_finished_trials(monkeypatch):
    pytest.importorskip("ray.tune", reason="the test extras install Ray Tune")
    from humanoid_walk.experiments.tune_ray_progress import PROGRESS_VARIABLE, TrialProgress, progress_shown

    monkeypatch.delenv(PROGRESS_VARIABLE, raising=False)
    progress = TrialProgress()
    kept = pickle.dumps(progress)  # what Ray Tune keeps with the experiment, before it starts
    with progress_shown(total=10, done=4, quiet=False):
        progress.setup()
    assert PROGRESS_VARIABLE not in os.environ
    assert (progress.bar.total, progress.bar.n) == (10, 4)
    trials = _trials("TERMINATED", "RUNNING", "RUNNING")  # a restored experiment: one finished earlier
    progress.on_trial_result(1, trials, trials[1], {"objective_mm": 12.5})
    progress.on_trial_complete(1, trials, trials[1])
    assert progress.bar.n == 4 + 2 and progress.best == 12.5
    assert pickle.loads(pickle.dumps(progress)).bar is None
    progress.on_experiment_end(trials)
    assert progress.bar is None
    restored = pickle.loads(kept)
    with progress_shown(total=10, done=6, quiet=True):
        restored.setup()
    assert restored.bar is None
