"""The Python API (`hw.run`, `hw.load_run`): the command line's metrics for the same configuration,
the run folder written and read back, and the command line's errors for bad options."""

from __future__ import annotations

import json

import numpy as np
import pytest

import humanoid_walk as hw
from humanoid_walk.cli.main import main

pytestmark = pytest.mark.sim

TIMING = {"wall_time_s", "loop_wall_time_s", "real_time_factor", "wall_per_tick_us"}
"""The metrics that measure the computer, not the walk."""

OPTIONS = {"pattern.method": "preview", "sim.duration_s": 1.5}


@pytest.fixture(scope="module")
def api_run():
    return hw.run(robot="g1", scenario="forward", **OPTIONS)


def test_same_metrics_as_the_command_line(api_run, tmp_path, capsys):
    code = main(["run", "--robot", "g1", "--method", "preview", "--duration", "1.5", "--no-rrd", "--json",
                 "--out", str(tmp_path / "cli")])
    cli = json.loads(capsys.readouterr().out)
    assert code == 0
    assert set(cli) - {"execute_wall_time_s"} == set(api_run.metrics)
    for key in sorted(set(api_run.metrics) - TIMING):
        assert api_run.metrics[key] == cli[key], key
    assert api_run.metrics["ticks"] == 300 and api_run.metrics["method"] == "preview"
    assert api_run.timeseries.num_rows == 300 and not api_run.fell and not api_run.failed
    assert api_run.status == cli["status"] == "incomplete"  # 1.5 s of a 16-step plan


def test_save_and_load_run(api_run, tmp_path):
    folder = api_run.save(tmp_path / "run")
    assert sorted(p.name for p in folder.iterdir()) == ["config.toml", "metrics.json", "timeseries.parquet"]
    back = hw.load_run(folder)
    assert back.metrics == api_run.metrics
    assert back.timeseries.schema.equals(api_run.timeseries.schema)
    for name in api_run.timeseries.column_names:  # NaN (no contact) is equal to NaN here
        a = api_run.timeseries[name].to_numpy(zero_copy_only=False)
        b = back.timeseries[name].to_numpy(zero_copy_only=False)
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
    assert back.config == api_run.config and back.config.pattern.method == "preview"


def test_a_run_config_with_options_on_top(api_run):
    cfg = hw.RunConfig(robot="g1")
    cfg.pattern.method = "pzcsa"
    again = hw.run(cfg, **OPTIONS)  # the options win over the RunConfig
    assert again.metrics == {**api_run.metrics, **{k: again.metrics[k] for k in TIMING}}


@pytest.mark.parametrize("options, message", [
    ({"pattern.methd": "preview"}, "unknown key 'methd'"),
    ({"pattern.method": "fast"}, "pattern.method must be one of pzcsa, pzcsa-basic, preview, zpetc, placo, got 'fast'"),
    ({"stabilizer.enabled": "no"}, "enabled must be true or false, got 'no'"),
    ({"push.force_n": -5.0}, "push.force_n must be >= 0, got -5.0"),
    ({"robot": "asimo"}, "asimo"),
    ({"scenario": "moonwalk"}, "moonwalk"),
])
def test_bad_options_are_user_errors(options, message):
    with pytest.raises(hw.UserError, match=message):
        hw.run(**options)


def test_load_run_of_a_folder_that_is_not_a_run(tmp_path):
    with pytest.raises(hw.UserError, match="has no metrics.json"):
        hw.load_run(tmp_path)


def test_hw_run_is_the_api_function_after_every_submodule_is_imported():
    import humanoid_walk.runner.python_api
    import humanoid_walk.runner.walk  # noqa: F401 - no submodule import may rebind hw.run

    assert hw.run is humanoid_walk.runner.python_api.run
    assert hw.load_run is humanoid_walk.runner.python_api.load_run


def test_a_robot_file_s_own_stabilizer_gains_are_the_run_s_unless_the_run_sets_them(api_run, tmp_path):
    from humanoid_walk.paths import models_dir

    tuned = tmp_path / "g1_tuned.toml"
    tuned.write_text((models_dir() / "robots" / "g1.toml").read_text() + "\n[stabilizer]\nzmp_gain = 0.9\n")
    own = hw.run(robot=str(tuned), scenario="forward", **OPTIONS)
    spelt = hw.run(robot="g1", scenario="forward", **OPTIONS, **{"stabilizer.zmp_gain": 0.9})
    overridden = hw.run(robot=str(tuned), scenario="forward", **OPTIONS, **{"stabilizer.zmp_gain": 0.6})
    assert own.config.stabilizer.zmp_gain == 0.9 and own.config.stabilizer.dcm_gain == 1.5
    for key in ("zmp_error_rms_m", "zmp_error_max_m", "com_error_rms_m"):
        assert own.metrics[key] == spelt.metrics[key], key
        assert overridden.metrics[key] == api_run.metrics[key], key
    assert own.metrics["zmp_error_rms_m"] != api_run.metrics["zmp_error_rms_m"]
