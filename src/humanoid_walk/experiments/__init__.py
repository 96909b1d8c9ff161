"""Many runs: sweeps (sweep files, their cases and results table, the local and the Ray engines),
stability suites and their JUnit reports, grids of specs for the studies, report tables, the
benchmark, and the paper's reproduction.

May import every stage before it.
"""
