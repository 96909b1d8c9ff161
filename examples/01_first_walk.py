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
# # A first walk and its ZMP
#
# Talos walks forward with the advanced PZCSA and the stabilizer (the defaults). We simulate the
# first 4 s only, so the status is `incomplete` (the plan is longer); the ZMP the generator plans
# (`zmp_ref_y`) is plotted against the ZMP measured from the contact forces (`zmp_measured_y`).
# Run it as a script (`python examples/01_first_walk.py`) or open it as a notebook with jupytext.

# %%
from pathlib import Path

import matplotlib.pyplot as plt

import humanoid_walk as hw

run = hw.run(robot="talos", scenario="forward", **{"sim.duration_s": 4.0})
print(run.status, f"{run.metrics['steps_completed']}/{run.metrics['steps_planned']} steps,",
      f"ZMP error {1000 * run.metrics['zmp_error_rms_m']:.1f} mm rms")

# %% [markdown]
# `run.timeseries` is a `pyarrow.Table`, one row per 5 ms control tick (the columns of
# timeseries.parquet, in SI units).

# %%
ts = run.timeseries
t = ts.column("t").to_numpy()
fig, ax = plt.subplots(figsize=(8, 3.5))
ax.plot(t, ts.column("zmp_desired_y").to_numpy(), label="desired (footsteps)", lw=1, color="grey")
ax.plot(t, ts.column("zmp_ref_y").to_numpy(), label="reference (pattern generator)")
ax.plot(t, ts.column("zmp_measured_y").to_numpy(), label="measured (contact forces)", lw=1)
ax.set(xlabel="t (s)", ylabel="ZMP y (m)", title="Talos forward, lateral ZMP")
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8)
out = Path("runs/examples")
out.mkdir(parents=True, exist_ok=True)
fig.savefig(out / "first_walk_zmp.png", dpi=100, bbox_inches="tight")
print("wrote", out / "first_walk_zmp.png")

# %% [markdown]
# `run.save("runs/examples/first_walk")` writes the run folder (timeseries.parquet, metrics.json,
# config.toml); `hw.load_run` reads it back.
