"""cuRobo's world YAML (``cuboid`` / ``sphere`` / ``capsule`` / ``cylinder`` entries; eosma adds
``halfspace``), read into a :class:`~eosma.collision.scene.Scene` with one clear error for each
fault.

    cuboid:   {name: {dims: [x, y, z], pose: [x, y, z, qw, qx, qy, qz]}}
    sphere:   {name: {radius: r, position: [x, y, z]}}   (or pose: its first three)
    capsule:  {name: {radius: r, base: [x, y, z], tip: [x, y, z], pose: [...]}}
    cylinder: {name: {radius: r, height: h, pose: [...]}}
    halfspace: {name: {normal: [x, y, z], point: [x, y, z]}}
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from eosma.collision.scene_values import SceneError, quaternion_pose

_KEYS = {"cuboid": ({"dims", "pose"}, {"dims"}),
         "sphere": ({"radius", "position", "pose"}, {"radius"}),
         "capsule": ({"radius", "base", "tip", "pose"}, {"radius", "base", "tip"}),
         "cylinder": ({"radius", "height", "pose"}, {"radius", "height", "pose"}),
         "halfspace": ({"normal", "point"}, {"normal"})}
_UNSUPPORTED = {"mesh", "blox", "voxel"}
_LOOKS = {"color", "texture", "texture_id"}  # cuRobo's rendering fields: ignored


def read_scene(scene: Any, source: str | Path) -> Any:
    """Parse a YAML file (a path) or YAML text (a string with a newline or a colon)."""
    import yaml

    text_given = isinstance(source, str) and ("\n" in source or ":" in source) and not Path(
        source).is_file()
    where = "scene text" if text_given else f"scene file {source}"
    if text_given:
        text = str(source)
    else:
        path = Path(source)
        if not path.is_file():
            raise SceneError(f"scene file not found: {path}")
        text = path.read_text(encoding="utf-8")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SceneError(f"{where}: not YAML: {exc}".splitlines()[0]) from None
    return scene_from_dict(scene, data, where)


def scene_from_dict(scene: Any, data: Any, where: str = "scene") -> Any:
    """Add the obstacles of a parsed world mapping to ``scene``."""
    if data is None:
        return scene
    if not isinstance(data, dict):
        raise SceneError(f"{where}: the top level must map kinds (cuboid, sphere, capsule, "
                         f"cylinder, halfspace) to obstacles, got {type(data).__name__}")
    for kind, entries in data.items():
        if kind in _UNSUPPORTED:
            raise SceneError(f"{where}: {kind!r} obstacles are not supported (use cuboid, "
                             "sphere, capsule, cylinder or halfspace)")
        if kind not in _KEYS:
            raise SceneError(f"{where}: unknown obstacle kind {kind!r} (use cuboid, sphere, "
                             "capsule, cylinder or halfspace)")
        if entries is None:
            continue
        if not isinstance(entries, dict):
            raise SceneError(f"{where}: {kind} must map names to obstacles")
        allowed, needed = _KEYS[kind]
        for name, entry in entries.items():
            label = f"{where}: {kind} {name!r}"
            if not isinstance(entry, dict):
                raise SceneError(f"{label} must be a mapping of its fields")
            missing = sorted(needed - set(entry))
            if missing:
                raise SceneError(f"{label} has no {', '.join(missing)}")
            extra = sorted(set(entry) - allowed - _LOOKS)
            if extra:
                raise SceneError(f"{label}: unknown field(s) {', '.join(map(str, extra))} "
                                 f"(allowed: {', '.join(sorted(allowed | _LOOKS))})")
            try:
                _add(scene, kind, str(name), entry)
            except SceneError as exc:
                raise SceneError(f"{where}: {exc}") from None
    return scene


def _add(scene: Any, kind: str, name: str, e: dict) -> None:
    pose = e.get("pose", (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0))
    if kind == "cuboid":
        scene.add_box(name, e["dims"], pose)
    elif kind == "sphere":
        if "position" in e and "pose" in e:
            raise SceneError(f"sphere {name!r}: give position or pose, not both")
        if "position" in e:
            scene.add_sphere(name, e["position"], e["radius"])
        else:
            if "pose" not in e:
                raise SceneError(f"sphere {name!r} has no position")
            scene.add_sphere(name, quaternion_pose(pose, f"sphere {name!r}: pose")[:, 3],
                             e["radius"])
    elif kind == "capsule":
        scene.add_capsule(name, e["radius"], e["base"], e["tip"], pose)
    elif kind == "cylinder":
        scene.add_cylinder(name, e["radius"], e["height"], pose)
    else:
        scene.add_halfspace(name, e["normal"], e.get("point", (0.0, 0.0, 0.0)))
