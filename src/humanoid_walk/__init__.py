"""humanoid-walk: headless humanoid walking experiments.

footsteps -> desired ZMP -> pattern generator (the paper's discrete LIPM with pole placement and
advanced PZCSA, preview control, ZPETC, PlaCo's) -> swing feet -> PlaCo whole-body IK ->
MuJoCo -> ZMP measured from the contact forces -> Rerun.

The subpackages, in data-flow order (a module imports from its own subpackage, from an earlier
one and from the shared modules, never from a later one; tests/test_architecture.py checks it):

    world -> robot -> plan -> pattern -> control -> sim -> measure -> output -> runner -> experiments -> cli

The Python API, `import humanoid_walk as hw`: `hw.run(robot="talos", scenario="forward",
**{"pattern.method": "preview"})` -> a `Run` (`.metrics`, `.timeseries`, `.fell`, `.save(dir)`),
`hw.load_run(dir)`, `hw.RunConfig`, `hw.UserError`; imported on first use, so that
`import humanoid_walk` stays light.

Shared modules, which import no subpackage: errors, validators, config, events, frames, geometry,
paths, toml_tables, stage_clock.
"""

__version__ = "0.1.0"

_API = {"run": "humanoid_walk.runner.python_api", "load_run": "humanoid_walk.runner.python_api",
        "Run": "humanoid_walk.runner.python_api", "RunConfig": "humanoid_walk.config",
        "UserError": "humanoid_walk.errors"}


def __getattr__(name: str):
    if name not in _API:
        raise AttributeError(f"module 'humanoid_walk' has no attribute {name!r}")
    import importlib

    module = importlib.import_module(_API[name])
    return getattr(module, name)
