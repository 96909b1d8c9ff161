"""Contact measurement: the CoP of a wrench, the wrench in a sole's frame, the ZMP on a stated
plane, per tick (`tick_contacts` + `support_polygon` + `signed_margin`) on known wrenches and on
a standing robot, and the vectorised series against the per-tick functions."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.measure.contact import (
    SUPPORT_LABELS,
    ZmpSeries,
    cop_from_wrench,
    foot_wrenches,
    measure_zmp_series,
    moment_about_origin,
    sole_cop,
    tick_contacts,
    wrench_in_sole,
)
from humanoid_walk.measure.support_polygon import signed_margin, support_polygon
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.robot.mujoco_model import build_mj_model
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.sim.simulation import Simulation
from tests.sway import ROLL
from tests.ticks import Ticks

FOOT = FootGeometry(length_m=0.2, width_m=0.1, offset_x_m=0.02)


@pytest.fixture(scope="module", params=["talos", "g1"])
def mj(request):
    return build_mj_model(robots.load_robot(request.param))


def _rot(yaw, roll=0.0, pitch=0.0):
    cy, sy = np.cos(yaw), np.sin(yaw)
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1.0]])
    ry = np.array([[cp, 0, sp], [0, 1.0, 0], [-sp, 0, cp]])
    rx = np.array([[1.0, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def _state(force, moment, pos, rot) -> SimpleNamespace:
    return SimpleNamespace(foot_force_N=np.asarray(force, float), foot_moment_Nm=np.asarray(moment, float),
                           sole_pos_m=np.asarray(pos, float), sole_rot=np.asarray(rot, float))


def _step(ticks: Ticks, q) -> SimpleNamespace:
    """One tick of `ticks` with targets q: its row's wrenches, sole poses, CoM, time and fall."""
    k = ticks.step(q)
    tr = ticks.trace
    force, moment = foot_wrenches(tr.contact_row(k))
    return SimpleNamespace(foot_force_N=force, foot_moment_Nm=moment, sole_pos_m=tr.sole_pos_m[k],
                           sole_rot=tr.sole_rot[k], com_m=tr.com_m[k], t_s=float(tr.t_s[k]), fall=ticks.fall)


def _measure(st, foot: FootGeometry, fz_min: float = 5.0) -> SimpleNamespace:
    """The per-tick reference: `tick_contacts`, the support label, `support_polygon` and
    `signed_margin` of one tick's wrenches and sole poses."""
    c = tick_contacts(st.foot_force_N, st.foot_moment_Nm, fz_min)
    fzl, fzr = float(c.force_N[0, 2]), float(c.force_N[1, 2])
    in_contact = np.array([fzl > fz_min, fzr > fz_min])
    poly = support_polygon(st.sole_pos_m, st.sole_rot, foot, in_contact)
    return SimpleNamespace(zmp_xy_m=c.zmp_xy_m, cop_xy_m=c.cop_xy_m, fz_left_N=fzl, fz_right_N=fzr,
                           in_contact=in_contact, support=SUPPORT_LABELS[int(in_contact[0]) + 2 * int(in_contact[1])],
                           polygon_xy_m=poly, margin_m=signed_margin(c.zmp_xy_m, poly))


def _same_nan(a, b, tol=0.0):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    assert np.array_equal(np.isnan(a), np.isnan(b))
    ok = ~np.isnan(a)
    assert np.all(np.abs(a[ok] - b[ok]) <= tol), np.abs(a[ok] - b[ok]).max()


def _compare(force, moment, pos, rot, foot, fz_min=5.0) -> ZmpSeries:
    """Batch against per tick, tick by tick. Returns the series."""
    s = measure_zmp_series(force, moment, pos, rot, foot, fz_min)
    n = len(force)
    assert s.zmp_xy_m.shape == (n, 2) and s.cop_xy_m.shape == (n, 2, 2) and s.polygon_xy_m.shape == (n, 8, 2)
    assert len(s.support) == n
    for i in range(n):
        z = _measure(_state(force[i], moment[i], pos[i], rot[i]), foot, fz_min)
        _same_nan(s.zmp_xy_m[i], z.zmp_xy_m)  # the same float operations: equal to the bit
        _same_nan(s.cop_xy_m[i], z.cop_xy_m)
        assert s.fz_N[i].tolist() == [z.fz_left_N, z.fz_right_N]
        assert s.in_contact[i].tolist() == z.in_contact.tolist()
        assert s.support[i] == z.support
        # the same vertices in the same (CCW) order, to the bit
        assert np.array_equal(s.polygon(i), z.polygon_xy_m), (i, s.polygon(i), z.polygon_xy_m)
        assert int(s.polygon_count[i]) == len(z.polygon_xy_m)
        assert np.isnan(s.polygon_xy_m[i, len(z.polygon_xy_m):]).all()
        _same_nan(s.margin_m[i], z.margin_m, tol=1e-12)
    return s


def test_random_configurations_match_per_tick():
    rng = np.random.default_rng(20240611)
    n = 3000
    pos = np.zeros((n, 2, 3))
    pos[:, :, :2] = rng.uniform(-0.3, 0.3, (n, 2, 2))
    pos[:, :, 2] = rng.uniform(-0.01, 0.01, (n, 2))
    close = rng.random(n) < 0.4  # overlapping feet, one often inside the other's hull
    pos[close, 1, :2] = pos[close, 0, :2] + rng.uniform(-0.08, 0.08, (close.sum(), 2))
    yaw = rng.uniform(-np.pi, np.pi, (n, 2))
    tilt = rng.normal(0.0, 0.03, (n, 2, 2))
    nested = rng.random(n) < 0.1  # the right foot, tilted, at the left one's place: inside it
    pos[nested, 1] = pos[nested, 0]
    yaw[nested, 1] = yaw[nested, 0]
    tilt[nested, 0] = 0.0
    pitch = rng.choice([-1.0, 1.0], nested.sum()) * rng.uniform(0.02, 0.05, nested.sum())
    tilt[nested, 1] = np.stack([0.5 * pitch, pitch], axis=1)  # (roll < pitch: strictly inside)
    rot = np.array([[_rot(yaw[i, k], *tilt[i, k]) for k in range(2)] for i in range(n)])
    fz = rng.choice([-20.0, 0.0, 3.0, 5.0, 50.0, 400.0], (n, 2)) * rng.uniform(0.5, 1.5, (n, 2))
    fz[rng.random((n, 2)) < 0.1] = 5.0  # exactly the threshold: not in contact
    force = np.concatenate([rng.normal(0, 20, (n, 2, 2)), fz[:, :, None]], axis=2)
    moment = rng.normal(0, 30, (n, 2, 3))
    s = _compare(force, moment, pos, rot, FOOT)
    assert set(s.support) == {"none", "left", "right", "double"}
    double = s.in_contact.all(axis=1)
    assert (s.polygon_count[double & nested] == 4).all()  # the outer rectangle alone
    assert set(s.polygon_count[double & ~nested].tolist()) >= {5, 6, 7, 8}
    margins = s.margin_m[np.isfinite(s.margin_m)]
    assert (margins > 0).any() and (margins < 0).any()
    nan_zmp_with_polygon = np.isnan(s.zmp_xy_m[:, 0]) & (s.polygon_count > 0)
    assert nan_zmp_with_polygon.any() and np.isnan(s.margin_m[nan_zmp_with_polygon]).all()


def _wrench_at(points_xy, fz):
    """Forces (2, 3) and moments about the origin (2, 3) of vertical forces fz at points on z = 0."""
    f = np.zeros((2, 3))
    f[:, 2] = fz
    p = np.zeros((2, 3))
    p[:, :2] = points_xy
    return f, np.cross(p, f)


EDGE_CASES = {
    # name: (left pos, right pos, left yaw, right yaw, left tilt (roll, pitch), right tilt, fz, zmp-ish points)
    "no contact": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (0.0, 0.0), ((0, 0.1), (0, -0.1))),
    "below threshold": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (4.0, 5.0), ((0, 0.1), (0, -0.1))),
    "negative total": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (30.0, -40.0), ((0, 0.1), (0, -0.1))),
    "polygon but no zmp": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (8.0, -4.0), ((0, 0.1), (0, -0.1))),
    "left only": ((0.1, 0.1), (0, -0.1), 0.3, 0, (0, 0), (0, 0), (300.0, 2.0), ((0.1, 0.12), (0, -0.1))),
    "right only": ((0.1, 0.1), (0, -0.1), 0, -0.4, (0, 0), (0, 0), (0.0, 300.0), ((0.1, 0.1), (0.3, -0.1))),
    "side by side (collinear edges)": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (200.0, 300.0),
                                       ((0.02, 0.1), (0.02, -0.1))),
    "touching (duplicate corners)": ((0, 0.05), (0, -0.05), 0, 0, (0, 0), (0, 0), (200.0, 300.0),
                                     ((0, 0.05), (0, -0.05))),
    "same place (all duplicates)": ((0.1, 0.1), (0.1, 0.1), 0, 0, (0, 0), (0, 0), (200.0, 300.0),
                                    ((0.1, 0.1), (0.1, 0.1))),
    "shifted copy": ((0, 0), (0.01, 0.01), 0, 0, (0, 0), (0, 0), (200.0, 300.0), ((0, 0), (0.01, 0.01))),
    "nested (tilted foot inside)": ((0.1, 0.1), (0.1, 0.1), 0.3, 0.3, (0, 0), (0.02, 0.04), (200.0, 300.0),
                                    ((0.1, 0.1), (0.1, 0.1))),
    "overlapping crossed": ((0, 0), (0.0, 0.0), 0, np.pi / 2, (0, 0), (0, 0), (200.0, 300.0),
                            ((0.02, 0), (0, 0.02))),
    "in line (heel to toe)": ((0.2, 0.0), (0, 0.0), 0, 0, (0, 0), (0, 0), (200.0, 300.0),
                              ((0.22, 0), (0.02, 0))),
    "yawed and tilted": ((0.1, 0.12), (-0.05, -0.1), 0.4, -0.2, (0.02, -0.01), (-0.03, 0.02), (250.0, 350.0),
                         ((0.1, 0.1), (0, -0.1))),
    "same yaw, offset": ((0.1, 0.1), (-0.1, -0.1), np.pi / 4, np.pi / 4, (0, 0), (0, 0), (250.0, 350.0),
                         ((0.1, 0.1), (-0.1, -0.1))),
    "zmp far outside (to a corner)": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (100.0, 100.0),
                                      ((1.0, 1.0), (1.0, 1.0))),
    "zmp on an edge": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (100.0, 100.0),
                       ((0.12, 0.1), (0.12, -0.1))),
    "zmp on a vertex": ((0, 0.1), (0, -0.1), 0, 0, (0, 0), (0, 0), (100.0, 100.0),
                        ((0.12, 0.15), (0.12, 0.15))),
}


def _edge_case_arrays():
    force, moment, pos, rot = [], [], [], []
    for lp, rp, ly, ry, lt, rt, fz, pts in EDGE_CASES.values():
        f, m = _wrench_at(np.array(pts, float), np.array(fz))
        force.append(f)
        moment.append(m)
        pos.append([[lp[0], lp[1], 0.0], [rp[0], rp[1], 0.0]])
        rot.append([_rot(ly, *lt), _rot(ry, *rt)])
    return np.array(force), np.array(moment), np.array(pos), np.array(rot)


def test_edge_cases_match_per_tick():
    force, moment, pos, rot = _edge_case_arrays()
    s = _compare(force, moment, pos, rot, FOOT)
    got = dict(zip(EDGE_CASES, range(len(EDGE_CASES))))
    assert s.support[got["no contact"]] == "none" and s.polygon_count[got["no contact"]] == 0
    assert np.isnan(s.zmp_xy_m[got["no contact"]]).all() and np.isnan(s.margin_m[got["no contact"]])
    assert np.isnan(s.zmp_xy_m[got["negative total"]]).all()
    i = got["polygon but no zmp"]
    assert s.support[i] == "left" and s.polygon_count[i] == 4 and np.isnan(s.margin_m[i])
    assert s.support[got["left only"]] == "left" and s.support[got["right only"]] == "right"
    # collinear and duplicate corners are dropped: two aligned rectangles give a 4-vertex hull
    for name in ("side by side (collinear edges)", "touching (duplicate corners)", "same place (all duplicates)",
                 "in line (heel to toe)"):
        assert s.polygon_count[got[name]] == 4, name
    assert s.polygon_count[got["shifted copy"]] == 6
    i = got["nested (tilted foot inside)"]  # the hull is the flat (left) foot's rectangle
    assert s.polygon_count[i] == 4
    assert sorted(map(tuple, s.polygon(i))) == sorted(map(tuple, support_polygon(pos[i], rot[i], FOOT, [1, 0])))
    assert s.polygon_count[got["overlapping crossed"]] == 8
    assert s.margin_m[got["zmp on an edge"]] == pytest.approx(0.0, abs=1e-15)
    assert s.margin_m[got["zmp on a vertex"]] == pytest.approx(0.0, abs=1e-15)
    assert s.margin_m[got["zmp far outside (to a corner)"]] == pytest.approx(-np.hypot(0.88, 0.85))
    area = [0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
            for p in (s.polygon(k) for k in range(len(EDGE_CASES))) if len(p) >= 3]
    assert min(area) > 0  # counter-clockwise


def test_margins_of_a_zmp_swept_across_both_feet():
    """Independent numbers: two aligned feet side by side, ZMP swept along y across the gap."""
    foot = FootGeometry(length_m=0.2, width_m=0.1)
    ys = np.linspace(-0.3, 0.3, 61)
    n = len(ys)
    pos = np.tile(np.array([[0.0, 0.1, 0.0], [0.0, -0.1, 0.0]]), (n, 1, 1))
    rot = np.tile(np.eye(3), (n, 2, 1, 1))
    force = np.tile(np.array([[0, 0, 200.0], [0, 0, 200.0]]), (n, 1, 1))
    moment = np.zeros((n, 2, 3))
    moment[:, :, 0] = ys[:, None] * 200.0  # M_x = p_y f_z per foot: ZMP at (0, ys)
    s = _compare(force, moment, pos, rot, foot)
    assert s.zmp_xy_m[:, 1] == pytest.approx(ys)
    # the hull: |x| <= 0.1, |y| <= 0.15; outside, the distance to the side edge
    assert s.margin_m == pytest.approx(np.minimum(0.1, 0.15 - np.abs(ys)), abs=1e-12)
    assert (s.polygon_count == 4).all()


def test_bad_shapes_raise_user_error():
    force, moment, pos, rot = _edge_case_arrays()
    with pytest.raises(UserError, match="sole_rot"):
        measure_zmp_series(force, moment, pos, rot[:, :, :2], FOOT)
    with pytest.raises(UserError, match="tick counts"):
        measure_zmp_series(force, moment[:-1], pos, rot, FOOT)


@pytest.mark.sim
def test_simulated_ticks_match__measure():
    robot = build_robot("talos")
    sim = Simulation(robot.mj, 0.005)
    ticks = Ticks(sim)
    hold = robot.mj.nominal_ctrl
    states = [_step(ticks, hold) for _ in range(200)]
    s = measure_zmp_series(np.array([st.foot_force_N for st in states]),
                           np.array([st.foot_moment_Nm for st in states]),
                           np.array([st.sole_pos_m for st in states]),
                           np.array([st.sole_rot for st in states]), robot.desc.foot)
    for i, st in enumerate(states):
        z = _measure(st, robot.desc.foot)
        _same_nan(s.zmp_xy_m[i], z.zmp_xy_m)
        _same_nan(s.cop_xy_m[i], z.cop_xy_m)
        assert s.support[i] == z.support
        assert np.array_equal(s.polygon(i), z.polygon_xy_m)
        assert np.array_equal(s.polygon(i), support_polygon(st.sole_pos_m, st.sole_rot, robot.desc.foot,
                                                            z.in_contact))
        _same_nan(s.margin_m[i], signed_margin(z.zmp_xy_m, z.polygon_xy_m), tol=1e-12)
    assert s.support[-1] == "double" and s.margin_m[-1] > 0.02  # standing: ZMP well inside


def test_cop_of_a_known_wrench_includes_tangential_forces():
    f = np.array([30.0, -20.0, 500.0])
    for p in (np.array([0.1, -0.05, 0.0]), np.array([0.1, -0.05, 0.02])):
        moment = np.cross(p, f) + np.array([0, 0, 3.0])  # a yaw torque does not move the CoP
        cop = cop_from_wrench(f, moment)
        # the line of action pierces z = 0 at p - p_z f / f_z
        assert cop == pytest.approx(p[:2] - p[2] * f[:2] / f[2], abs=1e-12)
    assert np.isnan(cop_from_wrench(np.array([1.0, 0, 0]), np.zeros(3))).all()


def test_margin_changes_sign_when_the_zmp_leaves_the_polygon():
    foot = FootGeometry(length_m=0.2, width_m=0.1)
    pos = np.array([[0.0, 0.1, 0.0], [0.0, -0.1, 0.0]])
    rot = np.stack([np.eye(3), np.eye(3)])
    margins, labels = [], []
    for x in np.linspace(0.0, 0.2, 21):  # move the left foot's CoP forward past its toe
        f = np.array([[0, 0, 400.0], [0, 0, 0.0]])
        p = np.array([x, 0.1, 0.0])
        m = np.stack([np.cross(p, f[0]), np.zeros(3)])
        z = _measure(_state(f, m, pos, rot), foot)
        assert z.zmp_xy_m == pytest.approx([x, 0.1])
        margins.append(z.margin_m)
        labels.append(z.support)
    assert set(labels) == {"left"}
    margins = np.array(margins)
    assert margins[0] == pytest.approx(0.05) and margins[-1] == pytest.approx(-0.1)
    assert np.all(np.diff(margins[5:]) < 0)
    assert margins[9] > 0 > margins[11] and abs(margins[10]) < 1e-12  # the toe is at x = 0.1
    none = _measure(_state(np.zeros((2, 3)), np.zeros((2, 3)), pos, rot), foot)
    assert none.support == "none" and np.isnan(none.zmp_xy_m).all() and np.isnan(none.margin_m)


@pytest.mark.sim
def test_standing_still_zmp_is_the_com_projection(mj):
    sim = Simulation(mj, 0.005)
    ticks = Ticks(sim)
    hold = sim.data.ctrl.copy()
    for _ in range(400):
        st = _step(ticks, hold)
    for _ in range(200):  # t in [2, 3] s
        st = _step(ticks, hold)
        z = _measure(st, mj.desc.foot)
        assert np.abs(z.zmp_xy_m - st.com_m[:2]).max() < 0.002
        assert (z.fz_left_N + z.fz_right_N) == pytest.approx(mj.mass_kg * 9.81, rel=0.005)
        assert z.support == "double" and z.margin_m > 0.02
        for i in (0, 1):  # each foot's CoP lies on its own sole
            own = support_polygon(st.sole_pos_m, st.sole_rot, mj.desc.foot, [i == 0, i == 1])
            assert signed_margin(z.cop_xy_m[i], own) > 0


@pytest.mark.sim
def test_shifting_the_com_over_one_foot_moves_the_zmp_there(mj):
    """Roll hips and ankles until the simulated CoM is over the left foot (closed loop on the
    measured CoM, slowly), hold, and check the measured ZMP: on the left sole, under the CoM;
    its margin to the left foot's rectangle goes from negative (between the feet) to positive."""
    sim = Simulation(mj, 0.005)
    ticks = Ticks(sim)
    foot = mj.desc.foot
    hips, ankles = ROLL[mj.desc.name]
    ih, ia = mj.joint_index(hips), mj.joint_index(ankles)
    hold = sim.data.ctrl.copy()
    for _ in range(200):
        st = _step(ticks, hold)

    def left_margin(state, z):
        return signed_margin(z.zmp_xy_m, support_polygon(state.sole_pos_m, state.sole_rot, foot, [True, False]))

    z = _measure(st, foot)
    start_margin = left_margin(st, z)
    inside = {"talos": 0.03, "g1": 0.015}[mj.desc.name]
    target = st.sole_pos_m[0, 1] - foot.width_m / 2 + inside
    delta, margins = 0.0, [start_margin]
    while st.com_m[1] < target and st.t_s < 8.0:
        delta -= 0.0004  # rad per tick
        q = hold.copy()
        q[ih] += delta
        q[ia] -= delta
        st = _step(ticks, q)
        margins.append(left_margin(st, _measure(st, foot)))
    assert st.com_m[1] >= target
    for _ in range(400):  # hold 2 s
        st = _step(ticks, q)
    z = _measure(st, foot)
    assert st.fall is None
    assert start_margin < -0.01 < 0.005 < left_margin(st, z)
    assert np.abs(z.zmp_xy_m - st.com_m[:2]).max() < 0.002
    assert z.fz_left_N > 1.3 * z.fz_right_N  # (the split between two flat feet is not the lever rule)
    margins = np.array(margins)
    crossing = np.flatnonzero(np.diff(np.sign(margins)) > 0)
    assert len(crossing) >= 1  # the sign change is observed on the way


def test_the_moment_about_the_origin_of_a_force_at_a_point():
    # 100 N up at (0.2, -0.1, 0): M = p x f = (-0.1 * 100, -0.2 * 100, 0) plus the torque about p
    m = moment_about_origin(np.array([0.0, 0.0, 2.0]), np.array([0.2, -0.1, 0.0]), np.array([0.0, 0.0, 100.0]))
    assert m.tolist() == pytest.approx([-10.0, -20.0, 2.0])
    rows = np.zeros((2, 10))
    rows[0, 1:4], rows[0, 7:10] = [0, 0, 100.0], [0.2, -0.1, 0.0]
    force, moment = foot_wrenches(rows)
    assert force[0].tolist() == [0, 0, 100.0] and moment[0].tolist() == pytest.approx([-10.0, -20.0, 0.0])
    assert cop_from_wrench(force[0], moment[0]).tolist() == pytest.approx([0.2, -0.1])


def test_the_zmp_on_a_raised_plane():
    """A force along a slanted line: the plane z = h is pierced at p + (h - p_z) f / f_z."""
    f = np.array([40.0, -30.0, 400.0])
    p = np.array([0.1, 0.05, 0.0])
    m = np.cross(p, f)
    for h in (0.0, 0.15, -0.2):
        want = p[:2] + (h - p[2]) * f[:2] / f[2]
        assert cop_from_wrench(f, m, plane_z_m=h) == pytest.approx(want, abs=1e-12)
        c = tick_contacts(np.stack([f, np.zeros(3)]), np.stack([m, np.zeros(3)]), plane_z_m=h)
        assert c.zmp_xy_m == pytest.approx(want, abs=1e-12) and c.cop_xy_m[0] == pytest.approx(want, abs=1e-12)
        assert np.isnan(c.cop_xy_m[1]).all()
        s = measure_zmp_series(np.stack([f, np.zeros(3)])[None], np.stack([m, np.zeros(3)])[None],
                               np.zeros((1, 2, 3)), np.tile(np.eye(3), (1, 2, 1, 1)), FOOT, plane_z_m=h)
        assert s.zmp_xy_m[0] == pytest.approx(want, abs=1e-12) and s.plane_z_m == h


def test_a_plane_height_per_tick_is_each_ticks_own_plane():
    """A (T,) plane height measures every tick on its own plane: the same numbers as one call
    per tick with that height (a walk whose ZMP plane follows the support sole up a stair)."""
    rng = np.random.default_rng(3)
    t_count = 20
    force = np.zeros((t_count, 2, 3))
    force[:, :, 2] = rng.uniform(50, 400, (t_count, 2))
    force[:, :, :2] = rng.uniform(-30, 30, (t_count, 2, 2))
    points = rng.uniform(-0.2, 0.2, (t_count, 2, 3))
    moment = np.cross(points, force)
    heights = rng.uniform(0.0, 0.6, t_count)
    pos, rot = np.zeros((t_count, 2, 3)), np.tile(np.eye(3), (t_count, 2, 1, 1))
    s = measure_zmp_series(force, moment, pos, rot, FOOT, plane_z_m=heights)
    for k in range(t_count):
        one = measure_zmp_series(force[k:k + 1], moment[k:k + 1], pos[k:k + 1], rot[k:k + 1], FOOT,
                                 plane_z_m=float(heights[k]))
        assert s.zmp_xy_m[k] == pytest.approx(one.zmp_xy_m[0], abs=1e-12)
        assert s.cop_xy_m[k] == pytest.approx(one.cop_xy_m[0], abs=1e-12)
        tick = tick_contacts(force[k], moment[k], plane_z_m=float(heights[k]))
        assert tick.zmp_xy_m == pytest.approx(s.zmp_xy_m[k], abs=1e-12)
    assert s.plane_z_m.tolist() == heights.tolist()
    # the heights matter: the same wrenches on the floor plane give other points
    flat = measure_zmp_series(force, moment, pos, rot, FOOT)
    assert np.abs(flat.zmp_xy_m - s.zmp_xy_m).max() > 0.01


def test_tick_contacts_gives_each_foot_and_the_zmp():
    # left 300 N at (0.1, 0.1), right 100 N at (0.1, -0.1): ZMP at (0.1, 0.05)
    f = np.array([[0, 0, 300.0], [0, 0, 100.0]])
    m = np.cross(np.array([[0.1, 0.1, 0.0], [0.1, -0.1, 0.0]]), f)
    c = tick_contacts(f, m)
    assert c.force_N.tolist() == f.tolist()
    assert c.cop_xy_m == pytest.approx(np.array([[0.1, 0.1], [0.1, -0.1]]))
    assert c.zmp_xy_m == pytest.approx([0.1, 0.05])
    light = tick_contacts(np.array([[0, 0, 300.0], [0, 0, 4.0]]), m)  # 4 N: below the contact threshold
    assert np.isnan(light.cop_xy_m[1]).all() and np.isfinite(light.zmp_xy_m).all()


def test_the_wrench_in_a_tilted_sole_frame():
    """A sole pitched 0.3 rad nose-down at (0.5, 0.2, 0.1), pressed by a force normal to it at a
    point 3 cm ahead and 1 cm left of its origin: in the sole frame the force is (0, 0, 500) and
    the CoP (0.03, 0.01); in the world, that point."""
    rot = _rot(0.4, pitch=0.3)
    origin = np.array([0.5, 0.2, 0.1])
    local = np.array([0.03, 0.01, 0.0])
    point = origin + rot @ local
    f = rot @ np.array([0.0, 0.0, 500.0])
    m = np.cross(point, f)
    fs, ms = wrench_in_sole(f, m, origin, rot)
    assert fs == pytest.approx([0.0, 0.0, 500.0], abs=1e-9)
    assert ms == pytest.approx(np.cross(local, [0.0, 0.0, 500.0]), abs=1e-9)  # (5, -15, 0) N m
    cop_local, cop_world = sole_cop(f, m, origin, rot)
    assert cop_local == pytest.approx([0.03, 0.01], abs=1e-12)
    assert cop_world == pytest.approx(point, abs=1e-12)
    pulled = sole_cop(-f, -m, origin, rot)[0]  # pulling the sole off: no CoP
    assert np.isnan(pulled).all()
