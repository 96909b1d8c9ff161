"""Screenshots of a recording in the real Rerun web viewer, as a user first sees it.

    python scripts/recording_screenshots.py RUN_DIR_OR_RRD [MORE...] [--out DIR] [--at 6.0 ...]

Serves the recording(s) with the installed viewer (`python -m rerun_cli --serve-web`, several runs
combined as `humanoid-walk view` does), opens the page in headless Chromium (Debian's `chromium`
driven by `playwright`, software WebGL through SwiftShader) at 1600x1000, waits until the picture
stops changing (the wasm viewer is slow to load in software rendering), and saves `start.png` (the
layout as it opens) and one `t_<S>.png` per `--at S` (the time typed into the time panel's field).
Needs `apt-get install chromium` and `pip install playwright` (not its browser download).
The README's pictures:

    humanoid-walk run --out runs/default
    python scripts/recording_screenshots.py runs/default --at 6 --readme results/readme/recording_mid_walk.png
    humanoid-walk run --out runs/stab_off --stabilizer off
    python scripts/recording_screenshots.py runs/default runs/stab_off --prefix compare_ --at 6 \
        --readme results/readme/recording_compare.png
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CHROMIUM_ARGS = ["--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--enable-webgl", "--ignore-gpu-blocklist"]
VIEWPORT = {"width": 1600, "height": 1000}
SCREENSHOT_TIMEOUT_MS = 240_000
"""How long one screenshot may take (playwright's 30 s default times out on a loaded 2-core machine)."""
TIME_FIELD_XY = (1500, 986)
"""Where the collapsed time panel's current-time field is at 1600x1000 (it accepts a typed time)."""


def free_port() -> int:
    """A free localhost TCP port (so that two of these can run side by side)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_steady(page, min_s: float, max_s: float, every_s: float = 4.0) -> float:
    """Wait at least `min_s`, then until two screenshots `every_s` apart are identical (the viewer
    has loaded everything and is paused) or `max_s` have passed; returns the time waited, s."""
    t0 = time.monotonic()
    time.sleep(min_s)
    last = None
    while time.monotonic() - t0 < max_s:
        digest = hashlib.sha256(page.screenshot()).hexdigest()
        if digest == last:
            break
        last = digest
        time.sleep(every_s)
    return time.monotonic() - t0


def set_time(page, t_s: float) -> None:
    """Type a time into the time panel's field (triple-click selects its text)."""
    page.mouse.click(*TIME_FIELD_XY, click_count=3)
    time.sleep(1.0)
    page.keyboard.press("Control+A")
    page.keyboard.type(f"{t_s}s")
    page.keyboard.press("Enter")


def stop(server: subprocess.Popen) -> None:
    """Stop the server started here and the viewer binary it runs (its process group), even when
    this script runs in the background (where SIGINT is ignored)."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(server.pid, sig)
        except ProcessLookupError:
            return
        try:
            server.wait(timeout=5)
            return
        except subprocess.TimeoutExpired:
            continue


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run folders or .rrd files (several: one combined recording)")
    ap.add_argument("--out", default="runs/shots", help="folder for the PNG files (default runs/shots)")
    ap.add_argument("--prefix", default="", help="file-name prefix of the screenshots")
    ap.add_argument("--at", type=float, action="append", default=[], metavar="S",
                    help="also a screenshot at this simulated time (repeatable)")
    ap.add_argument("--loading", type=float, metavar="S",
                    help="also a screenshot S seconds after the page loads, while the data still arrive")
    ap.add_argument("--min-wait", type=float, default=25.0, help="seconds before looking for a steady picture")
    ap.add_argument("--max-wait", type=float, default=120.0, help="seconds after which to shoot anyway")
    ap.add_argument("--readme", metavar="PNG", help="also copy the first --at shot there (for the README: "
                    "results/readme/recording_mid_walk.png)")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    a = ap.parse_args(argv)

    from playwright.sync_api import sync_playwright

    from humanoid_walk.cli.view import recording_path

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        paths = [recording_path(r) for r in a.runs]
        if len(paths) == 1:
            rrd = paths[0]
        else:
            from humanoid_walk.output.compare import combined_recording

            rrd = combined_recording(paths, Path(tmp) / "combined.rrd")
        grpc_port, web_port = free_port(), free_port()
        env = dict(os.environ, RERUN_ANALYTICS="off")
        server = subprocess.Popen([sys.executable, "-m", "rerun_cli", "--serve-web", "--bind", "127.0.0.1",
                                   "--port", str(grpc_port), "--web-viewer-port", str(web_port), str(rrd)],
                                  env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                  start_new_session=True)  # its own group: the viewer binary stops with it
        written = []
        try:
            time.sleep(4)
            url = (f"http://127.0.0.1:{web_port}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc_port}%2Fproxy")
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=a.chromium, headless=True, args=CHROMIUM_ARGS)
                page = browser.new_page(viewport=VIEWPORT)
                page.set_default_timeout(SCREENSHOT_TIMEOUT_MS)  # software WebGL on a busy machine is slow
                page.goto(url, wait_until="load", timeout=120_000)
                t_load = time.monotonic()
                if a.loading is not None:
                    time.sleep(a.loading)
                    shot = out / f"{a.prefix}loading.png"
                    page.screenshot(path=shot)
                    written.append(shot)
                    print(f"{shot} ({time.monotonic() - t_load:.0f} s after the page loaded)")
                wait_steady(page, max(0.0, a.min_wait - (time.monotonic() - t_load)), a.max_wait)
                shot = out / f"{a.prefix}start.png"
                page.screenshot(path=shot)
                written.append(shot)
                print(f"{shot} (steady {time.monotonic() - t_load:.0f} s after the page loaded)")
                for t_s in a.at:
                    set_time(page, t_s)
                    wait_steady(page, 10.0, a.max_wait, every_s=8.0)  # a busy viewer can freeze for 3 s
                    shot = out / f"{a.prefix}t_{t_s:g}.png"
                    page.screenshot(path=shot)
                    written.append(shot)
                    print(shot)
                browser.close()
        finally:
            stop(server)
    mid = [w for w in written if w.name.startswith(f"{a.prefix}t_")]
    if a.readme and mid:
        target = Path(a.readme)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(mid[0], target)
        print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
