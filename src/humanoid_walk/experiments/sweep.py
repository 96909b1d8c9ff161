"""Running a sweep: its output folder, the cases still to run, an engine, the results table and
the progress; `run_sweep` returns the rows of every case of the file.

DIR/sweep.toml (a copy of the file), DIR/results.parquet (see `results_table`) and
DIR/runs/<case_id>/ (what --save keeps). Without --resume an existing results.parquet is an error
(nothing is overwritten); with it only the cases missing from the file run.
"""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.case_run import STATUSES, CaseOutcome, CaseTask
from humanoid_walk.experiments.results_table import RESULTS, ResultsTable
from humanoid_walk.experiments.sweep_file import Sweep


class Engine(Protocol):
    """Runs tasks in workers and yields their outcomes as they finish."""

    name: str

    def run(self, tasks: Iterable[CaseTask]) -> Iterator[CaseOutcome]: ...


@dataclass(frozen=True)
class SweepOptions:
    out: Path
    save: str = "metrics"
    resume: bool = False
    progress: bool = True
    source: Path | None = None
    """The sweep file, copied to DIR/sweep.toml."""


@dataclass
class SweepReport:
    """What a sweep did: every case's row (file order) and what ran this time."""

    rows: list[dict[str, Any]]
    ran: int
    skipped: int
    wall_s: float
    counts: dict[str, int] = field(default_factory=dict)
    """Rows by status, every one of STATUSES."""

    @property
    def first_error(self) -> dict[str, Any] | None:
        """The first row (file order) whose case raised, None when none did."""
        return next((r for r in self.rows if r["status"] == "error"), None)


def prepare(sweep: Sweep, options: SweepOptions) -> ResultsTable:
    """The output folder and its results table (loaded on --resume); UserError before any write."""
    out = options.out
    if out.exists() and not out.is_dir():
        raise UserError(f"output {str(out)!r} exists and is not a folder")
    table = ResultsTable(out / RESULTS, sweep.swept_keys, [c.case_id for c in sweep.cases])
    if table.path.exists():
        if not options.resume:
            raise UserError(f"{str(table.path)!r} exists: pass --resume to run the missing cases, "
                            "or choose another --out")
        table.load()
    try:
        (out / "runs").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot write output folder {str(out)!r}: {exc.strerror or exc}") from None
    if options.source is not None:
        shutil.copyfile(options.source, out / "sweep.toml")
    return table


def run_sweep(sweep: Sweep, engine: Engine, options: SweepOptions) -> SweepReport:
    """Run the cases of `sweep` that the results table lacks; the table is on disk at each return."""
    t0 = time.monotonic()
    table = prepare(sweep, options)
    todo = [c for c in sweep.cases if c.case_id not in table.rows]
    by_id = {c.case_id: c for c in todo}
    runs_dir = str(options.out / "runs")
    tasks = [CaseTask(c.case_id, c.config.to_dict(), options.save, runs_dir) for c in todo]
    bar = Progress(len(todo), options.progress)
    try:
        for out in engine.run(tasks):
            table.add(by_id[out.case_id], out)
            bar.update(out.status)
    finally:
        bar.close()
        table.write()
    rows = [table.rows[c.case_id] for c in sweep.cases if c.case_id in table.rows]
    counts = {s: sum(r["status"] == s for r in rows) for s in STATUSES}
    return SweepReport(rows=rows, ran=len(todo), skipped=len(sweep.cases) - len(todo),
                       wall_s=time.monotonic() - t0, counts=counts)


class Progress:
    """A bar on stderr when it is a terminal (or on `file`): runs done out of the total, the runs
    not `ok` so far, the time left."""

    def __init__(self, total: int, show: bool, file: Any = None) -> None:
        self.failures = 0
        self.bar = None
        if show and total and (file is not None or sys.stderr.isatty()):
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="run", file=file or sys.stderr, desc="sweep",
                            bar_format="{desc} {bar} {n}/{total} runs{postfix} [{elapsed}<{remaining} left]")
            self.bar.set_postfix_str("0 not ok")

    def update(self, status: str) -> None:
        self.failures += status != "ok"
        if self.bar is not None:
            self.bar.set_postfix_str(f"{self.failures} not ok", refresh=False)
            self.bar.update()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
