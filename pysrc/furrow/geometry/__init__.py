"""The geometry method: grooves built into the mesh as triangles
(docs/geometry.md), the reference the grooves method is measured against.
The builder is C++ (cpp/src/geometry)."""
from .build import GrooveGeometry, build_groove_geometry, groove_arrays

__all__ = ["GrooveGeometry", "build_groove_geometry", "groove_arrays"]
