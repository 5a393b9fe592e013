"""build_groove_geometry: a grooved surface as plain triangles (the
geometry method, the reference for the grooves method; docs/geometry.md).

Pipeline, all in the UV space of the mesh:
  pieces.py      paths -> straight pieces (Bezier tessellated, periodic closed,
                 uvWrap repeat copies)
  strip.py       each piece's groove as lines (breaklines, ends) and planes
  cell_complex   the base triangles as a conforming complex of convex cells
  quadtree.py    phase 0: cut cells where carving would cut far and wide
  carve.py       phase 1: split cells by each piece's strip and breaklines
  resolve.py     phase 2: split until one plane wins each cell (the rule)
  merge.py       phase 2b: merge neighbours on the same plane
  lift.py        phase 3: raise cells by height * s along the normal, weld,
                 fan-triangulate
  walls.py       phase 4: vertical walls along jumps
Exact (to float rounding) for straight pieces on planar meshes with affine
UVs; Bezier paths are exact for their tessellation.
"""
from dataclasses import dataclass, field

import numpy as np

from .base_mesh import BaseMesh
from .carve import carve
from .cell_complex import CellComplex
from .merge import merge_cells
from .lift import Lifted, cell_heights, triangulate, weld
from .pieces import repeat_copies, straight_pieces
from .quadtree import subdivide
from .resolve import resolve
from ..resources import BYTES_PER_GEOMETRY_PIECE
from .strip import piece_strips
from .walls import build_walls, split_twisting_jumps


@dataclass
class GrooveGeometry:
    points: np.ndarray              # (N, 3) float32 world
    indices: np.ndarray             # (T, 3) uint32
    normals: np.ndarray             # (T, 3, 3) float32, or (0,) = flat facets
    uvs: np.ndarray                 # (T, 3, 2) float32, or (0,)
    triangle_materials: np.ndarray  # (T,) int32 core material ids
    info: dict = field(default_factory=dict)


def _profiles(gdata):
    counts = np.asarray(gdata.profile_counts, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    facets = np.concatenate([[0], np.cumsum(counts - 1)[:-1]])
    pts = np.asarray(gdata.profile_points, dtype=np.float64).reshape(-1, 2)
    return [(pts[s:s + n], int(f)) for s, n, f in zip(starts, counts, facets)]


def _reach(pieces, profiles):
    """Reach of each piece's strip beyond its ends: twice the largest |b|
    times the largest scale (a mitred corner lies within 1 / cos(30 deg))."""
    width = np.array([np.abs(p[:, 0]).max() for p, _ in profiles])
    return 2.0 * width[pieces.profile] * np.maximum(pieces.s0, pieces.s1)


def build_groove_geometry(mesh, gdata, chordal_tolerance=1e-3, keep_uvs=False,
                          budget=None) -> GrooveGeometry:
    """Triangles of the grooved surface of `mesh` (MeshData) with grooves
    `gdata` (GrooveSurfaceData). keep_uvs: also return corner UVs (the
    renderer does not need them: materials are constant per triangle).
    budget: a resources.MemoryBudget that the straight pieces are counted in
    before the triangles are built (a tiny tolerance multiplies them)."""
    if not chordal_tolerance > 0:
        raise ValueError("chordal tolerance must be > 0 (UV units)")
    base = BaseMesh(mesh)
    profiles = _profiles(gdata)
    pieces = straight_pieces(gdata, chordal_tolerance)
    if budget is not None:
        budget.add(len(pieces) * BYTES_PER_GEOMETRY_PIECE,
                   f"{len(pieces)} straight groove pieces (chordal tolerance "
                   f"{chordal_tolerance:g})")
    valid = np.nonzero(base.valid)[0]
    uv_valid = base.uv[valid].reshape(-1, 2)
    if gdata.repeat and len(valid):
        pieces = repeat_copies(pieces, _reach(pieces, profiles), uv_valid.min(0), uv_valid.max(0))
    scale_uv = max(1.0, float(np.abs(uv_valid).max()) if len(valid) else 1.0,
                   float(np.abs(pieces.p0).max()) if len(pieces) else 1.0)
    eps = 1e-9 * scale_uv
    cx = CellComplex(eps)

    # Base triangles as cells; corners with the same point and UV are one vertex.
    vertex_of = {}
    for t in valid.tolist():
        verts = []
        for c in range(3):
            key = (int(base.indices[t, c]), float(base.uv[t, c, 0]), float(base.uv[t, c, 1]))
            if key not in vertex_of:
                vertex_of[key] = cx.add_vertex(key[1], key[2])
            verts.append(vertex_of[key])
        cx.add_cell(verts, t)

    strips = []
    for i in range(len(pieces)):
        prof, first_facet = profiles[pieces.profile[i]]
        strips += piece_strips(len(strips), pieces.p0[i], pieces.p1[i], pieces.s0[i],
                               pieces.s1[i], prof, first_facet, pieces.m0[i], pieces.m1[i])
    for k, s in enumerate(strips):  # members are (strip index, facet)
        s.piece = k
    facet_materials = np.asarray(gdata.facet_materials, dtype=np.int64)

    def plane_of(member):
        return strips[member[0]].planes[member[1]]

    def material_of(member):
        if member is None:
            return int(gdata.surface_material)
        s = strips[member[0]]
        return int(facet_materials[s.first_facet + member[1]])

    nodes = subdivide(cx, strips)
    carve(cx, strips)
    winner = resolve(cx, plane_of)
    merges = merge_cells(cx, winner, base.group)
    split_twisting_jumps(cx, winner, plane_of)
    heights = cell_heights(cx, winner, plane_of)
    lifted = Lifted()
    wid, levels = weld(cx, heights, lifted, eps)
    cell_tris, cell_owner = triangulate(cx, winner, plane_of, wid, lifted)
    wall_tris, wall_mats, wall_dirs = build_walls(cx, winner, plane_of, material_of, strips,
                                                  wid, levels, lifted)
    points = lifted.finish(base)

    # Assemble: cell triangles, walls, then untouched triangles (no UV area).
    tri = np.array(cell_tris + wall_tris, dtype=np.int64).reshape(-1, 3)
    mats = [material_of(winner[c]) for c in cell_owner] + wall_mats
    n_cell = len(cell_tris)
    src_tri = np.array([cx.tri[c] for c in cell_owner] +
                       [lifted.tri[w[0]] for w in wall_tris], dtype=np.int64)
    passthrough = np.nonzero(~base.valid)[0]
    if len(passthrough):
        off = len(points)
        points = np.vstack([points, base.world[passthrough].reshape(-1, 3)])
        tri = np.vstack([tri, off + np.arange(3 * len(passthrough)).reshape(-1, 3)])
        mats += [int(gdata.surface_material)] * len(passthrough)

    # Drop triangles without area (slivers of width below eps).
    P = points[tri]
    area2 = np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1)
    extent = max(1e-30, float(np.ptp(points, axis=0).max()) if len(points) else 1.0)
    keep = area2 > (1e-12 * extent) ** 2
    uv_corner = np.array(lifted.uv, dtype=np.float64).reshape(-1, 2)
    normals = np.zeros((0,), np.float32)
    if base.normals is not None:
        normals = _normals(base, tri, n_cell, len(wall_tris), src_tri, uv_corner, cell_owner,
                           winner, plane_of, wall_dirs, passthrough, mesh)
        normals = normals[keep].astype(np.float32)
    uvs = np.zeros((0,), np.float32)
    if keep_uvs:
        uvs = _corner_uvs(tri, uv_corner, base, passthrough)[keep].astype(np.float32)
    tri = tri[keep]
    info = {
        "triangles": int(len(tri)),
        "wall_triangles": int(keep[n_cell:n_cell + len(wall_tris)].sum()),
        "cells": int(len(winner)),
        "pieces": int(len(pieces)),
        "strips": int(len(strips)),
        "quadtree_splits": int(nodes),
        "merges": int(merges),
        "chordal_tolerance": float(chordal_tolerance),
    }
    return GrooveGeometry(points.astype(np.float32), tri.astype(np.uint32), normals, uvs,
                          np.array(mats, dtype=np.int32)[keep], info)


def _corner_uvs(tri, uv_corner, base, passthrough):
    n_lifted = len(uv_corner)
    uv = np.zeros((len(tri), 3, 2))
    lifted_rows = tri.max(axis=1) < n_lifted
    uv[lifted_rows] = uv_corner[tri[lifted_rows]]
    uv[~lifted_rows] = base.uv[passthrough]
    return uv


def _normals(base, tri, n_cell, n_wall, src_tri, uv_corner, cell_owner, winner, plane_of,
             wall_dirs, passthrough, mesh):
    """Corner shading normals when the base mesh has normals: each facet's
    texture-space normal through the interpolated frame (base_mesh.py)."""
    n_tex = np.zeros((n_cell + n_wall, 3))
    for i, c in enumerate(cell_owner):
        m = winner[c]
        gu, gv = (0.0, 0.0) if m is None else plane_of(m)[:2]
        n_tex[i] = (-gu, -gv, 1.0)
    if n_wall:
        d = np.array(wall_dirs, dtype=np.float64)
        n_tex[n_cell:] = np.stack([d[:, 1], -d[:, 0], np.zeros(len(d))], -1)
    rows = n_cell + n_wall
    corners_uv = uv_corner[tri[:rows]].reshape(-1, 2)
    tri3 = np.repeat(src_tri, 3)
    out = np.zeros((len(tri), 3, 3))
    if rows:
        out[:rows] = base.world_normals(tri3, corners_uv, np.repeat(n_tex, 3, axis=0)).reshape(-1, 3, 3)
    if len(passthrough):
        out[rows:] = base.normals[passthrough]
    return out
