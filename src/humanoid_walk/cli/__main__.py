"""`python -m humanoid_walk.cli` runs the command line."""

import sys

from humanoid_walk.cli.main import main

sys.exit(main())
