"""Robot geometry: the URDF's collision elements, SRDF pairs, mesh fits, the built-in Panda."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import eosma
from eosma.collision import distances, geometry_of, load_urdf, read_srdf_pairs
from eosma.collision.mesh_fit import capsule_around, fit_capsule
from eosma.collision.model import primitive_shape, rpy_matrix, transform
from eosma.collision.place import body_frames, world_shapes
from eosma.kinematics.urdf import URDFError
from eosma.kinematics.urdf import load_urdf as load_chain

DATA = Path(__file__).resolve().parents[1] / "data"
PANDA_URDF = DATA / "panda_collision.urdf"
OPEN = {"panda_finger_joint1": 0.04}
trimesh = pytest.importorskip("trimesh")


def _panda_urdf(**kw):
    return load_urdf(PANDA_URDF, base_link="panda_link0", tip_link="panda_link8",
                     srdf=DATA / "panda.srdf", joint_values=OPEN, **kw)


def _seg_dist(p, a, b):
    d = b - a
    t = np.clip((p - a) @ d / max(d @ d, 1e-300), 0.0, 1.0)
    return np.linalg.norm(p - (a + t * d))


@pytest.mark.parametrize("name", ["panda_arm.urdf", "lbr_iiwa.urdf", "panda_collision.urdf"])
def test_the_chain_is_bit_for_bit_the_kinematic_one(name):
    kw = {"base_link": "panda_link0", "tip_link": "panda_link8"} if "panda" in name else {}
    plain, with_geo = load_chain(DATA / name, **kw), load_urdf(DATA / name, **kw)
    for attr in ("frames", "joint_types", "lower", "upper"):
        assert np.array_equal(getattr(plain, attr), getattr(with_geo, attr))
    assert (with_geo.geometry is None) == ("collision" not in name)
    assert plain.geometry is None


def test_urdf_shapes_sit_where_the_urdf_puts_them():
    """Every sphere of the URDF, placed by the loaded shapes, equals yourdfpy's own FK of its
    link at random joint values (the fingers open)."""
    import yourdfpy

    chain = _panda_urdf()
    robot = yourdfpy.URDF.load(str(PANDA_URDF), load_meshes=False,
                               build_collision_scene_graph=False, load_collision_meshes=False)
    rng = np.random.default_rng(7)
    geo = chain.geometry
    for _ in range(3):
        q = chain.random_q(rng)
        robot.update_cfg({**dict(zip(chain.joint_names, q, strict=True)),
                          "panda_finger_joint1": 0.04, "panda_finger_joint2": 0.04})
        a, _ = world_shapes(chain, geo, q)
        k = 0
        for link in robot.robot.links:
            for c in link.collisions:
                T = robot.get_transform(link.name, "panda_link0") @ c.origin
                if c.geometry.sphere is not None:
                    assert geo.links[k] == link.name
                    assert np.allclose(a[k], T[:3, 3], atol=1e-12, rtol=0)
                k += 1
        assert k == geo.n_shapes


def test_the_builtin_panda_is_the_urdf_model():
    """The built-in capsules' ends are the URDF's spheres, their radii its radii, each URDF
    cylinder's end centres within 1e-4 m of a capsule's axis; the self pairs are the same link
    pairs."""
    urdf = _panda_urdf()
    builtin = geometry_of(eosma.get_robot("panda"))
    rng = np.random.default_rng(11)
    for _ in range(3):
        q = urdf.random_q(rng)
        ua, ub = world_shapes(urdf, urdf.geometry, q)
        ba, bb = world_shapes(eosma.get_robot("panda"), builtin, q)
        for k in range(urdf.geometry.n_shapes):
            link, r = urdf.geometry.links[k], urdf.geometry.radius[k]
            mine = [j for j in range(builtin.n_shapes) if builtin.links[j] == link
                    and builtin.radius[j] == r]
            if np.array_equal(ua[k], ub[k]):  # a sphere: one end of a capsule
                gap = min(min(np.linalg.norm(ua[k] - ba[j]), np.linalg.norm(ua[k] - bb[j]))
                          for j in mine)
                assert gap < 1e-9
            else:  # a cylinder: its end centres on a capsule's axis
                for p in (ua[k], ub[k]):
                    assert min(_seg_dist(p, ba[j], bb[j]) for j in mine) < 1e-4
    pairs = {frozenset((g.links[i], g.links[j])) for g in (urdf.geometry,) for i, j in g.pairs}
    mine = {frozenset((builtin.links[i], builtin.links[j])) for i, j in builtin.pairs}
    assert pairs == mine


def test_srdf_pairs_and_adjacency():
    off = read_srdf_pairs(DATA / "panda.srdf")
    assert len(off) == 35 and ("panda_link0", "panda_link1") in off
    chain = _panda_urdf()
    g = chain.geometry
    gaps = np.abs(np.diff(g.body[g.pairs], axis=1))
    assert gaps.min() >= 2
    assert not any(frozenset((g.links[i], g.links[j])) in {frozenset(p) for p in off}
                   for i, j in g.pairs)
    everything = load_urdf(PANDA_URDF, base_link="panda_link0", tip_link="panda_link8",
                           skip_adjacent=False).geometry
    assert everything.pairs.shape[0] > g.pairs.shape[0]
    assert np.abs(np.diff(everything.body[everything.pairs], axis=1)).min() == 1


def test_primitives_enclose_what_they_stand_for():
    rng = np.random.default_rng(3)
    for _ in range(20):
        T = transform(rng.normal(size=3), rng.uniform(-3, 3, 3))
        size = rng.uniform(0.01, 0.5, 3)
        box = primitive_shape("l", 0, T, "box", size)
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                            for sz in (-1, 1)]) * size / 2
        for c in corners @ T[:3, :3].T + T[:3, 3]:
            assert _seg_dist(c, np.array(box.a), np.array(box.b)) <= box.radius + 1e-12
        r, length = size[0], size[1]
        cyl = primitive_shape("l", 0, T, "cylinder", [r, length])
        phi = rng.uniform(0, 2 * np.pi, 50)
        rim = np.c_[r * np.cos(phi), r * np.sin(phi), rng.choice([-1, 1], 50) * length / 2]
        for p in rim @ T[:3, :3].T + T[:3, 3]:
            assert _seg_dist(p, np.array(cyl.a), np.array(cyl.b)) <= cyl.radius + 1e-12
        assert box.inflation == box.radius and cyl.inflation == r


def test_rpy_is_urdf_order():
    r, p, y = np.random.default_rng(0).uniform(-3, 3, 3)
    def rx(t):
        return np.array([[1, 0, 0], [0, np.cos(t), -np.sin(t)], [0, np.sin(t), np.cos(t)]])
    def ry(t):
        return np.array([[np.cos(t), 0, np.sin(t)], [0, 1, 0], [-np.sin(t), 0, np.cos(t)]])
    def rz(t):
        return np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1]])
    assert np.allclose(rpy_matrix((r, p, y)), rz(y) @ ry(p) @ rx(r), atol=1e-15)


@pytest.mark.parametrize("seed", range(4))
def test_capsule_fit_holds_every_vertex(seed):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(200, 3)) * rng.uniform(0.01, 0.3, 3)
    mesh = trimesh.convex.convex_hull(pts @ rpy_matrix(rng.uniform(-3, 3, 3)).T)
    fit = fit_capsule(mesh)
    d = np.array([_seg_dist(v, fit.a, fit.b) for v in mesh.vertices])
    assert d.max() <= fit.radius * (1 + 1e-12)
    assert 0.0 <= fit.inflation <= fit.radius + np.linalg.norm(fit.b - fit.a)

    def volume(a, b, r):
        return np.pi * r * r * (np.linalg.norm(b - a) + 4 * r / 3)

    pca = capsule_around(mesh.vertices, search=False)  # the principal axes only
    assert volume(fit.a, fit.b, fit.radius) <= volume(*pca)
    # a mesh that is a capsule is fitted by (nearly) itself
    cap = trimesh.creation.capsule(height=0.3, radius=0.05, count=[32, 32])
    a, b, r = capsule_around(cap.vertices)
    assert abs(r - 0.05) < 1e-3 and abs(np.linalg.norm(b - a) - 0.3) < 1e-2


def test_mesh_links_are_fitted(tmp_path):
    mesh = trimesh.creation.box(extents=(0.1, 0.2, 0.5))
    mesh.export(tmp_path / "part.stl")
    xml = (PANDA_URDF.read_text().replace('<sphere radius="0.09"/>',
                                          '<mesh filename="package://x/part.stl" scale="1 1 1"/>'))
    (tmp_path / "robot.urdf").write_text(xml)
    chain = load_urdf(tmp_path / "robot.urdf", base_link="panda_link0", tip_link="panda_link8")
    g = chain.geometry
    fitted = np.isclose(g.radius, np.hypot(0.05, 0.1), rtol=1e-6)  # the box's capsule
    assert fitted.sum() == xml.count("part.stl") == 12
    assert np.all(g.inflation[fitted] > 0.05) and np.all(np.linalg.norm(g.b - g.a, axis=1)[
        fitted] > 0.2)
    with pytest.raises(URDFError, match="mesh_dir"):
        load_urdf(xml, base_link="panda_link0", tip_link="panda_link8")
    bare = load_urdf(xml, base_link="panda_link0", tip_link="panda_link8", collision=False)
    assert bare.geometry is None and np.array_equal(bare.frames, chain.frames)


def test_bad_inputs_get_clear_errors(tmp_path):
    with pytest.raises(URDFError, match="joint_values names joints not in the URDF: nope"):
        load_urdf(PANDA_URDF, base_link="panda_link0", tip_link="panda_link8",
                  joint_values={"nope": 1.0})
    (tmp_path / "bad.srdf").write_text("<robot><disable_collisions link1='a'/></robot>")
    with pytest.raises(URDFError, match="link1 and link2"):
        read_srdf_pairs(tmp_path / "bad.srdf")
    with pytest.raises(ValueError, match="has no collision geometry"):
        geometry_of(eosma.get_robot("paper7dof"))


def test_body_frames_end_at_fk():
    chain = eosma.get_robot("panda")
    q = chain.random_q(np.random.default_rng(5))
    F = body_frames(chain, q)
    M = np.eye(4)
    M[:3] = chain.frames[-1]
    assert np.allclose(F[-1] @ M, chain.fk(q), atol=1e-12)


def test_the_builtin_iiwa_sits_on_the_urdf_links():
    """The built-in iiwa14's capsules, placed by the DH chain, equal their ends in the URDF
    link frames placed by yourdfpy's FK of tests/data/lbr_iiwa.urdf (the URDF the meshes were
    fitted in), at random joint values."""
    import yourdfpy

    from eosma.collision.builtin import _IIWA

    chain = eosma.get_robot("iiwa14")
    geo = geometry_of(chain)
    robot = yourdfpy.URDF.load(str(DATA / "lbr_iiwa.urdf"), load_meshes=False,
                               build_collision_scene_graph=False, load_collision_meshes=False)
    names = [j.name for j in robot.robot.joints if j.type != "fixed"]
    rng = np.random.default_rng(13)
    for _ in range(3):
        q = chain.random_q(rng)
        robot.update_cfg(dict(zip(names, q, strict=True)))
        a, b = world_shapes(chain, geo, q)
        for k, (ea, eb, _, _) in enumerate(_IIWA):
            L = robot.get_transform(f"lbr_iiwa_link_{k}", "lbr_iiwa_link_0")
            assert np.allclose(a[k], L[:3, :3] @ ea + L[:3, 3], atol=1e-9, rtol=0)
            assert np.allclose(b[k], L[:3, :3] @ eb + L[:3, 3], atol=1e-9, rtol=0)
    assert geo.max_inflation == pytest.approx(0.0946)
    assert np.abs(np.diff(geo.body[geo.pairs], axis=1)).min() >= 2
    assert distances(chain, np.zeros(7)).min_distance > 0  # self-free at q = 0
