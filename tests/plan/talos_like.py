"""A Talos-like foot and walking parameters, written out so that the plan tests need no robot file."""

from humanoid_walk.robot.description import FootGeometry, WalkParams

FOOT = FootGeometry(length_m=0.205, width_m=0.122)
WALK = WalkParams(com_height_m=0.87, foot_spacing_m=0.17, step_height_m=0.05,
                  single_support_s=0.7, double_support_s=0.1, step_length_max_m=0.3,
                  step_width_min_m=0.12, step_width_max_m=0.4, step_yaw_max_rad=0.5)
DT = 0.005
