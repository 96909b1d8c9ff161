"""`write_recording` in a child process, so that `import rerun`, the conversion of the robot's
geometry and the writing overlap the parent's simulation.
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Self

from humanoid_walk.output.lazy_modules import mujoco
from humanoid_walk.output.recording import finish_recording
from humanoid_walk.output.recording_input import recorded_body_poses
from humanoid_walk.output.recording_stream import start_recording
from humanoid_walk.output.robot_scene import RobotScene, robot_scene
from humanoid_walk.output.run_log import RunLog


def _child_main() -> None:
    """RecordingProcess's child: import rerun at once; then a "start" job (spawn a viewer if asked,
    convert the robot's geometry while the parent simulates) and a "finish" job (write the run:
    layout, first frame, meshes, the rest), from stdin."""
    import pickle

    result_out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)  # anything printed goes to stderr, not into the result pipe
    import rerun.blueprint  # noqa: F401  (the slow import, overlapping the parent's simulation)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            try:
                _, (path, scene, kwargs) = pickle.load(sys.stdin.buffer)
            except EOFError:  # closed without a job
                return
            pending = start_recording(path, scene, **kwargs)
            try:
                _, (log, poses) = pickle.load(sys.stdin.buffer)
            except EOFError:  # started but never finished: nothing was written
                pending.rec.disconnect()
                return
            finish_recording(pending, log, poses)
            result = ("ok", [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)])
        except Exception as exc:  # noqa: BLE001 (any failure is reported to the parent)
            result = ("error", f"{type(exc).__name__}: {exc}")
    pickle.dump(result, result_out)
    result_out.close()


class RecordingProcess:
    """`write_recording` in a child process, so that `import rerun` (about 0.3 s), the robot's
    geometry and the writing overlap the parent's work:

        rec = RecordingProcess()            # child starts, imports rerun
        rec.start(path, model)              # child converts the meshes (the file waits for the run)
        ...simulate...
        rec.finish(log)                     # the run's log (body poses computed here)
        ...write parquet, metrics...
        rec.wait()                          # file complete; a failure raises RuntimeError

    `submit(path, model, log)` is start + finish at once. The child is a fresh interpreter
    (`python -c`, not multiprocessing: no re-import of the caller's main module); the parent
    pickles the drawn geometry and the log, not the MjModel. `close()` (or leaving a `with` block)
    stops it.
    """

    def __init__(self) -> None:
        src = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([src] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
        self._proc = subprocess.Popen(
            [sys.executable, "-c", "from humanoid_walk.output.recording_process import _child_main; _child_main()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)
        self._submitted = False
        self._model: mujoco.MjModel | None = None
        self._scene: RobotScene | None = None

    def start(self, path: Path | None, model: mujoco.MjModel, *, spawn: bool = False, connect: str | None = None,
              application_id: str = "humanoid-walk", recording_id: str | None = None) -> None:
        """Prepare the recording in the child (a spawned viewer, the robot's geometry) while the
        run goes on; `finish(log)` sends the run, and the file is written then."""
        if self._model is not None:
            raise RuntimeError("RecordingProcess takes one recording")
        self._model = model
        self._scene = robot_scene(model)
        kwargs = {"spawn": spawn, "connect": connect, "application_id": application_id,
                  "recording_id": recording_id}
        target = None if path is None else Path(path).resolve()
        self._send(("start", (target, self._scene, kwargs)))

    def finish(self, log: RunLog) -> None:
        """Send the run's log to the child started with `start`; `wait()` for the file."""
        if self._model is None or self._submitted:
            raise RuntimeError("finish() needs one start() before it")
        poses = recorded_body_poses(self._model, log, self._scene)
        self._submitted = True
        light = dataclasses.replace(log, body_pos_m=None, body_quat_wxyz=None)  # the poses go as `poses`
        self._send(("finish", (light, poses)))
        self._close_stdin()

    def submit(self, path: Path | None, model: mujoco.MjModel, log: RunLog, *, spawn: bool = False,
               connect: str | None = None, application_id: str = "humanoid-walk",
               recording_id: str | None = None) -> None:
        """`start` and `finish` at once."""
        self.start(path, model, spawn=spawn, connect=connect, application_id=application_id,
                   recording_id=recording_id)
        self.finish(log)

    def _send(self, job) -> None:
        import pickle

        try:
            pickle.dump(job, self._proc.stdin, protocol=pickle.HIGHEST_PROTOCOL)
            self._proc.stdin.flush()
        except BrokenPipeError:
            pass  # the child died: wait() reports it

    def _close_stdin(self) -> None:
        if self._proc.stdin is not None:
            try:
                self._proc.stdin.close()
            except BrokenPipeError:
                pass
            self._proc.stdin = None  # so that communicate() does not flush it

    def wait(self, timeout_s: float | None = None) -> None:
        """Wait until the file is complete (the child then exits by itself); re-emit the child's
        RuntimeWarnings; RuntimeError if it failed."""
        import pickle
        import select

        if not self._submitted:
            raise RuntimeError("nothing submitted")
        ready, _, _ = select.select([self._proc.stdout], [], [], timeout_s)
        if not ready:
            self._proc.kill()
            self.close()
            raise RuntimeError(f"the recording was not written within {timeout_s} s")
        try:
            status, payload = pickle.load(self._proc.stdout)
        except Exception:  # noqa: BLE001 (a dead child leaves a truncated or empty pipe)
            status, payload = "error", f"the recording process died (exit code {self._proc.wait()})"
        if status == "error":
            raise RuntimeError(f"writing the recording failed: {payload}")
        for message in payload:
            warnings.warn(message, RuntimeWarning, stacklevel=2)

    def close(self) -> None:
        """Reap the child: it exits by itself after its job or, with none, once stdin closes;
        one still busy after 5 s is killed."""
        if self._proc.poll() is None:
            self._close_stdin()
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
        if self._proc.stdout is not None and not self._proc.stdout.closed:
            self._proc.stdout.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
