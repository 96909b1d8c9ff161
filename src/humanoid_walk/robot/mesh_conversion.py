"""Meshes MuJoCo cannot read (Collada `.dae`), converted once to binary STL.

MuJoCo decodes STL, OBJ and MSH only, while many shipped URDFs (Romeo, iCub) use Collada. A
Collada file is read with trimesh (through pycollada), its scene graph flattened into one
triangle mesh, and rewritten in the URDF's convention: metres and z up. Collada states both in
its `<asset>`: `<unit meter="...">` (default 1) and `<up_axis>` (default `Y_UP`); trimesh
applies neither, so they are applied here (a converter that ignores `up_axis` lays a `Y_UP`
mesh on its back).

Converted files are named by a digest of the source file's stamp and this module's rules, in
the model cache's `meshes/` folder (or a temporary folder when the cache is off), so each file
is converted once per machine. A file that cannot be read gives None: the caller drops that
visual geom and says so, rather than failing the whole model over a picture.
"""

from __future__ import annotations

import hashlib
import tempfile
from functools import cache
from pathlib import Path

import numpy as np

from humanoid_walk.robot import model_cache

CONVERTED_SUFFIXES = (".dae",)
"""Mesh file types this module converts (case-insensitive)."""

RULES_VERSION = 1
"""Bump when the conversion writes something different for the same source file."""

_UP_AXIS_TO_Z_UP = {
    "Z_UP": np.eye(3),
    "Y_UP": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),  # (x, y, z) -> (x, -z, y)
    "X_UP": np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),  # x up: a turn about y
}


def needs_conversion(path: str | Path) -> bool:
    return str(path).lower().endswith(CONVERTED_SUFFIXES)


def collada_frame(path: str | Path) -> tuple[str, float]:
    """(up_axis, metres per unit) of a Collada file's `<asset>` (defaults `Y_UP`, 1.0)."""
    import collada

    doc = collada.Collada(str(path), ignore=[collada.common.DaeUnsupportedError,
                                             collada.common.DaeBrokenRefError])
    up = (doc.assetInfo.upaxis or "Y_UP").upper()
    unit = float(doc.assetInfo.unitmeter or 1.0)
    return up, unit


def collada_vertices_faces(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """The triangles of a Collada file in metres, z up: (vertices (n, 3), faces (m, 3))."""
    import trimesh

    up, unit = collada_frame(path)
    if up not in _UP_AXIS_TO_Z_UP:
        raise ValueError(f"unknown up_axis {up!r}")
    mesh = trimesh.load(str(path), force="mesh", process=False)
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError("no triangles")
    vertices = (np.asarray(mesh.vertices, dtype=float) * unit) @ _UP_AXIS_TO_Z_UP[up].T
    return vertices, np.asarray(mesh.faces, dtype=np.int64)


def write_binary_stl(path: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    """A binary STL of the triangles (normals from the vertex order), written atomically."""
    tri = vertices[faces].astype(np.float32)
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    record = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["n"], record["v"] = normals, tri
    header = b"humanoid-walk mesh conversion".ljust(80, b" ")
    payload = header + np.uint32(len(tri)).tobytes() + record.tobytes()
    if not model_cache.atomic_write(path, lambda f: f.write(payload)):
        raise OSError(f"cannot write {path}")


@cache
def _scratch_dir() -> Path:
    """Where converted meshes go when the model cache is off (removed with the process's /tmp)."""
    return Path(tempfile.mkdtemp(prefix="humanoid-walk-meshes-"))


def converted_path(source: str | Path) -> Path:
    """The path the STL of `source` has (or will have)."""
    key = model_cache.digest({"rules": RULES_VERSION, "source": model_cache.file_stamp(source),
                              "module": hashlib.blake2b(Path(__file__).read_bytes(), digest_size=8).hexdigest()})
    folder = model_cache.cache_dir()
    folder = _scratch_dir() if folder is None else folder / "meshes"
    return folder / f"{Path(source).stem}-{key[:16]}.stl"


def convert_mesh(source: str | Path) -> tuple[Path | None, str]:
    """(STL path, "") for a convertible mesh, converting it unless already done; (None, why)
    when it cannot be read."""
    target = converted_path(source)
    if target.is_file():
        return target, ""
    try:
        vertices, faces = collada_vertices_faces(source)
        write_binary_stl(target, vertices, faces)
    except Exception as exc:  # any reader failure means: this mesh cannot be shown
        return None, f"{type(exc).__name__}: {exc}".strip()
    return target, ""
