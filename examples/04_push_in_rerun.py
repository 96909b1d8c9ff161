# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # A pushed walk opened in Rerun
#
# Talos walks forward and is pushed forward (250 N for 0.1 s at 6.6 s, the start of a double
# support) with footstep adaptation on: it moves a footstep to catch itself. We simulate the first
# 10 s of the walk (status `incomplete`). The command line writes the run
# folder with its recording, `recording.rrd`; the Python API records nothing.

# %%
import json
from pathlib import Path

from humanoid_walk.cli.main import main as humanoid_walk

out = Path("runs/examples")
out.mkdir(parents=True, exist_ok=True)
config = out / "push.toml"
config.write_text("""
robot = "talos"
scenario = "forward"
[stepping]
enabled = true
[push]
force_n = 250.0
duration_s = 0.1
time_s = 6.6
direction = "forward"
[sim]
duration_s = 10.0
""")
run_dir = out / "push"
code = humanoid_walk(["run", "--config", str(config), "--out", str(run_dir), "--quiet"])
assert code == 0, f"humanoid-walk run exited {code}"
metrics = json.loads((run_dir / "metrics.json").read_text())
print(metrics["status"], f"- {metrics['steps_adapted']} footstep(s) moved, recording",
      (run_dir / "recording.rrd").stat().st_size // 1024, "KiB")

# %% [markdown]
# Open it in the viewer: `humanoid-walk view runs/examples/push` (`--web` on a headless machine).
# In Jupyter, Rerun's notebook viewer shows it inline; it needs the notebook extra
# (`pip install "rerun-sdk[notebook]"`), so this cell does nothing without it or outside a notebook.

# %%
import importlib.util  # noqa: E402

in_notebook = "get_ipython" in globals()
if in_notebook and importlib.util.find_spec("rerun_notebook") is not None:
    import rerun as rr

    rr.init("pushed walk")
    rr.log_file_from_path(run_dir / "recording.rrd")
    rr.notebook_show()
else:
    print(f"open it with: humanoid-walk view {run_dir}")
