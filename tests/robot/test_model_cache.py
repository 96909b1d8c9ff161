"""The on-disk cache of compiled MuJoCo models and PlaCo joint lists: a hit gives the identical
model, any changed input misses, a bad file is rebuilt, a disabled or unwritable cache is skipped."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import threading
from pathlib import Path

import mujoco
import numpy as np
import pytest

from humanoid_walk.robot import description as robots
from humanoid_walk.robot import model_cache, placo_model
from humanoid_walk.robot import mujoco_model as mjmodel
from humanoid_walk.robot.mj_options import MjOptions
from humanoid_walk.robot.mj_robot_model import MjRobotModel
from humanoid_walk.robot.mujoco_model import build_mj_model
from humanoid_walk.sim.simulation import Simulation

pytestmark = pytest.mark.sim

ARRAYS = ("body_mass", "body_inertia", "body_subtreemass", "actuator_gainprm", "actuator_biasprm",
          "actuator_forcerange", "dof_armature", "dof_invweight0", "qpos0", "key_qpos", "key_ctrl",
          "geom_size", "geom_friction", "geom_contype", "mesh_vert", "mesh_face", "sensor_adr")


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch) -> Path:
    d = tmp_path / "cache"
    monkeypatch.setenv(model_cache.ENV, str(d))
    return d


@pytest.fixture(scope="module")
def talos():
    return robots.load_robot("talos")


def _files(d: Path, pattern: str = "*") -> list[Path]:
    return sorted(d.glob(pattern)) if d.is_dir() else []


def _no_compile(monkeypatch):
    def fail(*args):
        raise AssertionError("compiled although the cache holds the model")
    monkeypatch.setattr(mjmodel, "_compile", fail)


def _stand_qpos(robot, steps: int = 200) -> np.ndarray:
    sim = Simulation(robot, robot.model.opt.timestep)
    hold = sim.data.ctrl.copy()
    for _ in range(steps):
        sim.advance(hold)
    return sim.data.qpos.copy()


def assert_same_model(a: MjRobotModel, b: MjRobotModel) -> None:
    for name in ARRAYS:
        x, y = getattr(a.model, name), getattr(b.model, name)
        assert x.shape == y.shape and np.array_equal(x, y), name
    for name in ("timestep", "integrator", "cone", "solver", "iterations", "ls_iterations", "tolerance"):
        assert getattr(a.model.opt, name) == getattr(b.model.opt, name), name
    assert np.array_equal(model_cache.model_bytes(a.model), model_cache.model_bytes(b.model))  # all of it
    for f in dataclasses.fields(MjRobotModel):
        if f.name != "model":
            x, y = getattr(a, f.name), getattr(b, f.name)
            assert np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y, f.name


def test_cache_folder_from_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(model_cache.ENV, str(tmp_path / "x"))
    assert model_cache.cache_dir() == tmp_path / "x"
    for off in ("off", "OFF", "0", "", " none "):
        monkeypatch.setenv(model_cache.ENV, off)
        assert model_cache.cache_dir() is None
        assert model_cache.entry_path("talos", "k", ".mjb") is None
    monkeypatch.delenv(model_cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert model_cache.cache_dir() == tmp_path / "xdg" / "humanoid-walk"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert model_cache.cache_dir() == tmp_path / "home" / ".cache" / "humanoid-walk"
    monkeypatch.setenv(model_cache.ENV, str(tmp_path / "x"))
    assert model_cache.entry_path("../we ird", "k", ".mjb") == tmp_path / "x" / "_we_ird-k.mjb"


def test_a_hit_gives_the_identical_model(cache, talos, monkeypatch):
    fresh = build_mj_model(talos, cache=False)
    assert _files(cache) == []
    first = build_mj_model(talos)  # miss: compiles and writes the file
    (entry,) = _files(cache, "*.mjb")
    assert entry.name.startswith("talos-mujoco-")
    _no_compile(monkeypatch)
    hit = build_mj_model(talos)
    assert hit.model is not first.model  # a model of its own, free to be changed
    assert_same_model(hit, fresh)
    assert_same_model(first, fresh)
    assert hit.mass_kg == pytest.approx(90.272192, abs=1e-6)
    assert hit.model.opt.timestep == MjOptions().timestep_s
    # a walking-relevant quantity: 200 physics steps from the stand keyframe, bit for bit
    assert np.array_equal(_stand_qpos(hit), _stand_qpos(fresh))


def test_options_and_mass_scale_are_applied_after_the_cache(cache, talos, monkeypatch):
    """The file holds the model before the options and the mass scaling, so one file serves
    every timestep and mass scale, and the result equals a fresh build with those inputs."""
    build_mj_model(talos)
    files = _files(cache)
    options = MjOptions(timestep_s=0.002, integrator="rk4", cone="pyramidal", iterations=13,
                        ls_iterations=7, tolerance=1e-6)
    fresh = build_mj_model(talos, options, mass_scale=1.2, cache=False)
    _no_compile(monkeypatch)
    hit = build_mj_model(talos, options, mass_scale=1.2)
    assert _files(cache) == files
    assert_same_model(hit, fresh)
    assert hit.model.opt.timestep == 0.002 and hit.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert hit.mass_kg == pytest.approx(1.2 * 90.272192, abs=1e-6)
    assert np.array_equal(_stand_qpos(hit, 50), _stand_qpos(fresh, 50))
    plain = build_mj_model(talos)  # and the scaling did not leak into the file
    assert plain.mass_kg == pytest.approx(90.272192, abs=1e-6)


def test_a_changed_description_misses(cache, talos):
    base = build_mj_model(talos)
    servo = tuple(dataclasses.replace(g, kp=g.kp + 1.0) for g in talos.servo)
    stiffer = build_mj_model(dataclasses.replace(talos, servo=servo))
    assert len(_files(cache, "*.mjb")) == 2
    assert np.array_equal(stiffer.model.actuator_gainprm[:, 0], base.model.actuator_gainprm[:, 0] + 1.0)
    # the description's file path is not part of the key, its content is
    moved = dataclasses.replace(talos, source="/elsewhere/talos.toml")
    assert mjmodel.cache_key(moved, "x") == mjmodel.cache_key(talos, "x")
    wider = dataclasses.replace(talos, foot=dataclasses.replace(talos.foot, width_m=talos.foot.width_m + 0.01))
    assert mjmodel.cache_key(wider, "x") != mjmodel.cache_key(talos, "x")
    assert mjmodel.cache_key(talos, "y") != mjmodel.cache_key(talos, "x")  # the URDF text


def test_the_key_follows_the_mesh_files_and_the_versions(talos, tmp_path, monkeypatch):
    mesh = tmp_path / "foot.stl"
    mesh.write_bytes(b"solid x\nendsolid x\n")
    text = (f'<robot name="r"><link name="a"><visual><geometry><mesh filename="{mesh}"/></geometry></visual>'
            '</link></robot>')
    k0 = mjmodel.cache_key(talos, text)
    assert mjmodel.cache_key(talos, text) == k0
    st = mesh.stat()
    os.utime(mesh, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000_000))
    k1 = mjmodel.cache_key(talos, text)
    assert k1 != k0
    mesh.write_bytes(b"solid x\n\nendsolid x\n")
    os.utime(mesh, ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000_000))  # same mtime, new size
    assert mjmodel.cache_key(talos, text) != k1
    k2 = mjmodel.cache_key(talos, text)
    with monkeypatch.context() as m:
        m.setattr(mujoco, "__version__", "0.0.1")
        assert mjmodel.cache_key(talos, text) != k2
    assert mjmodel.cache_key(talos, text) == k2
    monkeypatch.setattr(mjmodel, "CACHE_SCHEMA", mjmodel.CACHE_SCHEMA + 1)
    assert mjmodel.cache_key(talos, text) != k2


@pytest.mark.parametrize("content", [b"", b"junk" * 1000, "half"], ids=["empty", "junk", "truncated"])
def test_a_corrupt_file_is_rebuilt_and_overwritten(cache, talos, tmp_path, monkeypatch, content):
    monkeypatch.chdir(tmp_path)  # MuJoCo's default warning handler would write MUJOCO_LOG.TXT here
    good = build_mj_model(talos)
    (entry,) = _files(cache, "*.mjb")
    data = entry.read_bytes()
    entry.write_bytes(data[: len(data) // 2] if content == "half" else content)
    again = build_mj_model(talos)
    assert_same_model(again, good)
    assert entry.read_bytes() == data  # rewritten
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_a_foreign_model_under_the_name_is_rebuilt(cache, talos):
    good = build_mj_model(talos)
    (entry,) = _files(cache, "*.mjb")
    other = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1'/></worldbody></mujoco>")
    mujoco.mj_saveModel(other, str(entry), None)
    assert_same_model(build_mj_model(talos), good)
    assert mujoco.MjModel.from_binary_path(str(entry)).nu == good.model.nu


def test_disabled_cache_writes_nothing(tmp_path, talos, monkeypatch):
    monkeypatch.setenv(model_cache.ENV, "off")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    robot = build_mj_model(talos)
    names = placo_model.placo_joint_names(talos)
    assert robot.model.nu == len(names) == 32
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_cache_folder_is_skipped(tmp_path, talos, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(model_cache.ENV, str(blocker / "cache"))
    robot = build_mj_model(talos)
    assert robot.mass_kg == pytest.approx(90.272192, abs=1e-6)
    assert len(placo_model.placo_joint_names(talos)) == 32
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]


def test_the_write_is_a_rename_of_a_complete_temporary_file(tmp_path):
    target = tmp_path / "c" / "entry.mjb"
    seen = []

    def write(f):
        seen.append(sorted(p.name for p in target.parent.iterdir()))
        f.write(b"x" * 1000)

    assert model_cache.atomic_write(target, write)
    (names,) = seen  # written next to the target, which did not exist yet
    assert len(names) == 1 and names[0].startswith(".entry.mjb.") and names[0].endswith(".tmp")
    assert target.read_bytes() == b"x" * 1000

    def fail(f):
        f.write(b"partial")
        raise OSError("disk full")

    assert not model_cache.atomic_write(target, fail)
    assert target.read_bytes() == b"x" * 1000  # the old file stays whole
    assert [p.name for p in target.parent.iterdir()] == ["entry.mjb"]  # no temporary left


def test_concurrent_writers_leave_one_whole_file(tmp_path):
    m = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>")
    target = tmp_path / "c" / "m.mjb"
    threads = [threading.Thread(target=model_cache.save_model, args=(m, target)) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert [p.name for p in target.parent.iterdir()] == ["m.mjb"]
    assert np.array_equal(model_cache.model_bytes(model_cache.load_model(target)), model_cache.model_bytes(m))


def test_two_processes_building_at_once(cache, talos):
    code = ("from humanoid_walk.robot import description as robots; "
            "from humanoid_walk.robot.mujoco_model import build_mj_model; "
            "print(build_mj_model(robots.load_robot('talos')).mass_kg)")
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=120)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0]
    assert [float(o) for o in outs] == [pytest.approx(90.272192, abs=1e-6)] * 2
    assert [p.suffix for p in _files(cache)] == [".mjb"]  # no temporary left behind
    assert_same_model(build_mj_model(talos), build_mj_model(talos, cache=False))


def test_placo_joint_names_are_cached(cache, talos, monkeypatch):
    fresh = placo_model.placo_joint_names(talos, cache=False)
    assert placo_model.placo_joint_names(talos) == fresh
    (entry,) = _files(cache, "*.json")
    assert entry.name.startswith("talos-placo-joints-")
    with monkeypatch.context() as m:
        m.setattr(placo_model, "_import", lambda name: pytest.fail("parsed again"))
        assert placo_model.placo_joint_names(talos) == fresh
    entry.write_text("{not json")
    assert placo_model.placo_joint_names(talos) == fresh  # recomputed, rewritten
    assert list(model_cache.load_json(entry)) == list(fresh)
    g1 = robots.load_robot("g1")
    assert placo_model.placo_joint_names(g1) == placo_model.placo_joint_names(g1, cache=False)
    assert len(_files(cache, "*.json")) == 2


def test_prune_drops_the_least_recently_used(tmp_path):
    d = tmp_path / "c"
    d.mkdir()
    for i, name in enumerate(["a.mjb", "b.json", "c.mjb", "d.mjb"]):
        p = d / name
        p.write_bytes(b"x" * 100)
        os.utime(p, (1000 + i, 1000 + i))  # a oldest ... d newest
    (d / "keep.txt").write_text("not an entry")
    old_tmp, new_tmp = d / ".a.mjb.x1.tmp", d / ".a.mjb.x2.tmp"
    old_tmp.write_bytes(b"t")
    new_tmp.write_bytes(b"t")
    os.utime(old_tmp, (1000, 1000))
    model_cache.prune(d, max_bytes=250)
    assert sorted(p.name for p in d.iterdir()) == [".a.mjb.x2.tmp", "c.mjb", "d.mjb", "keep.txt"]
    model_cache.prune(d, max_bytes=10)
    assert sorted(p.name for p in d.iterdir()) == [".a.mjb.x2.tmp", "d.mjb", "keep.txt"]  # newest stays
    model_cache.prune(tmp_path / "missing")  # no error


def test_the_world_is_a_key_part_of_its_own(talos, tmp_path, monkeypatch):
    """The robot's key does not read the world; the compiled scene's key is the robot's key and
    the world's parts (its description and its scene file)."""
    from humanoid_walk.world import mujoco_world
    from humanoid_walk.world.world import FLAT_FLOOR, World

    robot = mjmodel.cache_key(talos, "x")
    scene = mjmodel.scene_cache_key(robot, FLAT_FLOOR)
    assert mjmodel.scene_cache_key(robot, World()) == scene
    assert mjmodel.scene_cache_key(robot, World(floor_height_m=0.1)) != scene
    assert mjmodel.scene_cache_key(mjmodel.cache_key(talos, "y"), FLAT_FLOOR) != scene
    (tmp_path / "scene.xml").write_text("<mujoco/>")
    monkeypatch.setattr(mujoco_world, "models_dir", lambda: tmp_path)
    assert mjmodel.cache_key(talos, "x") == robot
    assert mjmodel.scene_cache_key(robot, FLAT_FLOOR) != scene
