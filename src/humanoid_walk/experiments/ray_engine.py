"""The Ray engine: one long-lived actor per worker on a local or a remote Ray cluster.

Each actor imports the package once and keeps its built robots, so that the fixed costs of a
worker are paid once per worker, not per case; tasks are plain data. An actor that dies is the
outcome `error` of its case, and a fresh actor takes its place. Without an address the engine
starts a local Ray of `workers` CPUs (and stops it after the sweep); with one (or $RAY_ADDRESS) it
connects to that cluster, after checking that its port answers. A Ray already initialised in this
process (a test session's) is used as it is.
"""

from __future__ import annotations

import contextlib
import signal
import socket
import threading
from collections.abc import Iterable, Iterator
from typing import Any

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.case_run import CaseOutcome, CaseTask, run_case

CONNECT_TIMEOUT_S = 20.0
"""How long an address may take to answer (the port, then Ray's handshake) before exit 2."""

INSTALL_HINT = "the ray engine needs Ray: pip install 'humanoid-walk[ray]' (or pip install ray)"


def import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise UserError(INSTALL_HINT) from None
    return ray


class _CaseActor:
    """A worker: its robots live as long as the actor."""

    def __init__(self, runner: Any) -> None:
        from humanoid_walk.experiments.case_run import pin_threads
        from humanoid_walk.runner.one_run import Robots

        pin_threads()
        self.runner = runner
        self.robots = Robots()

    def run(self, task: CaseTask) -> CaseOutcome:
        return self.runner(task, self.robots)


class RayEngine:
    """`workers` actors of one CPU each."""

    name = "ray"

    def __init__(self, workers: int, address: str | None = None, runner: Any = run_case,
                 keep_open: bool = False) -> None:
        self.ray = import_ray()
        self.workers = max(1, workers)
        self.runner = runner
        self.keep_open = keep_open
        """Keep the Ray this engine started between `run` calls (a study's trials) until `close`."""
        self.owned = False
        if address:
            check_reachable(address)
        if not self.ray.is_initialized():
            start_ray(self.ray, self.workers, address)
            self.owned = True

    def run(self, tasks: Iterable[CaseTask]) -> Iterator[CaseOutcome]:
        """The outcome of every task, in the order they finish."""
        ray = self.ray
        todo = list(tasks)[::-1]
        actor_class = ray.remote(num_cpus=1, max_restarts=0)(_CaseActor)
        idle = [actor_class.remote(self.runner) for _ in range(min(self.workers, len(todo)))]
        pending: dict[Any, tuple[Any, CaseTask]] = {}
        try:
            while todo or pending:
                while idle and todo:
                    actor, task = idle.pop(), todo.pop()
                    pending[actor.run.remote(task)] = (actor, task)
                (ref,), _ = ray.wait(list(pending), num_returns=1)
                actor, task = pending.pop(ref)
                try:
                    out = ray.get(ref)
                except ray.exceptions.RayActorError as exc:
                    out = CaseOutcome(task.case_id, "error", f"the Ray worker died running this case: {_first(exc)}")
                    actor = actor_class.remote(self.runner)
                except ray.exceptions.RayError as exc:
                    out = CaseOutcome(task.case_id, "error", f"Ray: {_first(exc)}")
                idle.append(actor)
                yield out
        finally:
            for actor in idle + [a for a, _ in pending.values()]:
                ray.kill(actor)
            if not self.keep_open:
                self.close()

    def close(self) -> None:
        """Stop the Ray this engine started (a Ray it found running is left as it is)."""
        if self.owned:
            self.ray.shutdown()
            self.owned = False


def start_ray(ray: Any, workers: int, address: str | None) -> None:
    """`ray.init`: a local Ray of `workers` CPUs, or connected to the cluster at `address`; any
    failure, or no answer within CONNECT_TIMEOUT_S, is one UserError line."""
    kwargs: dict[str, Any] = dict(include_dashboard=False, log_to_driver=False, logging_level="error")
    if address:
        kwargs["address"] = address
    else:
        kwargs["num_cpus"] = workers
    where = f"the Ray cluster at {address!r}" if address else "a local Ray"
    try:
        with _deadline(CONNECT_TIMEOUT_S, f"{where} did not answer within {CONNECT_TIMEOUT_S:.0f} s"):
            ray.init(**kwargs)
    except UserError:
        raise
    except Exception as exc:  # noqa: BLE001 - any failure to start or connect is one line
        raise UserError(f"cannot start or reach {where}: {_first(exc)}") from None


def check_reachable(address: str) -> None:
    """UserError unless host:port (also ray://host:port) accepts a connection; other forms
    ("auto", "local") are Ray's to resolve."""
    target = address.removeprefix("ray://")
    host, sep, port = target.rpartition(":")
    if not sep or not port.isdigit():
        return
    try:
        socket.create_connection((host or "127.0.0.1", int(port)), timeout=min(5.0, CONNECT_TIMEOUT_S)).close()
    except OSError as exc:
        raise UserError(f"cannot reach the Ray cluster at {address!r}: {exc.strerror or exc}") from None


@contextlib.contextmanager
def _deadline(seconds: float, message: str) -> Iterator[None]:
    """UserError(message) if the block lasts longer than `seconds` (SIGALRM: main thread only;
    elsewhere the block runs unbounded)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(signum, frame):
        raise UserError(message)

    old = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _first(exc: BaseException) -> str:
    lines = [ln for ln in str(exc).splitlines() if ln.strip()]
    return lines[0] if lines else type(exc).__name__
