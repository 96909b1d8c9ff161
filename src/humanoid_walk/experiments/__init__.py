"""Many runs: grids of runs for tables, the benchmark, and the paper's reproduction.

May import every stage before it.
"""
