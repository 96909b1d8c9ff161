"""One run: the walking loop and its stages, standing, the time-series columns and the metrics, the
run result, writing a run folder, and the Python API (`python_api`).

May import every stage before it.

`humanoid_walk.run` is this subpackage and, called, the API's `run` (`hw.run(robot="g1")`): the
name cannot be both a package attribute and a subpackage (importing the subpackage rebinds the
attribute), so the subpackage itself is callable.
"""

import sys
import types


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        from humanoid_walk.run.python_api import run

        return run(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
