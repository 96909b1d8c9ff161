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
# # The paper's generators compared on one plan
#
# The desired ZMP of the paper's Fig. 8 (walking phase times that change from step to step,
# frontal plane), given to each LIPM generator: advanced PZCSA (eq. 13-14), PZCSA (eq. 9-10),
# Kajita's preview control and Tomizuka's ZPETC. No simulation: the pattern alone, on the paper's
# LIPM (z_c = 0.814 m, T = 5 ms, N_order = 320). `humanoid-walk pattern --scenario paper-fig8`
# does the same from the command line.

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from humanoid_walk.experiments.paper_cases import METHOD_LABELS, N_ORDER, paper_case, paper_params
from humanoid_walk.pattern.offline import generate

case = paper_case("paper-fig8")
desired = case.followed()  # the desired ZMP in force at each sample
params = paper_params()
print(case.title, f"- z_u = {params.z_u:.4f}, {len(desired.t_s)} samples")

# %% [markdown]
# The tracking error in single support, the paper's figure of merit (its bound for Fig. 8 is
# `case.bound_m`). ZPETC's gain at high frequency makes its error large.

# %%
results = {}
for method in ("pzcsa", "pzcsa-basic", "preview", "zpetc"):
    pattern = generate(method, desired.zmp_xy_m, params, n_order=N_ORDER)
    err = np.abs(pattern.zmp_ref_m[:, 1] - desired.zmp_xy_m[:, 1])[desired.single_support]
    results[method] = pattern
    print(f"{METHOD_LABELS[method]:>16}: largest single-support error {1000 * err.max():8.2f} mm")

# %% [markdown]
# On the scale of the steps (0.1 m) the references lie on the desired ZMP; their errors tell
# them apart (ZPETC's, metres, is left out).

# %%
fig, ax = plt.subplots(figsize=(8, 3.5))
for method in ("pzcsa", "pzcsa-basic", "preview"):
    error_mm = 1000 * (results[method].zmp_ref_m[:, 1] - desired.zmp_xy_m[:, 1])
    ax.plot(desired.t_s, error_mm, lw=1, label=METHOD_LABELS[method])
ax.set(xlabel="t (s)", ylabel="reference - desired ZMP y (mm)", title=case.title)
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8)
out = Path("runs/examples")
out.mkdir(parents=True, exist_ok=True)
fig.savefig(out / "generators_compared.png", dpi=100, bbox_inches="tight")
print("wrote", out / "generators_compared.png")
