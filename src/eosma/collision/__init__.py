"""Collision geometry: robot shapes (spheres, capsules), scenes, signed distances.

Its names load on first use (a module ``__getattr__``), so that the goal kernels, which take
its compiled distances, do not load the URDF readers with ``import eosma``."""

from __future__ import annotations

import importlib

_HOME = {"CollisionModel": "distance", "DistanceReport": "distance", "distances": "distance",
         "RobotGeometry": "model", "Shape": "model", "build_geometry": "model",
         "Scene": "scene", "SceneError": "scene", "geometry_of": "urdf", "load_urdf": "urdf",
         "read_srdf_pairs": "urdf"}

__all__ = ["CollisionModel", "DistanceReport", "RobotGeometry", "Scene", "SceneError", "Shape",
           "build_geometry", "distances", "geometry_of", "load_urdf", "read_srdf_pairs"]


def __getattr__(name: str):
    home = _HOME.get(name)
    if home is None:
        try:
            return importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    return getattr(importlib.import_module(f"{__name__}.{home}"), name)


def __dir__() -> list[str]:
    return sorted(__all__)
