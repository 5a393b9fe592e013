"""MeshData / GrooveSurfaceData built directly (no stage), and a reader of
the built triangles back into (u, v, height) for checks."""
import numpy as np

from furrow.delegate.groove_adapter import GrooveSurfaceData
from furrow.delegate.mesh_adapter import MeshData


def plane_mesh(origin=(0, 0, 0), du=(1, 0, 0), dv=(0, 1, 0), uv0=(0, 0), uv_size=(1, 1), n=1):
    """An n x n grid of quads spanning UV [uv0, uv0 + uv_size] mapped
    affinely to world origin + u' du + v' dv (u', v' in [0, 1])."""
    origin, du, dv = (np.asarray(x, float) for x in (origin, du, dv))
    g = np.linspace(0, 1, n + 1)
    uu, vv = np.meshgrid(g, g, indexing="xy")
    pts = origin + uu.reshape(-1, 1) * du + vv.reshape(-1, 1) * dv
    uvp = np.asarray(uv0) + np.stack([uu.ravel(), vv.ravel()], -1) * np.asarray(uv_size)
    tris = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 2, a + n + 1
            tris += [(a, b, c), (a, c, d)]
    idx = np.array(tris, np.uint32)
    return MeshData(pts.astype(np.float32), idx, np.zeros((0,), np.float32),
                    uvp[idx].astype(np.float32))


def grooves(paths, profile_list, profile_index=None, scales=None, cubic=False, periodic=False,
            facet_materials=None, repeat=False, surface_material=0):
    pc = np.array([len(p) for p in profile_list], np.int32)
    nf = int((pc - 1).sum())
    fm = (np.arange(nf, dtype=np.int32) + 1 if facet_materials is None
          else np.asarray(facet_materials, np.int32))
    paths = [np.asarray(p, float) for p in paths]
    n = len(paths)
    idx = np.zeros(n, np.int32) if profile_index is None else np.asarray(profile_index, np.int32)
    sc = (np.ones(sum(len(p) for p in paths)) if scales is None
          else np.concatenate([np.broadcast_to(np.asarray(s, float), (len(p),))
                               for s, p in zip(scales, paths)]))
    return GrooveSurfaceData(
        profile_points=np.concatenate([np.asarray(p, float) for p in profile_list]),
        profile_counts=pc, facet_materials=fm,
        path_points=np.concatenate(paths), path_counts=np.array([len(p) for p in paths], np.int32),
        path_profiles=idx, path_scales=sc, path_cubic=np.full(n, int(cubic), np.int32),
        path_periodic=np.full(n, int(periodic), np.int32), grid=(0, 0), repeat=repeat,
        surface_material=surface_material)


def to_uvh(mesh, geo):
    """Built triangles in (u, v, height) coordinates (T, 3, 3) of the base
    plane (one affine map for the whole mesh: planar meshes only), and the
    triangles' materials."""
    P = mesh.points[mesh.indices[0]].astype(float)
    UV = mesh.uvs[0].astype(float)
    E = np.stack([P[1] - P[0], P[2] - P[0]], 0)            # (2, 3)
    D = np.stack([UV[1] - UV[0], UV[2] - UV[0]], 1)        # (2, 2) columns... rows
    A = np.linalg.solve(D.T, E)                           # rows dP/du, dP/dv
    n = np.cross(A[0], A[1])
    s = np.sqrt(np.linalg.norm(n))
    n = n / np.linalg.norm(n)
    M = np.stack([A[0], A[1], n * s], 0)                  # rows: world = uvh @ M + c
    c = P[0] - UV[0] @ A
    W = geo.points[geo.indices].astype(float)
    uvh = (W - c) @ np.linalg.inv(M)
    return uvh


def ray_heights(uvh, samples, chunk=512):
    """Height of the built surface above each UV sample (first hit of a
    vertical ray from above) and the number of non-vertical triangles
    covering it (1 for a heightfield without holes or overlaps), and the
    index of the triangle hit."""
    tri = uvh
    a, b, c = tri[:, 0, :2], tri[:, 1, :2], tri[:, 2, :2]
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    flat = np.abs(det) > 1e-14
    index = np.nonzero(flat)[0]
    a, b, c, det, hh = a[flat], b[flat], c[flat], det[flat], tri[flat][:, :, 2]
    heights = np.full(len(samples), np.nan)
    count = np.zeros(len(samples), int)
    hit = np.full(len(samples), -1)
    for s in range(0, len(samples), chunk):
        p = samples[s:s + chunk, None, :]
        l1 = ((p[..., 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (p[..., 1] - a[:, 1]) * (c[:, 0] - a[:, 0])) / det
        l2 = ((b[:, 0] - a[:, 0]) * (p[..., 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (p[..., 0] - a[:, 0])) / det
        l0 = 1 - l1 - l2
        tol = -1e-9
        inside = (l0 >= tol) & (l1 >= tol) & (l2 >= tol)
        strictly = (l0 > 1e-7) & (l1 > 1e-7) & (l2 > 1e-7)
        h = l0 * hh[:, 0] + l1 * hh[:, 1] + l2 * hh[:, 2]
        hv = np.where(inside, h, -np.inf)
        best = hv.argmax(axis=1)
        heights[s:s + chunk] = hv[np.arange(len(best)), best]
        hit[s:s + chunk] = index[best]
        count[s:s + chunk] = strictly.sum(axis=1)
        miss = ~inside.any(axis=1)
        heights[s:s + chunk][miss] = np.nan
        hit[s:s + chunk][miss] = -1
    return heights, count, hit
