"""The local engine: warm worker processes on this machine, one case at a time each.

Each worker is a process of its own (spawned: a fresh interpreter, one BLAS/OpenMP thread) that
imports the package once and keeps its built robots between cases. The parent hands out the
cases and reads the outcomes; a worker that dies (a crash in native code, os._exit, the OOM
killer) is the outcome `error` of the case it was running, and a fresh worker takes its place.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait

from humanoid_walk.experiments.case_run import CaseOutcome, CaseTask, one_thread_environment, run_case

Runner = Callable[[CaseTask, object], CaseOutcome]
"""What a worker does with a task and its robots (`case_run.run_case`; tests pass others)."""


def _worker_main(conn: Connection, runner: Runner) -> None:
    from humanoid_walk.experiments.case_run import pin_threads

    pin_threads()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    from humanoid_walk.runner.one_run import Robots

    robots = Robots()
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):  # the parent has gone
            return
        if task is None:
            return
        try:
            conn.send(runner(task, robots))
        except (BrokenPipeError, OSError):
            return


@dataclass
class _Worker:
    process: multiprocessing.process.BaseProcess
    conn: Connection
    task: CaseTask | None = None


class LocalEngine:
    """`workers` processes on this machine."""

    name = "local"

    def __init__(self, workers: int, runner: Runner = run_case) -> None:
        self.workers = max(1, workers)
        self.runner = runner
        self.ctx = multiprocessing.get_context("spawn")

    def _start(self) -> _Worker:
        parent, child = self.ctx.Pipe()
        process = self.ctx.Process(target=_worker_main, args=(child, self.runner), daemon=True)
        with one_thread_environment():  # before the child imports its main module (numpy, maybe)
            process.start()
        child.close()
        return _Worker(process, parent)

    def run(self, tasks: Iterable[CaseTask]) -> Iterator[CaseOutcome]:
        """The outcome of every task, in the order they finish."""
        todo = list(tasks)[::-1]
        pool = [self._start() for _ in range(min(self.workers, len(todo)))]
        try:
            for w in pool:
                self._give(w, todo)
            while any(w.task is not None for w in pool):
                busy = {w.conn: w for w in pool if w.task is not None}
                for conn in wait(list(busy)):
                    w = busy[conn]
                    out = self._receive(w)
                    if out.status == "error" and not w.process.is_alive():
                        pool[pool.index(w)] = w = self._start()
                    yield out
                    self._give(w, todo)
        finally:
            self._stop(pool)

    @staticmethod
    def _give(w: _Worker, todo: list[CaseTask]) -> None:
        w.task = todo.pop() if todo else None
        if w.task is not None:
            w.conn.send(w.task)

    @staticmethod
    def _receive(w: _Worker) -> CaseOutcome:
        task, w.task = w.task, None
        try:
            return w.conn.recv()
        except (EOFError, OSError):
            w.process.join(5)
            return CaseOutcome(task.case_id, "error",
                               f"the worker process died running this case (exit code {w.process.exitcode})")

    @staticmethod
    def _stop(pool: list[_Worker]) -> None:
        for w in pool:
            try:
                w.conn.send(None)
            except OSError:
                pass
        for w in pool:
            w.process.join(2)
            if w.process.is_alive():
                w.process.terminate()
                w.process.join(2)
            w.conn.close()
