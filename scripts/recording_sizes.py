"""What each part of a recording costs on disk: its chunks written alone as an .rrd (compressed as
the recording is), grouped by entity path prefix.

    python scripts/recording_sizes.py RUN_DIR_OR_RRD [--depth 2]

Prints a Markdown table, largest first; the parts add up to about the file's size (each part file
has its own small header).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

GEOMETRY = ("Mesh3D:", "Boxes3D:", "Ellipsoids3D:", "Capsules3D:", "Cylinders3D:")


def group_of(entity: str, components: list[str], depth: int) -> str:
    """The entity's group: its first `depth` path parts; the robot split into its meshes (static)
    and its body poses (per tick)."""
    parts = entity.strip("/").split("/")
    if parts[:2] == ["world", "robot"]:
        return "world/robot (meshes)" if any(c.startswith(GEOMETRY) for c in components) else "world/robot (poses)"
    return "/".join(parts[:depth])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="a run folder or a .rrd file")
    ap.add_argument("--depth", type=int, default=2, help="entity path parts per group (default 2)")
    a = ap.parse_args(argv)

    from rerun.chunk import ChunkStore, RrdReader

    from humanoid_walk.cli.view import recording_path

    path = recording_path(a.run)
    groups: dict[str, list] = defaultdict(list)
    for chunk in RrdReader(path).stream():
        groups[group_of(chunk.entity_path, chunk.to_record_batch().schema.names, a.depth)].append(chunk)
    sizes = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, chunks) in enumerate(groups.items()):
            part = Path(tmp) / f"{i}.rrd"
            ChunkStore.from_chunks(chunks).write_rrd(part, application_id="sizes", recording_id=str(i))
            sizes[name] = part.stat().st_size
    total = path.stat().st_size
    print(f"{path}: {total / 1e6:.1f} MB\n\n| entities | MB | share |\n|---|---:|---:|")
    for name, size in sorted(sizes.items(), key=lambda kv: -kv[1]):
        print(f"| `{name}` | {size / 1e6:.2f} | {100 * size / total:.0f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
