"""Writers of a run's outputs: the Rerun recording (in a child process or in-process), the video, the
robot's scene geometry, and atomic file writing (a file or a folder appears whole or not at all).

May import every stage before it; it comes before `run` so that the run folder can use it: the
recording's input (`RunLog`) is defined here, and `run` fills it.
"""
