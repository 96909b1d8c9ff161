"""DIR/results.parquet of a sweep: one row per finished case, rewritten through a temporary name
and a rename as cases finish, so that a kill leaves a whole file of the cases finished so far.

Columns: case_id, robot, scenario, the other swept keys (dotted names), status, error, then every
scalar metric under its metrics.json name (a metric named like a swept key is left to the key).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.case_run import CaseOutcome
from humanoid_walk.experiments.sweep_file import Case

RESULTS = "results.parquet"


class ResultsTable:
    """The rows of a sweep, by case id, written in the sweep's case order."""

    def __init__(self, path: Path, keys: list[str], order: list[str], every_s: float = 1.0) -> None:
        self.path = path
        self.keys = ["robot", "scenario", *(k for k in keys if k not in ("robot", "scenario"))]
        self.order = {cid: i for i, cid in enumerate(order)}
        self.every_s = every_s
        self.rows: dict[str, dict[str, Any]] = {}
        self.written_at = 0.0

    def load(self) -> None:
        """The rows already in the file (--resume)."""
        import pyarrow.parquet as pq

        try:
            table = pq.read_table(self.path)
        except Exception as exc:  # noqa: BLE001 - any unreadable file is the user's to look at
            raise UserError(f"cannot read {str(self.path)!r} to resume: {exc}") from None
        for row in table.to_pylist():
            self.rows[row["case_id"]] = row

    def add(self, case: Case, out: CaseOutcome) -> None:
        row = {"case_id": case.case_id}
        values = {"robot": case.config.robot, "scenario": case.config.scenario, **case.swept}
        row.update({k: _scalar(values.get(k)) for k in self.keys})
        row.update(status=out.status, error=out.error)
        row.update({k: v for k, v in out.metrics.items() if k not in row and _is_scalar(v)})
        self.rows[case.case_id] = row
        if time.monotonic() - self.written_at >= self.every_s:
            self.write()

    def write(self) -> None:
        """Rewrite the file whole: a temporary file beside it, then a rename."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        rows = sorted(self.rows.values(), key=lambda r: self.order.get(r["case_id"], len(self.order)))
        names = list(dict.fromkeys(k for r in rows for k in r))
        table = pa.table({k: pa.array([r.get(k) for r in rows]) for k in names})
        tmp = self.path.with_name(f".{self.path.name}.tmp-{os.getpid()}")
        pq.write_table(table, tmp)
        os.replace(tmp, self.path)
        self.written_at = time.monotonic()


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _scalar(value: Any) -> Any:
    return value if _is_scalar(value) else json.dumps(value)
