"""humanoid-walk: headless humanoid walking experiments.

Pipeline (one module per stage, no stage imports a later one):
footsteps -> zmp_plan (desired ZMP) -> pattern (LIPM CoM/ZMP, the paper) -> swing ->
kinematics (PlaCo IK) -> sim (MuJoCo) -> measure (ZMP from contacts) -> record (Rerun).
"""

__version__ = "0.1.0"
