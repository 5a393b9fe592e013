"""UsdGeomMesh -> world-space triangles with corner-expanded primvars.

Polygons are fan-triangulated; every primvar (normals, the UV primvar) of
any interpolation (constant, uniform, vertex, varying, faceVarying; indexed
or not) is expanded to the three corners of each triangle, so the C++ core
sees one layout only. Subdivision surfaces (catmullClark, loop) go to
subdiv_adapter instead; bilinear ones are their cage, which this adapter
triangulates.
"""
from dataclasses import dataclass, field

import numpy as np
from pxr import Gf, UsdGeom

from ..errors import FurrowError
from ..validation.scene_checks import primvar_findings, refuse


@dataclass
class MeshData:
    points: np.ndarray    # (N, 3) float32, world space
    indices: np.ndarray   # (T, 3) uint32 into points
    normals: np.ndarray   # (T, 3, 3) float32 world corner normals, or (0,)
    uvs: np.ndarray       # (T, 3, 2) float32 corner UVs, or (0,)
    # displayColor: (3,) constant or (T, 3, 3) corners, or (0,)
    colors: np.ndarray = field(default_factory=lambda: np.zeros((0,), np.float32))
    tri_face: np.ndarray = None  # (T,) the polygon each triangle comes from


def _fan(counts: np.ndarray):
    """Face-vertex index (T, 3) and face index (T,) of each fan triangle."""
    counts = counts.astype(np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    ntri = np.maximum(counts - 2, 0)
    face = np.repeat(np.arange(len(counts)), ntri)
    # k-th triangle of a face: (start, start + k + 1, start + k + 2)
    k = np.arange(ntri.sum()) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    s = starts[face]
    return np.stack([s, s + k + 1, s + k + 2], axis=1), face


def _expand(values, interpolation, tri_fv, tri_face, fvi, what, prim):
    """Expand primvar values to triangle corners (T, 3, dim)."""
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        values = values[:, None]
    if interpolation == UsdGeom.Tokens.constant:
        idx = np.zeros_like(tri_fv)
    elif interpolation == UsdGeom.Tokens.uniform:
        idx = np.repeat(tri_face[:, None], 3, axis=1)
    elif interpolation in (UsdGeom.Tokens.vertex, UsdGeom.Tokens.varying):
        idx = fvi[tri_fv]
    elif interpolation == UsdGeom.Tokens.faceVarying:
        idx = tri_fv
    else:
        raise FurrowError(f"unknown interpolation '{interpolation}'", prim=prim, prop=what)
    if len(idx) and (idx.max() >= len(values)):
        raise FurrowError(
            f"{len(values)} values are too few for {interpolation} interpolation",
            prim=prim, prop=what)
    return values[idx]


def _numbers(value, dtype, prim, what) -> np.ndarray:
    """An attribute's value as a numpy array, or FurrowError when it is not
    numbers (an attribute authored with a foreign type)."""
    try:
        return np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise FurrowError(f"holds {type(value).__name__} {str(value)[:40]!r}; expected "
                          "numbers", prim=prim, prop=what) from None


def _world(matrix: Gf.Matrix4d):
    m = np.array(matrix, dtype=np.float64)  # row-vector convention: p' = p @ m
    return m[:3, :3], m[3, :3]


def read_topology(mesh: UsdGeom.Mesh, time):
    """points (N, 3), faceVertexCounts, faceVertexIndices as checked arrays."""
    prim = mesh.GetPrim()
    path = str(prim.GetPath())
    pts = mesh.GetPointsAttr().Get(time)
    counts = mesh.GetFaceVertexCountsAttr().Get(time)
    fvi = mesh.GetFaceVertexIndicesAttr().Get(time)
    if pts is None or counts is None or fvi is None:
        raise FurrowError("mesh needs points, faceVertexCounts and faceVertexIndices",
                          prim=path)
    pts = _numbers(pts, np.float64, path, "points").reshape(-1, 3)
    counts = _numbers(counts, np.int64, path, "faceVertexCounts")
    fvi = _numbers(fvi, np.int64, path, "faceVertexIndices")
    if counts.sum() != len(fvi) or (counts < 0).any():
        raise FurrowError("faceVertexCounts does not match faceVertexIndices", prim=path,
                          prop="faceVertexCounts")
    if len(fvi) and (fvi.min() < 0 or fvi.max() >= len(pts)):
        raise FurrowError("faceVertexIndices out of range of points", prim=path,
                          prop="faceVertexIndices")
    if not np.isfinite(pts).all():
        raise FurrowError("non-finite point coordinates", prim=path, prop="points")
    return pts, counts, fvi


def flattened(pv: UsdGeom.Primvar, time):
    """pv.ComputeFlattened(time), refused with the primvar named when a value
    is not finite or an index is out of range of its values (furrow:MeshValues'
    check of one primvar)."""
    refuse(pv.GetAttr().GetPrim(), primvar_findings(pv, time))
    return pv.ComputeFlattened(time)


def display_color(pv_api, time):
    """The displayColor primvar's (flattened values (K, 3), interpolation), or None."""
    pv = pv_api.GetPrimvar("displayColor")
    if not (pv and pv.HasAuthoredValue()):
        return None
    values = flattened(pv, time)
    if values is None or len(values) == 0:
        return None
    return np.asarray(values, np.float64).reshape(-1, 3), pv.GetInterpolation()


def translate_mesh(mesh: UsdGeom.Mesh, time, xform_cache, uv_primvar="st",
                   matrix=None) -> MeshData:
    """Read, triangulate and transform one mesh at `time` (to the world, or
    by `matrix` when given: into a prototype's space)."""
    prim = mesh.GetPrim()
    path = str(prim.GetPath())
    pts, counts, fvi = read_topology(mesh, time)
    tri_fv, tri_face = _fan(counts)
    rot, trans = _world(xform_cache.GetLocalToWorldTransform(prim) if matrix is None else matrix)
    world = pts @ rot + trans
    with np.errstate(over="ignore"):  # the core stores float: overflow is what we look for
        in_float_range = np.isfinite(world.astype(np.float32)).all()
    if not in_float_range:
        raise FurrowError("points leave the float range under the world transform",
                          prim=path, prop="points")
    indices = fvi[tri_fv].astype(np.uint32)

    normals = np.zeros((0,), np.float32)
    pv_api = UsdGeom.PrimvarsAPI(prim)
    pv_n = pv_api.GetPrimvar("normals")
    if pv_n and pv_n.HasAuthoredValue():
        nvals, ninterp = flattened(pv_n, time), pv_n.GetInterpolation()
    else:
        nvals, ninterp = mesh.GetNormalsAttr().Get(time), mesh.GetNormalsInterpolation()
    if nvals is not None and len(nvals):
        n = _expand(nvals, ninterp, tri_fv, tri_face, fvi, "normals", path)
        if not np.isfinite(n).all():
            raise FurrowError("non-finite normals", prim=path, prop="normals")
        inv_t = np.linalg.inv(rot).T  # normals transform by the inverse transpose
        normals = (n @ inv_t).astype(np.float32)

    uvs = np.zeros((0,), np.float32)
    pv_uv = pv_api.GetPrimvar(uv_primvar)
    if pv_uv and pv_uv.HasAuthoredValue():
        uv = _expand(flattened(pv_uv, time), pv_uv.GetInterpolation(), tri_fv, tri_face,
                     fvi, f"primvars:{uv_primvar}", path)
        if uv.shape[-1] != 2:
            raise FurrowError("UV primvar must have 2 components", prim=path,
                              prop=f"primvars:{uv_primvar}")
        if not np.isfinite(uv).all():
            raise FurrowError("non-finite texture coordinates", prim=path,
                              prop=f"primvars:{uv_primvar}")
        uvs = uv.astype(np.float32)

    colors = np.zeros((0,), np.float32)
    dc = display_color(pv_api, time)
    if dc is not None:
        values, interp = dc
        if interp == UsdGeom.Tokens.constant:
            colors = values[0].astype(np.float32)
        else:
            colors = _expand(values, interp, tri_fv, tri_face, fvi, "primvars:displayColor",
                             path).astype(np.float32)
    return MeshData(world.astype(np.float32), indices, normals, uvs, colors, tri_face)
