"""The world the robot stands in: today a flat floor (its height and contact parameters) with the
scene's lights and cameras; terrain is the next kind of element. Described without any robot,
built into the MuJoCo scene beside the robot (`mujoco_world`), and asked for the ground height
under a point (the fall check).

May import only the shared modules.
"""
