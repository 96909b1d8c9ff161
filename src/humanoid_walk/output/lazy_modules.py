"""Modules imported on first use: `import rerun` costs about 0.3 s, which a run that only builds a
`RunLog` (e.g. with --no-rrd) should not pay, and the recording child needs no `mujoco` (about
0.14 s of import). Type checkers see the real modules.
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import mujoco
    import rerun as rr
    import rerun.blueprint as rrb
else:

    class LazyModule:
        """Imports a module on first attribute access: `import rerun` costs about 0.3 s, which a
        run that only builds a RunLog (e.g. with --no-rrd) should not pay."""

        def __init__(self, name: str) -> None:
            self._name = name
            self._module: ModuleType | None = None

        def __getattr__(self, attr: str):
            if self._module is None:
                self._module = importlib.import_module(self._name)
            return getattr(self._module, attr)

    rr = LazyModule("rerun")
    rrb = LazyModule("rerun.blueprint")
    mujoco = LazyModule("mujoco")  # the recording child needs none of it (~0.14 s of import)
