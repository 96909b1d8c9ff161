"""Regenerate the README's pictures in results/readme/: Talos walking (MuJoCo, offscreen) and the
desired, reference and measured ZMP of the default run.

    python scripts/readme_figures.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from humanoid_walk.config import RunConfig  # noqa: E402
from humanoid_walk.output.video import CameraSpec, render_frame
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.runner.walk import run_walk

OUT = Path("results/readme")


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    cfg = RunConfig()  # the default run: Talos, forward, advanced PZCSA, stabilizer on
    robot = build_robot(cfg.robot, cfg)
    sc = load_scenario(cfg.scenario, robot.desc, cfg.sim.control_dt_s)
    r = run_walk(cfg, sc, robot)
    ts = r.columns
    t = ts["t"]

    # a strip of three frames in single support, mid-walk
    frames = []
    for t_pick in (4.45, 4.85, 5.25):
        k = int(np.argmin(np.abs(t - t_pick)))
        frames.append(render_frame(robot.mj.model, r.log.qpos[k], width=480, height=600,
                                   camera=CameraSpec(azimuth_deg=120, elevation_deg=-8, distance_m=3.4,
                                                     lookat_height_m=0.55)))
    plt.imsave(OUT / "talos_walking.png", np.concatenate(frames, axis=1))

    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, a, name in zip(axes, "xy", ("sagittal x", "frontal y")):
        ax.plot(t, ts[f"zmp_desired_{a}"], color="0.6", lw=2, label="desired ZMP (footsteps)")
        ax.plot(t, ts[f"zmp_ref_{a}"], color="C0", lw=1.2, label="reference ZMP (advanced PZCSA)")
        ax.plot(t, ts[f"zmp_measured_{a}"], color="C3", lw=0.8, label="measured ZMP (contact forces)")
        ax.plot(t, ts[f"com_{a}"], color="C2", lw=1, ls="--", label="CoM (simulated)")
        ax.set_ylabel(f"{name} [m]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, ncol=2, loc="upper left")
    axes[1].set_xlabel("time [s]")
    m = r.metrics
    fig.suptitle(f"Talos, forward, 16 steps of 0.2 m: ZMP error rms {1000 * m['zmp_error_rms_m']:.1f} mm, "
                 f"min single-support margin {1000 * m['zmp_margin_min_single_support_m']:.1f} mm", fontsize=10)
    fig.tight_layout()
    fig.savefig(OUT / "zmp_forward.png", dpi=110)
    print(f"wrote {OUT}/talos_walking.png and {OUT}/zmp_forward.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
