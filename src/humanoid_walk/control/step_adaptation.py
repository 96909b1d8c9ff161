"""Footstep adaptation from the measured capture point: where the next foot lands when a push
takes the robot's divergent component of motion away from the plan.

The divergent component of motion (DCM, Englsberger et al., "Three-dimensional bipedal walking
control based on divergent component of motion", IEEE T-RO 2015), xi = c + c' / omega, is the
instantaneous capture point of the LIPM (Koolen et al., "Capturability-based analysis and
control of legged locomotion, Part 1", IJRR 2012): with the ZMP held at p, xi' = omega (xi - p),
so xi runs away from p exponentially. The plan's own DCM is that of the commanded CoM of the plan
as it was before any adaptation, carried along with the support foot (the simulated sole against
the one that plan placed); the difference, the DCM offset, is what a push leaves behind.

The check (every whole-body period, from the simulated CoM position and velocity): the offset,
put on the centre of the current step's (simulated) support sole, is the *checked point*; the *capture-point
margin* is its signed distance to that sole's rectangle (positive inside). Inside, the support
foot can absorb the offset (the ZMP can move by as much, which the servos and the stabilizer do);
outside, it cannot, and the offset grows until the swing foot lands, with the ZMP at best on the
sole's edge nearest the checked point: offset(T) = e + (offset - e) exp(omega T), e the edge
point relative to the centre (the DCM solution above, `offset_at_touchdown`).

The adaptation, in single support only, moves the swinging foot by that predicted offset at
touch-down, so that the DCM meets the new foothold as the plan meant it to meet the old one,
clipped to the robot's step limits (`plan.limits.nearest_feasible_pose`) and to what the swing
can still travel; the later steps move with it (the rest of the plan is walked, shifted). The
new steps go to the pattern generator through the same replanning as the paper's sudden change
of footsteps (its Fig. 10), and the swing is re-aimed in flight from its current state
(`plan.retarget.RetargetedSwing`). The step's timing is kept: landing earlier when the limits
cut the move short (after Khadiv et al.'s step timing adaptation, IEEE T-RO 2020) was tried and
raised no push survived. What it does on the four shipped robots: results/push_map.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from humanoid_walk.config import SteppingConfig
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, other_side
from humanoid_walk.plan.limits import nearest_feasible_pose
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.retarget import RetargetedSwing
from humanoid_walk.plan.timeline import Phase
from humanoid_walk.robot.description import FootGeometry, WalkParams

QUINTIC_PEAK_SPEED = 1.875
"""Peak speed of a rest-to-rest quintic over distance h in time T, in units of h / T."""


def dcm(com_xy_m: np.ndarray, com_vel_xy_mps: np.ndarray, omega_rad_s: float) -> np.ndarray:
    """(2,) the divergent component of motion xi = c + c' / omega, metres."""
    return np.asarray(com_xy_m, dtype=float) + np.asarray(com_vel_xy_mps, dtype=float) / omega_rad_s


def _to_sole(point: np.ndarray, centre: np.ndarray, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    d = np.asarray(point, dtype=float) - centre
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def _to_world(local: np.ndarray, centre: np.ndarray, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return centre + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])


def rectangle_margin(point_xy: np.ndarray, centre_xy: np.ndarray, yaw_rad: float, length_m: float,
                     width_m: float) -> float:
    """Signed distance of a point to a length x width rectangle's boundary (centre, yaw): > 0 inside."""
    u = np.abs(_to_sole(point_xy, centre_xy, yaw_rad)) - (length_m / 2, width_m / 2)
    if (u <= 0).all():
        return float(-u.max())
    return -float(np.hypot(max(u[0], 0.0), max(u[1], 0.0)))


def nearest_in_rectangle(point_xy: np.ndarray, centre_xy: np.ndarray, yaw_rad: float, length_m: float,
                         width_m: float) -> np.ndarray:
    """(2,) the point of the rectangle nearest `point_xy` (itself when inside), world frame."""
    u = _to_sole(point_xy, centre_xy, yaw_rad)
    u = np.clip(u, (-length_m / 2, -width_m / 2), (length_m / 2, width_m / 2))
    return _to_world(u, centre_xy, yaw_rad)


def offset_at_touchdown(offset_xy_m: np.ndarray, centre_xy: np.ndarray, yaw_rad: float, foot: FootGeometry,
                        omega_rad_s: float, time_s: float) -> np.ndarray:
    """(2,) the DCM offset after `time_s` with the support's ZMP at best on the sole point nearest
    the checked point (centre + offset): e + (offset - e) exp(omega T), e that point minus the
    centre. Inside the sole, e = offset and the offset stays (the foot absorbs it)."""
    point = centre_xy + offset_xy_m
    edge = nearest_in_rectangle(point, centre_xy, yaw_rad, foot.length_m, foot.width_m) - centre_xy
    return edge + (np.asarray(offset_xy_m) - edge) * math.exp(omega_rad_s * max(time_s, 0.0))


@dataclass(frozen=True)
class CaptureCheck:
    """One period's check of the measured DCM against the current step's support sole."""

    step_index: int
    dcm_m: np.ndarray
    """(2,) measured DCM, world frame."""
    offset_m: np.ndarray
    """(2,) measured minus commanded DCM."""
    support_centre_m: np.ndarray
    """(2,) centre of the support sole (the region's centre)."""
    support_yaw_rad: float
    point_m: np.ndarray
    """(2,) the checked point: support centre + offset."""
    margin_m: float
    """Signed distance of the checked point to the support sole's boundary, > 0 inside."""


@dataclass(frozen=True)
class Adaptation:
    """New footsteps from `step_index` on, and the re-aimed swing of that step (in flight)."""

    t_s: float
    step_index: int
    steps: tuple[Footstep, ...]
    swing: RetargetedSwing
    displacement_m: np.ndarray
    """(2,) how far this adaptation moved the step (world frame)."""
    total_displacement_m: np.ndarray
    """(2,) how far the step now is from where the original plan put it."""
    reason: str


class StepAdapter:
    """The check and the adaptation of one run (remembers how far each step has been moved)."""

    def __init__(self, cfg: SteppingConfig, walk: WalkParams, foot: FootGeometry, omega_rad_s: float,
                 period_s: float) -> None:
        self.cfg = cfg
        self.walk = walk
        self.foot = foot
        self.omega = float(omega_rad_s)
        self.blend = min(1.0, float(period_s) / cfg.offset_filter_s)
        """Per-check weight of the new offset in the low-pass."""
        self.offset_m = np.zeros(2)
        """The low-passed DCM offset (measured minus commanded), metres."""
        self.support_shift_m = np.zeros(2)
        """How far the last check's support sole is from where the unadapted plan put it, metres."""
        self.moved: dict[int, np.ndarray] = {}
        """Step index -> its displacement from the original plan, metres."""

    def check(self, cur: PlanState, phase: Phase, dcm_m: np.ndarray, dcm_cmd_m: np.ndarray,
              support_m: ContactPose | None = None, nominal_support: ContactPose | None = None) -> CaptureCheck | None:
        """The check during a step (its double or single support); None outside the steps.

        `dcm_cmd_m` is the DCM of the commanded CoM of the plan *before* any adaptation, whose
        support foot for this step was `nominal_support`; `support_m` is where the support sole
        really is (the simulated one; both default to the plan's). The offset is the measured
        DCM relative to the real support foot minus the DCM that plan meant relative to its own:
        against the adapted plan's command instead, the pattern's own move onto the new
        footsteps would show as an offset the other way and call for the next adaptation, and
        a foot that landed short of its target would go unnoticed. The low-pass runs at every
        call."""
        i = phase.step_index
        planned = phase.support_pose
        if planned is None or not 0 <= i < len(cur.plan.steps):
            self._filter(np.asarray(dcm_m, dtype=float) - dcm_cmd_m)
            return None
        support = support_m or planned
        nominal = nominal_support or planned
        foot = self.foot.on(other_side(cur.plan.steps[i].side))  # the support foot's rectangle
        centre = np.array(support.sole_centre(foot))
        shift = centre - nominal.sole_centre(foot)
        self.support_shift_m = shift
        offset = self._filter(np.asarray(dcm_m, dtype=float) - dcm_cmd_m - shift)
        point = centre + offset
        margin = rectangle_margin(point, centre, support.yaw_rad, self.foot.length_m, self.foot.width_m)
        return CaptureCheck(i, np.asarray(dcm_m, dtype=float), offset, centre, support.yaw_rad, point, margin)

    def _filter(self, raw: np.ndarray) -> np.ndarray:
        self.offset_m = self.offset_m + self.blend * (raw - self.offset_m)
        return self.offset_m.copy()

    def adapt(self, cur: PlanState, phase: Phase, t_s: float, check: CaptureCheck) -> Adaptation | None:
        """New steps when the swing foot is in flight, the checked point is out of the support
        (margin under the trigger) and the wanted landing lies further out, in the same direction,
        than the step's present one by more than the tolerance; None otherwise.

        Only in single support: in the double support before a step the prediction would run over
        the whole next single support (exp(omega T) of 10 to 20) and turn the jolt of the
        touch-down into moves to the step limits; acting there too made fewer pushes survived on
        both robots. A step's displacement only grows: once moved, a footstep is not pulled back
        when the pattern's reference, replanned onto it, moves ahead of the robot for a while."""
        if phase.kind != "single" or not check.margin_m < self.cfg.trigger_margin_m:
            return None
        i = check.step_index
        t_land = float(cur.timeline.single_end_s[i])
        remaining = t_land - t_s
        if remaining < self.cfg.min_time_to_land_s:
            return None
        wanted = self.support_shift_m + offset_at_touchdown(
            check.offset_m, check.support_centre_m, check.support_yaw_rad, self.foot, self.omega, remaining)
        moved = self.moved.get(i, np.zeros(2))
        extra = wanted - moved
        if float(np.hypot(*wanted)) < float(np.hypot(*moved)) + self.cfg.retarget_tolerance_m \
                or float(wanted @ moved) < 0.0:
            return None
        reach = self.cfg.swing_speed_max_mps * remaining / QUINTIC_PEAK_SPEED
        if float(np.hypot(*extra)) > reach:
            extra = extra * (reach / float(np.hypot(*extra)))
        steps = self._shifted_steps(cur, i, extra)
        if steps is None:
            return None
        old = cur.plan.steps[i].pose
        if math.hypot(steps[0].pose.x_m - old.x_m, steps[0].pose.y_m - old.y_m) < self.cfg.retarget_tolerance_m / 2:
            return None  # held at a limit
        done = self._record(cur, i, steps)
        swing = RetargetedSwing(cur.swings[i], steps[0].pose, t_s, t_land)
        reason = (f"capture point {-check.margin_m * 1e3:.0f} mm outside the {phase.support_side} sole; "
                  f"wanted ({wanted[0] * 1e3:.0f}, {wanted[1] * 1e3:.0f}) mm from the original plan for the "
                  f"DCM predicted at touch-down in {remaining:.2f} s")
        return Adaptation(t_s, i, tuple(steps), swing, done, self.moved[i].copy(), reason)

    def _record(self, cur: PlanState, i: int, steps: list[Footstep]) -> np.ndarray:
        """Add the new steps' displacements to `moved`; returns step i's."""
        for j, st in enumerate(steps, start=i):
            old = cur.plan.steps[j].pose
            self.moved[j] = self.moved.get(j, np.zeros(2)) + (st.pose.x_m - old.x_m, st.pose.y_m - old.y_m)
        old = cur.plan.steps[i].pose
        return np.array([steps[0].pose.x_m - old.x_m, steps[0].pose.y_m - old.y_m])

    def _shifted_steps(self, cur: PlanState, i: int, shift: np.ndarray) -> list[Footstep] | None:
        """Steps i.. moved: step i by `shift`, clipped to the limits beside its support foot; the
        later ones by as much as step i really moved (the rest of the plan walked as planned from
        the new foothold), each clipped beside its new support foot."""
        plan = cur.plan
        left, right = plan.feet_before(i)
        out: list[Footstep] = []
        for st in plan.steps[i:]:
            sup = right if st.side == "left" else left
            want = replace(st.pose, x_m=st.pose.x_m + shift[0], y_m=st.pose.y_m + shift[1])
            pose = nearest_feasible_pose(want, st.side, sup, self.walk, self.foot)
            if pose is None:
                return None
            if not out:
                shift = np.array([pose.x_m - st.pose.x_m, pose.y_m - st.pose.y_m])
            out.append(Footstep(st.side, pose, st.single_support_s, st.double_support_s))
            if st.side == "left":
                left = pose
            else:
                right = pose
        return out
