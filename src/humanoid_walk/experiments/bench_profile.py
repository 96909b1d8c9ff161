"""A pyinstrument profile of one walking run (the loop part's last look), and its text trimmed for
the report."""

from __future__ import annotations

from humanoid_walk.config import RunConfig


def profile_text(robot, cfg: RunConfig, scenario, interval_s: float = 0.0005) -> tuple[str, str]:
    """pyinstrument profile of one run_walk: (call tree, flat self-time list)."""
    from pyinstrument import Profiler

    from humanoid_walk.runner.walk import run_walk

    prof = Profiler(interval=interval_s)
    prof.start()
    run_walk(cfg, scenario, robot)
    prof.stop()
    tree = prof.output_text(unicode=False, color=False, show_all=False, short_mode=True)
    flat = prof.output_text(unicode=False, color=False, flat=True)
    return tree, flat


def trim_profile(text: str, max_lines: int = 60) -> str:
    """pyinstrument's text without its banner and frame, at most `max_lines` lines."""
    lines = []
    for ln in text.splitlines():
        ln = ln.rstrip()
        if ln.startswith(". "):
            ln = ln[2:]
        elif ln.startswith("."):
            ln = ln[1:]
        if not ln.strip() or set(ln.strip()) <= {"."} or "pyinstrument" in ln or ln.strip().startswith("Profile at"):
            continue
        lines.append(ln)
    if len(lines) > max_lines:
        lines = lines[:max_lines] + [f"... ({len(lines) - max_lines} more lines)"]
    return "\n".join(lines)
