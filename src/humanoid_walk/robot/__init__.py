"""Robots: descriptions (TOML), the files of example-robot-data, the URDF reader (`urdf_model`) and
what walks it (forward kinematics, mass checks, body size, the `robots init` draft), the MuJoCo
model builder (the robot's spec, its servos, sensors, inertia fixes and meshes, placed in its
world) and its cache, the PlaCo model, the PlaCo <-> MuJoCo joint map, and `Robot`, which bundles
them for a run.

Right after `world` in the pipeline's order: a robot's description (foot, step limits, posture)
is an input of every later stage. Imports `world` (the MuJoCo scene the robot is placed in) and
the shared modules.
"""
