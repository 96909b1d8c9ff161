"""`humanoid-walk tune ROBOT.toml`: search the robot's walking timing, CoM height, leg servo gains
and stabilizer gains for the smallest measured ZMP error that passes a suite (`experiments.tune_*`).

Writes TUNED.toml (a plain robot file: `run`, `sweep` and `check` take it, its tuned stabilizer
gains in its own `[stabilizer]` table) with a comment block saying what was tuned, the trials and
the before/after metrics; the study (TUNED.study.db, SQLite, for --resume; with --engine ray-tune
the Ray Tune experiments' folder TUNED.raytune/) and each trial's robot file (TUNED.trials/).
Ctrl-C stops the study and writes the best trial so far.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.engines import ENGINES

DEFAULT_TRIALS = 50
RAY_TUNE = "ray-tune"
"""The engine that hands the whole study to Ray Tune (`experiments.tune_ray`); `ray` keeps Optuna
here and sends each trial's cases to Ray workers."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("robot", metavar="ROBOT.toml", help="the robot file to tune (its [tune] table sets ranges)")
    add_tune_arguments(parser)


def add_tune_arguments(parser: argparse.ArgumentParser, prefix: str = "") -> None:
    """The options `tune` and `robots init --tune` share."""
    parser.add_argument("--suite", metavar="SUITE.toml",
                        help="a check suite the tuned robot must pass (default: stand, forward, turn, lateral, "
                             "backward at the robot's scaled sizes without a fall)")
    parser.add_argument("--trials", type=int, default=DEFAULT_TRIALS, metavar="N",
                        help=f"the study's trials in all, a resumed one's too (default: {DEFAULT_TRIALS})")
    parser.add_argument("--engine", choices=(*ENGINES, RAY_TUNE), default="local",
                        help="where the runs run (default: local); ray-tune: the study on Ray Tune, a trial per "
                             "worker (its cases one after the other)")
    parser.add_argument("--workers", type=int, metavar="N", help="worker processes (default: the cores)")
    parser.add_argument("--address", metavar="ADDR",
                        help="a running Ray cluster (--engine ray or ray-tune; default: $RAY_ADDRESS, else a "
                             "local Ray)")
    parser.add_argument("--storage", metavar="URL",
                        help="the Optuna storage (default: sqlite:///TUNED.study.db beside --out); with --engine "
                             "ray-tune a folder (default: TUNED.raytune beside --out)")
    parser.add_argument("--resume", action="store_true", help="continue the study in --storage")
    parser.add_argument("--margin", type=float, default=10.0, metavar="MM",
                        help="the single-support ZMP margin below which a walk is penalised (default: 10 mm)")
    if not prefix:
        parser.add_argument("--out", metavar="TUNED.toml", help="the tuned robot file (default: ROBOT.tuned.toml)")
        parser.add_argument("--quiet", action="store_true", help="no progress bar")


def main(args: argparse.Namespace) -> int:
    return tune(Path(args.robot), args, Path(args.out) if args.out else None)


def tune(robot_path: Path, args: argparse.Namespace, out: Path | None) -> int:
    """Run the study of `args` on the robot file and write its outputs (the module docstring)."""
    from humanoid_walk.experiments import tune_study as ts
    from humanoid_walk.experiments.engines import make_engine
    from humanoid_walk.experiments.tune_space import search_space
    from humanoid_walk.robot.description import load_robot
    from humanoid_walk.toml_tables import read_toml

    if args.trials < 1:
        raise UserError(f"--trials must be >= 1, got {args.trials}")
    desc = load_robot(str(robot_path))
    robot = read_toml(robot_path, "robot description")
    space = search_space(robot, str(robot_path))
    suite = read_toml(args.suite, "suite file") if args.suite else ts.default_suite(str(robot_path))
    checks = ts.tune_checks(suite, str(robot_path), args.suite or "the default suite")
    out = out or robot_path.with_name(f"{robot_path.stem}.tuned.toml")
    if out.exists() and not args.resume:
        raise UserError(f"{str(out)!r} exists: give another --out, or --resume")
    stem = out.with_suffix("")
    default_storage = f"{stem}.raytune" if args.engine == RAY_TUNE else f"sqlite:///{stem}.study.db"
    options = ts.TuneOptions(trials=args.trials, storage=args.storage or default_storage,
                             study_name=stem.name, folder=Path(f"{stem}.trials"), resume=args.resume,
                             margin_min_m=args.margin / 1000.0,
                             batch=ts.batch_size(args.workers or 1, len(ts.suite_sweep(checks).cases)))
    trial_robot = {**robot, "urdf": str(desc.urdf_path())}  # trial files live in another folder
    quiet = getattr(args, "quiet", False)
    if args.engine == RAY_TUNE:
        return _ray_tune(space, trial_robot, checks, options, args, (robot, robot_path, out), quiet)
    study = ts.open_study(options, space)
    os.environ.setdefault("PYTHONWARNINGS", "ignore::humanoid_walk.errors.LoadWarning")  # workers: once per trial
    engine = make_engine(args.engine, args.workers, args.address, keep_open=True)
    start = time.monotonic()
    try:
        report = _run_with_progress(study, space, trial_robot, checks, engine, options, quiet)
    finally:
        getattr(engine, "close", lambda: None)()
    return _finish(report, space, robot, robot_path, out, (time.monotonic() - start) / 60.0)


def _ray_tune(space, trial_robot, checks, options, args: argparse.Namespace, files: tuple, quiet: bool) -> int:
    """The study on Ray Tune (`experiments.tune_ray`), then the same outputs as the other engines'."""
    from humanoid_walk.experiments import tune_ray
    from humanoid_walk.experiments.engines import default_workers

    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers must be >= 1, got {args.workers}")
    cluster = tune_ray.Cluster(args.workers or default_workers(), args.address or os.environ.get("RAY_ADDRESS") or None)
    os.environ.setdefault("PYTHONWARNINGS", "ignore::humanoid_walk.errors.LoadWarning")  # trials: once each
    start = time.monotonic()
    report = tune_ray.run_study(space, trial_robot, checks, options, cluster, quiet)
    robot, robot_path, out = files
    return _finish(report, space, robot, robot_path, out, (time.monotonic() - start) / 60.0)


def _run_with_progress(study, space, robot, checks, engine, options, quiet: bool):
    from tqdm import tqdm

    from humanoid_walk.experiments.tune_study import finished_trials, import_optuna, run_study

    done = len(finished_trials(study, import_optuna()))
    bar = tqdm(total=options.trials, initial=min(done, options.trials), unit="trial", disable=quiet,
               desc="tune", dynamic_ncols=True)
    best = [float("inf")]

    def on_trial(record) -> None:
        best[0] = min(best[0], record.score.value_mm)
        bar.set_postfix_str(f"last {record.score.value_mm:.1f}, best {best[0]:.1f}")
        bar.update(1)

    try:
        return run_study(study, space, robot, checks, engine, options, on_trial)
    finally:
        bar.close()


def _finish(report, space, robot: dict, robot_path: Path, out: Path, minutes: float) -> int:
    from humanoid_walk.experiments import tune_output as to
    from humanoid_walk.experiments.tune_space import robot_with

    best, before = report.best(), report.baseline()
    if best is None:
        raise UserError("no trial finished: nothing to write")
    values = {**best.values, **space.fixed}
    if out.parent.resolve() != robot_path.parent.resolve():
        from humanoid_walk.robot.description import load_robot

        robot = {**robot, "urdf": str(load_robot(str(robot_path)).urdf_path())}
    here = len(report.trials) - report.earlier
    comments = to.tuned_comments(str(robot_path), space, before.values, values, (before.score, best.score),
                                 (len(report.trials), here, best.number), minutes)
    to.write_robot(out, robot_with(robot, values), comments)
    print(to.summary_table([(t.number, t.score, t.values) for t in report.trials], [p.name for p in space.params]))
    for line in to.metrics_lines("before", before.score) + to.metrics_lines("after ", best.score):
        print(f"  {line}")
    stopped = " (interrupted: the best trial so far)" if report.interrupted else ""
    verdict = "passes the suite" if best.score.passed else "does NOT pass the suite"
    print(f"wrote {out}{stopped}: trial {best.number} {verdict}")
    return 0
