"""One run: the walking loop and its stages, standing, the time-series columns and the metrics, the
run result and writing a run folder.

May import every stage before it.
"""
