"""The MuJoCo simulation under joint position servos, advanced per control tick, and its per-tick
trace.

May import `robot`, `plan`, `pattern` and `control`.
"""
