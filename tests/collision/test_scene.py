"""Scenes: built in Python, read from cuRobo's world YAML, one clear error per fault."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from eosma import Scene
from eosma.collision.scene import BOX, CAPSULE, CYLINDER, HALFSPACE, SPHERE, SceneError

CUROBO = Path(__file__).resolve().parents[1] / "data" / "curobo"
MBM = CUROBO.parent / "motion_bench_maker"


def test_curobo_world_files_parse():
    table = Scene.from_yaml(CUROBO / "collision_table.yml")
    k, pose, dims = table.arrays()
    assert table.names == ["table"] and list(k) == [BOX]
    assert np.array_equal(dims[0], [2.0, 2.0, 0.1]) and np.array_equal(pose[0, :, 3],
                                                                       [0, 0, -0.2])
    assert np.array_equal(pose[0, :, :3], np.eye(3))
    test = Scene.from_yaml(CUROBO / "collision_test.yml")
    assert test.names == ["table", "box"]
    prim = Scene.from_yaml(CUROBO / "collision_primitives_3d.yml")
    k, pose, dims = prim.arrays()
    assert sorted(prim.names) == ["capsule1", "capsule2", "cube2", "cube3", "sphere1",
                                  "sphere2"]
    i = prim.names.index("capsule1")
    assert k[i] == CAPSULE and np.allclose(dims[i], [0.1, 0.2, 0.0])
    assert np.allclose(pose[i, :, 3], [0.5, 0.0, 0.3]) and np.allclose(pose[i, :, 2], [0, 0, 1])
    j = prim.names.index("sphere2")
    assert k[j] == SPHERE and np.array_equal(pose[j, :, 3], [-0.5, 0.1, 0.1])


def test_motion_bench_maker_scenes_keep_their_source_sizes_and_offsets():
    """MotionBenchMaker's objects (MoveIt: box full sizes, cylinder [height, radius]) moved by
    the Panda problems' base offsets: bookshelf_small (0.2, 0, -0.7), cage (0, 0, -0.18)."""
    shelf = Scene.from_yaml(MBM / "bookshelf_small.yml")
    k, pose, dims = shelf.arrays()
    assert list(k).count(BOX) == 4 and list(k).count(CYLINDER) == 3 and len(shelf) == 7
    i = shelf.names.index("Can1")  # [0.14, 0.03] at (0.9, 0, 1.08)
    assert k[i] == CYLINDER and np.allclose(dims[i, :2], [0.03, 0.07])
    assert np.allclose(pose[i, :, 3], [1.1, 0.0, 0.38])
    j = shelf.names.index("side_left")  # [1.2, 0.04, 0.34] at (1, -0.5, 1.15)
    assert np.allclose(dims[j], [0.6, 0.02, 0.17]) and np.allclose(pose[j, :, 3],
                                                                   [1.2, -0.5, 0.45])
    cage = Scene.from_yaml(MBM / "cage.yml")
    k, pose, dims = cage.arrays()
    assert list(k) == [BOX] * 8
    j = cage.names.index("side_back")  # [0.04, 0.7, 0.7] at (1.15, 0, 0.8)
    assert np.allclose(dims[j], [0.02, 0.35, 0.35]) and np.allclose(pose[j, :, 3],
                                                                    [1.15, 0.0, 0.62])
    assert all(np.array_equal(pose[n, :, :3], np.eye(3)) for n in range(len(cage)))


def test_poses_follow_curobo_quaternion_order():
    rng = np.random.default_rng(2)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        t = rng.normal(size=3)
        s = Scene().add_box("b", rng.uniform(0.1, 1, 3), [*t, *q])
        R = Rotation.from_quat(q, scalar_first=True).as_matrix()
        assert np.allclose(s.arrays().pose[0, :, :3], R, atol=1e-14)
        assert np.array_equal(s.arrays().pose[0, :, 3], t)


def test_python_scene_and_capsule_frame():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=3), rng.normal(size=3)
    s = (Scene().add_capsule("c", 0.1, a, b).add_cylinder("y", 0.2, 0.4)
         .add_halfspace("floor", (0, 0, 2.0), (0, 0, -0.1)).add_sphere("s", (1, 2, 3), 0.5))
    k, pose, dims = s.arrays()
    assert list(k) == [CAPSULE, CYLINDER, HALFSPACE, SPHERE]
    z, c, h = pose[0, :, 2], pose[0, :, 3], dims[0, 1]
    assert np.allclose(c + h * z, b, atol=1e-14) and np.allclose(c - h * z, a, atol=1e-14)
    assert np.allclose(pose[0, :, :3].T @ pose[0, :, :3], np.eye(3), atol=1e-14)
    assert np.allclose(pose[2, :, 2], [0, 0, 1]) and dims[1, 1] == 0.2
    assert "1 capsule" in repr(s)


BAD = {
    "mesh:\n  m: {file_path: x.obj}\n": "'mesh' obstacles are not supported",
    "wall:\n  w: {dims: [1, 1, 1]}\n": "unknown obstacle kind 'wall'",
    "cuboid:\n  t: {pose: [0, 0, 0, 1, 0, 0, 0]}\n": "cuboid 't' has no dims",
    "sphere:\n  s: {radius: -0.1, position: [0, 0, 0]}\n": "radius must be a finite number > 0",
    "cuboid:\n  t: {dims: [1, 1, 1], pose: [0, 0, 0, 1, 0, 0]}\n": "must be 7 numbers, got 6",
    "cuboid:\n  t: {dims: [1, .nan, 1]}\n": "contains NaN or inf",
    "cuboid:\n  t: {dims: [1, 1, 1], pose: [0, 0, 0, 1, 1, 0, 0]}\n": "has norm 1.41421, not 1",
    "cuboid:\n  t: {dims: [1, 1, 1], size: 2}\n": "unknown field\\(s\\) size",
    "cuboid:\n  t: {dims: [1, 0, 1]}\n": "dims must be a finite number > 0",
    "cylinder:\n  c: {radius: 0.1, pose: [0, 0, 0, 1, 0, 0, 0]}\n": "has no height",
    "- cuboid\n": "the top level must map kinds",
    "cuboid: [1, 2]\n": "cuboid must map names to obstacles",
    "cuboid:\n  t: {dims: [a, 1, 1]}\n": "dims must be 3 numbers",
    "halfspace:\n  h: {normal: [0, 0, 0]}\n": "the normal must not be zero",
    "cuboid: {t: {dims: [1, 1, 1]}\n": "not YAML",
}


@pytest.mark.parametrize("text", sorted(BAD))
def test_bad_scene_files_get_one_clear_error(text, tmp_path):
    path = tmp_path / "scene.yml"
    path.write_text(text)
    with pytest.raises(SceneError, match=BAD[text]) as err:
        Scene.from_yaml(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_curobo_rendering_fields_are_ignored():
    s = Scene.from_yaml("cuboid:\n  t: {dims: [1, 1, 1], color: [0.5, 0.5, 0.5, 1.0]}\n")
    assert s.names == ["t"]


def test_scene_errors_in_python():
    with pytest.raises(SceneError, match="two obstacles named 'a'"):
        Scene().add_sphere("a", (0, 0, 0), 1).add_sphere("a", (1, 0, 0), 1)
    with pytest.raises(SceneError, match="scene file not found"):
        Scene.from_yaml("/nonexistent/world.yml")
    with pytest.raises(SceneError, match="not a rotation"):
        Scene().add_box("b", (1, 1, 1), np.diag([1.0, 1.0, -1.0, 1.0]))


def test_random_scene_mappings_get_a_scene_error_or_a_scene():
    """Any mapping of kinds, names and fields: a Scene, or one SceneError line, never another
    exception (a dict for a pose, strings for numbers, NaN, huge values…)."""
    import random

    rnd = random.Random(0)
    values = [None, 1, -1, 0, 0.5, float("nan"), float("inf"), "x", [], [1], [1, 2, 3],
              [1, 2, 3, 4, 5, 6, 7], [0, 0, 0, 1, 0, 0, 0], {"a": 1}, [[1, 2], [3, 4]], True,
              [1e400, 0, 0], ["a", "b", "c"], [0] * 7]
    keys = ["dims", "pose", "radius", "position", "base", "tip", "height", "normal", "point",
            "color", "foo"]
    kinds = ["cuboid", "sphere", "capsule", "cylinder", "halfspace", "mesh", "blah", 3]
    built = 0
    for _ in range(3000):
        data = {}
        for _ in range(rnd.randint(0, 3)):
            entries = {rnd.choice(["a", "b", 1]): (
                {rnd.choice(keys): rnd.choice(values) for _ in range(rnd.randint(0, 4))}
                if rnd.random() < 0.9 else rnd.choice(values)) for _ in range(rnd.randint(0, 2))}
            data[rnd.choice(kinds)] = entries if rnd.random() < 0.9 else rnd.choice(values)
        try:
            Scene.from_dict(data)
            built += 1
        except SceneError as exc:
            assert "\n" not in str(exc)
    assert built > 0
