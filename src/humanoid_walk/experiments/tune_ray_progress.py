"""The progress bar of a Ray Tune study (`tune_ray`): a Ray Tune callback, run by the driver.

Ray Tune keeps an experiment's callbacks with the experiment (a restored experiment runs the ones
it was started with), so the bar is made when the experiment starts, not when the callback is,
and is never part of what is kept.
"""

from __future__ import annotations

from typing import Any

from ray.tune import Callback


class TrialProgress(Callback):
    """A tqdm bar of the study's finished trials out of `total` (`done` finished before this
    experiment), with the last and the best objective of this session; nothing when `quiet`."""

    def __init__(self, total: int, done: int, quiet: bool) -> None:
        self.total, self.done, self.quiet = total, done, quiet
        self.bar: Any = None
        self.best = float("inf")

    def setup(self, **info: Any) -> None:
        from tqdm import tqdm

        if not self.quiet:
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
