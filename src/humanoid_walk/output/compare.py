"""Several runs in one recording, to compare them on the same plots (`humanoid-walk view A B`).

Rerun shows one recording at a time in its views (several open recordings are switched between,
not overlaid), so the runs are copied into one recording, each under `/<label>/`: every plot then
holds the lines of every run, coloured by run, and each run keeps its own 3D and top views (tabs).
"""

from __future__ import annotations

import uuid
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from humanoid_walk.output.blueprint import Framing, RunViews, default_blueprint, framing_from_property
from humanoid_walk.output.entity_paths import numbered, path_part
from humanoid_walk.output.lazy_modules import rr, rrb
from humanoid_walk.output.plot_series import PLOTS, PlotLine, Rgb, y_range

RUN_COLORS: tuple[Rgb, ...] = ((213, 94, 0), (0, 114, 178), (0, 158, 115), (204, 121, 167), (230, 159, 0),
                               (86, 180, 233), (30, 30, 30))
"""One colour per run (Okabe-Ito): a run's lines share it, lighter for the planned ones."""

COMPARE_APPLICATION_ID = "humanoid-walk-compare"
"""Its own application id: the viewer keeps one layout per application, and single runs keep theirs."""


@dataclass
class _Series:
    """A plotted line of one run as read back: entity path (without the run prefix), legend name, width."""

    path: str
    name: str = ""
    width: float = 2.0
    values: list[np.ndarray] = field(default_factory=list)

    @property
    def plot(self) -> str:
        """The plot's key (`/plots/<key>/...`)."""
        return self.path.split("/")[2]


@dataclass
class _Run:
    label: str
    prefix: str
    framing: Framing
    chunks: list
    series: dict[str, _Series]
    marks: frozenset[str] = frozenset()
    """The footstep adaptation's marks it has (`RunViews.marks`): runs with and without stepping mix."""
    terrain: bool = False
    """Whether it has terrain solids (`RunViews.terrain`)."""


def run_labels(paths: Sequence[Path]) -> list[str]:
    """A distinct label per recording: its run folder's name (the file's name if it is not a run
    folder's `recording.rrd`), made an entity-path part, numbered when two are the same."""
    labels: list[str] = []
    for p in paths:
        p = Path(p)
        base = path_part(p.parent.name if p.name == "recording.rrd" and p.parent.name else p.stem)
        labels.append(numbered(base, labels))
    return labels


def _first_row(batch) -> dict[str, object]:
    """The first row of a property chunk: column name -> its value (one-element lists unwrapped)."""
    row = {n: batch.column(n).to_pylist()[0] for n in batch.schema.names if n != "rerun.controls.RowId"}
    return {k: (v[0] if isinstance(v, list) and v else v) for k, v in row.items()}


def _read_series(s: _Series, batch) -> None:
    """A plotted line's legend name and width (its style chunk) or values (a Scalars chunk)."""
    names = batch.schema.names
    if "SeriesLines:names" in names:
        s.name = (batch.column("SeriesLines:names").to_pylist()[0] or [""])[0]
        widths = batch.column("SeriesLines:widths").to_pylist()[0] if "SeriesLines:widths" in names else None
        s.width = float(widths[0]) if widths else s.width
    if "Scalars:scalars" in names:
        s.values.append(np.array([v[0] if v else np.nan for v in batch.column("Scalars:scalars").to_pylist()],
                                 dtype=float))


def _read_run(path: Path, label: str, zero_lines: set[str]) -> _Run:
    """A run's chunks under `/<label>`, its camera framing and its plotted lines (values, names).
    `zero_lines`: the plots whose zero line an earlier run brings (one per plot is enough, and a
    plot only some runs have, such as the capture-point margin, still gets one); this run's are
    added to it."""
    from rerun.chunk import RrdReader

    framing = Framing(None)
    series: dict[str, _Series] = {}
    chunks = []
    earlier = set(zero_lines)
    for chunk in RrdReader(path).stream():
        entity = chunk.entity_path
        if entity == "/__properties/framing":
            framing = framing_from_property(_first_row(chunk.to_record_batch()))
        if entity.startswith("/plots/"):
            parts = entity.split("/")
            if "axis" in parts[3:4]:
                if parts[2] in earlier:
                    continue
                zero_lines.add(parts[2])
            if "events" in parts[3:4]:
                continue  # step events stay in the Events view: markers of every run would crowd the legend
            _read_series(series.setdefault(entity, _Series(entity)), chunk.to_record_batch())
        if entity.startswith("/__properties") and entity != "/__properties/metadata":
            continue  # the combined recording has its own name and start time
        chunks.append(chunk.with_entity_path(f"/{label}{entity}"))
    entities = {c.entity_path for c in chunks}
    terrain = any(e.startswith(f"/{label}/world/terrain/") for e in entities)
    return _Run(label, f"/{label}", framing, chunks, series, _marks(entities, label), terrain)


def _marks(entities: set[str], label: str) -> frozenset[str]:
    """The footstep adaptation's marks among a run's entities (under `/<label>`)."""
    marks = {"adapted": f"/{label}/world/footsteps/adapted", "capture": f"/{label}/world/capture/"}
    return frozenset(key for key, path in marks.items() if any(e.startswith(path) for e in entities))


def _same(a: _Series, b: _Series) -> bool:
    va, vb = np.concatenate(a.values), np.concatenate(b.values)
    return va.shape == vb.shape and bool(np.allclose(va, vb, rtol=0.0, atol=1e-12, equal_nan=True))


def _drop_repeated_plan_lines(run: _Run, first: _Run) -> None:
    """Planned lines are shown once when they equal the first run's (the same footsteps, the same
    pattern); the desired ZMP (the footsteps' ZMP, shared by runs of one plan) only for the first run."""
    repeated = {path for path, s in run.series.items()
                if "/plan/" in path and (path.endswith("/plan/desired")
                                         or (path in first.series and s.values and _same(s, first.series[path])))}
    for path in repeated:
        del run.series[path]
    run.chunks = [c for c in run.chunks if c.entity_path.removeprefix(run.prefix) not in repeated]


def _shade(color: Rgb, lightness: float) -> list[int]:
    """`color` mixed with white: 0 keeps it, 1 is white."""
    return [round(c + (255 - c) * lightness) for c in color]


def _blueprint(runs: Sequence[_Run]) -> rrb.Blueprint:
    """The layout over `runs`: the plots that have lines in some run, their y ranges over all runs."""
    by_plot: dict[str, list[_Series]] = {}
    for run in runs:
        for s in run.series.values():
            if s.plot in PLOTS and s.values:
                by_plot.setdefault(s.plot, []).append(s)
    ranges = {}
    for key, lines in by_plot.items():
        plotted = [PlotLine(s.path[len("/plots/"):], np.concatenate(s.values), s.name, (0, 0, 0)) for s in lines]
        ranges[key] = y_range(plotted, PLOTS[key], len(lines))
    views = [RunViews(r.prefix, r.label, r.framing, r.marks, r.terrain) for r in runs]
    return default_blueprint(views, plots=list(by_plot), y_ranges=ranges)


def _log_line_styles(rec: rr.RecordingStream, run: _Run, color: Rgb) -> None:
    """The run's lines in its colour, named after it: in each plot the last drawn (measured) in
    the full colour, the ones before it lighter."""
    by_key: dict[str, list[_Series]] = {}
    for s in run.series.values():
        by_key.setdefault(s.plot, []).append(s)
    for lines in by_key.values():
        lines = sorted((s for s in lines if "/axis/" not in s.path), key=lambda s: s.path)
        for rank, s in enumerate(lines):
            light = 0.0 if rank == len(lines) - 1 else min(0.3 + 0.25 * (len(lines) - 2 - rank), 0.7)
            rec.log(f"/{run.label}{s.path}", rr.SeriesLines(colors=[_shade(color, light)],
                                                            names=[f"{run.label} {s.name}"], widths=[s.width]),
                    static=True)


def combined_recording(paths: Sequence[Path], out: Path, labels: Sequence[str] | None = None) -> Path:
    """Write the recordings at `paths` as one recording at `out`, each under `/<label>/`, with a
    layout where every plot shows every run; returns `out`."""
    paths = [Path(p) for p in paths]
    labels = list(labels) if labels is not None else run_labels(paths)
    if len(labels) != len(paths) or len(set(labels)) != len(labels):
        raise ValueError(f"need one distinct label per run, got {labels}")
    labels = [path_part(lb) for lb in labels]
    zero_lines: set[str] = set()
    runs = [_read_run(p, lb, zero_lines) for p, lb in zip(paths, labels)]
    for run in runs[1:]:
        _drop_repeated_plan_lines(run, runs[0])
    rec = rr.RecordingStream(COMPARE_APPLICATION_ID, recording_id=str(uuid.uuid4()))
    rec.save(str(out), default_blueprint=_blueprint(runs))
    rec.send_recording_name(" vs ".join(labels))
    for i, run in enumerate(runs):
        rec.send_chunks(run.chunks)
        _log_line_styles(rec, run, RUN_COLORS[i % len(RUN_COLORS)])
    rec.flush()
    rec.disconnect()
    return out
