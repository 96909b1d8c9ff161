"""Files of the installed `example-robot-data` package, found at run time.

The package ships no Python module, only data under its cmeel prefix
(`<site-packages>/cmeel.prefix/share/example-robot-data/robots/...`). We locate that folder from
the distribution's file list (`importlib.metadata`), so no path of a particular machine is written
anywhere. URDF meshes are `package://example-robot-data/robots/...` URIs: `package://NAME/rest`
resolves to `<share>/NAME/rest`, where `<share>` is the cmeel prefix's `share` folder.
"""

from __future__ import annotations

import functools
import importlib.metadata
import re
from pathlib import Path

from humanoid_walk.errors import UserError

DISTRIBUTION = "example-robot-data"


_PACKAGE_URI = re.compile(r"package://([^/\"'\s]+)/([^\"'\s<>]*)")


@functools.cache
def share_dir() -> Path:
    """The `share` folder holding `example-robot-data/` (a cmeel prefix's `share`)."""
    try:
        dist = importlib.metadata.distribution(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise UserError(f"the Python package {DISTRIBUTION!r} is not installed "
                        f"(pip install {DISTRIBUTION})") from None
    marker = f"share/{DISTRIBUTION}/"
    for f in dist.files or ():
        s = f.as_posix()
        i = s.find(marker)
        if i >= 0:
            share = Path(dist.locate_file(s[: i + len("share")]))
            if (share / DISTRIBUTION / "robots").is_dir():
                return share.resolve()
    raise UserError(f"no share/{DISTRIBUTION}/robots folder in the installed {DISTRIBUTION} package")


def robots_dir() -> Path:
    """`<share>/example-robot-data/robots`."""
    return share_dir() / DISTRIBUTION / "robots"


def robot_file(relative: str) -> Path:
    """A file of the `robots/` folder, e.g. `talos_data/robots/talos_reduced.urdf`; UserError if absent."""
    path = robots_dir() / relative
    if not path.is_file():
        raise UserError(f"{relative!r} not found in {DISTRIBUTION} (looked in {robots_dir()})")
    return path


def resolve_package_uri(uri: str) -> Path:
    """`package://NAME/rest` -> `<share>/NAME/rest` (a plain path is returned unchanged)."""
    m = _PACKAGE_URI.fullmatch(uri)
    if m is None:
        return Path(uri)
    return share_dir() / m.group(1) / m.group(2)


def resolve_package_uris(text: str) -> str:
    """Replace every `package://NAME/rest` URI in a URDF text by the absolute file path."""
    return _PACKAGE_URI.sub(lambda m: str(share_dir() / m.group(1) / m.group(2)), text)
