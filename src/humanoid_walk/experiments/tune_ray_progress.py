"""The progress bar of a Ray Tune study (`tune_ray`): a Ray Tune callback, run by the driver.

Ray Tune keeps an experiment's callbacks with the experiment, and a restored experiment runs the
ones it was started with, as they were then. So the callback holds no setting of its own: it
reads this session's (`PROGRESS_VARIABLE`, which `progress_shown` sets around a fit) when the
experiment starts, and makes its bar then.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from typing import Any

from ray.tune import Callback

PROGRESS_VARIABLE = "HUMANOID_WALK_TUNE_PROGRESS"
"""'TOTAL DONE' (the study's trials in all, and those finished before the experiment) while a
fit shows its bar; unset or empty: no bar."""


@contextlib.contextmanager
def progress_shown(total: int, done: int, quiet: bool) -> Iterator[None]:
    """`PROGRESS_VARIABLE` set for the block (empty when `quiet`), then as it was."""
    old = os.environ.get(PROGRESS_VARIABLE)
    os.environ[PROGRESS_VARIABLE] = "" if quiet else f"{total} {done}"
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(PROGRESS_VARIABLE, None)
        else:
            os.environ[PROGRESS_VARIABLE] = old


class TrialProgress(Callback):
    """A tqdm bar of the study's finished trials, with the last and the best objective of this
    session."""

    def __init__(self) -> None:
        self.bar: Any = None
        self.total = self.done = 0
        self.best = float("inf")

    def setup(self, **info: Any) -> None:
        from tqdm import tqdm

        shown = os.environ.get(PROGRESS_VARIABLE, "").split()
        if len(shown) == 2:
            self.total, self.done = int(shown[0]), int(shown[1])
            self.bar = tqdm(total=self.total, initial=min(self.done, self.total), unit="trial", desc="tune",
                            dynamic_ncols=True)

    def on_trial_result(self, iteration: int, trials: list, trial: Any, result: dict, **info: Any) -> None:
        from humanoid_walk.experiments.tune_ray import METRIC

        if self.bar is not None and METRIC in result:
            self.best = min(self.best, float(result[METRIC]))
            self.bar.set_postfix_str(f"last {float(result[METRIC]):.1f}, best {self.best:.1f}")

    def on_trial_complete(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
        """The bar at the experiment's finished trials (a restored one's earlier ones too; `trial`
        is not marked finished yet)."""
        if self.bar is not None:
            ended = sum(1 for t in trials if t.status == "TERMINATED" and t is not trial)
            self.bar.n = min(self.total, self.done + ended + 1)
            self.bar.refresh()

    def on_experiment_end(self, trials: list, **info: Any) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __getstate__(self) -> dict[str, Any]:
        return {**self.__dict__, "bar": None}
