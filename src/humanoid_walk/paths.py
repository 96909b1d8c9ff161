"""Where the project's data files (robot descriptions, scene, scenarios) live at run time."""

from __future__ import annotations

from pathlib import Path


def models_dir() -> Path:
    """The `models/` folder: inside the installed wheel, or the source tree for an editable install."""
    here = Path(__file__).resolve().parent
    packaged = here / "_models"
    if packaged.is_dir():
        return packaged
    source = here.parents[1] / "models"
    if source.is_dir():
        return source
    raise FileNotFoundError(f"models folder not found (looked in {packaged} and {source})")
