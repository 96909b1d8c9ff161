"""Whether two Rerun recordings (.rrd) hold the same content, entity by entity: a check for changes
to the recording's code that must not change what it writes.

For every entity of the recording and of its stored blueprint, the rows of every component column
(time columns included, in file order) must be equal; what differs from one write to the next is
left out: row ids, wall-clock log times, the recording's id and start time, and the ids the blueprint gives its views
and containers (compared after renaming them in order of first appearance). NaN equals NaN.

    python scripts/compare_recordings.py runs/rec_before/recording.rrd runs/rec_after/recording.rrd

Prints one line per difference and `identical` (exit 0) or `different` (exit 1).
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import uuid
from collections import defaultdict
from pathlib import Path

import pyarrow as pa
from rerun.chunk import RrdReader

PER_WRITE_COLUMNS = {"rerun.controls.RowId", "log_time"}
"""Columns that differ on every write (row ids, the wall-clock time of a `log` call)."""

PER_WRITE_PROPERTIES = {"RecordingInfo:start_time"}
"""Recording properties that differ on every write (the id is not a column)."""

UUID = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}|[0-9a-f]{32}")


def _rows(column: pa.ChunkedArray | pa.Array) -> list:
    if pa.types.is_duration(column.type) or pa.types.is_timestamp(column.type):
        column = column.cast(pa.int64())  # to_pylist would round to microseconds
    return column.to_pylist()


def store_columns(path: Path, blueprint: bool) -> dict[str, dict[str, list]]:
    """entity path -> column name -> rows (file order) of the recording's store or of its blueprint."""
    reader = RrdReader(path)
    store = reader.blueprints()[0] if blueprint else None
    out: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for chunk in reader.stream(store=store) if store is not None else reader.stream():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name in PER_WRITE_COLUMNS or name in PER_WRITE_PROPERTIES:
                continue
            out[chunk.entity_path][name].extend(_rows(batch.column(name)))
    return out


def layout_ids(columns: dict[str, dict[str, list]]) -> dict[str, str]:
    """The blueprint's view and container ids -> `id0`, `id1`, ... in layout order: the root
    container first, then each container's contents in order, depth first."""
    root = columns.get("/viewport", {}).get("ViewportBlueprint:root_container", [None])[0]
    order: list[str] = []

    def visit(item: str) -> None:
        order.append(item.rsplit("/", 1)[-1])
        for child in (columns.get(f"/{item}", {}).get("ContainerBlueprint:contents") or [[]])[0]:
            visit(child)

    if root:
        visit(f"container/{uuid.UUID(bytes=bytes(root[0]))}")
    return {u: f"id{i}" for i, u in enumerate(order)}


def without_ids(columns: dict[str, dict[str, list]]) -> dict[str, dict[str, list]]:
    """The blueprint with its view and container ids replaced as `layout_ids` numbers them (in
    entity paths and values alike; an id outside the layout stays), so that two writes of one
    layout compare equal."""
    names = layout_ids(columns)

    def walk(value):
        if isinstance(value, str):
            return UUID.sub(lambda m: names.get(m.group(0), m.group(0)), value)
        if isinstance(value, list):
            return [walk(v) for v in value]
        if isinstance(value, dict):
            return {k: walk(v) for k, v in value.items()}
        return value

    out = {walk(entity): {name: walk(rows) for name, rows in cols.items()} for entity, cols in columns.items()}
    root = out.get("/viewport", {}).get("ViewportBlueprint:root_container")
    if root and root[0]:
        out["/viewport"]["ViewportBlueprint:root_container"] = [names.get(str(uuid.UUID(bytes=bytes(root[0][0]))))]
    return out


def same(a, b) -> bool:
    """Equality with NaN equal to NaN, through nested lists and dicts."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    return a == b


def differences(a: dict[str, dict[str, list]], b: dict[str, dict[str, list]], what: str) -> list[str]:
    """One line per entity or column present in one side only, or whose rows differ."""
    out = [f"{what}: {e} only in the first" for e in sorted(set(a) - set(b))]
    out += [f"{what}: {e} only in the second" for e in sorted(set(b) - set(a))]
    for entity in sorted(set(a) & set(b)):
        ca, cb = a[entity], b[entity]
        out += [f"{what}: {entity} {c} in one only" for c in sorted(set(ca) ^ set(cb))]
        for column in sorted(set(ca) & set(cb)):
            if not same(ca[column], cb[column]):
                out.append(f"{what}: {entity} {column} differs ({len(ca[column])} vs {len(cb[column])} rows)")
    return out


def compare(first: Path, second: Path) -> list[str]:
    """Every difference between the two recordings' data and their blueprints."""
    diffs = differences(store_columns(first, False), store_columns(second, False), "data")
    diffs += differences(without_ids(store_columns(first, True)), without_ids(store_columns(second, True)),
                         "blueprint")
    return diffs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first", type=Path)
    parser.add_argument("second", type=Path)
    args = parser.parse_args(argv)
    diffs = compare(args.first, args.second)
    for line in diffs:
        print(line)
    print("identical" if not diffs else "different")
    return 0 if not diffs else 1


if __name__ == "__main__":
    sys.exit(main())
