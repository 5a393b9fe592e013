"""build_groove_geometry: a grooved surface as plain triangles (the
geometry method, the reference for the grooves method; docs/geometry.md).

The builder is C++ (cpp/src/geometry/build_geometry.h: straight pieces,
strips, a conforming cell complex carved by every groove, the heightfield
rule resolved per cell, merged, lifted, welded and walled); this module
hands it the flat arrays of the mesh and groove adapters.
"""
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from ..resources import BYTES_PER_GEOMETRY_PIECE
from .arrays import expand_arrays


@dataclass
class GrooveGeometry:
    points: np.ndarray              # (N, 3) float32 world
    indices: np.ndarray             # (T, 3) uint32
    normals: np.ndarray             # (T, 3, 3) float32, or (0,) = flat facets
    uvs: np.ndarray                 # (T, 3, 2) float32, or (0,)
    triangle_materials: np.ndarray  # (T,) int32 core material ids
    info: dict = field(default_factory=dict)


def groove_arrays(gdata):
    """The GrooveSurfaceData fields the C++ builder takes, in its order."""
    return (gdata.profile_points, gdata.profile_counts, gdata.facet_materials,
            gdata.path_points, gdata.path_counts, gdata.path_profiles, gdata.path_scales,
            gdata.path_cubic, gdata.path_periodic)


def build_groove_geometry(mesh, gdata, chordal_tolerance=1e-3, keep_uvs=False,
                          budget=None) -> GrooveGeometry:
    """Triangles of the grooved surface of `mesh` (MeshData) with grooves
    `gdata` (GrooveSurfaceData; procedural arrays are built as their
    copies, geometry/arrays.py). keep_uvs: also return corner UVs (each
    point's UV is that of the base point it is raised from; the renderer
    looks textures up there).
    budget: a resources.MemoryBudget that the straight pieces are counted in
    before the triangles are built (a tiny tolerance multiplies them).
    info holds the counts, build_seconds and peak_bytes (the builder's own
    structures at their largest)."""
    if not chordal_tolerance > 0:
        raise ValueError("chordal tolerance must be > 0 (UV units)")

    def on_pieces(n):
        if budget is not None:
            budget.add(n * BYTES_PER_GEOMETRY_PIECE,
                       f"{n} straight groove pieces (chordal tolerance {chordal_tolerance:g})")

    gdata = expand_arrays(gdata, budget)
    out = _core.build_groove_geometry(
        mesh.points, mesh.indices, mesh.normals, mesh.uvs, *groove_arrays(gdata),
        repeat=bool(gdata.repeat), surface_material=int(gdata.surface_material),
        chordal_tolerance=float(chordal_tolerance), keep_uvs=keep_uvs, on_pieces=on_pieces)
    return GrooveGeometry(out["points"], out["indices"], out["normals"], out["uvs"],
                          out["triangle_materials"], out["info"])
