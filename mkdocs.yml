# The documentation site: `pip install -e ".[docs]"`, then `mkdocs serve` (live, http://127.0.0.1:8000)
# or `mkdocs build` (into site/). tests/docs/test_site.py builds it with --strict.
site_name: humanoid-walk
site_description: Headless humanoid walking experiments - LIPM pattern generation, PlaCo whole-body IK, MuJoCo, measured ZMP, Rerun.
repo_name: humanoid-walk
docs_dir: docs
site_dir: site
strict: true
# With --strict these fail the build: a link to a missing page or anchor, a page left out of the nav.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.suggest

# Generated pages (reference/cli.md, config.md, columns.md, metrics.md) and the files of results/
# are added at build time from the code and the repository: nothing of them is copied into docs/.
hooks:
  - scripts/mkdocs_hooks.py
# `mkdocs serve` rebuilds when the code, the generators, the results or the README change too.
watch:
  - src
  - scripts
  - results
  - examples
  - README.md

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts: concepts.md
  - How-to guides:
      - Write a footstep plan: how-to/footstep-plan.md
      - Walk on stairs, slopes and stones: how-to/terrain.md
      - Add your robot from its URDF: how-to/add-robot.md
      - Run a sweep (locally, on Ray): how-to/sweep.md
      - A stability suite in CI: how-to/ci.md
      - Read results with pandas or polars: how-to/read-results.md
      - Compare runs in Rerun: how-to/compare-in-rerun.md
  - Examples: examples.md
  - Reference:
      - Python API: reference/api.md
      - Command line: reference/cli.md
      - Run configuration: reference/config.md
      - Robot, plan and sweep files: reference/files.md
      - timeseries.parquet columns: reference/columns.md
      - metrics.json fields: reference/metrics.md
  - Results:
      - Overview: results.md
      - The paper's tracking: results/paper/tracking.md
      - Walking: results/walking.md
      - New robots: results/walking_new_robots.md
      - Tracking parts: results/tracking.md
      - Terrain: results/terrain.md
      - Generators compared: results/comparison.md
      - Robustness: results/robustness.md
      - Push map: results/push_map.md
      - Stage costs: results/bench.md
      - Sweep engines: results/bench_sweep.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details
  - pymdownx.tabbed:
      alternate_style: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            separate_signature: true
            show_signature_annotations: true
            merge_init_into_class: true
            show_if_no_docstring: false
            filters: ["!^_"]
