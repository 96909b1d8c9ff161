"""Writers of a run's outputs: the Rerun recording (in a child process or in-process; `recording`
orders its parts, each written by a module of its own), the video, the robot's scene geometry,
and atomic file writing (a file or a folder appears whole or not at all).

May import every stage before it; it comes before `runner` so that the run folder can use it: the
recording's input (`RunLog`) is defined here, and `runner` fills it.
"""
