"""Output files written atomically: a run folder appears whole or not at all."""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path

import numpy as np

from humanoid_walk.errors import UserError


@contextlib.contextmanager
def atomic_dir(out: Path | str, overwrite: bool = True) -> Iterator[Path]:
    """Yield a temporary folder beside `out`; on success rename it to `out`.

    On an exception the temporary folder is removed and `out` is left as it was.
    """
    out = Path(out)
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=parent))
        umask = os.umask(0)
        os.umask(umask)
        tmp.chmod(0o777 & ~umask)  # mkdtemp makes 0700; a run folder gets the usual permissions
    except OSError as exc:
        raise UserError(f"cannot write output folder {str(out)!r}: {exc.strerror or exc}") from None
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if out.exists():
        if not overwrite:
            shutil.rmtree(tmp, ignore_errors=True)
            raise UserError(f"output folder {str(out)!r} exists")
        old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=parent))
        os.replace(out, old / out.name)
        os.replace(tmp, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(tmp, out)


def atomic_write_bytes(path: Path | str, data: bytes) -> None:
    """Write a file through a temporary name and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.tmp-", dir=path.parent)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _jsonable(value):
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return _jsonable(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_json(path: Path | str, data: Mapping) -> None:
    """JSON with numpy values converted and non-finite floats written as null."""
    text = json.dumps(_jsonable(data), indent=2, sort_keys=False) + "\n"
    atomic_write_bytes(path, text.encode())


def write_parquet(path: Path | str, columns: Mapping[str, np.ndarray | list]) -> None:
    """One parquet table from equal-length columns (numeric arrays or lists of strings)."""
    import pyarrow.parquet as pq

    table = columns_table(columns)
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)


def columns_table(columns: Mapping[str, np.ndarray | list]):
    """The `pyarrow.Table` of equal-length columns, as `write_parquet` writes it."""
    import pyarrow as pa

    return pa.table({k: (np.asarray(v) if not isinstance(v, list) else v) for k, v in columns.items()})


def read_parquet(path: Path | str) -> dict[str, np.ndarray]:
    """Read a table written by `write_parquet` back as numpy columns."""
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    return {name: table.column(name).to_numpy(zero_copy_only=False) for name in table.column_names}
