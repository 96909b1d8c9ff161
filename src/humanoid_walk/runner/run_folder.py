"""Run one configuration and write its folder (timeseries.parquet, metrics.json, config.toml,
recording.rrd, video.mp4): the folder appears whole or not at all.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from humanoid_walk.config import RunConfig
from humanoid_walk.errors import UserError
from humanoid_walk.output.files import atomic_dir, write_json, write_parquet
from humanoid_walk.robot.description import RobotDescription, load_robot
from humanoid_walk.runner.one_run import run_scenario, simulated_duration_s
from humanoid_walk.toml_tables import read_toml

if TYPE_CHECKING:
    pass


ROBOT_COPY = "robot.toml"
"""The run folder's copy of a robot description given as a file (its `config.toml` names it)."""


def _config_with_robot_copy(cfg: RunConfig, desc: RobotDescription, folder: Path) -> RunConfig:
    """The configuration to save: a robot given as a TOML file is copied into the run folder (its
    `urdf` made absolute, so the copy loads from anywhere) and named relative to `config.toml`, so
    `--config` repeats the run even after the original file changes. Built-in robots stay names.
    The stabilizer gains the run left to the robot are written as the robot gave them."""
    cfg = cfg.for_robot(desc.stabilizer)  # the gains the run used, the robot's among them
    if Path(cfg.robot).suffix != ".toml":
        return cfg
    import tomli_w

    data = read_toml(cfg.robot, "robot description")
    data["urdf"] = str(desc.urdf_path())
    (folder / ROBOT_COPY).write_text(f"# copy of {desc.source} as this run used it\n" + tomli_w.dumps(data))
    return dataclasses.replace(cfg, robot=ROBOT_COPY)


class _Progress:
    """A progress bar over simulated time; silent when not on a terminal or when quiet."""

    def __init__(self, total_s: float, label: str, quiet: bool) -> None:
        self.bar = None
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=round(total_s, 2), desc=label, unit="s", leave=False,
                            bar_format="{desc} {bar} {n:.1f}/{total:.1f} s sim [{elapsed}<{remaining}]")

    def __call__(self, t_s: float) -> None:
        if self.bar is not None:
            self.bar.n = round(min(t_s, self.bar.total), 2)
            self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def execute(cfg: RunConfig, out: Path, *, spawn: bool = False, connect: str | None = None,
            quiet: bool = True) -> dict:
    """Run `cfg` and write its folder at `out`; returns the metrics (a fall is not an exception)."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot

    t_start = time.perf_counter()
    desc = load_robot(cfg.robot)
    scenario = load_scenario(cfg.scenario, desc, cfg.sim.control_dt_s)  # checks the plan first
    if out.exists() and not out.is_dir():
        raise UserError(f"output {str(out)!r} exists and is not a folder")
    recorder = None
    if cfg.output.rrd:
        from humanoid_walk.output.recording_process import RecordingProcess

        recorder = RecordingProcess()  # imports rerun in a child while we simulate
    try:
        with atomic_dir(out) as tmp:
            robot = build_robot(desc, cfg, world=scenario.world)
            if recorder is not None:  # the child logs the robot's meshes while we simulate
                recorder.start(tmp / "recording.rrd", robot.mj.model, spawn=spawn, connect=connect)
            progress = _Progress(simulated_duration_s(cfg, scenario), f"{desc.name} {scenario.name}", quiet)
            result = run_scenario(robot, cfg, scenario, progress)
            progress.close()
            model = result.mj_model
            t0 = time.perf_counter()
            if recorder is not None:
                recorder.finish(result.log)
            write_parquet(tmp / "timeseries.parquet", result.columns)
            (tmp / "config.toml").write_text(_config_with_robot_copy(cfg, desc, tmp).to_toml())
            metrics = dict(result.metrics)
            if recorder is not None:
                recorder.wait()
                metrics["record_wall_time_s"] = time.perf_counter() - t0
                metrics["record_overhead_fraction"] = metrics["record_wall_time_s"] / metrics["wall_time_s"]
            elif spawn or connect is not None:
                from humanoid_walk.output.recording import write_recording

                write_recording(None, model, result.log, spawn=spawn, connect=connect)
            if cfg.output.video:
                from humanoid_walk.output.video import render_video

                t0 = time.perf_counter()
                render_video(tmp / "video.mp4", model, result.log.t_s, result.log.qpos)
                metrics["video_wall_time_s"] = time.perf_counter() - t0
            metrics["execute_wall_time_s"] = time.perf_counter() - t_start  # model, run, outputs (not the interpreter)
            write_json(tmp / "metrics.json", metrics)
    finally:
        if recorder is not None:
            recorder.close()
    return metrics
