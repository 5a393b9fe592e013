"""The geometry method: grooves built into the mesh as triangles
(docs/geometry.md), the reference the grooves method is measured against."""
from .build import GrooveGeometry, build_groove_geometry

__all__ = ["GrooveGeometry", "build_groove_geometry"]
