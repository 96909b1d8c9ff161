"""The same configuration gives bit-identical metrics and time series, each run in a fresh process
(the two at once), and the runs are whole walks: exit 0, no fall, every planned step completed."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from humanoid_walk.output.files import read_parquet

pytestmark = pytest.mark.sim

TIMING = {"wall_time_s", "loop_wall_time_s", "execute_wall_time_s", "real_time_factor", "wall_per_tick_us"}
"""The metrics that measure the computer, not the walk."""


def _start(out, args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "humanoid_walk.cli", "run", *args, "--json", "--no-rrd",
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("args, ticks", [
    # holds of 1 s, 16 steps (0.7 / 0.6 s single + 0.1 s double support), 0.1 s transfer, 1 s settling
    (["--robot", "talos", "--scenario", "forward"], 3180),
    (["--robot", "g1", "--scenario", "forward", "--method", "placo"], 2860),
], ids=["talos-pzcsa", "g1-placo"])
def test_same_config_same_metrics(tmp_path, args, ticks):
    procs = [_start(tmp_path / name, args) for name in ("a", "b")]
    outs = [p.communicate(timeout=300) for p in procs]
    for p, (_, err) in zip(procs, outs):
        assert p.returncode == 0, err
    m1, m2 = (json.loads(out) for out, _ in outs)
    assert not m1["fell"] and m1["failure"] is None
    assert m1["ticks"] == ticks and m1["steps_planned"] == 16 and m1["steps_completed"] == 16
    assert TIMING <= set(m1) and set(m1) == set(m2)
    for key in sorted(set(m1) - TIMING):
        assert m1[key] == m2[key], key  # JSON floats round-trip exactly: equal means bit-identical
    ts1, ts2 = (read_parquet(tmp_path / name / "timeseries.parquet") for name in ("a", "b"))
    assert set(ts1) == set(ts2) and len(ts1["t"]) == ticks
    for name in ts1:
        a, b = np.asarray(ts1[name]), np.asarray(ts2[name])
        if a.dtype.kind == "f":
            assert np.array_equal(a.view(np.int64), b.view(np.int64)), name  # NaN-safe, bit for bit
        else:
            assert list(a) == list(b), name
