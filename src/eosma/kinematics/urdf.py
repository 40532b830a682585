"""Serial chains from URDF files, parsed by yourdfpy (a maintained URDF parser).

The XML is first read by a hardened lxml parser (no external entities, no DTD loading, no
network), so a URDF cannot make eosma read other files or URLs. Fixed joints fold into the
neighbouring transforms, a joint axis becomes the local z axis of its frame, continuous
joints get the range [−π, π] unless told otherwise.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from eosma.kinematics._kernels import PRISMATIC, REVOLUTE
from eosma.kinematics.chain import Chain, check_limits


class URDFError(ValueError):
    """A URDF file that cannot be turned into a serial chain."""


def _align_z(axis: np.ndarray) -> np.ndarray:
    """A rotation whose third column is the unit vector ``axis`` (so local z = axis)."""
    z = axis / np.abs(axis).max()  # scaled first: no overflow or underflow in the norm
    z /= np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.eye(4)
    R[:3, :3] = np.column_stack([x, y, z])
    if np.allclose(z, (0.0, 0.0, 1.0)):
        R = np.eye(4)
    return R


def _read_xml(source: str | Path) -> bytes:
    try:
        from lxml import etree
    except ImportError:  # pragma: no cover - lxml comes with yourdfpy
        raise URDFError("URDF support needs the 'urdf' extra: pip install 'eosma[urdf]'") from None
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             dtd_validation=False, huge_tree=False, remove_blank_text=True)
    try:
        if isinstance(source, str) and source.lstrip().startswith("<"):
            data = source.encode()
        else:
            path = Path(source)
            if not path.is_file():
                raise URDFError(f"URDF file not found: {path}")
            try:
                data = path.read_bytes()
            except OSError as exc:
                raise URDFError(f"cannot read the URDF file {path}: {exc.strerror}") from None
        root = etree.fromstring(data, parser=parser)
    except etree.XMLSyntaxError as exc:
        raise URDFError(f"malformed URDF (XML): {exc}") from None
    if root is None or root.tag != "robot":
        raise URDFError("not a URDF: the root element must be <robot>")
    return etree.tostring(root)


def _no_cycle(seen: dict[str, None], link: str) -> None:
    """Add ``link`` to the walk so far (an ordered dict); a link met twice means the joints
    form a cycle."""
    if link in seen:
        walk = list(seen)
        loop = " → ".join([*walk[walk.index(link):], link])
        raise URDFError(f"the URDF's joints form a cycle ({loop}): not a tree")
    seen[link] = None


class URDFChain(NamedTuple):
    """What :func:`load_urdf_tree` read: the chain, yourdfpy's model, the joints from the base
    link to the tip link (fixed ones included) and the base link's name."""

    chain: Chain
    model: Any
    joints: list[Any]
    base_link: str


def load_urdf(source: str | Path, *, base_link: str | None = None, tip_link: str | None = None,
              name: str | None = None, continuous_range: float = np.pi) -> Chain:
    """A :class:`Chain` from ``base_link`` to ``tip_link`` of a URDF file (or XML string).

    Without ``base_link`` the URDF's root link is used; without ``tip_link`` the chain follows
    the only child at each link and fails with the choices listed where it branches. The
    chain's ``description`` says which links it runs between and why (given, or the end of
    the only branch); a chain whose last moving joint is named like a gripper's or a
    finger's, chosen without ``tip_link``, warns (UserWarning) with the ``tip_link`` that
    leaves it out.
    """
    return load_urdf_tree(source, base_link=base_link, tip_link=tip_link, name=name,
                          continuous_range=continuous_range).chain


def load_urdf_tree(source: str | Path, *, base_link: str | None = None,
                   tip_link: str | None = None, name: str | None = None,
                   continuous_range: float = np.pi) -> URDFChain:
    """:func:`load_urdf`, with the parsed model and the chain's joints (for the collision
    elements, :mod:`eosma.collision`)."""
    try:
        import yourdfpy
    except ImportError:
        raise URDFError("URDF support needs the 'urdf' extra: pip install 'eosma[urdf]'") from None
    xml = _read_xml(source)
    try:  # NaN or huge origins make yourdfpy's matrix code warn; they are refused below
        with np.errstate(all="ignore"):
            model = yourdfpy.URDF.load(io.BytesIO(xml), build_scene_graph=False,
                                       load_meshes=False, build_collision_scene_graph=False,
                                       load_collision_meshes=False)
    except Exception as exc:  # yourdfpy raises many kinds for bad content
        raise URDFError(f"malformed URDF: {exc}") from None
    joints = model.robot.joints
    links = {link.name for link in model.robot.links}
    parent_joint: dict[str, Any] = {}  # yourdfpy's Joint objects (yourdfpy is untyped)
    children: dict[str, list[Any]] = {}
    for j in joints:
        if j.child in parent_joint:
            raise URDFError(f"link {j.child!r} has two parent joints: not a tree")
        parent_joint[j.child] = j
        children.setdefault(j.parent, []).append(j)
    ends: set[str] = set()  # links whose walk to the root is known to end
    for start in parent_joint:  # every link's walk to its root ends: no cycle
        seen = {start: None}
        link = start
        while link in parent_joint and link not in ends:
            link = parent_joint[link].parent
            _no_cycle(seen, link)
        ends.update(seen)
    roots = [link for link in links if link not in parent_joint]
    if base_link is None:
        if len(roots) != 1:
            raise URDFError(f"URDF has {len(roots)} root links; give base_link")
        base_link = roots[0]
    for what, given in (("base", base_link), ("tip", tip_link)):
        if given is not None and given not in links:
            raise URDFError(f"{what} link {given!r} is not in the URDF; links: "
                            f"{', '.join(sorted(links))}")
    why = "tip_link as given"
    if tip_link is None:
        why = "tip_link not given: the end of the only branch"
        tip_link = base_link
        while children.get(tip_link):
            kids = children[tip_link]
            if len(kids) > 1:
                raise URDFError(f"the chain branches at link {tip_link!r} (to "
                                f"{', '.join(k.child for k in kids)}); give tip_link")
            tip_link = kids[0].child
    path = []
    link = tip_link
    while link != base_link:
        if link not in parent_joint:
            raise URDFError(f"tip link {tip_link!r} does not descend from base link "
                            f"{base_link!r}")
        j = parent_joint[link]
        path.append(j)
        link = j.parent
    path.reverse()

    mats = [np.eye(4)]
    types: list[int] = []
    lower: list[float] = []
    upper: list[float] = []
    names: list[str] = []
    velocity: list[float] = []  # the URDF's <limit velocity>, inf where absent
    for j in path:
        origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
        if j.type == "fixed":
            mats[-1] = mats[-1] @ origin
            continue
        if j.type not in ("revolute", "continuous", "prismatic"):
            raise URDFError(f"joint {j.name!r} is of type {j.type!r}; only revolute, "
                            "continuous, prismatic and fixed joints form a serial arm")
        axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=float)
        if axis.shape != (3,) or not np.all(np.isfinite(axis)) or not np.abs(axis).max() > 0:
            raise URDFError(f"joint {j.name!r} has a zero or invalid axis")
        align = _align_z(axis)
        mats[-1] = mats[-1] @ origin @ align
        mats.append(align.T.copy())
        types.append(PRISMATIC if j.type == "prismatic" else REVOLUTE)
        if j.type == "continuous":
            lo, hi = -continuous_range, continuous_range
        else:
            if j.limit is None or j.limit.lower is None or j.limit.upper is None:
                raise URDFError(f"joint {j.name!r} ({j.type}) has no position limits")
            lo, hi = float(j.limit.lower), float(j.limit.upper)
        try:
            check_limits([lo], [hi], [f"joint {j.name!r}"])
        except ValueError as exc:
            raise URDFError(str(exc)) from None
        lower.append(lo)
        upper.append(hi)
        names.append(j.name)
        speed = None if j.limit is None else getattr(j.limit, "velocity", None)
        velocity.append(float(speed) if speed is not None and float(speed) > 0 else np.inf)
    if not types:
        raise URDFError(f"no moving joint between {base_link!r} and {tip_link!r}")
    if why != "tip_link as given":
        _warn_gripper([j for j in path if j.type != "fixed"], tip_link)
    frames = np.stack([m[:3, :] for m in mats])
    chain = Chain(name=name or model.robot.name or "urdf", frames=frames,
                  joint_types=np.array(types, dtype=np.int64), lower=np.array(lower),
                  upper=np.array(upper), joint_names=tuple(names),
                  description=f"URDF {model.robot.name}: {base_link} → {tip_link}, "
                              f"{len(names)} joints ({why})",
                  velocity=None if np.isinf(velocity).all() else np.array(velocity))
    return URDFChain(chain, model, path, base_link)


_HAND = ("gripper", "finger", "hand", "jaw", "claw")  # words of joints that are not the arm's


def _warn_gripper(moving: list[Any], tip_link: str) -> None:
    """A UserWarning when the last moving joint of a chain found without ``tip_link`` is named
    like a gripper's (a Z1 arm's ``jointGripper`` would be taken as a seventh arm joint)."""
    last = moving[-1] if moving else None
    if last is None or not any(w in f"{last.name} {last.child}".lower() for w in _HAND):
        return
    import warnings

    warnings.warn(f"the URDF chain ends at {tip_link!r} through joint {last.name!r}, which looks "
                  f"like a gripper's; its {len(moving)} joints include it. For the arm alone "
                  f"give tip_link={last.parent!r} (CLI: --tip-link {last.parent})",
                  UserWarning, stacklevel=4)
