"""Shared test data of the tuning tests: a robot table (G1's shipped file, parsed), and a fake
engine whose case results follow the trial's values (no simulation)."""

from __future__ import annotations

from humanoid_walk.experiments.case_run import CaseOutcome
from humanoid_walk.paths import models_dir
from humanoid_walk.toml_tables import read_toml


def g1_table() -> dict:
    return read_toml(models_dir() / "robots" / "g1.toml")


class FakeEngine:
    """Every case ok, its ZMP error 10 mm plus 20 mm per 0.1 s of single support away from 0.9 s
    (read back from the trial's robot file), margin 12 mm; standing cases have no ZMP error.
    `interrupt_after`: raise KeyboardInterrupt (Ctrl-C) on that call of `run` (1 = the first)."""

    name = "fake"

    def __init__(self, interrupt_after: int | None = None) -> None:
        self.calls = 0
        self.interrupt_after = interrupt_after

    def run(self, tasks):
        self.calls += 1
        if self.calls == self.interrupt_after:
            raise KeyboardInterrupt
        for t in tasks:
            ss = read_toml(t.config["robot"])["walk"]["single_support_s"]
            metrics = {"fell": False, "failed": False}
            if t.config["scenario"] != "stand":
                metrics |= {"zmp_error_rms_m": 0.01 + 0.2 * abs(ss - 0.9), "zmp_margin_min_single_support_m": 0.012}
            yield CaseOutcome(t.case_id, "ok", None, metrics)
