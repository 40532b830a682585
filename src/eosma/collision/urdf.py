"""Chains with their collision shapes, from a URDF's ``<collision>`` elements (and an SRDF).

Every link of the subtree under ``base_link`` counts: the chain's links, and the links fixed to
them (a hand, a camera), and links behind joints off the chain (fingers), held at
``joint_values`` (default: 0 clipped into the joint's limits; a ``<mimic>`` joint follows its
leader). Links above ``base_link`` are left out. Spheres are exact; cylinders and boxes become
their enclosing capsules; meshes become the capsule of :mod:`eosma.collision.mesh_fit`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from eosma.collision.mesh_fit import fit_capsule
from eosma.collision.model import RobotGeometry, Shape, build_geometry, primitive_shape
from eosma.kinematics.chain import Chain
from eosma.kinematics.urdf import URDFError, _align_z, _read_xml, load_urdf_tree


def load_urdf(source: str | Path, *, base_link: str | None = None, tip_link: str | None = None,
              srdf: str | Path | None = None, name: str | None = None,
              continuous_range: float = np.pi, joint_values: Mapping[str, float] | None = None,
              mesh_dir: str | Path | None = None, skip_adjacent: bool = True,
              collision: bool = True) -> Chain:
    """A :class:`~eosma.kinematics.Chain` from ``base_link`` to ``tip_link`` of a URDF file
    (or XML string), its ``geometry`` read from the links' ``<collision>`` elements (None when
    the subtree has none). The chain itself is bit for bit
    :func:`eosma.kinematics.urdf.load_urdf`'s. ``srdf``: a file (or XML string) whose
    ``<disable_collisions>`` pairs are not checked; ``mesh_dir``: where meshes are looked for
    (default: the URDF's folder); ``collision=False``: the chain alone (no mesh is read)."""
    tree = load_urdf_tree(source, base_link=base_link, tip_link=tip_link, name=name,
                          continuous_range=continuous_range)
    if not collision:
        return tree.chain
    base_dir = Path(mesh_dir) if mesh_dir is not None else (
        Path(source).parent if not _is_xml(source) else Path.cwd())
    shapes = _shapes(tree.model, tree.joints, tree.base_link, dict(joint_values or {}),
                     base_dir)
    if not shapes:
        return tree.chain
    disabled = read_srdf_pairs(srdf) if srdf is not None else set()
    geometry = build_geometry(shapes, tree.chain.dof, disabled=disabled,
                              skip_adjacent=skip_adjacent)
    return dataclasses.replace(tree.chain, geometry=geometry)


def _is_xml(source: str | Path) -> bool:
    return isinstance(source, str) and source.lstrip().startswith("<")


def read_srdf_pairs(source: str | Path) -> set[tuple[str, str]]:
    """The link pairs of an SRDF's ``<disable_collisions link1= link2=>`` elements."""
    from lxml import etree

    try:
        root = etree.fromstring(_read_xml(source))
    except URDFError as exc:
        raise URDFError(str(exc).replace("URDF", "SRDF")) from None
    pairs = set()
    for el in root.iter("disable_collisions"):
        one, two = el.get("link1"), el.get("link2")
        if not one or not two:
            raise URDFError("SRDF: a <disable_collisions> element needs link1 and link2")
        pairs.add((one, two))
    return pairs


def _motion(joint: Any, value: float) -> np.ndarray:
    """The 4×4 motion of an off-chain joint held at ``value``."""
    T = np.eye(4)
    if joint.type == "fixed":
        return T
    axis = np.array([1.0, 0.0, 0.0]) if joint.axis is None else np.asarray(joint.axis, float)
    if axis.shape != (3,) or not np.all(np.isfinite(axis)) or not np.abs(axis).max() > 0:
        raise URDFError(f"joint {joint.name!r} has a zero or invalid axis")
    axis = axis / np.linalg.norm(axis)
    if joint.type == "prismatic":
        T[:3, 3] = value * axis
    elif joint.type in ("revolute", "continuous"):
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        T[:3, :3] = np.eye(3) + np.sin(value) * K + (1 - np.cos(value)) * (K @ K)
    else:
        raise URDFError(f"joint {joint.name!r} of type {joint.type!r} cannot be held fixed")
    return T


def _held_value(joint: Any, joints: dict[str, Any], given: dict[str, float]) -> float:
    if joint.name in given:
        return float(given[joint.name])
    if joint.mimic is not None and joint.mimic.joint in joints:
        lead = _held_value(joints[joint.mimic.joint], joints, given)
        return (joint.mimic.multiplier or 1.0) * lead + (joint.mimic.offset or 0.0)
    lim = joint.limit
    lo = -np.inf if lim is None or lim.lower is None else float(lim.lower)
    hi = np.inf if lim is None or lim.upper is None else float(lim.upper)
    return float(np.clip(0.0, lo, hi))


def _link_frames(model: Any, chain_joints: list[Any], base_link: str,
                 given: dict[str, float]) -> dict[str, tuple[int, np.ndarray]]:
    """Each link of the subtree under ``base_link``: (its body, its frame in the body)."""
    on_chain = {j.name for j in chain_joints if j.type != "fixed"}
    joints = {j.name: j for j in model.robot.joints}
    unknown = sorted(set(given) - set(joints))
    if unknown:
        raise URDFError(f"joint_values names joints not in the URDF: {', '.join(unknown)}")
    children: dict[str, list[Any]] = {}
    for j in model.robot.joints:
        children.setdefault(j.parent, []).append(j)
    body_of = {name: k + 1 for k, name in enumerate(
        j.name for j in chain_joints if j.type != "fixed")}
    frames = {base_link: (0, np.eye(4))}
    todo = [base_link]
    while todo:
        parent = todo.pop()
        body, T = frames[parent]
        for j in children.get(parent, []):
            origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
            if j.name in on_chain:
                axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, float)
                frames[j.child] = (body_of[j.name], _align_z(axis).T)
            else:
                frames[j.child] = (body, T @ origin @ _motion(j, _held_value(j, joints, given)))
            todo.append(j.child)
    return frames


def _shapes(model: Any, chain_joints: list[Any], base_link: str, given: dict[str, float],
            base_dir: Path) -> list[Shape]:
    shapes = []
    frames = _link_frames(model, chain_joints, base_link, given)
    for link in model.robot.links:
        if link.name not in frames:
            continue
        body, T_link = frames[link.name]
        for c in link.collisions:
            T = T_link @ (np.eye(4) if c.origin is None else np.asarray(c.origin, dtype=float))
            g = c.geometry
            if g.sphere is not None:
                shapes.append(primitive_shape(link.name, body, T, "sphere", [g.sphere.radius]))
            elif g.cylinder is not None:
                shapes.append(primitive_shape(link.name, body, T, "cylinder",
                                              [g.cylinder.radius, g.cylinder.length]))
            elif g.box is not None:
                shapes.append(primitive_shape(link.name, body, T, "box", list(g.box.size)))
            elif g.mesh is not None:
                shapes.append(_mesh_shape(link.name, body, T, g.mesh, base_dir))
    for s in shapes:
        if not (s.radius >= 0.0 and np.all(np.isfinite(np.r_[s.a, s.b, s.radius]))):
            raise URDFError(f"link {s.link!r}: a collision element with a negative, NaN or "
                            "infinite size")
    return shapes


def _mesh_path(filename: str, base_dir: Path) -> Path:
    """A mesh file named by a URDF, looked for under ``base_dir`` (``package://`` and
    ``file://`` prefixes dropped, then leading folders one by one)."""
    name = filename.split("://", 1)[-1]
    parts = Path(name).parts
    if Path(name).is_absolute() and Path(name).is_file():
        return Path(name)
    for k in range(len(parts)):
        candidate = base_dir.joinpath(*parts[k:])
        if candidate.is_file():
            return candidate
    raise URDFError(f"mesh {filename!r} not found under {base_dir}: give mesh_dir= (the folder "
                    "that holds the meshes)")


def _mesh_shape(link: str, body: int, T: np.ndarray, mesh: Any, base_dir: Path) -> Shape:
    try:
        import trimesh
    except ImportError:
        raise URDFError("meshes need trimesh: pip install trimesh") from None
    path = _mesh_path(mesh.filename, base_dir)
    try:
        loaded = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # trimesh raises many kinds
        raise URDFError(f"cannot read mesh {path}: {exc}") from None
    if mesh.scale is not None:
        loaded.apply_scale(mesh.scale)
    fit = fit_capsule(loaded)
    a = T[:3, :3] @ fit.a + T[:3, 3]
    b = T[:3, :3] @ fit.b + T[:3, 3]
    return Shape(link, body, (float(a[0]), float(a[1]), float(a[2])),
                 (float(b[0]), float(b[1]), float(b[2])), fit.radius, fit.inflation)


def geometry_of(chain: Chain) -> RobotGeometry:
    """``chain.geometry``, or the built-in model of a built-in robot, or a clear error."""
    if isinstance(chain.geometry, RobotGeometry):
        return chain.geometry
    from eosma.collision.builtin import builtin_geometry

    found = builtin_geometry(chain)
    if found is None:
        raise ValueError(f"robot {chain.name!r} has no collision geometry: load it with "
                         "eosma.load_urdf(path, ...) from a URDF with <collision> elements")
    return found
