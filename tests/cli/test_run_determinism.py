"""The same configuration gives bit-identical metrics and time series, each run in a fresh process."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from humanoid_walk.output.files import read_parquet

pytestmark = pytest.mark.sim

WALL_KEYS = {"wall_time_s", "loop_wall_time_s", "execute_wall_time_s", "real_time_factor", "wall_per_tick_us",
             "record_wall_time_s", "video_wall_time_s"}


def _run(tmp_path, name: str, args: list[str]) -> tuple[dict, dict]:
    out = tmp_path / name
    proc = subprocess.run([sys.executable, "-m", "humanoid_walk.cli", "run", *args, "--json", "--no-rrd",
                           "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode in (0, 3), proc.stderr
    return json.loads(proc.stdout), read_parquet(out / "timeseries.parquet")


@pytest.mark.parametrize("args", [
    ["--robot", "talos", "--scenario", "forward", "--duration", "1.6"],
    ["--robot", "g1", "--scenario", "forward", "--method", "placo", "--duration", "1.6"],
], ids=["talos-pzcsa", "g1-placo"])
def test_same_config_same_metrics(tmp_path, args):
    m1, ts1 = _run(tmp_path, "a", args)
    m2, ts2 = _run(tmp_path, "b", args)
    assert m1["ticks"] == 320 and m1["steps_completed"] >= 0
    assert set(m1) == set(m2)
    for key in sorted(set(m1) - WALL_KEYS):
        assert m1[key] == m2[key], key  # JSON floats round-trip exactly: equal means bit-identical
    assert set(ts1) == set(ts2)
    for name in ts1:
        a, b = np.asarray(ts1[name]), np.asarray(ts2[name])
        if a.dtype.kind == "f":
            assert np.array_equal(a.view(np.int64), b.view(np.int64)), name  # NaN-safe, bit for bit
        else:
            assert list(a) == list(b), name
