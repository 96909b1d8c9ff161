"""Robots: descriptions (TOML), the files of example-robot-data, the MuJoCo model builder and its
cache, the PlaCo model, the PlaCo <-> MuJoCo joint map, and `Robot`, which bundles them for a run.

First in the pipeline's order: a robot's description (foot, step limits, posture) is an input of
every later stage. Imports only the shared modules (errors, validators, config, geometry, paths,
toml_tables).
"""
