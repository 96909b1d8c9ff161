"""mkdocs hooks of the documentation site (mkdocs.yml `hooks:`).

`on_files` adds, at build time and without writing into docs/:
- the reference pages generated from the code (`docs_reference.PAGES`: command line from the
  argparse parser, config.toml from the config dataclasses, parquet columns, metrics);
- the tables and figures of results/ (`results/**/*.md`, `*.png`), served at the same paths as in
  the repository, so that the pages show the files the README shows.
"""

from __future__ import annotations

import sys
from pathlib import Path

from mkdocs.structure.files import File, Files

sys.path.insert(0, str(Path(__file__).parent))

import docs_reference  # noqa: E402

RESULT_SUFFIXES = (".md", ".png")


def on_files(files: Files, config) -> Files:
    root = Path(config["config_file_path"]).parent
    for path, make in docs_reference.PAGES.items():
        files.append(File.generated(config, path, content=make()))
    for path in sorted((root / "results").rglob("*")):
        if path.suffix in RESULT_SUFFIXES:
            files.append(File(path.relative_to(root).as_posix(), src_dir=str(root), dest_dir=config["site_dir"],
                              use_directory_urls=config["use_directory_urls"]))
    return files
