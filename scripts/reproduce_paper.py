#!/usr/bin/env python
"""Reproduce the paper's Fig. 5, 6, 8, 9, 10 and the tracking table into results/paper/.

Same as `humanoid-walk paper --out results/paper` run from the repository root.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from humanoid_walk.cli.main import main

if __name__ == "__main__":
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(root / "results" / "paper"))
    sys.exit(main(["paper", "--out", ap.parse_args().out]))
