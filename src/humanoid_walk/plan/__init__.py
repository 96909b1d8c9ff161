"""Footstep plans and what follows from them without the robot's dynamics: footsteps and their
timeline, generators (straight, lateral, turn, curve), limit checks, TOML plans, replanning, the
desired ZMP, swing-foot trajectories and the built-in scenarios.

May import `world` and `robot` (foot geometry, step limits).
"""
