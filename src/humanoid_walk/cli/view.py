"""`humanoid-walk view RUN [RUN...]`: open one or several recordings in the Rerun viewer.

The viewer is the one of the installed rerun-sdk (`python -m rerun_cli`), found whether or not a
`rerun` command is on PATH. Several runs are combined into one recording (each under its run's
label) so that their plots overlay. `--web` serves the web viewer on localhost and prints its URL,
the way to look at a recording from a headless machine; without a display and without `--web`,
the command says both ways instead of failing.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path
from urllib.parse import quote

from humanoid_walk.errors import UserError

WEB_PORT = 9090
GRPC_PORT = 9876


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("targets", nargs="+", metavar="RUN", help="run folders or .rrd files (several: compared "
                        "on the same plots)")
    parser.add_argument("--web", action="store_true", help="serve the web viewer on localhost and print its URL "
                        "(for a headless machine: forward the two ports with ssh -L)")
    parser.add_argument("--web-port", type=int, default=WEB_PORT, help=f"web viewer HTTP port (default {WEB_PORT})")
    parser.add_argument("--grpc-port", type=int, default=GRPC_PORT,
                        help=f"port the web viewer fetches the data from (default {GRPC_PORT})")
    parser.add_argument("--labels", metavar="A,B,...", help="names of the runs in the plots (default: folder names)")
    parser.add_argument("--save", metavar="FILE.rrd", help="with several runs: keep the combined recording here")


def recording_path(target: str | Path) -> Path:
    """The recording of a run folder (its recording.rrd) or a .rrd file; UserError if missing."""
    path = Path(target)
    if path.is_dir():
        path = path / "recording.rrd"
    if not path.is_file():
        raise UserError(f"no recording at {str(path)!r} (was the run made with --no-rrd?)")
    return path


def viewer_command() -> list[str]:
    """The installed package's viewer: `python -m rerun_cli` with this interpreter."""
    if importlib.util.find_spec("rerun_cli") is None:
        raise UserError("the Rerun viewer is not installed in this Python (pip install 'rerun-sdk==0.41.*')")
    return [sys.executable, "-m", "rerun_cli"]


def web_url(web_port: int = WEB_PORT, grpc_port: int = GRPC_PORT, host: str = "127.0.0.1") -> str:
    """The page of a web viewer served by `rerun --serve-web`, pointed at its data."""
    data = f"rerun+http://{host}:{grpc_port}/proxy"
    return f"http://{host}:{web_port}/?url={quote(data, safe='')}"


def web_command(path: Path, web_port: int = WEB_PORT, grpc_port: int = GRPC_PORT) -> list[str]:
    """Serve `path` with the web viewer on localhost only."""
    return viewer_command() + ["--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", str(web_port),
                               "--port", str(grpc_port), str(path)]


def no_display_message(targets: list[str], paths: list[Path]) -> str:
    """What to do without a display: the web viewer from here, or the file on another machine."""
    runs = " ".join(targets)
    files = " ".join(str(p) for p in paths)
    return (f"No display here (DISPLAY / WAYLAND_DISPLAY unset). Two ways to look at {files}:\n"
            f"  - serve the web viewer from this machine: humanoid-walk view {runs} --web\n"
            f"    then open {web_url()} in a browser here, or from another machine after\n"
            f"    ssh -L {WEB_PORT}:127.0.0.1:{WEB_PORT} -L {GRPC_PORT}:127.0.0.1:{GRPC_PORT} THIS_HOST\n"
            f"  - copy the file(s) to a machine with a screen and open them there: "
            f"humanoid-walk view FILE.rrd (or `rerun FILE.rrd`; pip install 'rerun-sdk==0.41.*')")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.output.recording_stream import has_display

    targets = list(args.targets)
    paths = [recording_path(t) for t in targets]
    if not args.web and not has_display():
        print(no_display_message(targets, paths))
        return 0
    env = dict(os.environ)
    env.setdefault("RERUN_ANALYTICS", "off")
    env.setdefault("RUST_LOG", "warn")  # the viewer's own start-up lines would bury the URL printed here
    with tempfile.TemporaryDirectory(prefix="humanoid-walk-view-") as tmp:
        path = paths[0]
        if len(paths) > 1:
            from humanoid_walk.output.compare import combined_recording

            labels = [s.strip() for s in args.labels.split(",")] if args.labels else None
            if labels is not None and len(labels) != len(paths):
                raise UserError(f"--labels gives {len(labels)} names for {len(paths)} runs")
            out = Path(args.save) if args.save else Path(tmp) / "combined.rrd"
            path = combined_recording(paths, out, labels)
            print(f"{len(paths)} runs combined in {path}")
        if args.web:
            print(f"Serving the Rerun web viewer: open {web_url(args.web_port, args.grpc_port)}\n"
                  f"(from another machine: ssh -L {args.web_port}:127.0.0.1:{args.web_port} "
                  f"-L {args.grpc_port}:127.0.0.1:{args.grpc_port} THIS_HOST); Ctrl-C stops it.", flush=True)
            command = web_command(path, args.web_port, args.grpc_port)
        else:
            command = viewer_command() + [str(path)]
        return run_viewer(command, env)


def run_viewer(command: list[str], env: dict[str, str]) -> int:
    """Run the viewer until it exits, or until Ctrl-C / SIGTERM here, which stop it too: it runs in
    its own process group (`python -m rerun_cli` starts the viewer binary as a child) so that no
    server is left behind."""
    proc = subprocess.Popen(command, env=env, start_new_session=True)

    def stop(*_):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        return proc.wait()
    except KeyboardInterrupt:
        for sig in (signal.SIGINT, signal.SIGKILL):
            try:
                os.killpg(proc.pid, sig)
                proc.wait(timeout=5)
                break
            except (ProcessLookupError, subprocess.TimeoutExpired):
                continue
        return 0
    finally:
        signal.signal(signal.SIGTERM, previous)
