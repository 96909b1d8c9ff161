"""results.parquet: rows in the sweep's order whatever the order they finish in, the swept keys
before the metrics, a row per case id, and a whole file after each write."""

from __future__ import annotations

import pyarrow.parquet as pq

from humanoid_walk.experiments.case_run import CaseOutcome, outcome
from humanoid_walk.experiments.results_table import ResultsTable
from humanoid_walk.experiments.sweep_file import expand


def _sweep():
    return expand({"sim.settle_s": 0.5}, {"robot": ["talos", "g1"], "pattern.poles": [[0.9, 0.9]]}, [], "t")


def test_rows_in_case_order_with_swept_keys_first(tmp_path):
    sweep = _sweep()
    a, b = sweep.cases
    table = ResultsTable(tmp_path / "results.parquet", sweep.swept_keys, [a.case_id, b.case_id], every_s=0.0)
    table.add(b, outcome(b.case_id, {"robot": "G1", "fell": True, "fall_reason": "base low", "ticks": 10,
                                     "parameters": {"x": 1}}))
    rows = pq.read_table(table.path).to_pylist()
    assert rows == [{"case_id": b.case_id, "robot": "g1", "scenario": "forward", "pattern.poles": "[0.9, 0.9]",
                     "status": "fell", "error": "base low", "fell": True, "fall_reason": "base low", "ticks": 10}]
    table.add(a, CaseOutcome(a.case_id, "error", "worker died"))
    table.add(b, outcome(b.case_id, {"fell": False, "ticks": 12}))  # the same case again: one row
    rows = pq.read_table(table.path).to_pylist()
    assert [(r["robot"], r["status"], r["ticks"]) for r in rows] == [("talos", "error", None), ("g1", "ok", 12)]
    again = ResultsTable(table.path, sweep.swept_keys, [a.case_id, b.case_id])
    again.load()
    assert list(again.rows) == [a.case_id, b.case_id]
    assert [p.name for p in tmp_path.iterdir()] == ["results.parquet"]  # no temporary file left


def test_status_of_a_finished_run():
    assert outcome("x", {"fell": False, "failed": False, "failure": None}).status == "ok"
    assert outcome("x", {"fell": True, "fall_reason": "tilt"}).error == "tilt"
    failed = outcome("x", {"fell": False, "failed": True, "failure": "whole-body IK failed"})
    assert (failed.status, failed.error) == ("failed", "whole-body IK failed")

    cut = outcome("x", {"fell": False, "steps_planned": 16, "steps_completed": 1, "sim_time_s": 2.0})
    assert (cut.status, cut.error) == ("incomplete", "the duration (2.00 s simulated) ended the run before the "
                                                     "plan: steps 1/16 completed")
    stamped = outcome("x", {"fell": False, "status": "zmp_outside", "zmp_margin_min_single_support_m": -0.002})
    assert stamped.status == "zmp_outside" and "by 2.0 mm" in stamped.error  # the metrics' own status
