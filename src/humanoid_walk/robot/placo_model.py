"""The same URDF in PlaCo (pinocchio), with the frames PlaCo's humanoid tools expect.

`placo.HumanoidRobot`, `WalkTasks` and `WalkPatternGenerator` look for frames named `left_foot`,
`right_foot` and `trunk`; they are added in memory as fixed links on the description's sole
frames and trunk link (identity offsets), so `left_foot` *is* the left sole frame. The URDF text
is the one MuJoCo reads (`robots.urdf_text`), with `package://` URIs already resolved.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import sys
import tempfile
import warnings
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot import model_cache
from humanoid_walk.robot.description import AddedFrame, RobotDescription

if TYPE_CHECKING:
    from collections.abc import Iterator
    from types import ModuleType

    import placo

LEFT_FOOT, RIGHT_FOOT, TRUNK = "left_foot", "right_foot", "trunk"


def _import(name: str) -> ModuleType:
    """Import placo / pinocchio without hpp-fcl's "update your 'hppfcl' imports" warning."""
    import importlib

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*hppfcl.*", category=DeprecationWarning)
        return importlib.import_module(name)


def placo_frames(desc: RobotDescription) -> tuple[AddedFrame, ...]:
    return (AddedFrame(LEFT_FOOT, desc.left_sole), AddedFrame(RIGHT_FOOT, desc.right_sole),
            AddedFrame(TRUNK, desc.trunk_link))


_GEOMETRY = re.compile(r"<(visual|collision)\b.*?</\1>", re.S)


def placo_urdf_text(desc: RobotDescription, geometry: bool = False) -> str:
    """The URDF text PlaCo loads: MuJoCo's text plus the PlaCo frames. Without `geometry` the
    <visual>/<collision> elements are dropped (the IK needs none; loading Talos' meshes into
    pinocchio costs 0.65 s, G1's 1.9 s, against 5-10 ms without)."""
    text = robots.urdf_text(desc, extra_frames=placo_frames(desc))
    return text if geometry else _GEOMETRY.sub("", text)


@contextlib.contextmanager
def _quiet_native_output() -> Iterator[None]:
    """Silence the C++ library's prints (collision and frame warnings) on fds 1 and 2;
    they are replayed on stderr if the block raises."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        try:
            yield
        except BaseException:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            sink.seek(0)
            sys.stderr.write(sink.read().decode(errors="replace"))
            raise
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)


def make_placo_robot(desc: RobotDescription, posture: bool = True, geometry: bool = False) -> placo.HumanoidRobot:
    """A fresh `placo.HumanoidRobot` of `desc` (no collision pairs; no meshes unless `geometry`),
    at the nominal posture with the soles on z = 0 and their midpoint at x = y = 0 when `posture`."""
    placo = _import("placo")
    text = placo_urdf_text(desc, geometry=geometry)
    try:
        with _quiet_native_output():
            robot = placo.HumanoidRobot("", placo.Flags.ignore_collisions, text)
    except RuntimeError as exc:
        raise UserError(f"{desc.name}: PlaCo cannot load {desc.urdf!r}: {exc}") from None
    names = set(robot.joint_names())
    bad = sorted(set(desc.posture) - names)
    if bad:
        raise UserError(f"{desc.name}: posture names unknown joint {bad[0]!r}")
    if posture:
        set_nominal_posture(desc, robot)
    return robot


def set_nominal_posture(desc: RobotDescription, robot: placo.RobotWrapper,
                        posture: dict[str, float] | None = None) -> np.ndarray:
    """Set `robot` to the posture (default: the description's; joints not named are 0), upright
    root turned by `root_yaw_rad`, soles' lower point on z = 0 and soles' midpoint at x = y = 0. Returns q (a copy)."""
    posture = desc.posture if posture is None else posture
    q = np.zeros(robot.model.nq)
    q[3:7] = [0.0, 0.0, np.sin(desc.root_yaw_rad / 2), np.cos(desc.root_yaw_rad / 2)]  # xyzw
    robot.state.q = q
    for name, value in posture.items():
        robot.set_joint(name, value)
    robot.update_kinematics()
    soles = np.array([robot.get_T_world_frame(LEFT_FOOT)[:3, 3], robot.get_T_world_frame(RIGHT_FOOT)[:3, 3]])
    q = robot.state.q.copy()
    q[0:2] -= soles[:, :2].mean(axis=0)
    q[2] -= soles[:, 2].min()
    robot.state.q = q
    robot.update_kinematics()
    return q.copy()


def placo_joint_names(desc: RobotDescription, *, cache: bool = True) -> tuple[str, ...]:
    """PlaCo's joint order without building PlaCo: pinocchio's model of the same URDF text
    (PlaCo builds its model with pinocchio's URDF parser and a free flyer).

    The list is kept in `model_cache` under a digest of the URDF text and the installed
    pinocchio's files, so a hit neither imports pinocchio nor parses the URDF."""
    text = placo_urdf_text(desc)
    path = None
    if cache:
        stamp = _pinocchio_stamp()
        if stamp is not None:
            key = model_cache.digest({"schema": 1, "urdf": hashlib.blake2b(text.encode(), digest_size=20).hexdigest(),
                                      "pinocchio": stamp})
            path = model_cache.entry_path(f"{desc.name}-placo-joints", key, ".json")
    cached = model_cache.load_json(path)
    if isinstance(cached, list) and cached and all(isinstance(n, str) for n in cached):
        return tuple(cached)
    pin = _import("pinocchio")
    model = pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
    names = []
    for j in range(2, model.njoints):  # 0: universe, 1: the free flyer
        if model.nqs[j] != 1 or model.nvs[j] != 1:
            raise UserError(f"{desc.name}: joint {model.names[j]!r} is not a 1-DOF revolute/prismatic joint")
        names.append(model.names[j])
    if path is not None:
        model_cache.save_json(names, path)
    return tuple(names)


def _pinocchio_stamp() -> list | None:
    """(path, size, mtime) of the installed pinocchio's `__init__.py` and compiled modules, found
    without importing it (None when it is not installed)."""
    import importlib.util

    try:
        spec = importlib.util.find_spec("pinocchio")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.origin:
        return None
    folder = os.path.dirname(spec.origin)
    try:
        libs = sorted(e.path for e in os.scandir(folder) if e.name.endswith((".so", ".pyd", ".dylib")))
    except OSError:
        return None
    return [model_cache.file_stamp(p) for p in [spec.origin, *libs]]
