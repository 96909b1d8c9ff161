"""`humanoid-walk tune --engine ray-tune`: the tuning study on Ray Tune, for a cluster.

The same study as `tune_study`'s, with Ray Tune in charge: the search space (`tune_space`) as Ray
Tune's distributions, Ray Tune's Optuna searcher (`OptunaSearch`, TPE seeded with
`tune_study.SEED`, the robot as written its first point: trial 0 is the "before"), and one Ray Tune
trial per study trial. A trial (`run_trial`, on one CPU; `workers` trials at once) writes its robot
file as every engine does (`tune_study.write_trial`), runs the suite's cases one after the other
with the sweep's case runner (`case_run.run_case`), scores them with the same objective
(`tune_objective.score`) and reports that to Ray Tune. The trials come back as the same
`StudyReport`, so that `tune` writes the same tuned file and prints the same summary.

The study lives in a storage folder (shared by the nodes on a cluster, as the trials folder must
be): one Ray Tune experiment per stretch of trials, `trials_FFFF-LLLL` (trial numbers first to
last). A stopped experiment (Ctrl-C, a lost driver) is continued by `Tuner.restore`, which re-runs
the trials it had running. Ray Tune fixes an experiment's number of trials when it starts (its
restore is for fault tolerance, not for changing the experiment), so a resumed study that asks
for more trials in all runs them as a new experiment whose searcher is told every earlier trial's
values and objective first (`evaluated_rewards`), seeded `SEED + its first trial number` so that
its random start-up trials differ from the earlier ones'.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.check_suite import Check
from humanoid_walk.experiments.tune_objective import (
    TrialScore,
    case_scores,
    rows_of,
    score,
    score_from_dict,
    score_to_dict,
)
from humanoid_walk.experiments.tune_space import Space
from humanoid_walk.experiments.tune_study import SEED, StudyReport, TrialRecord, TuneOptions, import_optuna

METRIC = "objective_mm"
"""The objective as Ray Tune's metric (minimised): `tune_objective.score`'s value."""
INSTALL_HINT = "--engine ray-tune needs Ray Tune: pip install 'humanoid-walk[ray]' (or pip install 'ray[tune]')"
PART_NAME = re.compile(r"^trials_(\d{4,})-(\d{4,})$")


@dataclass(frozen=True)
class Part:
    """One Ray Tune experiment of the study: the trials numbered `first` to `last`."""

    first: int
    last: int

    @property
    def name(self) -> str:
        return f"trials_{self.first:04d}-{self.last:04d}"

    @property
    def count(self) -> int:
        return self.last - self.first + 1


@dataclass(frozen=True)
class TrialSetup:
    """What every trial needs besides its values (in Ray's object store once per session)."""

    robot: dict[str, Any]
    """The robot table being tuned (its urdf an absolute path)."""
    checks: list[Check]
    fixed: dict[str, float]
    """The `[tune]` values set, not searched (`Space.fixed`)."""
    folder: str
    """Where the trials' robot files go (absolute)."""
    margin_min_m: float
    cwd: str
    """The driver's working directory: relative paths of the suite are the user's, not the trial
    folder's that Ray Tune makes the working directory."""


class TrialNames:
    """Ray Tune's names of the trials of `part`: "trial_NNNN", NNNN the study's trial number (Ray
    Tune counts an experiment's trials from 1 in the experiment tag)."""

    def __init__(self, first: int) -> None:
        self.first = first

    def __call__(self, trial: Any) -> str:
        return f"trial_{self.first + int(str(trial.experiment_tag).split('_')[0]) - 1:04d}"


def trial_number(name: str) -> int:
    """The study's number of the trial named `name` by `TrialNames`."""
    return int(name.removeprefix("trial_"))


def import_tune() -> Any:
    try:
        from ray import tune
    except ImportError:
        raise UserError(INSTALL_HINT) from None
    return tune


def param_space(tune: Any, space: Space) -> dict[str, Any]:
    """Each searched parameter as Ray Tune's distribution (`tune` the `ray.tune` module):
    `loguniform` on a log scale, else `uniform`, over [low, high]."""
    return {p.name: (tune.loguniform if p.log else tune.uniform)(p.low, p.high) for p in space.params}


def warm_start(records: Sequence[TrialRecord], space: Space) -> tuple[list[dict[str, float]], list[float] | None]:
    """The searcher's first points and their objectives: the robot as written (not yet run) for a
    new study, else every earlier trial whose values lie in the space (a `[tune]` range changed
    since may leave some out)."""
    if not records:
        return [space.nominal()], None
    points, rewards = [], []
    for r in records:
        point = {p.name: r.values.get(p.name) for p in space.params}
        if all(v is not None and p.low <= v <= p.high for p, v in zip(space.params, point.values())):
            points.append(point)
            rewards.append(r.score.value_mm)
    return points, rewards


def metrics_of(number: int, s: TrialScore) -> dict[str, Any]:
    """What a trial reports to Ray Tune: the objective, and the whole score as JSON text."""
    return {METRIC: s.value_mm, "passed": s.passed, "number": number, "score": json.dumps(score_to_dict(s))}


def record_of(metrics: Mapping[str, Any], config: Mapping[str, Any], space: Space) -> TrialRecord | None:
    """The study's record of a Ray Tune result (None when the trial reported nothing: unfinished
    or failed)."""
    if METRIC not in metrics or "score" not in metrics:
        return None
    values = {**{k: float(v) for k, v in config.items()}, **space.fixed}  # what the trial ran with
    return TrialRecord(int(metrics["number"]), values, score_from_dict(json.loads(metrics["score"])))


def find_parts(storage: Path, can_restore: Callable[[str], bool]) -> list[Part]:
    """The study's experiments in the storage folder, in trial order (`can_restore`:
    `Tuner.can_restore`)."""
    found = []
    for path in sorted(storage.iterdir()) if storage.is_dir() else []:
        m = PART_NAME.match(path.name)
        if m and can_restore(str(path)):
            found.append(Part(int(m.group(1)), int(m.group(2))))
    return sorted(found, key=lambda p: p.first)


def storage_folder(storage: str) -> Path:
    """The storage folder (absolute); UserError for a URL (an Optuna storage's, a bucket's)."""
    if "://" in storage or storage.startswith("sqlite:"):
        raise UserError(f"--storage {storage!r}: --engine ray-tune takes a folder (on a cluster, one that "
                        f"every node sees)")
    return Path(storage).resolve()


def check_resume(storage: Path, parts: Sequence[Part], resume: bool) -> None:
    """UserError for a study found without --resume, or none with it."""
    if parts and not resume:
        raise UserError(f"a Ray Tune study exists in {str(storage)!r}: give --resume to continue it, "
                        f"or another --storage")
    if resume and not parts:
        raise UserError(f"--resume: no Ray Tune study in {str(storage)!r}")


def run_trial(config: dict[str, float], setup: TrialSetup) -> None:
    """Ray Tune's function trainable: one trial of the study (the module docstring)."""
    from ray import tune

    from humanoid_walk.experiments.case_run import pin_threads

    pin_threads()
    if os.path.isdir(setup.cwd):
        os.chdir(setup.cwd)
    number = trial_number(tune.get_context().get_trial_name())
    tune.report(metrics_of(number, trial_score(number, {**config, **setup.fixed}, setup)))


def trial_score(number: int, values: dict[str, float], setup: TrialSetup, runner: Any = None) -> TrialScore:
    """Trial `number`'s robot file written and its suite's cases run one after the other (with
    `runner`, default `case_run.run_case`), scored."""
    from humanoid_walk.experiments.case_run import run_case
    from humanoid_walk.experiments.tune_study import write_trial
    from humanoid_walk.runner.one_run import Robots

    runner = runner or run_case
    robots = Robots()
    tasks = write_trial(Path(setup.folder), number, setup.robot, setup.checks, values)
    outcomes = [runner(task, robots) for task in tasks]
    return score(case_scores(setup.checks, rows_of(outcomes)), setup.margin_min_m)


@dataclass(frozen=True)
class Cluster:
    """Where the trials run: `workers` at once, on a local Ray of that many CPUs or on the cluster
    at `address` (a Ray already initialised in this process is used as it is)."""

    workers: int
    address: str | None = None


def run_study(space: Space, robot: dict[str, Any], checks: list[Check], options: TuneOptions, cluster: Cluster,
              quiet: bool = False) -> StudyReport:
    """Run the trials the study in `options.storage` lacks for `options.trials` in all (the module
    docstring): the last experiment restored and run to its end, then a new one for the trials
    still lacking. `robot`: the robot table being tuned."""
    storage = storage_folder(options.storage)
    tune = import_tune()
    import_optuna()  # OptunaSearch's, with its logging quiet
    parts = find_parts(storage, tune.Tuner.can_restore)
    check_resume(storage, parts, options.resume)
    options.folder.mkdir(parents=True, exist_ok=True)
    setup = TrialSetup(robot, checks, dict(space.fixed), str(options.folder.resolve()), options.margin_min_m,
                       os.getcwd())
    with _ray_running(cluster), _quiet_ray_output():
        trainable = tune.with_resources(tune.with_parameters(run_trial, setup=setup), {"cpu": 1})
        records, earlier, interrupted = _restored(tune, trainable, storage, parts, space, options.trials, quiet)
        left = options.trials - len(records)
        if left > 0 and not interrupted:
            first = parts[-1].last + 1 if parts else 0
            part = Part(first, first + left - 1)
            tuner = _new_tuner(tune, trainable, space, records, part, storage, cluster.workers)
            done, interrupted = _fit(tuner, part, space, (options.trials, len(records), quiet))
            records += done
    return StudyReport(sorted(records, key=lambda t: t.number), interrupted, earlier)


def _restored(tune: Any, trainable: Any, storage: Path, parts: Sequence[Part], space: Space, trials: int,
              quiet: bool) -> tuple[list[TrialRecord], int, bool]:
    """The study's experiments restored, the last one run to its end if the study lacks trials (a
    stopped experiment runs all of its own): (the finished trials, those finished before this
    session, whether it stopped again)."""
    records: list[TrialRecord] = []
    for part in parts:
        tuner = tune.Tuner.restore(str(storage / part.name), trainable=trainable)
        before = _records(tuner.get_results(), space)
        if part is not parts[-1] or len(records) + len(before) >= trials:
            records += before
            continue
        earlier = len(records) + len(before)
        done, interrupted = _fit(tuner, part, space, (trials, len(records), quiet))
        return records + done, earlier, interrupted
    return records, len(records), False


def _records(grid: Any, space: Space) -> list[TrialRecord]:
    """The finished trials of a Ray Tune result grid."""
    found = (record_of(r.metrics or {}, r.config or {}, space) for r in grid)
    return [r for r in found if r is not None]


def _fit(tuner: Any, part: Part, space: Space, shown: tuple[int, int, bool]) -> tuple[list[TrialRecord], bool]:
    """The experiment run to its end, its progress `shown` (the study's total, the trials finished
    before the experiment, quiet): its finished trials, and whether it stopped before (Ctrl-C: Ray
    Tune stops the experiment, keeps its state for a restore and returns). UserError when every
    trial failed."""
    from humanoid_walk.experiments.tune_ray_progress import progress_shown

    with progress_shown(*shown):
        grid = tuner.fit()
    done = _records(grid, space)
    failed = [r.error for r in grid if r.error is not None]
    if failed and not done:
        raise UserError(f"every Ray Tune trial of {part.name} failed, the last: {_last_line(failed[-1])}")
    return done, len(done) + len(failed) < part.count


def _new_tuner(tune: Any, trainable: Any, space: Space, records: Sequence[TrialRecord], part: Part, storage: Path,
               workers: int) -> Any:
    """A new experiment of `part.count` trials, its searcher warm-started (`warm_start`)."""
    from ray.tune.search.optuna import OptunaSearch

    from humanoid_walk.experiments.tune_ray_progress import TrialProgress

    points, rewards = warm_start(records, space)
    search = OptunaSearch(metric=METRIC, mode="min", seed=SEED + part.first, points_to_evaluate=points,
                          evaluated_rewards=rewards)
    config = tune.TuneConfig(search_alg=search, num_samples=part.count, max_concurrent_trials=workers,
                             reuse_actors=True, trial_name_creator=TrialNames(part.first))
    run = tune.RunConfig(name=part.name, storage_path=str(storage), verbose=0, callbacks=[TrialProgress()])
    return tune.Tuner(trainable, param_space=param_space(tune, space), tune_config=config, run_config=run)


@contextlib.contextmanager
def _ray_running(cluster: Cluster) -> Iterator[None]:
    """Ray for the block: the one initialised in this process, else started (and stopped after)."""
    from humanoid_walk.experiments.ray_engine import check_reachable, import_ray, start_ray

    ray = import_ray()
    if cluster.address:
        check_reachable(cluster.address)
    owned = not ray.is_initialized()
    if owned:
        start_ray(ray, cluster.workers, cluster.address)
    try:
        yield
    finally:
        if owned:
            ray.shutdown()


@contextlib.contextmanager
def _quiet_ray_output() -> Iterator[None]:
    """Ray Tune's own console output off (its tables and its experiment banner, which it prints at
    any verbosity of its newer output): `TrialProgress` is the progress shown."""
    old = os.environ.get("RAY_AIR_NEW_OUTPUT")
    os.environ["RAY_AIR_NEW_OUTPUT"] = "0"
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("RAY_AIR_NEW_OUTPUT", None)
        else:
            os.environ["RAY_AIR_NEW_OUTPUT"] = old


def _last_line(exc: BaseException) -> str:
    lines = [ln for ln in str(exc).splitlines() if ln.strip()]
    return lines[-1] if lines else type(exc).__name__
