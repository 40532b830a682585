"""Collision geometry: robot shapes (spheres, capsules), scenes, signed distances."""

from eosma.collision.distance import CollisionModel, DistanceReport, distances
from eosma.collision.model import RobotGeometry, Shape, build_geometry
from eosma.collision.scene import Scene, SceneError
from eosma.collision.urdf import geometry_of, load_urdf, read_srdf_pairs

__all__ = ["CollisionModel", "DistanceReport", "RobotGeometry", "Scene", "SceneError", "Shape",
           "build_geometry", "distances", "geometry_of", "load_urdf", "read_srdf_pairs"]
