"""One robot, built once per run: its description, the MuJoCo model, the PlaCo factory and the
PlaCo <-> MuJoCo joint map.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import RunConfig
from humanoid_walk.robot import frame_checks, placo_model
from humanoid_walk.robot import mujoco_model as mjmodel
from humanoid_walk.robot.description import RobotDescription, load_robot
from humanoid_walk.robot.joint_map import QMap
from humanoid_walk.robot.mj_options import MjOptions
from humanoid_walk.robot.mj_robot_model import MjRobotModel
from humanoid_walk.world.world import FLAT_FLOOR, World

if TYPE_CHECKING:
    import placo


@dataclass
class Robot:
    """Everything the pipeline needs about one robot (built once per run)."""

    desc: RobotDescription
    mj: MjRobotModel
    qmap: QMap
    nominal_q_placo: np.ndarray = field(repr=False)
    """PlaCo q of the nominal standing configuration (soles on z = 0, midpoint at the origin)."""

    def make_placo(self) -> placo.HumanoidRobot:
        """A fresh `placo.HumanoidRobot` at the nominal configuration (about 5-80 ms)."""
        return placo_model.make_placo_robot(self.desc)



def build_robot(desc: RobotDescription | str, cfg: RunConfig | None = None,
                options: MjOptions | None = None, world: World = FLAT_FLOOR) -> Robot:
    """Build the MuJoCo model of the robot in `world` (cfg.sim.timestep_s,
    cfg.model_error.mass_scale), check its frames in the nominal posture (`frame_checks`:
    UserError naming the key to fix) and the q mapping.

    PlaCo itself is built on demand (`Robot.make_placo()`); the mapping uses pinocchio's joint
    order of the same URDF text, which is PlaCo's.
    """
    if isinstance(desc, str):
        desc = load_robot(desc)
    cfg = cfg or RunConfig(robot=desc.name)
    opts = options or MjOptions(timestep_s=cfg.sim.timestep_s)
    mj = mjmodel.build_mj_model(desc, opts, mass_scale=cfg.model_error.mass_scale, world=world)
    frame_checks.check_frames(mj)
    qm = QMap.from_names(placo_model.placo_joint_names(desc), mj.joint_names)
    return Robot(desc=desc, mj=mj, qmap=qm, nominal_q_placo=qm.qpos_to_placo(mj.nominal_qpos))
