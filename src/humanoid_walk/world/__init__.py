"""The world the robot stands in: a floor (its height and contact parameters), the terrain on it
(stairs, slopes, boxes: `terrain`, read from a scenario file by `terrain_file`) and the scene's
lights and cameras. Described without any robot, built into the MuJoCo scene beside the robot
(`mujoco_world`), and asked for the surface under a point (footstep poses, the fall check).

May import only the shared modules.
"""
