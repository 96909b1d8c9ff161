"""Files of the installed `example-robot-data` package, found at run time.

The package ships no Python module, only data under its cmeel prefix
(`<site-packages>/cmeel.prefix/share/example-robot-data/robots/...`). We locate that folder from
the distribution's file list (`importlib.metadata`), so no path of a particular machine is written
anywhere. URDF meshes are `package://example-robot-data/robots/...` URIs, written with any
number of slashes after `package:` (`package:///NAME/rest` too). `package://NAME/rest` resolves,
first existing wins, to `<pkg>/rest` where `<pkg>` is a folder above the URDF named NAME or holding
a `package.xml` whose `<name>` is NAME (the URDF's own package), then `<share>/NAME/rest` (`<share>`:
the cmeel prefix's `share` folder), then `<share>/example-robot-data/robots/NAME/rest`; when none
exists, the `<share>` one (so the error names a path).
"""

from __future__ import annotations

import functools
import importlib.metadata
import re
from pathlib import Path

from humanoid_walk.errors import UserError

DISTRIBUTION = "example-robot-data"


_PACKAGE_URI = re.compile(r"package:/+([^/\"'\s]+)/([^\"'\s<>]*)")
_PACKAGE_NAME = re.compile(r"<name>\s*([^<\s]+)\s*</name>")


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


def resolve_package_uri(uri: str, urdf_folder: Path | None = None) -> Path:
    """`package://NAME/rest` (any number of slashes) -> the file of the module docstring; a plain
    path is returned unchanged. `urdf_folder`: the URDF's folder, for its own package."""
    m = _PACKAGE_URI.fullmatch(uri)
    if m is None:
        return Path(uri)
    return _package_file(m.group(1), m.group(2), urdf_folder)


def resolve_package_uris(text: str, urdf_folder: Path | None = None) -> str:
    """Replace every `package://NAME/rest` URI in a URDF text by the absolute file path."""
    return _PACKAGE_URI.sub(lambda m: str(_package_file(m.group(1), m.group(2), urdf_folder)), text)


def _package_file(name: str, rest: str, urdf_folder: Path | None) -> Path:
    own = next((p / rest for p in _own_package_dirs(name, urdf_folder) if (p / rest).is_file()), None)
    if own is not None:
        return own
    shared = [share_dir() / name / rest, robots_dir() / name / rest]
    return next((c for c in shared if c.is_file()), shared[0])


def _own_package_dirs(name: str, urdf_folder: Path | None) -> list[Path]:
    """The folders above (and at) `urdf_folder` that are the package NAME."""
    if urdf_folder is None:
        return []
    out = []
    for folder in (urdf_folder.resolve(), *urdf_folder.resolve().parents):
        if folder.name == name or _package_xml_name(folder) == name:
            out.append(folder)
    return out


@functools.cache
def _package_xml_name(folder: Path) -> str:
    try:
        m = _PACKAGE_NAME.search((folder / "package.xml").read_text())
    except OSError:
        return ""
    return m.group(1) if m else ""
