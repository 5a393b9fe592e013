"""UsdGeom Cube, Sphere, Cylinder, Cone, Capsule and Plane -> triangle
meshes, tessellated from their attributes (size, radius, height, axis,
width, length) at the render time.

Curved surfaces use kSegments around the axis: the chordal error of a circle
of radius R is R (1 - cos(pi / kSegments)) = 5e-4 R, a tenth of a pixel for
a sphere filling a 640x480 image. Normals are the analytic ones, texture
coordinates (u around the axis, v along it) parametric. displayColor is
honoured when constant.
"""
import math

import numpy as np
from pxr import UsdGeom

from .mesh_adapter import MeshData, _world, flattened

SEGMENTS = 96
RINGS = 48

# The canonical surfaces are built around +Z; a cyclic permutation of the
# coordinates (a rotation) points that axis along X or Y.
_AXIS = {"X": [2, 0, 1], "Y": [1, 2, 0], "Z": [0, 1, 2]}


def _grid(profile, segments=SEGMENTS):
    """A surface of revolution about +Z from a profile of (r, z, nr, nz, v)
    rows: points, triangles, per-vertex normals and uvs."""
    prof = np.asarray(profile, np.float64)
    phi = np.linspace(0.0, 2 * math.pi, segments + 1)
    c, s = np.cos(phi)[None, :], np.sin(phi)[None, :]
    r, z, nr, nz, v = (prof[:, k][:, None] for k in range(5))
    pts = np.stack([r * c, r * s, np.broadcast_to(z, (len(prof), segments + 1))], -1)
    nrm = np.stack([nr * c, nr * s, np.broadcast_to(nz, (len(prof), segments + 1))], -1)
    uv = np.stack([np.broadcast_to(phi / (2 * math.pi), (len(prof), segments + 1)),
                   np.broadcast_to(v, (len(prof), segments + 1))], -1)
    w = segments + 1
    i, j = np.meshgrid(np.arange(len(prof) - 1), np.arange(segments), indexing="ij")
    a, b = i * w + j, i * w + j + 1
    cc, d = a + w, b + w
    tris = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3),
                           np.stack([a, d, cc], -1).reshape(-1, 3)])
    return pts.reshape(-1, 3), tris, nrm.reshape(-1, 3), uv.reshape(-1, 2)


def _merge(parts):
    pts, tris, nrm, uv, off = [], [], [], [], 0
    for p, t, n, u in parts:
        pts.append(p); tris.append(t + off); nrm.append(n); uv.append(u)  # noqa: E702
        off += len(p)
    return np.concatenate(pts), np.concatenate(tris), np.concatenate(nrm), np.concatenate(uv)


def _cap(radius, z, up):
    """A disc at height z facing +Z (up) or -Z."""
    nz = 1.0 if up else -1.0
    return _grid([(0.0, z, 0.0, nz, 0.0), (radius, z, 0.0, nz, 1.0)] if up else
                 [(radius, z, 0.0, nz, 1.0), (0.0, z, 0.0, nz, 0.0)])


def _arc(radius, z0, t0, t1, rings, v0, v1):
    """Part of a sphere of `radius` centred at height z0, polar angle t0..t1
    (0 = +Z)."""
    t = np.linspace(t0, t1, rings + 1)
    return [(radius * math.sin(a), z0 + radius * math.cos(a), math.sin(a), math.cos(a),
             v0 + (v1 - v0) * k / rings) for k, a in enumerate(t)]


def _sphere(g, time):
    r = UsdGeom.Sphere(g).GetRadiusAttr().Get(time)
    return _grid(_arc(r, 0.0, math.pi, 0.0, RINGS, 0.0, 1.0)), "Z"


def _cylinder(g, time):
    c = UsdGeom.Cylinder(g)
    r, h = c.GetRadiusAttr().Get(time), c.GetHeightAttr().Get(time)
    side = _grid([(r, -h / 2, 1.0, 0.0, 0.0), (r, h / 2, 1.0, 0.0, 1.0)])
    return _merge([side, _cap(r, h / 2, True), _cap(r, -h / 2, False)]), c.GetAxisAttr().Get(time)


def _cone(g, time):
    c = UsdGeom.Cone(g)
    r, h = c.GetRadiusAttr().Get(time), c.GetHeightAttr().Get(time)
    ln = math.hypot(r, h)
    nr, nz = h / ln, r / ln
    side = _grid([(r, -h / 2, nr, nz, 0.0), (0.0, h / 2, nr, nz, 1.0)])
    return _merge([side, _cap(r, -h / 2, False)]), c.GetAxisAttr().Get(time)


def _capsule(g, time):
    c = UsdGeom.Capsule(g)
    r, h = c.GetRadiusAttr().Get(time), c.GetHeightAttr().Get(time)
    prof = (_arc(r, -h / 2, math.pi, math.pi / 2, RINGS // 2, 0.0, 0.25) +
            _arc(r, h / 2, math.pi / 2, 0.0, RINGS // 2, 0.75, 1.0))
    return _grid(prof), c.GetAxisAttr().Get(time)


def _cube(g, time):
    h = UsdGeom.Cube(g).GetSizeAttr().Get(time) / 2
    parts = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3); n[axis] = sign  # noqa: E702
            u = np.zeros(3); u[(axis + 1) % 3] = 1.0  # noqa: E702
            v = np.cross(n, u)
            corners = np.array([n * h + (a * u + b * v) * h for a, b in
                                ((-1, -1), (1, -1), (1, 1), (-1, 1))])
            parts.append((corners, np.array([[0, 1, 2], [0, 2, 3]]), np.repeat(n[None], 4, 0),
                          np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float64)))
    return _merge(parts), "Z"


def _plane(g, time):
    p = UsdGeom.Plane(g)
    w, ln = p.GetWidthAttr().Get(time) / 2, p.GetLengthAttr().Get(time) / 2
    pts = np.array([[-w, -ln, 0], [w, -ln, 0], [w, ln, 0], [-w, ln, 0]], np.float64)
    return (pts, np.array([[0, 1, 2], [0, 2, 3]]), np.repeat([[0.0, 0.0, 1.0]], 4, 0),
            np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float64)), p.GetAxisAttr().Get(time)


BUILDERS = {"Sphere": _sphere, "Cylinder": _cylinder, "Cone": _cone, "Capsule": _capsule,
            "Cube": _cube, "Plane": _plane}


def translate_gprim(prim, time, matrix) -> MeshData:
    """The prim as a triangle mesh placed by `matrix`."""
    (pts, tris, nrm, uv), axis = BUILDERS[prim.GetTypeName()](prim, time)
    perm = _AXIS.get(str(axis), _AXIS["Z"])
    pts, nrm = pts[:, perm], nrm[:, perm]
    rot, trans = _world(matrix)
    world = pts @ rot + trans
    normals = (nrm[tris] @ np.linalg.inv(rot).T).astype(np.float32)
    colors = np.zeros((0,), np.float32)
    pv = UsdGeom.PrimvarsAPI(prim).GetPrimvar("displayColor")
    if pv and pv.HasAuthoredValue() and pv.GetInterpolation() == UsdGeom.Tokens.constant:
        values = flattened(pv, time)
        if values is not None and len(values):
            colors = np.asarray(values[0], np.float32)
    return MeshData(world.astype(np.float32), tris.astype(np.uint32), normals,
                    uv[tris].astype(np.float32), colors, np.arange(len(tris)))
