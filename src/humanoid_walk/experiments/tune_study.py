"""`humanoid-walk tune`'s study: Optuna proposes the values (its TPE sampler, seeded), each trial's
suite runs on a sweep engine (`local` worker processes or `ray` actors on a cluster), the
objective (`tune_objective`) goes back to Optuna.

Optuna runs embedded, its study in a storage (SQLite by default) so that a stopped study resumes
where it stopped: `--trials N` is the study's total, and a resumed study runs only the trials it
lacks. The first trial of a new study is the robot as written (the "before" of the report). Each
trial writes its robot file into the study folder (the workers read files, not objects); the
cases of `batch` trials go to the engine together, so that `workers` > the suite's cases keeps
every worker busy. Ctrl-C stops the study after telling Optuna what finished: the best trial so
far is the result.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.case_run import CaseOutcome, CaseTask
from humanoid_walk.experiments.check_suite import Check, suite_checks, suite_sweep
from humanoid_walk.experiments.tune_objective import (
    TrialScore,
    case_scores,
    rows_of,
    score,
    score_from_dict,
    score_to_dict,
)
from humanoid_walk.experiments.tune_space import Space, robot_with, stabilizer_values

DEFAULT_SCENARIOS = ("forward", "turn", "lateral", "backward")
"""The walking scenarios of the default suite (built in, scaled to the robot), with `stand`."""
SEED = 7
"""The sampler's seed: the same study on the same machine proposes the same values."""
INSTALL_HINT = "humanoid-walk tune needs Optuna: pip install 'humanoid-walk[tune]' (or pip install optuna)"


@dataclass(frozen=True)
class TuneOptions:
    trials: int
    storage: str
    """An Optuna storage URL (sqlite:///FILE.db)."""
    study_name: str
    folder: Path
    """Where each trial's robot file goes."""
    resume: bool = False
    margin_min_m: float = 0.01
    batch: int = 1
    """Trials whose cases go to the engine together."""


@dataclass
class TrialRecord:
    number: int
    values: dict[str, float]
    score: TrialScore


@dataclass
class StudyReport:
    trials: list[TrialRecord] = field(default_factory=list)
    """Every finished trial of the study (resumed ones too), in order."""
    interrupted: bool = False
    earlier: int = 0
    """Trials finished before this session (a resumed study's)."""

    def best(self) -> TrialRecord | None:
        return min(self.trials, key=lambda t: (not t.score.passed, t.score.value_mm), default=None)

    def baseline(self) -> TrialRecord | None:
        return self.trials[0] if self.trials else None


def default_suite(robot_path: str, scenarios: Iterable[str] = DEFAULT_SCENARIOS) -> dict[str, Any]:
    """The default suite's table: standing, then every walking scenario without a fall or a failure."""
    return {"base": {"robot": robot_path}, "check": [
        {"name": "standing", "scenario": "stand", "expect": {"fell": False}},
        {"name": "walking", "scenario": list(scenarios), "expect": {"fell": False, "failed": False}}]}


def tune_checks(suite: dict[str, Any], robot_path: str, where: str) -> list[Check]:
    """The suite's checks with every case on the robot being tuned (its `robot` keys replaced)."""
    data = {**suite, "base": {**dict(suite.get("base", {})), "robot": robot_path}}
    checks = suite_checks(data, where)
    for check in checks:
        for case in check.cases:
            if case.config.robot != robot_path:
                raise UserError(f"{where}: check {check.name!r} sets robot; the tuned robot is every case's")
    return checks


def trial_tasks(checks: list[Check], robot_file: str, stabilizer: dict[str, float]) -> list[CaseTask]:
    """The suite's cases on `robot_file` with the trial's stabilizer gains, under the suite's ids."""
    tasks = []
    for case in suite_sweep(checks).cases:
        cfg = case.config.to_dict()
        cfg["robot"] = robot_file
        cfg.setdefault("stabilizer", {}).update(stabilizer)
        cfg.setdefault("output", {})["rrd"] = False
        tasks.append(CaseTask(case.case_id, cfg))
    return tasks


def import_optuna() -> Any:
    try:
        import optuna
    except ImportError:
        raise UserError(INSTALL_HINT) from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def open_study(options: TuneOptions, space: Space) -> Any:
    """The Optuna study: new (the robot as written queued first), or resumed (UserError when one
    exists without --resume, or --resume finds none)."""
    optuna = import_optuna()
    names = _study_names(optuna, options.storage)
    if options.study_name in names and not options.resume:
        raise UserError(f"a study {options.study_name!r} exists in {options.storage}: give --resume to continue it, "
                        f"or another --storage")
    if options.resume and options.study_name not in names:
        raise UserError(f"--resume: no study {options.study_name!r} in {options.storage}")
    study = optuna.create_study(study_name=options.study_name, storage=options.storage, direction="minimize",
                                sampler=optuna.samplers.TPESampler(seed=SEED), load_if_exists=options.resume)
    if not options.resume:
        study.enqueue_trial(space.nominal())
    return study


def _study_names(optuna: Any, storage: str) -> list[str]:
    try:
        return [s.study_name for s in optuna.study.get_all_study_summaries(storage)]
    except Exception as exc:  # noqa: BLE001 - any storage that cannot be opened is one line
        raise UserError(f"cannot open the study storage {storage!r}: {exc}") from None


def distributions(optuna: Any, space: Space) -> dict[str, Any]:
    return {p.name: optuna.distributions.FloatDistribution(p.low, p.high, log=p.log) for p in space.params}


def finished_trials(study: Any, optuna: Any) -> list[TrialRecord]:
    """The study's complete trials, from what each stored."""
    done = [t for t in study.get_trials(deepcopy=False) if t.state == optuna.trial.TrialState.COMPLETE]
    return [TrialRecord(t.number, dict(t.params), score_from_dict(t.user_attrs["score"]))
            for t in done if "score" in t.user_attrs]


def run_study(study: Any, space: Space, robot: dict[str, Any], checks: list[Check], engine: Any,
              options: TuneOptions, on_trial: Callable[[TrialRecord], None] = lambda t: None) -> StudyReport:
    """Run the trials the study lacks (see the module docstring); `robot`: the robot table being
    tuned; `on_trial` sees each finished trial (the progress bar)."""
    optuna = import_optuna()
    earlier = finished_trials(study, optuna)
    report = StudyReport(earlier, earlier=len(earlier))
    left = options.trials - len(report.trials)
    options.folder.mkdir(parents=True, exist_ok=True)
    dists = distributions(optuna, space)
    batch: list[Any] = []
    try:
        while left > 0:
            batch = [study.ask(dists) for _ in range(min(options.batch, left))]
            for trial, record in zip(batch, _run_batch(batch, space, robot, checks, engine, options)):
                trial.set_user_attr("score", score_to_dict(record.score))
                study.tell(trial, record.score.value_mm)
                report.trials.append(record)
                on_trial(record)
            left, batch = left - len(batch), []
    except KeyboardInterrupt:
        report.interrupted = True
        for trial in batch:  # asked, never finished: failed, so a resumed study does not wait for them
            study.tell(trial, state=optuna.trial.TrialState.FAIL)
    return report


def _run_batch(batch: list[Any], space: Space, robot: dict[str, Any], checks: list[Check], engine: Any,
               options: TuneOptions) -> list[TrialRecord]:
    """Every case of the batch's trials on the engine at once, scored per trial."""
    tasks: dict[int, list[CaseTask]] = {}
    values: dict[int, dict[str, float]] = {}
    for trial in batch:
        values[trial.number] = {**dict(trial.params), **space.fixed}
        tasks[trial.number] = [_tagged(t, trial.number) for t in
                               write_trial(options.folder, trial.number, robot, checks, values[trial.number])]
    outcomes: dict[int, list[CaseOutcome]] = {n: [] for n in tasks}
    for out in engine.run([t for ts in tasks.values() for t in ts]):
        number, _, cid = out.case_id.partition(":")
        outcomes[int(number)].append(CaseOutcome(cid, out.status, out.error, out.metrics))
    return [TrialRecord(n, values[n], score(case_scores(checks, rows_of(outcomes[n])), options.margin_min_m))
            for n in tasks]


def write_trial(folder: Path, number: int, robot: dict[str, Any], checks: list[Check],
                values: dict[str, float]) -> list[CaseTask]:
    """Trial `number`'s robot file (FOLDER/trial_NNNN.toml: `robot` with `values`) and the suite's
    cases on it (every engine's trials are written so)."""
    from humanoid_walk.experiments.tune_output import write_robot

    path = folder / f"trial_{number:04d}.toml"
    write_robot(path, robot_with(robot, values), [f"trial {number} of humanoid-walk tune"])
    return trial_tasks(checks, str(path), stabilizer_values(values))


def _tagged(task: CaseTask, number: int) -> CaseTask:
    """The task under an id that names its trial too (cases of several trials share the engine)."""
    return CaseTask(f"{number}:{task.case_id}", task.config, task.save, task.runs_dir)


def batch_size(workers: int, cases: int) -> int:
    """Trials run together so that `workers` workers have a case each."""
    return max(1, math.ceil(workers / max(1, cases)))
