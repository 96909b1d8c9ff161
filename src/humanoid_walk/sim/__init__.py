"""The MuJoCo simulation under joint position servos, advanced per control tick, and its per-tick
trace.

May import `world` (the ground height of the fall check), `robot`, `plan`, `pattern` and
`control`.
"""
