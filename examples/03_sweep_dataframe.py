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
# # A sweep into a dataframe, one metric against a parameter
#
# Three short Talos walks (the first 3 s of `forward`), each with another gain `zmp_gain` of the
# ZMP-feedback stabilizer (0: no feedback). The sweep writes one row per case to
# `results.parquet`; we read it with pyarrow (installed with the package) and, if pandas is
# installed (`pip install -e ".[analysis]"`), show it as a DataFrame too.

# %%
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import pyarrow.parquet as pq

out = Path("runs/examples")
out.mkdir(parents=True, exist_ok=True)
sweep_file = out / "zmp_gain.toml"
sweep_file.write_text("""
[base]
robot = "talos"
scenario = "forward"
"sim.duration_s" = 3.0
[grid]
"stabilizer.zmp_gain" = [0.0, 0.3, 0.6]
""")
shutil.rmtree(out / "sweep-zmp-gain", ignore_errors=True)  # a sweep refuses to overwrite (or --resume)
# `humanoid-walk sweep` as a command: its worker processes start fresh interpreters, which a
# script without an `if __name__ == "__main__"` guard would not survive in-process.
subprocess.run([sys.executable, "-m", "humanoid_walk.cli", "sweep", str(sweep_file),
                "--out", str(out / "sweep-zmp-gain"), "--workers", "1", "--quiet"], check=True)

# %%
table = pq.read_table(out / "sweep-zmp-gain" / "results.parquet")
rows = sorted(table.select(["stabilizer.zmp_gain", "status", "zmp_error_rms_m"]).to_pylist(),
              key=lambda r: r["stabilizer.zmp_gain"])
for r in rows:
    print(f"zmp_gain {r['stabilizer.zmp_gain']:.1f}: {r['status']:>10},",
          f"ZMP error {1000 * r['zmp_error_rms_m']:.1f} mm rms")
try:
    import pandas  # noqa: F401  (optional)

    print(table.to_pandas()[["stabilizer.zmp_gain", "status", "zmp_error_rms_m", "zmp_margin_min_m"]])
except ImportError:
    print("(pandas not installed: pip install -e '.[analysis]' for table.to_pandas())")

# %%
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.plot([r["stabilizer.zmp_gain"] for r in rows], [1000 * r["zmp_error_rms_m"] for r in rows], "o-")
ax.set(xlabel="stabilizer.zmp_gain", ylabel="ZMP error rms (mm)", title="Talos forward, first 3 s")
fig.savefig(out / "sweep_zmp_gain.png", dpi=100, bbox_inches="tight")
print("wrote", out / "sweep_zmp_gain.png")
