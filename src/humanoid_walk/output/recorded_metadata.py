"""The run's metadata in the recording: recording properties (`__properties/metadata`, nested keys
flattened to `a.b`), a static Markdown TextDocument at `metadata` (the JSON), and the recording's
name (robot / scenario / method / stabilizer)."""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np

from humanoid_walk.output.lazy_modules import rr

NAME_KEYS = ("robot", "scenario", "method", "stabilizer")
"""The metadata that name the recording, in this order."""


def _json_default(value: object) -> object:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


def metadata_values(meta: Mapping[str, object], prefix: str = "") -> dict[str, object]:
    """Flatten nested metadata to `a.b` keys with str/int/float/bool values (others as JSON text)."""
    out: dict[str, object] = {}
    for key, value in meta.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(metadata_values(value, prefix=f"{name}."))
            continue
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, (bool, int, float, str)):
            out[name] = value
        else:
            out[name] = json.dumps(value, default=_json_default)
    return out


def log_metadata(rec: rr.RecordingStream, meta: Mapping[str, object]) -> None:
    """The metadata as properties and as a document; the recording named after the run."""
    values = metadata_values(meta)
    if values:
        rec.send_property("metadata", rr.AnyValues(**values))
    text = "# Run metadata\n\n```json\n" + json.dumps(meta, indent=2, default=_json_default) + "\n```\n"
    rec.log("metadata", rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN), static=True)
    name = " / ".join(str(meta[k]) for k in NAME_KEYS if k in meta)
    if name:
        rec.send_recording_name(name)
