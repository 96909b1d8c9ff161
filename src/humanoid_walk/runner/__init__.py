"""One run: the walking loop and its stages, standing, the time-series columns and the metrics, the
run result, writing a run folder, and the Python API (`python_api`, whose `run` is `hw.run`).

May import every stage before it.
"""
