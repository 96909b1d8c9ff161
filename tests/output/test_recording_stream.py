"""Where a recording goes: the file, live viewers (gRPC), a spawned viewer."""

from __future__ import annotations

import warnings

import pytest
import rerun as rr

from humanoid_walk.output.recording import write_recording
from humanoid_walk.output.recording_stream import viewer_url
from tests.output.small_scene import fabricated_log, read_entities, small_model


def test_live_stream_to_a_listening_server(tmp_path):
    """--connect: the data goes to a gRPC server as well as to the (complete) file."""
    model = small_model()
    server = rr.RecordingStream("viewer-stand-in")
    url = server.serve_grpc(grpc_port=_free_port())
    path = tmp_path / "live.rrd"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            address = url.split("//")[1].split("/")[0]  # host:port
            write_recording(path, model, fabricated_log(model, n=30), connect=address)
            write_recording(None, model, fabricated_log(model, n=30), connect=address)  # live only
    finally:
        server.disconnect()
    assert len(read_entities(path)["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 30


def test_spawn_without_display_warns_and_writes_the_file(tmp_path, monkeypatch):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)
    model = small_model()
    path = tmp_path / "spawn.rrd"
    with pytest.warns(RuntimeWarning, match="no display"):
        write_recording(path, model, fabricated_log(model, n=30), spawn=True)
    assert len(read_entities(path)["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 30


@pytest.mark.slow
def test_unreachable_viewer_warns_but_writes_the_file(tmp_path):
    model = small_model()
    path = tmp_path / "nolive.rrd"
    with pytest.warns(RuntimeWarning, match="live Rerun stream failed"):
        write_recording(path, model, fabricated_log(model, n=30), connect=f"127.0.0.1:{_free_port()}")
    assert len(read_entities(path)["/plots/zmp_x/sim/measured"]["Scalars:scalars"]) == 30


def test_viewer_url():
    assert viewer_url("") == "rerun+http://127.0.0.1:9876/proxy"
    assert viewer_url("10.0.0.2:9000") == "rerun+http://10.0.0.2:9000/proxy"
    assert viewer_url("rerun+https://host/proxy") == "rerun+https://host/proxy"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
