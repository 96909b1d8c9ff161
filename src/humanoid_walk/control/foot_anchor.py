"""IK foot targets anchored at the simulated soles, so that a creeping support foot does not
accumulate into the placement error (the stabilizer's second part).
"""

from __future__ import annotations

import numpy as np

from humanoid_walk.frames import ContactPose, wrap_angle


class FootAnchor:
    """IK foot targets anchored at the simulated soles.

    The support foot's target is the planned pose plus the measured-minus-planned (x, y, yaw),
    low-passed with time constant `tau_s`; the swing foot goes from where it really lifted off to
    the planned landing (the lift-off error fades with the minimum-jerk scaling s(u)), so it lands
    exactly on the plan. tau_s <= 0 disables the anchor (targets as planned).
    """

    def __init__(self, tau_s: float, dt_s: float) -> None:
        self.tau = float(tau_s)
        self.dt = float(dt_s)
        self.err = [np.zeros(3), np.zeros(3)]    # (x, y, yaw) measured - planned, per side
        self.lift = [np.zeros(3), np.zeros(3)]   # err at lift-off
        self.swinging = [False, False]

    def apply(self, j: int, planned_pose: ContactPose, swing_u: float | None, sole_xy_m: np.ndarray,
              sole_yaw_rad: float) -> ContactPose:
        """Corrected target of foot j (0 left, 1 right): the planned pose moved in x, y and yaw
        (its height and tilt kept). swing_u: the swing's normalised time in [0, 1], None when the
        foot is on the ground."""
        if self.tau <= 0:
            return planned_pose
        p = planned_pose
        px, py, pyaw = float(p.x_m), float(p.y_m), float(p.yaw_rad)
        if swing_u is not None:
            if not self.swinging[j]:
                self.swinging[j] = True
                self.lift[j] = self.err[j].copy()
            u = min(1.0, max(0.0, swing_u))
            fade = 1.0 - u ** 3 * (10 + u * (-15 + 6 * u))
            cx, cy, cyaw = (float(v) * fade for v in self.lift[j])
        else:
            if self.swinging[j]:
                self.swinging[j] = False
                self.err[j][:] = 0.0   # the swing ended on the planned pose
            a = self.dt / self.tau
            ex, ey, eyaw = self.err[j].tolist()
            ex += a * ((float(sole_xy_m[0]) - px) - ex)
            ey += a * ((float(sole_xy_m[1]) - py) - ey)
            eyaw += a * (wrap_angle(float(sole_yaw_rad) - pyaw) - eyaw)
            self.err[j][:] = (ex, ey, eyaw)
            cx, cy, cyaw = ex, ey, eyaw
        return ContactPose(px + cx, py + cy, pyaw + cyaw, z_m=float(p.z_m), roll_rad=p.roll_rad, pitch_rad=p.pitch_rad)
