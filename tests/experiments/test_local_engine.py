"""The local engine: a worker that dies is its case's `error` and a fresh worker takes the rest,
and two workers give the rows of one."""

from __future__ import annotations

import pytest

from humanoid_walk.experiments.case_run import CaseTask
from humanoid_walk.experiments.local_engine import LocalEngine
from tests.experiments.sweeps import crashing_runner, without_timing

pytestmark = pytest.mark.sim


def test_a_dead_worker_is_recorded_and_the_others_go_on(short_sweep, local_rows, tmp_path):
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep

    engine = LocalEngine(2, runner=crashing_runner)
    report = run_sweep(short_sweep, engine, SweepOptions(out=tmp_path, progress=False))
    status = {(r["robot"], r["pattern.method"]): r["status"] for r in report.rows}
    assert status == {("talos", "pzcsa"): "incomplete", ("talos", "preview"): "incomplete",
                      ("g1", "pzcsa"): "incomplete", ("g1", "preview"): "error"}
    dead = next(r for r in report.rows if r["status"] == "error")
    assert dead["error"] == "the worker process died running this case (exit code 7)"
    assert report.counts == {"ok": 0, "zmp_outside": 0, "incomplete": 3, "fell": 0, "failed": 0, "error": 1}
    # the cases that ran, on two workers (one of them fresh), give the rows of one worker
    ok = [r for r in report.rows if r["status"] == "incomplete"]
    assert without_timing(ok) == without_timing([r for r in local_rows if r["case_id"] != dead["case_id"]])


def test_a_case_that_raises_is_an_error_row():
    task = CaseTask("abc", {"robot": "talos", "scenario": "no-such-plan.toml"})
    (out,) = LocalEngine(1).run([task])
    assert out.case_id == "abc" and out.status == "error"
    assert out.error.startswith("UserError: scenario") and "no-such-plan.toml" in out.error


def test_the_reference_rows(local_rows):
    """The short sweep's four cases stand through their 1.5 s (no step yet): the duration cut the
    plan (incomplete, steps 0/16), 300 ticks."""
    assert [(r["robot"], r["pattern.method"], r["status"], r["ticks"]) for r in local_rows] == [
        ("talos", "pzcsa", "incomplete", 300), ("talos", "preview", "incomplete", 300),
        ("g1", "pzcsa", "incomplete", 300), ("g1", "preview", "incomplete", 300)]
    assert local_rows[0]["error"] == ("the duration (1.50 s simulated) ended the run before the plan: "
                                      "steps 0/16 completed")
    assert local_rows[0]["zmp_error_rms_m"] == pytest.approx(0.01196, abs=1e-5)


def thread_settings(task, robots):
    """A runner that reports the worker's thread variables."""
    import os

    from humanoid_walk.experiments.case_run import THREAD_VARIABLES, CaseOutcome

    return CaseOutcome(task.case_id, "ok", None, {name: os.environ.get(name) for name in THREAD_VARIABLES})


def test_workers_run_with_one_blas_thread(monkeypatch):
    import os

    from humanoid_walk.experiments.case_run import THREAD_VARIABLES

    monkeypatch.setenv("OMP_NUM_THREADS", "8")
    (out,) = LocalEngine(1, runner=thread_settings).run([CaseTask("t", {})])
    assert out.metrics == {name: "1" for name in THREAD_VARIABLES}
    assert os.environ["OMP_NUM_THREADS"] == "8"  # the parent's own setting is left as it was
