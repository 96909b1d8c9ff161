"""The recording written by a child process: the same file, warnings and failures relayed."""

from __future__ import annotations

import pytest
from rerun.chunk import RrdReader

from humanoid_walk.output.recording_process import RecordingProcess
from tests.output.small_scene import fabricated_log, read_entities, small_model

pytestmark = pytest.mark.sim


def test_recording_process_writes_the_same_file(tmp_path, recorded):
    model, log, _, ents = recorded
    path = tmp_path / "child.rrd"
    with RecordingProcess() as proc:
        proc.submit(path, model, log)
        proc.wait(timeout_s=120)
    child = read_entities(path)
    assert set(child) == set(ents)
    for entity in ("/plots/zmp_x/sim/measured", "/world/robot/foot", "/world/support_polygon"):
        for component, values in ents[entity].items():
            if component != "sim_time":
                assert repr(child[entity][component]) == repr(values), (entity, component)  # nan == nan
    assert RrdReader(path).blueprints()


def test_recording_process_relays_warnings_and_failures(tmp_path, monkeypatch):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)
    model = small_model()
    with RecordingProcess() as proc:
        proc.submit(tmp_path / "w.rrd", model, fabricated_log(model, n=10), spawn=True)
        with pytest.warns(RuntimeWarning, match="no display"):
            proc.wait(timeout_s=120)
    assert len(read_entities(tmp_path / "w.rrd")["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 10
    with RecordingProcess() as proc:
        proc.submit(tmp_path / "no-such-dir" / "x.rrd", model, fabricated_log(model, n=10))
        with pytest.raises(RuntimeError, match="writing the recording failed"):
            proc.wait(timeout_s=120)
    idle = RecordingProcess()
    idle.close()
    assert idle._proc.poll() == 0  # an idle child exits by itself once its stdin closes, not killed
