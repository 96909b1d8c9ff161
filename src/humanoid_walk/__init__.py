"""humanoid-walk: headless humanoid walking experiments.

footsteps -> desired ZMP -> pattern generator (the paper's discrete LIPM with pole placement and
advanced PZCSA, preview control, ZPETC, PlaCo's) -> swing feet -> PlaCo whole-body IK ->
MuJoCo -> ZMP measured from the contact forces -> Rerun.

The subpackages, in data-flow order (a module imports from its own subpackage, from an earlier
one and from the shared modules, never from a later one; tests/test_architecture.py checks it):

    robot -> plan -> pattern -> control -> sim -> measure -> output -> run -> experiments -> cli

Shared modules, which import no subpackage: errors, config, geometry, paths, toml_tables,
stage_clock.
"""

__version__ = "0.1.0"
