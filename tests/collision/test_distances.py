"""Signed distances: random pairs of every kind against independent references, signs and
depths under penetration, gradients against finite differences, and error messages."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import eosma
from eosma.collision import CollisionModel, Scene, distances
from eosma.collision._kernels import pair_distances
from eosma.collision.scene import BOX, CAPSULE, CYLINDER, HALFSPACE, SPHERE

from . import brute

CUROBO = Path(__file__).resolve().parents[1] / "data" / "curobo"


def _pairs(rng, kind, n, capsule=True):
    """Random robot segments (n, 6), radii, and obstacles of ``kind`` (poses, sizes)."""
    R = Rotation.random(n, random_state=rng).as_matrix()
    pose = np.concatenate([R, rng.normal(scale=0.05, size=(n, 3, 1))], axis=2)
    dims = np.zeros((n, 3))
    if kind == BOX:
        dims[:] = rng.uniform(0.01, 0.3, (n, 3))
    elif kind != HALFSPACE:
        dims[:, 0] = rng.uniform(0.01, 0.2, n)
        dims[:, 1] = rng.uniform(0.01, 0.3, n) if kind != SPHERE else 0.0
    c = pose[:, :, 3] + rng.normal(scale=0.25, size=(n, 3))
    axis = rng.normal(size=(n, 3))
    axis *= rng.uniform(0.0, 0.3, (n, 1)) * capsule / np.linalg.norm(axis, axis=1, keepdims=True)
    return np.hstack([c - axis, c + axis]), pose, dims


def _local(ends, pose):
    return np.einsum("rc,kr->kc", pose[:, :3], ends.reshape(2, 3) - pose[:, 3])


def _mine(kind, ends, pose, dims):
    out = np.empty((len(ends), 5))
    pair_distances(np.full(len(ends), kind, dtype=np.int64), ends, pose, dims, out)
    return out


def _reference(kind, a, b, dims):
    if kind in (SPHERE, CAPSULE):
        h = np.array([0.0, 0.0, dims[1] if kind == CAPSULE else 0.0])
        return brute.segment_segment(a, b, -h, h) - dims[0]
    if kind == HALFSPACE:
        return min(a[2], b[2])
    if kind == BOX:
        sep = brute.segment_box(a, b, dims)
        if sep > 1e-12:
            return sep
        return -brute.depth(a, b, lambda n: np.abs(n) @ dims)
    sep = brute.segment_cylinder(a, b, dims[0], dims[1])
    if sep > 0:
        return sep
    return -brute.depth(a, b, lambda n: dims[1] * np.abs(n[:, 2])
                        + dims[0] * np.hypot(n[:, 0], n[:, 1]))


@pytest.mark.parametrize("kind", [SPHERE, CAPSULE, BOX, CYLINDER, HALFSPACE])
def test_random_pairs_match_independent_references(kind):
    rng = np.random.default_rng(100 + kind)
    n = 150
    ends, pose, dims = _pairs(rng, kind, n)
    ends[:n // 3, 3:] = ends[:n // 3, :3]  # a third are spheres
    out = _mine(kind, ends, pose, dims)
    inside = 0
    for i in range(n):
        loc = _local(ends[i], pose[i])
        ref = _reference(kind, loc[0], loc[1], dims[i])
        inside += ref < 0
        # separated: exact references; penetrating: the brute force is an upper bound on the
        # depth, converged to about 1e-10
        assert out[i, 0] == pytest.approx(ref, abs=1e-9 if ref < 0 else 1e-12), (i, ref)
    assert 0 < inside < n  # both regimes were drawn


@pytest.mark.parametrize("kind", [SPHERE, CAPSULE, BOX, CYLINDER, HALFSPACE])
def test_a_penetrating_shape_moved_by_its_depth_along_n_just_touches(kind):
    """The depth is a separating translation: moving the segment by −d along n leaves it
    touching (distance 0), moving it 1 % less leaves it inside."""
    rng = np.random.default_rng(200 + kind)
    ends, pose, dims = _pairs(rng, kind, 400)
    out = _mine(kind, ends, pose, dims)
    pen = out[:, 0] < -1e-6
    assert pen.sum() > 20
    for frac, check in ((1.0, lambda d: np.abs(d) < 1e-12), (0.99, lambda d: d < 0)):
        moved = ends[pen] - frac * out[pen, :1] * np.tile(out[pen, 1:4], 2)
        after = _mine(kind, np.ascontiguousarray(moved), pose[pen], dims[pen])[:, 0]
        assert np.all(check(after)), after[~check(after)]


def _near_scene(chain, q, rng):
    """Obstacles of every kind placed near random points of the arm at q."""
    from eosma.collision import geometry_of
    from eosma.collision.place import world_shapes

    a, b = world_shapes(chain, geometry_of(chain), q)
    pts = (a + b)[rng.choice(len(a), 5, replace=False)] / 2 + rng.normal(scale=0.1, size=(5, 3))
    quat = Rotation.random(5, random_state=rng).as_quat(scalar_first=True)
    return (Scene().add_sphere("s", pts[0], 0.05)
            .add_capsule("c", 0.04, pts[1] - 0.1, pts[1] + 0.1)
            .add_box("b", (0.1, 0.2, 0.15), [*pts[2], *quat[2]])
            .add_cylinder("y", 0.06, 0.2, [*pts[3], *quat[3]])
            .add_halfspace("h", rng.normal(size=3), pts[4]))


@pytest.mark.parametrize(("robot", "seed"), [("panda", 0), ("panda", 1), ("iiwa14", 2)])
def test_gradients_match_finite_differences(robot, seed):
    rng = np.random.default_rng(seed)
    chain = eosma.get_robot(robot)
    q = chain.random_q(rng)
    model = CollisionModel(chain, _near_scene(chain, q, rng))
    rep = model.distances(q, gradient=True)
    h = 1e-6
    fd = np.empty_like(rep.gradient)
    for j in range(chain.dof):
        dq = np.zeros(chain.dof)
        dq[j] = h
        fd[:, j] = (model.distances(q + dq).values - model.distances(q - dq).values) / (2 * h)
    err = np.abs(fd - rep.gradient).max(axis=1)
    # a few rows may sit on a kink (the witness switching ends or faces); nearly all are smooth
    assert np.mean(err < 1e-6) > 0.97, np.sort(err)[-5:]
    assert np.median(err) < 1e-8
    assert np.any(rep.gradient[-len(model.pairs_self):] != 0)  # self rows too


def test_report_and_the_curobo_scene():
    chain = eosma.get_robot("panda")
    scene = Scene.from_yaml(CUROBO / "collision_test.yml")
    q = chain.named_configurations["ready"]
    rep = distances(chain, q, scene)
    assert rep.closest == ("panda_link1", "table") and rep.min_distance < 0
    mine = distances(chain, q, scene, ignore_world=["panda_link0", "panda_link1"])
    assert all(p[0] not in ("panda_link0", "panda_link1") for p in mine.pairs[:-28])
    assert mine.min_distance > 0 and mine.colliding() == []
    free = distances(chain, q, None)
    assert len(free.pairs) == 28 and free.min_distance > 0  # the ready pose is self-free
    assert rep.colliding()[0][:2] == rep.closest


def test_distance_errors_are_clear():
    chain = eosma.get_robot("panda")
    with pytest.raises(ValueError, match="q must be one vector of 7 joint values"):
        distances(chain, np.zeros(6))
    with pytest.raises(TypeError, match=r"scene must be an eosma\.Scene"):
        distances(chain, np.zeros(7), "table.yml")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="has no collision geometry"):
        distances(eosma.get_robot("paper7dof"), np.zeros(7))
    with pytest.raises(ValueError, match="ignore_world names links without shapes: nope"):
        distances(chain, np.zeros(7), ignore_world=["nope"])


def test_segments_apart_from_boxes_match_bounded_least_squares():
    """Many more box pairs than above (the piecewise minimiser's kinks are where bugs hide)."""
    rng = np.random.default_rng(9)
    n = 1500
    ends, pose, dims = _pairs(rng, BOX, n)
    out = _mine(BOX, ends, pose, dims)
    apart = np.flatnonzero(out[:, 0] > 0)
    assert len(apart) > 1000
    for i in apart:
        loc = _local(ends[i], pose[i])
        assert out[i, 0] == pytest.approx(brute.segment_box(loc[0], loc[1], dims[i]),
                                          abs=1e-12), i


@pytest.mark.parametrize("robot", ["panda", "iiwa14"])
def test_the_robot_s_pairs_are_its_placed_shapes_pairs(robot):
    """The compiled loop (its own FK of the bodies) gives each world pair the distance of the
    shapes placed by NumPy's FK (place.py), and each self pair the bounded-least-squares
    distance of the two placed segments less both radii."""
    from eosma.collision import geometry_of
    from eosma.collision.place import world_shapes

    rng = np.random.default_rng(21)
    chain = eosma.get_robot(robot)
    geo = geometry_of(chain)
    for _ in range(3):
        q = chain.random_q(rng)
        scene = _near_scene(chain, q, rng)
        rep = CollisionModel(chain, scene).distances(q)
        a, b = world_shapes(chain, geo, q)
        k, pose, dims = scene.arrays()
        W = len(scene)
        for s in range(geo.n_shapes):
            ends = np.tile(np.r_[a[s], b[s]], (W, 1))
            out = np.empty((W, 5))
            pair_distances(k, np.ascontiguousarray(ends), pose, dims, out)
            assert np.allclose(rep.values[s * W:(s + 1) * W], out[:, 0] - geo.radius[s],
                               atol=1e-12, rtol=0)
        for m, (i, j) in enumerate(geo.pairs):
            ref = brute.segment_segment(a[i], b[i], a[j], b[j]) - geo.radius[i] - geo.radius[j]
            assert rep.values[geo.n_shapes * W + m] == pytest.approx(ref, abs=1e-12)


@pytest.mark.parametrize("robot", ["panda", "iiwa14"])
def test_a_finite_band_keeps_far_pairs_at_lower_bounds_and_the_rest_exact(robot):
    """With the repair's finite band, band_distances may leave a far pair at a lower bound of
    its distance, but what the repair reads is the exact loop's: the rows closer than the
    band (their pairs, distances and gradients), the smallest distance and its first pair;
    with band ±inf every distance is exact. Boxes near the arm and random joints, many in
    contact, so that both branches run."""
    from eosma.collision._kernels import band_distances

    rng = np.random.default_rng(5)
    chain = eosma.get_robot(robot)
    kept = 0
    for _ in range(40):
        q = chain.random_q(rng)
        scene = Scene.from_yaml(CUROBO / "collision_test.yml")
        scene.add_box("near", (0.1, 0.3, 0.2), [*(chain.fk(q)[:3, 3] + rng.normal(scale=0.1,
                                                                                     size=3)),
                                                1, 0, 0, 0])
        model = CollisionModel(chain, scene)
        exact = model.distances(q, gradient=True)
        args = (chain.frames, chain.joint_types, q, model.geometry.body, model.ends,
                model.geometry.radius, model.checked, model.pairs_self, model.kind,
                model.pose, model.dims)
        P = model.n_pairs
        for band in (-np.inf, np.inf, 0.0, 0.015, 0.1):
            d, G = np.empty(P), np.empty((P, chain.dof))
            idx = np.empty(P, dtype=np.int64)
            count = band_distances(*args, d, G, idx, band)
            rows = np.flatnonzero(exact.values < band)
            assert count == len(rows) and np.array_equal(idx[:count], rows)
            assert np.array_equal(G[:count], exact.gradient[rows])
            assert np.array_equal(d[rows], exact.values[rows])
            assert d.min() == exact.min_distance and np.argmin(d) == np.argmin(exact.values)
            assert np.all(d <= exact.values)
            if np.isinf(band):
                assert np.array_equal(d, exact.values)
            kept += int(np.sum(d < exact.values))
    assert kept > 1000  # far pairs were left at their bounds
