"""The machine a benchmark runs on: one CPU for the process (`pin_one_core`), and the line of the
report that says which CPU, OS and library versions the timings were taken with, and how loaded
the machine was (it may be shared).
"""

from __future__ import annotations

import contextlib
import os
import platform
from pathlib import Path

import numpy as np


def pin_one_core() -> int | None:
    """Restrict this process (and the children it starts) to one CPU; returns it (None if the
    platform cannot)."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"  # for child processes (this one's BLAS pool is already up)
    return cpu


def machine() -> str:
    """CPU, OS and the versions of the libraries the timings depend on."""
    from importlib.metadata import PackageNotFoundError, version

    import mujoco
    import scipy

    cpu = platform.processor() or platform.machine()
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    try:
        placo_v = version("placo")
    except PackageNotFoundError:
        placo_v = "?"
    return (f"{cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"mujoco {mujoco.__version__}, placo {placo_v}")


def load_average() -> str:
    """The 1, 5 and 15 minute load averages ("?" where the platform has none)."""
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"
