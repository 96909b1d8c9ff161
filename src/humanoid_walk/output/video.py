"""Offscreen MuJoCo pictures and videos of a run, from a camera that follows the floating base (in
x and y, and up and down with the terrain under it). The world's geoms, terrain included, are
drawn as MuJoCo draws them.

MuJoCo picks its OpenGL backend from `MUJOCO_GL` when `mujoco` is first imported, so this module
sets `MUJOCO_GL=egl` (if unset) before its own import of mujoco, which helps only when nothing
imported mujoco earlier. To be independent of import order it does not use `mujoco.Renderer`
(whose backend is fixed at that first import): it opens the GL context of the backend named by
`MUJOCO_GL` itself (egl, osmesa or glfw; default egl, which runs on the CPU through Mesa here).
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.output.robot_scene import root_body_id, visual_geom_ids
from humanoid_walk.output.terrain_scene import surface_height_m, terrain_boxes

os.environ.setdefault("MUJOCO_GL", "egl")


@dataclass
class CameraSpec:
    """A camera looking at the floating base from a fixed direction, following it in x and y, and
    in z by the height of the terrain under the base (none on a flat floor).

    distance_m None: twice the robot's size at the first frame. lookat_height_m None: 0.6 x the
    base height at the first frame (above the ground under it then). follow_tau_s: time constant
    of the low-pass filter on the followed point, s.
    """

    azimuth_deg: float = 130.0
    elevation_deg: float = -12.0
    distance_m: float | None = None
    lookat_height_m: float | None = None
    follow_tau_s: float = 0.3


def _gl_context(width: int, height: int):
    backend = os.environ.get("MUJOCO_GL", "egl").strip().lower() or "egl"
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        elif backend == "osmesa":
            from mujoco.osmesa import GLContext
        elif backend in ("glfw", "glx"):
            from mujoco.glfw import GLContext
        else:
            raise UserError(f"MUJOCO_GL={backend!r} cannot render offscreen here: use egl or osmesa")
        return GLContext(width, height)
    except UserError:
        raise
    except Exception as exc:
        raise UserError(f"cannot open an offscreen OpenGL context (MUJOCO_GL={backend}): {exc}") from None


def _render_model(model: mujoco.MjModel, width: int, height: int) -> tuple[mujoco.MjModel, mujoco.MjvOption]:
    """A copy of `model` with a large enough offscreen buffer, and visualisation options that show
    the world's geoms and the robot's visual geoms (its collision geoms, when it has visual-only
    ones, go to an otherwise unused group that is switched off). Sites are not drawn."""
    m = copy.copy(model)
    m.vis.global_.offwidth = max(int(m.vis.global_.offwidth), width)
    m.vis.global_.offheight = max(int(m.vis.global_.offheight), height)
    drawn = np.zeros(m.ngeom, dtype=bool)
    drawn[visual_geom_ids(m)] = True
    drawn |= m.geom_bodyid == 0
    if m.nlight == 0:  # only the headlight: make it brighter than MuJoCo's default
        m.vis.headlight.ambient[:] = 0.35
        m.vis.headlight.diffuse[:] = 0.65
    option = mujoco.MjvOption()
    option.sitegroup[:] = 0
    groups = set(np.unique(m.geom_group[drawn]).tolist())
    for g in range(len(option.geomgroup)):
        option.geomgroup[g] = int(g in groups)
    free = [g for g in range(len(option.geomgroup) - 1, -1, -1) if g not in groups]
    if free:
        m.geom_group[~drawn] = free[0]
    return m, option


class OffscreenRenderer:
    """RGB frames of a model at given qpos, on an offscreen framebuffer."""

    def __init__(self, model: mujoco.MjModel, width: int = 640, height: int = 480,
                 camera: CameraSpec | None = None, shadows: bool = True) -> None:
        if width <= 0 or height <= 0:
            raise UserError(f"image size {width}x{height} must be positive")
        self.model, self._option = _render_model(model, width, height)
        self.width, self.height = width, height
        self.spec = camera or CameraSpec()
        self._gl = _gl_context(width, height)
        self._gl.make_current()
        self._data = mujoco.MjData(self.model)
        self._scene = mujoco.MjvScene(self.model, maxgeom=max(1000, 2 * self.model.ngeom))
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = int(shadows)
        self._ctx = mujoco.MjrContext(self.model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._camera.azimuth = self.spec.azimuth_deg
        self._camera.elevation = self.spec.elevation_deg
        self._camera.distance = self.spec.distance_m or 0.0  # set on the first frame
        self._root = root_body_id(self.model)
        self._terrain = terrain_boxes(self.model)
        self._follow: np.ndarray | None = None
        self._start_m = (0.0, 0.0)  # the look-at height and the ground's under the base at the first frame
        self._pixels = np.empty((height, width, 3), dtype=np.uint8)

    def _robot_size(self) -> float:
        """Largest side of the box around the robot's drawn geoms (bounding spheres), m."""
        robot = (self.model.geom_bodyid > 0) & (self.model.geom_rbound > 0)
        if not robot.any():
            return float(self.model.stat.extent)
        centre, radius = self._data.geom_xpos[robot], self.model.geom_rbound[robot][:, None]
        return float(np.max((centre + radius).max(axis=0) - (centre - radius).min(axis=0)))

    def _followed(self, base: np.ndarray, dt_s: float | None) -> np.ndarray:
        """The camera's look-at point for the base at `base`: its x and y, and the first frame's
        height plus how far the ground under the base rose since; low-pass filtered over `dt_s`
        (None: jump to it)."""
        ground = float(surface_height_m(self._terrain, base[:2])) if self._terrain else 0.0
        if self._camera.distance <= 0:
            self._camera.distance = 2.0 * self._robot_size()
        if self._follow is None:
            height = self.spec.lookat_height_m
            self._follow = np.array([base[0], base[1], 0.6 * base[2] if height is None else height])
            self._start_m = (float(self._follow[2]), ground)
        lookat_z0, ground0 = self._start_m
        target = np.array([base[0], base[1], lookat_z0 + (ground - ground0)])
        if dt_s is None:
            self._follow[:] = target
        else:
            alpha = 1.0 - np.exp(-dt_s / max(self.spec.follow_tau_s, 1e-9))
            self._follow += alpha * (target - self._follow)
        return self._follow

    def frame(self, qpos: np.ndarray, dt_s: float | None = None) -> np.ndarray:
        """(H, W, 3) uint8 image of the model at `qpos`. `dt_s`: time since the previous frame
        (the followed point is low-pass filtered); None jumps to the base."""
        self._data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self._data)
        mujoco.mj_comPos(self.model, self._data)  # subtree CoMs, for lights or cameras that track them
        mujoco.mj_camlight(self.model, self._data)
        self._camera.lookat[:] = self._followed(self._data.xpos[self._root], dt_s)
        self._gl.make_current()
        mujoco.mjv_updateScene(self.model, self._data, self._option, None, self._camera,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        mujoco.mjr_render(self._rect, self._scene, self._ctx)
        mujoco.mjr_readPixels(self._pixels, None, self._rect, self._ctx)
        return np.flipud(self._pixels).copy()

    def close(self) -> None:
        if self._ctx is not None:
            self._gl.make_current()
            self._ctx.free()
            self._ctx = None
            self._gl.free()

    def __enter__(self) -> OffscreenRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def frame_ticks(t_s: np.ndarray, fps: float) -> np.ndarray:
    """Index of the tick shown in each video frame: frames at t0 + k / fps up to the last tick."""
    t_s = np.asarray(t_s, dtype=float)
    if len(t_s) == 0:
        return np.zeros(0, dtype=int)
    n = int(np.floor((t_s[-1] - t_s[0]) * fps + 1e-9)) + 1
    times = t_s[0] + np.arange(n) / fps
    return np.clip(np.searchsorted(t_s, times + 1e-9, side="right") - 1, 0, len(t_s) - 1)


def render_video(path: Path, model: mujoco.MjModel, t_s: np.ndarray, qpos: np.ndarray, *, fps: float = 30.0,
                 width: int = 640, height: int = 480, camera: CameraSpec | None = None,
                 quality: int = 7, shadows: bool = False) -> int:
    """Write an mp4 (H.264, yuv420p) of the run at `fps` in simulated time; returns the frame count.

    t_s: (T,) tick times, s; qpos: (T, nq). Frame k shows the last tick at or before t0 + k / fps.
    width and height must be multiples of 16 (the encoder's macro block). Shadows are off by
    default: on the CPU (llvmpipe) they cost about 4x (Talos 640x480: about 35 ms a frame
    without, 150 ms with). A tick with a non-finite qpos shows the last finite one.
    """
    import imageio.v2 as imageio

    t_s = np.asarray(t_s, dtype=float).reshape(-1)
    qpos = np.asarray(qpos, dtype=float)
    if qpos.shape != (len(t_s), model.nq):
        raise ValueError(f"qpos has shape {qpos.shape}, expected ({len(t_s)}, {model.nq})")
    if fps <= 0:
        raise UserError(f"video fps {fps} must be positive")
    if width % 16 or height % 16:
        raise UserError(f"video size {width}x{height} must be a multiple of 16 in both directions")
    ticks = frame_ticks(t_s, fps)
    if len(ticks) == 0:
        raise ValueError("no ticks to render")
    writer = imageio.get_writer(str(path), format="FFMPEG", mode="I", fps=fps, codec="libx264",
                                quality=quality, pixelformat="yuv420p", macro_block_size=16)
    try:
        with OffscreenRenderer(model, width, height, camera, shadows=shadows) as renderer:
            good = np.asarray(model.qpos0, dtype=float)
            for k, tick in enumerate(ticks):
                if np.isfinite(qpos[tick]).all():
                    good = qpos[tick]
                writer.append_data(renderer.frame(good, None if k == 0 else 1.0 / fps))
    finally:
        writer.close()
    return len(ticks)


def render_frame(model: mujoco.MjModel, qpos: np.ndarray, path_png: Path | None = None, *, width: int = 960,
                 height: int = 720, camera: CameraSpec | None = None, shadows: bool = True) -> np.ndarray:
    """One picture of the model at `qpos`, looking at the floating base; saved as PNG if a path is given."""
    with OffscreenRenderer(model, width, height, camera, shadows=shadows) as renderer:
        image = renderer.frame(np.asarray(qpos, dtype=float))
    if path_png is not None:
        import imageio.v2 as imageio

        imageio.imwrite(str(path_png), image)
    return image
