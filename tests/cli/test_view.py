"""`humanoid-walk view`: the installed viewer (not a `rerun` on PATH), the messages without a
display, the web viewer's URL, several runs combined; checked without a display."""

from __future__ import annotations

import os
import select
import signal
import socket
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest

from humanoid_walk.cli import view
from humanoid_walk.cli.main import main
from humanoid_walk.output.recording import write_recording
from tests.output.small_scene import fabricated_log, read_entities, small_model

pytestmark = pytest.mark.sim

SRC = str(Path(__file__).resolve().parents[2] / "src")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("view")
    model = small_model()
    out = []
    for name in ("a", "b"):
        (tmp / name).mkdir()
        write_recording(tmp / name / "recording.rrd", model, fabricated_log(model, n=40))
        out.append(tmp / name)
    return out


@pytest.fixture
def no_display(monkeypatch):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)


@pytest.fixture
def launched(monkeypatch):
    """The viewer commands `view` would run (nothing is started)."""
    calls = []

    def fake(command, env):
        calls.append((command, {p: Path(p).is_file() for p in command if p.endswith(".rrd")}))
        if any(p.endswith("combined.rrd") for p in command):
            calls[-1][1]["entities"] = set(read_entities(next(p for p in command if p.endswith(".rrd"))))
        return 0

    monkeypatch.setattr(view, "run_viewer", fake)
    return calls


def test_without_a_display_it_says_both_ways(runs, no_display, launched, capsys):
    assert main(["view", str(runs[0])]) == 0
    out = capsys.readouterr().out
    assert "No display" in out and f"humanoid-walk view {runs[0]} --web" in out
    assert view.web_url() in out and "ssh -L 9090:127.0.0.1:9090 -L 9876:127.0.0.1:9876" in out
    assert "copy" in out and launched == []


def test_web_serves_on_localhost_and_prints_the_url(runs, no_display, launched, capsys):
    assert main(["view", str(runs[0]), "--web", "--web-port", "19191", "--grpc-port", "19292"]) == 0
    out = capsys.readouterr().out
    assert "http://127.0.0.1:19191/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A19292%2Fproxy" in out
    ((command, _),) = launched
    assert command[:3] == [sys.executable, "-m", "rerun_cli"]
    assert command[3:] == ["--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", "19191", "--port", "19292",
                           str(runs[0] / "recording.rrd")]


def test_with_a_display_it_opens_the_installed_viewer_not_one_on_path(runs, monkeypatch, launched):
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setenv("PATH", "/nonexistent")  # no `rerun` executable to find
    assert main(["view", str(runs[0])]) == 0
    ((command, _),) = launched
    assert command == [sys.executable, "-m", "rerun_cli", str(runs[0] / "recording.rrd")]


def test_several_runs_are_combined_into_one_recording(runs, no_display, launched, tmp_path):
    saved = tmp_path / "both.rrd"
    assert main(["view", *map(str, runs), "--web", "--labels", "first,second", "--save", str(saved)]) == 0
    ((command, exists),) = launched
    assert command[-1] == str(saved) and exists[str(saved)]
    ents = read_entities(saved)
    assert "/first/plots/zmp_y/sim/measured" in ents and "/second/plots/zmp_y/sim/measured" in ents


def test_missing_recording_and_bad_labels_are_user_errors(runs, tmp_path, capsys):
    assert main(["view", str(tmp_path / "nothing")]) == 2
    assert "no recording" in capsys.readouterr().err
    assert main(["view", *map(str, runs), "--web", "--labels", "one"]) == 2
    assert "--labels" in capsys.readouterr().err


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_printed_url_serves_the_web_viewer(runs):
    """A real `view --web`: the page at the printed URL answers; SIGTERM stops the viewer too."""
    web, grpc = _free_port(), _free_port()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([SRC, os.environ.get("PYTHONPATH", "")]))
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        env.pop(var, None)
    proc = subprocess.Popen([sys.executable, "-m", "humanoid_walk.cli", "view", str(runs[0]), "--web",
                             "--web-port", str(web), "--grpc-port", str(grpc)],
                            stdout=subprocess.PIPE, text=True, env=env)
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 60)
        assert ready
        line = proc.stdout.readline()
        url = line.split("open ", 1)[1].strip()
        assert url == view.web_url(web, grpc)
        page = None
        for _ in range(100):
            try:
                with urllib.request.urlopen(url, timeout=2) as response:
                    page = response.read().decode()
                break
            except OSError:
                select.select([], [], [], 0.1)
        assert page is not None and "rerun" in page.lower()
        with socket.create_connection(("127.0.0.1", grpc), timeout=2):
            pass  # the data server is up as well
    finally:
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=20) == 0
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", grpc), timeout=1).close()
