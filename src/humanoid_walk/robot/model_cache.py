"""An on-disk cache of derived model files (compiled MuJoCo models, joint name lists).

Entries are named by a digest of everything they were derived from (the caller's key parts), so
a stale entry is never found, only left behind; `prune` drops the least recently used ones above
a size budget. Where: `$HUMANOID_WALK_CACHE` if set (`off`, `0`, `no`, `false`, `none` or empty:
disabled), else `$XDG_CACHE_HOME/humanoid-walk`, else `~/.cache/humanoid-walk`.

The cache is an optimisation only: every failure (unwritable folder, unreadable or corrupt file)
is a miss, never an error. Files are written under a temporary name in the same folder and then
`os.replace`d, so a reader sees either no file or a complete one, also with concurrent writers.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

ENV = "HUMANOID_WALK_CACHE"


_OFF = {"", "off", "0", "no", "false", "none"}


MAX_BYTES = 1 << 30
"""Size budget of the folder's entries (Talos' compiled model is 28 MB, G1's 54 MB)."""


_TMP_MAX_AGE_S = 3600.0
"""A temporary file older than this is a writer's leftover (killed mid-write): pruned."""


def cache_dir() -> Path | None:
    """The cache folder (maybe not created yet), or None when the cache is disabled."""
    env = os.environ.get(ENV)
    if env is not None:
        return None if env.strip().lower() in _OFF else Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    if os.path.isabs(xdg):  # the XDG spec: a relative value is ignored
        return Path(xdg) / "humanoid-walk"
    try:
        return Path.home() / ".cache" / "humanoid-walk"
    except RuntimeError:  # no home directory
        return None


def digest(parts: Any) -> str:
    """A hex digest of `parts` (anything JSON can write; other objects by `repr`)."""
    text = json.dumps(parts, sort_keys=True, default=repr, separators=(",", ":"))
    return hashlib.blake2b(text.encode(), digest_size=20).hexdigest()


@functools.lru_cache(maxsize=64)
def source_digest(path: str) -> str:
    """A digest of a source file's bytes, read once per process (a builder's code is part of the
    key of what it builds; it does not change while the process runs)."""
    return hashlib.blake2b(Path(path).read_bytes(), digest_size=16).hexdigest()


def file_stamp(path: str | os.PathLike) -> list:
    """[path, size, mtime_ns] of a file, [path, None, None] when it cannot be stat'ed: a cheap
    stand-in for the content in a key."""
    try:
        st = os.stat(path)
        return [str(path), st.st_size, st.st_mtime_ns]
    except OSError:
        return [str(path), None, None]


def entry_path(name: str, key: str, suffix: str) -> Path | None:
    """The path of entry `name` with key digest `key` (None when the cache is disabled); `name`
    is made file-name safe."""
    d = cache_dir()
    if d is None:
        return None
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip(".") or "entry"
    return d / f"{safe}-{key}{suffix}"


def atomic_write(path: Path, write: Callable[[Any], None]) -> bool:
    """Create the folder, call `write(file)` on a temporary file next to `path` (opened "wb"),
    then rename it to `path`. False (and nothing left behind) when anything fails with OSError."""
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.fchmod(fd, 0o644)  # mkstemp's 0600 would hide the entry from a shared cache's other users
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, path)
        return True
    except OSError:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        return False


def touch(path: Path) -> None:
    """Mark an entry as just used (the LRU order of `prune`); silently skipped when read-only."""
    try:
        os.utime(path)
    except OSError:
        pass


def model_bytes(model: mujoco.MjModel) -> np.ndarray:
    """The model as .mjb bytes (uint8 array), as `mj_saveModel` writes them."""
    buf = np.empty(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return buf


def save_model(model: mujoco.MjModel, path: Path) -> bool:
    """Write `model` as an .mjb file at `path` atomically; False when it could not."""
    buf = model_bytes(model)
    ok = atomic_write(path, lambda f: f.write(memoryview(buf)))
    if ok:
        prune(path.parent)
    return ok


def load_model(path: Path | None) -> mujoco.MjModel | None:
    """The model in the .mjb file at `path`, or None when absent or unreadable (MuJoCo's
    warnings about a bad file are swallowed, so none is printed or logged to MUJOCO_LOG.TXT)."""
    if path is None or not os.path.isfile(path):
        return None
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda msg: None)
    try:
        model = mujoco.MjModel.from_binary_path(str(path))
    except Exception:  # ValueError from mj_loadModel; anything else is a bad file too
        return None
    finally:
        mujoco.set_mju_user_warning(previous)
    touch(path)
    return model


def save_json(obj: Any, path: Path) -> bool:
    ok = atomic_write(path, lambda f: f.write(json.dumps(obj).encode()))
    if ok:
        prune(path.parent)
    return ok


def load_json(path: Path | None) -> Any | None:
    """The JSON value in `path`, or None when absent or unreadable."""
    if path is None:
        return None
    try:
        value = json.loads(path.read_bytes())
    except (OSError, ValueError):
        return None
    touch(path)
    return value


def prune(folder: Path, max_bytes: int = MAX_BYTES) -> None:
    """Delete the least recently used entries until the folder's entries fit in `max_bytes`
    (the newest one always stays), and writers' temporary files older than an hour."""
    try:
        items = []
        now = time.time()
        with os.scandir(folder) as it:
            for e in it:
                if not e.is_file(follow_symlinks=False):
                    continue
                st = e.stat(follow_symlinks=False)
                if e.name.startswith(".") and e.name.endswith(".tmp"):
                    if now - st.st_mtime > _TMP_MAX_AGE_S:
                        _unlink(e.path)
                elif e.name.endswith((".mjb", ".json")):
                    items.append((st.st_mtime, st.st_size, e.path))
        items.sort(reverse=True)
        total = 0
        for i, (_, size, p) in enumerate(items):
            total += size
            if i > 0 and total > max_bytes:
                _unlink(p)
    except OSError:
        pass


def _unlink(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:  # gone already (another process pruned it) or read-only
        pass
