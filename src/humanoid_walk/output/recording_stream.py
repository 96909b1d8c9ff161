"""Where a recording goes: the file, a viewer spawned here, a running viewer to stream to (gRPC).
A recording is started before the run ends (`start_recording`: the viewer takes a while to start,
the robot's geometry is converted meanwhile) and gets its sinks once the layout is known; a
viewer that cannot be reached costs a warning, never the file."""

from __future__ import annotations

import os
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.robot_entities import geom_archetypes
from humanoid_walk.output.robot_scene import RobotScene

SPAWN_PORT = 9876


def has_display() -> bool:
    """Whether a native viewer window can open here (always true outside Linux)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or os.environ.get("WAYLAND_SOCKET"))


def viewer_url(address: str) -> str:
    """A gRPC URL for `--connect ADDR`: `host:port` becomes `rerun+http://host:port/proxy`;
    full `rerun://`, `rerun+http://` or `rerun+https://` URLs are kept; empty means the local default."""
    address = address.strip()
    if not address:
        return "rerun+http://127.0.0.1:9876/proxy"
    if address.startswith(("rerun://", "rerun+http://", "rerun+https://")):
        return address
    return f"rerun+http://{address}/proxy"


@dataclass
class PendingRecording:
    """A recording between `start_recording` and `finish_recording`: the stream (no sink yet: the
    layout needs the run), the file to write (None: stream only), the viewers to stream to and the
    robot's archetypes, ready to log."""

    rec: rr.RecordingStream
    path: Path | None
    urls: list[str]
    scene: RobotScene
    geoms: list[tuple[str, object]]

    def sinks(self) -> list:
        """The file sink (if any) and one gRPC sink per viewer."""
        return ([rr.FileSink(str(self.path))] if self.path is not None else []) + [rr.GrpcSink(u) for u in self.urls]


def _spawned_viewer(rec: rr.RecordingStream, path: Path | None) -> list[str]:
    """Spawn a local viewer (not connected yet) and return its URL; none without a display or when
    it cannot start (a RuntimeWarning: the file is still written)."""
    if not has_display():
        warnings.warn("no display (DISPLAY / WAYLAND_DISPLAY unset): not spawning a Rerun viewer; "
                      + (f"open the file later with `humanoid-walk view {path}`" if path else "nothing is written"),
                      RuntimeWarning, stacklevel=4)
        return []
    try:
        rec.spawn(port=SPAWN_PORT, connect=False)
    except Exception as exc:  # noqa: BLE001 (no viewer executable, ...: the file is still written)
        warnings.warn(f"could not spawn a Rerun viewer: {exc}", RuntimeWarning, stacklevel=4)
        return []
    return [viewer_url(f"127.0.0.1:{SPAWN_PORT}")]


def start_recording(path: Path | None, scene: RobotScene, *, spawn: bool, connect: str | None,
                    application_id: str, recording_id: str | None) -> PendingRecording:
    """What can be done before the run ends: a viewer spawned (it takes a while to start), the
    robot's geometry converted for Rerun. `connect`: an address (see `viewer_url`) to stream to."""
    rec = rr.RecordingStream(application_id, recording_id=recording_id)
    urls = _spawned_viewer(rec, path) if spawn else []
    if connect is not None and viewer_url(connect) not in urls:
        urls.append(viewer_url(connect))
    return PendingRecording(rec, path, urls, scene, geom_archetypes(scene))


def flush(rec: rr.RecordingStream, urls: list[str]) -> str | None:
    """Flush every sink; a live viewer that cannot be reached times out after 10 s (the file sink
    is written all the same). Returns why the flush failed, None when it did not."""
    try:
        rec.flush(timeout_sec=10.0 if urls else 1e38)
    except RuntimeError as exc:
        return str(exc)
    return None
