"""Rerun recording (.rrd) of a finished run, sent in columns (one `send_columns` call per entity).

The walking loop buffers a `RunLog`; `write_recording` writes it at the end, or a `RecordingProcess`
started with the run prepares the robot's geometry while the run goes on (`start_recording`) and
writes everything at the end (`finish_recording`). The file is ordered for its first frame: the
layout (blueprint), the body poses at the first tick, the meshes, ground and footsteps, then the
rest of the run, so that a viewer loading it never shows a mesh at the origin. Layout:

- `world/robot/<body>`: a Transform3D per tick (the world pose of the body); its visual geoms are
  static children `world/robot/<body>/<geom>` (named after the geom, its mesh or its shape) in the
  body frame (Mesh3D, Boxes3D, Ellipsoids3D, Capsules3D, Cylinders3D).
- `world/ground`, `world/terrain/{solids,edges,map,map/outlines}` (static, only with terrain: see
  `terrain_marks`), `world/footsteps/{left,right}` (static), `world/support_polygon` (outline) and
  `world/support_polygon/fill`, `world/zmp/{desired,reference,measured}/{point,trail}`,
  `world/com/{simulated,reference}/{point,ground}`, `world/com/simulated/plumb`,
  `world/forces/{left,right}`.
- Footstep adaptation: `world/footsteps/adapted` (the steps it moved, static) and
  `world/footsteps/original` (where the plan had them before); per tick of a capture-point check
  `world/capture/region` (the support sole checked against), `world/capture/checked` (the checked
  point) and `world/capture/dcm` (the measured DCM).
- `plots/<plot>/{plan,sim}/<line>`: Scalars on the `sim_time` timeline (a duration, seconds), styled
  once with SeriesLines (see `plot_series`); `plots/<plot>/axis/zero` zero lines; events as
  SeriesPoints in `plots/forces/events/<kind>` and a TextLog at `events`.
- Metadata as recording properties (`__properties/metadata`, `__properties/framing`) and a static
  TextDocument at `metadata`; the default blueprint (see `blueprint`) is stored in the file.

This module puts the parts in that order; each part has its own module: `robot_entities` (the
robot), `ground_marks` (floor, support polygon, ZMP, CoM, forces), `terrain_marks`, `footstep_marks`,
`capture_marks`, `recorded_plots`, `recorded_events`, `recorded_metadata`, `recording_stream`
(file and viewers), `recording_input` (the log checked, the body poses).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from humanoid_walk.output.blueprint import RunViews, default_blueprint, framing_property
from humanoid_walk.output.capture_marks import log_capture
from humanoid_walk.output.footstep_marks import log_footsteps, stepping_marks
from humanoid_walk.output.ground_marks import log_com, log_forces, log_ground, log_support_polygons, log_zmp
from humanoid_walk.output.lazy_modules import mujoco, rr
from humanoid_walk.output.plot_series import PlotLine, plot_lines
from humanoid_walk.output.recorded_events import log_events, log_text_columns
from humanoid_walk.output.recorded_metadata import log_metadata
from humanoid_walk.output.recorded_plots import log_plots, plot_layout
from humanoid_walk.output.recording_input import BodyPoses, recorded_body_poses
from humanoid_walk.output.recording_stream import PendingRecording, flush, start_recording
from humanoid_walk.output.robot_entities import log_robot_transforms, run_framing
from humanoid_walk.output.robot_scene import robot_scene
from humanoid_walk.output.run_log import RunLog
from humanoid_walk.output.terrain_marks import log_terrain


def _log_first_frame(pending: PendingRecording, log: RunLog, poses: BodyPoses, views: RunViews) -> None:
    """What a loading viewer shows first: the body poses at the first tick before the meshes,
    then the static scene (ground, footsteps), the metadata and the framing."""
    rec, scene = pending.rec, pending.scene
    t_s = np.asarray(log.t_s, dtype=float).reshape(-1)
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    t_pose = t_s[poses.rows]
    log_robot_transforms(rec, scene, t_pose[:1], poses.pos_m[:1], poses.quat_wxyz[:1])
    for entity, archetype in pending.geoms:
        rec.log(entity, archetype, static=True)
    if len(t_s):
        root = scene.root_index
        base_xy = poses.pos_m[:, root, :2] if root is not None else np.zeros((0, 2))
        log_ground(rec, base_xy, [*log.footsteps, *log.original_footsteps])
    log_terrain(rec, scene.terrain)
    log_footsteps(rec, log.footsteps, log.original_footsteps)
    log_metadata(rec, log.metadata)
    rec.send_property("framing", framing_property(views.framing))


def _log_run(pending: PendingRecording, log: RunLog, poses: BodyPoses, lines: list[PlotLine]) -> None:
    """The rest of the run: the body poses after the first tick, the ground markings (on the
    terrain's surface), the plots, the text columns and the events."""
    rec, terrain = pending.rec, pending.scene.terrain
    t_s = np.asarray(log.t_s, dtype=float).reshape(-1)
    t_pose = t_s[poses.rows]
    log_robot_transforms(rec, pending.scene, t_pose[1:], poses.pos_m[1:], poses.quat_wxyz[1:])
    if len(t_s):
        if log.support_polygons:
            log_support_polygons(rec, t_s, log.support_polygons, terrain)
        log_zmp(rec, t_s, log.series, terrain)
        log_com(rec, t_s, log.series, terrain)
        log_forces(rec, t_s, log.series, terrain)
        log_capture(rec, t_s, log.series, log.capture_regions_xy_m, terrain)
        log_plots(rec, t_s, lines)
        log_text_columns(rec, t_s, log.series)
    log_events(rec, log.events)


def finish_recording(pending: PendingRecording, log: RunLog, poses: BodyPoses) -> None:
    """Everything of the run, in the order a loading viewer needs it (layout, first frame, static
    scene, then the run), then flush. `poses`: the bodies' poses at the ticks with a finite qpos."""
    sinks = pending.sinks()
    if not sinks:
        pending.rec.disconnect()
        return
    lines = plot_lines(log.series, log.foot_offset_xy_m)
    plots, ranges = plot_layout(lines, log.events)
    views = RunViews("", "", run_framing(pending.scene, poses.pos_m), stepping_marks(log), bool(pending.scene.terrain))
    try:
        pending.rec.set_sinks(*sinks, default_blueprint=default_blueprint([views], plots=plots, y_ranges=ranges))
        _log_first_frame(pending, log, poses, views)
        failed = flush(pending.rec, pending.urls)  # keeps the first frame at the start of the file
        _log_run(pending, log, poses, lines)
        failed = flush(pending.rec, pending.urls) or failed
        if failed:
            warnings.warn(f"live Rerun stream failed ({', '.join(pending.urls)}): {failed}; the file is complete",
                          RuntimeWarning, stacklevel=3)
    finally:
        pending.rec.disconnect()


def write_recording(path: Path | None, model: mujoco.MjModel, log: RunLog, *, spawn: bool = False,
                    connect: str | None = None, application_id: str = "humanoid-walk",
                    recording_id: str | None = None) -> None:
    """Write `log` as a Rerun recording at `path` (default blueprint included).

    With `spawn` a local viewer is started and the same data streamed to it; with `connect` (an
    address, see `recording_stream.viewer_url`) the data is also streamed to a running viewer;
    `path` None streams only. The file is always complete; a viewer that cannot be reached gives
    a RuntimeWarning, not an error.
    `recording_id` None gives a fresh random id (two runs never merge in a viewer).
    See `RecordingProcess` for the same work in a child process.
    """
    scene = robot_scene(model)
    poses = recorded_body_poses(model, log, scene)
    pending = start_recording(None if path is None else Path(path), scene, spawn=spawn, connect=connect,
                              application_id=application_id, recording_id=recording_id)
    finish_recording(pending, log, poses)
