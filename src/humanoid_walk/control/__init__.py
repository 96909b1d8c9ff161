"""From the plan and the pattern to whole-body commands: the per-tick references (CoM, feet), the
whole-body IK and torque feedforward, the stabilizer, the foot anchor and the dynamics filter.

May import `world`, `robot`, `plan` and `pattern`.
"""
