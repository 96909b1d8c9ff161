"""Markdown tables of sweep rows (results.parquet's rows as dicts), for the studies' reports."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from humanoid_walk.runner.status import WALKED

Row = Mapping[str, Any]


def fmt_mm(v: float | None) -> str:
    """Metres as millimetres with one decimal, '-' for none."""
    return "-" if v is None else f"{1000 * v:.1f}"


def fmt_pct(v: float | None) -> str:
    """A fraction as a percentage with one decimal, '-' for none."""
    return "-" if v is None else f"{100 * v:.1f}"


def markdown_table(rows: list[Row], columns: list[tuple[str, str, Callable[[Any], str]]]) -> str:
    """A markdown table: columns are (header, row key, formatter)."""
    head = "| " + " | ".join(h for h, _, _ in columns) + " |"
    sep = "|" + "|".join("---" for _ in columns) + "|"
    body = ["| " + " | ".join(f(r.get(k)) for _, k, f in columns) + " |" for r in rows]
    return "\n".join([head, sep, *body])


def stopped(row: Row) -> bool:
    """The run did not walk to its end: it fell, it failed (infeasible IK), it raised, or its
    duration cut the plan (a `zmp_outside` run walked its plan: it did not stop)."""
    return row.get("status", "ok") not in WALKED or bool(row.get("fell") or row.get("failed"))


def outcome(row: Row) -> str:
    """'no', '**fell**' or '**failed**' (markdown), '-' without metrics (the run raised)."""
    if row.get("status") == "error" or row.get("fell") is None:
        return "-"
    if row.get("failed"):
        return "**failed**"
    return "**fell**" if row["fell"] else "no"


def reason(row: Row) -> str:
    """Why a run stopped without a fall, or why it raised; '' otherwise."""
    if row.get("status") == "error":
        return row.get("error") or ""
    return row.get("failure") or ""
