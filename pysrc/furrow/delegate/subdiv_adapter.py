"""UsdGeomMesh with subdivisionScheme catmullClark (or loop) -> the cage
for Embree's subdivision geometry, which renders the Catmull-Clark limit
surface (docs/conventions.md).

Creases (creaseIndices as chains, creaseLengths, creaseSharpnesses one per
crease or one per edge) become per-edge sharpness; cornerIndices /
cornerSharpnesses, holeIndices and interpolateBoundary map to Embree's
vertex creases, holes and boundary modes. Texture coordinates keep their
own face-varying topology (the primvar's indices, else one value per face
vertex, or the vertex indices for vertex interpolation). displayColor is
constant or per face (vertex and face-varying colours are averaged per face).
"""
from dataclasses import dataclass

import numpy as np
from pxr import UsdGeom

from ..errors import FurrowError
from .mesh_adapter import _world, display_color, read_topology

# Embree's RTCSubdivisionMode values.
_BOUNDARY = {"none": 0, "edgeOnly": 1, "edgeAndCorner": 2}


@dataclass
class SubdivData:
    points: np.ndarray        # (N, 3) float32
    face_counts: np.ndarray   # (F,) uint32
    indices: np.ndarray       # face vertex indices, uint32
    uvs: np.ndarray           # (K, 2) float32, or (0,)
    uv_indices: np.ndarray    # one per face vertex into uvs, or (0,)
    crease_edges: np.ndarray  # (E, 2) uint32
    crease_weights: np.ndarray
    corner_vertices: np.ndarray
    corner_weights: np.ndarray
    holes: np.ndarray
    boundary_mode: int
    colors: np.ndarray        # (3,) or (F, 3), or (0,)


def _creases(mesh, time, path):
    idx = np.asarray(mesh.GetCreaseIndicesAttr().Get(time) or [], np.int64)
    lengths = np.asarray(mesh.GetCreaseLengthsAttr().Get(time) or [], np.int64)
    sharp = np.asarray(mesh.GetCreaseSharpnessesAttr().Get(time) or [], np.float64)
    if lengths.sum() != len(idx) or (lengths < 2).any():
        raise FurrowError("creaseLengths does not match creaseIndices", prim=path,
                          prop="creaseLengths")
    per_edge = len(sharp) == int((lengths - 1).sum()) and len(sharp) != len(lengths)
    if not per_edge and len(sharp) != len(lengths):
        raise FurrowError("creaseSharpnesses needs one value per crease or per crease edge",
                          prim=path, prop="creaseSharpnesses")
    edges, weights, start, e = [], [], 0, 0
    for c, n in enumerate(lengths):
        chain = idx[start:start + n]
        for k in range(n - 1):
            edges.append((chain[k], chain[k + 1]))
            weights.append(sharp[e] if per_edge else sharp[c])
            e += 1
        start += n
    return (np.asarray(edges, np.uint32).reshape(-1, 2), np.asarray(weights, np.float32))


def _uvs(pv_api, uv_primvar, time, counts, fvi, path):
    pv = pv_api.GetPrimvar(uv_primvar)
    if not (pv and pv.HasAuthoredValue()):
        return np.zeros((0,), np.float32), np.zeros((0,), np.uint32)
    values = np.asarray(pv.Get(time), np.float64)
    if values.ndim != 2 or values.shape[1] != 2:
        raise FurrowError("UV primvar must have 2 components", prim=path,
                          prop=f"primvars:{uv_primvar}")
    interp = pv.GetInterpolation()
    indices = pv.GetIndices(time) if pv.IsIndexed() else None
    if interp == UsdGeom.Tokens.faceVarying:
        uv_idx = np.asarray(indices, np.int64) if indices is not None else np.arange(len(fvi))
    elif interp in (UsdGeom.Tokens.vertex, UsdGeom.Tokens.varying):
        if indices is not None:
            values = values[np.asarray(indices, np.int64)]
        uv_idx = fvi
    elif interp == UsdGeom.Tokens.uniform:
        if indices is not None:
            values = values[np.asarray(indices, np.int64)]
        uv_idx = np.repeat(np.arange(len(counts)), counts)
    else:  # constant
        values, uv_idx = values[:1], np.zeros(len(fvi), np.int64)
    if len(uv_idx) != len(fvi) or (len(uv_idx) and uv_idx.max() >= len(values)):
        raise FurrowError(f"{len(values)} values are too few for {interp} interpolation",
                          prim=path, prop=f"primvars:{uv_primvar}")
    return values.astype(np.float32), uv_idx.astype(np.uint32)


def _face_colors(pv_api, time, counts, fvi, path):
    dc = display_color(pv_api, time)
    if dc is None:
        return np.zeros((0,), np.float32)
    values, interp = dc
    if interp == UsdGeom.Tokens.constant:
        return values[0].astype(np.float32)
    if interp == UsdGeom.Tokens.uniform:
        per_face = values
    else:
        corner = values[fvi] if interp in (UsdGeom.Tokens.vertex, UsdGeom.Tokens.varying) \
            else values
        face = np.repeat(np.arange(len(counts)), counts)
        per_face = np.zeros((len(counts), 3))
        np.add.at(per_face, face, corner[:len(face)])
        per_face /= np.maximum(counts, 1)[:, None]
    if len(per_face) < len(counts):
        raise FurrowError(f"{len(per_face)} values are too few for {interp} interpolation",
                          prim=path, prop="primvars:displayColor")
    return per_face[:len(counts)].astype(np.float32)


def translate_subdiv(mesh: UsdGeom.Mesh, time, matrix, uv_primvar="st") -> SubdivData:
    prim = mesh.GetPrim()
    path = str(prim.GetPath())
    pts, counts, fvi = read_topology(mesh, time)
    rot, trans = _world(matrix)
    edges, weights = _creases(mesh, time, path)
    corners = np.asarray(mesh.GetCornerIndicesAttr().Get(time) or [], np.uint32)
    corner_w = np.asarray(mesh.GetCornerSharpnessesAttr().Get(time) or [], np.float32)
    if len(corners) != len(corner_w):
        raise FurrowError("cornerSharpnesses needs one value per corner", prim=path,
                          prop="cornerSharpnesses")
    pv_api = UsdGeom.PrimvarsAPI(prim)
    uvs, uv_idx = _uvs(pv_api, uv_primvar, time, counts, fvi, path)
    boundary = mesh.GetInterpolateBoundaryAttr().Get(time) or "edgeAndCorner"
    return SubdivData(
        points=(pts @ rot + trans).astype(np.float32),
        face_counts=counts.astype(np.uint32), indices=fvi.astype(np.uint32),
        uvs=uvs, uv_indices=uv_idx, crease_edges=edges, crease_weights=weights,
        corner_vertices=corners, corner_weights=corner_w,
        holes=np.asarray(mesh.GetHoleIndicesAttr().Get(time) or [], np.uint32),
        boundary_mode=_BOUNDARY.get(str(boundary), 2),
        colors=_face_colors(pv_api, time, counts, fvi, path))


def add_subdiv(core, data: SubdivData, material: int, face_materials, prototype: int) -> int:
    return core.add_mesh(
        data.points, data.indices, np.zeros(0, np.float32), data.uvs, material=material,
        triangle_materials=face_materials if face_materials is not None else np.zeros(0, np.int32),
        colors=data.colors, prototype=prototype, face_counts=data.face_counts,
        uv_indices=data.uv_indices, crease_edges=data.crease_edges,
        crease_weights=data.crease_weights, corner_vertices=data.corner_vertices,
        corner_weights=data.corner_weights, holes=data.holes, boundary_mode=data.boundary_mode)
