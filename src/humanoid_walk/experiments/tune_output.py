"""What `humanoid-walk tune` writes and prints: robot files (a trial's, and the tuned one with a
comment block saying what was tuned, the trials and the before/after metrics; the tuned stabilizer
gains in its own `[stabilizer]` table) and the summary table.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from humanoid_walk.experiments.tune_objective import TrialScore
from humanoid_walk.experiments.tune_space import Space

TOP_TRIALS = 5
"""Trials listed in the summary table, best first."""


def write_robot(path: Path, robot: Mapping[str, Any], comments: Sequence[str]) -> None:
    """A robot file: `comments` as `#` lines on top, then the table; written whole or not at all."""
    import tomli_w

    text = "".join(f"# {c}\n" for c in comments) + tomli_w.dumps(dict(robot))
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def metrics_lines(label: str, s: TrialScore) -> list[str]:
    """One line per case: its scenario, status, ZMP error and single-support margin in mm."""
    out = []
    for c in s.cases:
        rms = "" if c.rms_m is None else f" ZMP error {1000 * c.rms_m:.1f} mm rms"
        margin = "" if c.margin_m is None else f", margin {1000 * c.margin_m:.1f} mm"
        why = f" ({'; '.join(c.failures)})" if c.failures else ""
        out.append(f"{label} {c.scenario}: {c.status}{rms}{margin}{why}")
    return out


def tuned_comments(source: str, space: Space, before: Mapping[str, float], after: Mapping[str, float],
                   scores: tuple[TrialScore, TrialScore], trials: tuple[int, int, int], minutes: float) -> list[str]:
    """The tuned file's comment block. `trials`: (finished, in this session, the best's number);
    `scores`: (before, after)."""
    done, here, best = trials
    lines = [f"Tuned by `humanoid-walk tune` from {source}: {done} trials ({here} in the last session, "
             f"{minutes:.1f} min), best trial {best}; objective {scores[0].value_mm:.2f} -> {scores[1].value_mm:.2f} "
             f"(mean ZMP error rms + 10 x margin shortfall, mm; lower is better)"]
    for p in space.params:
        lines.append(f"tuned {p.name} in [{p.low:g}, {p.high:g}]: {before.get(p.name, p.nominal):.4g} -> "
                     f"{after[p.name]:.4g}")
    lines += [f"fixed by [tune]: {k} = {v:g}" for k, v in space.fixed.items()]
    if any(p.name.startswith("stabilizer.") for p in space.params):
        lines.append("the tuned stabilizer gains are this file's [stabilizer] table: a run that sets none uses them")
    return lines + metrics_lines("before", scores[0]) + metrics_lines("after", scores[1])


def summary_table(rows: Sequence[tuple[int, TrialScore, Mapping[str, float]]], names: Sequence[str]) -> str:
    """The best `TOP_TRIALS` trials: number, objective, passed, worst rms and margin, the values."""
    ranked = sorted(rows, key=lambda r: (not r[1].passed, r[1].value_mm))[:TOP_TRIALS]
    short = [n.split(".", 1)[1] for n in names]
    header = ["trial", "objective", "passed", "rms_max_mm", "margin_min_mm", *short]
    body = []
    for number, s, values in ranked:
        rms, margin = s.worst()
        body.append([str(number), f"{s.value_mm:.2f}", "yes" if s.passed else "no",
                     "-" if rms is None else f"{1000 * rms:.1f}", "-" if margin is None else f"{1000 * margin:.1f}",
                     *(f"{values[n]:.4g}" if n in values else "-" for n in names)])
    widths = [max(len(r[i]) for r in [header, *body]) for i in range(len(header))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in [header, *body])
