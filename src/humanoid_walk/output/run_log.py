"""What a run leaves for its outputs: the per-tick series, the MuJoCo qpos and body poses, the
footsteps, support polygons, events and metadata that the recording and the video show.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from humanoid_walk.frames import ContactPose


@dataclass
class FootstepMark:
    """A planned footstep: the pose of its sole centre (position, yaw, height and tilt), the sole
    size (m), the landing time (s)."""

    side: str  # 'left' | 'right'
    pose: ContactPose
    length_m: float
    width_m: float
    t_land_s: float
    replanned: bool = False


@dataclass
class RunLog:
    """Everything a run buffers for the recording; T control ticks.

    t_s: (T,) simulated time of each tick, s. qpos: (T, nq) MuJoCo qpos per tick.
    series: timeseries columns (names as in timeseries.parquet), each (T,); any may be missing.
    support_polygons: per tick an (M_i, 2) array of ground-plane vertices, m (M_i may be 0).
    events: (t_s, kind, text) with kind in liftoff, touchdown, replan, adapt, push, fall, failure.
    """

    t_s: np.ndarray
    qpos: np.ndarray
    series: dict[str, np.ndarray] = field(default_factory=dict)
    footsteps: list[FootstepMark] = field(default_factory=list)
    support_polygons: list[np.ndarray] = field(default_factory=list)
    events: list[tuple[float, str, str]] = field(default_factory=list)
    metadata: dict[str, object] = field(default_factory=dict)
    body_pos_m: np.ndarray | None = None
    """Optional (T, nbody, 3) world position of every MuJoCo body per tick (data.xpos), m: when
    given, the recording uses it instead of recomputing the kinematics from qpos."""
    body_quat_wxyz: np.ndarray | None = None
    """Optional (T, nbody, 4) world orientation of every body per tick (data.xquat)."""
    foot_offset_xy_m: tuple[float, float] = (0.0, 0.0)
    """Centre of the sole rectangle in the sole frame (x forward, y left), m: the recording plots
    the ZMP from the support foot's centre, which the `*_sole_*` columns locate through it."""
    original_footsteps: list[FootstepMark] = field(default_factory=list)
    """The plan's footsteps before any footstep adaptation (empty when no step was adapted)."""
    capture_regions_xy_m: np.ndarray | None = None
    """Optional (T, 4, 2) corners of the support sole the footstep adaptation checked the capture
    point against at each tick (NaN where no check ran; the `cp_check_*` columns hold the checked
    point, `dcm_*` the measured DCM)."""
