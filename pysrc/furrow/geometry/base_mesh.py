"""The base mesh seen from UV space: per triangle, the affine maps between
UV and world, the displacement direction and the UV-to-world scale.

A height w (UV units) at UV point X of triangle t is the world point
P_t(X) + w s_t n_t(X): P_t the triangle's affine UV -> world map, s_t =
sqrt(|dP/du x dP/dv|), n_t the unit face normal (right-hand winding; turned
to agree with authored normals) or, when the mesh has normals, the
normalised interpolated corner normal (continuous across shared edges of a
smooth mesh). Triangles whose UVs have no area cannot carry grooves and are
passed through unchanged.
"""
import numpy as np


class BaseMesh:
    def __init__(self, mesh):
        pts = np.asarray(mesh.points, dtype=np.float64)
        idx = np.asarray(mesh.indices, dtype=np.int64).reshape(-1, 3)
        self.indices = idx
        self.points = pts
        self.world = pts[idx]                                   # (T, 3, 3)
        self.uv = np.asarray(mesh.uvs, dtype=np.float64).reshape(-1, 3, 2)
        normals = np.asarray(mesh.normals, dtype=np.float64)
        self.normals = normals.reshape(-1, 3, 3) if normals.size else None
        P0, P1, P2 = self.world[:, 0], self.world[:, 1], self.world[:, 2]
        self.E1, self.E2 = P1 - P0, P2 - P0
        d1 = self.uv[:, 1] - self.uv[:, 0]
        d2 = self.uv[:, 2] - self.uv[:, 0]
        det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        face = np.cross(self.E1, self.E2)
        area = np.linalg.norm(face, axis=1)
        self.valid = (np.abs(det) > 1e-300) & (area > 0)
        safe = np.where(self.valid, det, 1.0)
        # barycentric (l1, l2) = inv @ (X - uv0), inv = [d1 d2]^-1
        self.inv = np.stack([np.stack([d2[:, 1], -d2[:, 0]], -1),
                             np.stack([-d1[:, 1], d1[:, 0]], -1)], 1) / safe[:, None, None]
        # dP/du, dP/dv = [E1 E2] @ inv
        self.dpdu = self.E1 * self.inv[:, 0, 0, None] + self.E2 * self.inv[:, 1, 0, None]
        self.dpdv = self.E1 * self.inv[:, 0, 1, None] + self.E2 * self.inv[:, 1, 1, None]
        self.scale = np.sqrt(np.linalg.norm(np.cross(self.dpdu, self.dpdv), axis=1))
        n = face / np.where(area > 0, area, 1.0)[:, None]
        if self.normals is not None:
            flip = np.einsum("ij,ij->i", self.normals.sum(axis=1), n) < 0
            n[flip] = -n[flip]
        self.face_normal = n
        self.group = self._coplanar_groups()

    def _coplanar_groups(self):
        """Group id per triangle: triangles with one common affine UV -> world
        map (a planar mesh with affine UVs) share a group, and their cells may
        merge across the triangles' edges. With authored normals (interpolated
        displacement directions) every triangle is its own group."""
        n = len(self.indices)
        if self.normals is not None or n == 0:
            return np.arange(n)
        origin = self.world[:, 0] - self.dpdu * self.uv[:, 0, :1] - self.dpdv * self.uv[:, 0, 1:]
        maps = np.concatenate([origin, self.dpdu, self.dpdv, self.face_normal], axis=1)
        scale = max(1e-300, float(np.abs(maps).max()))
        keys = np.round(maps / scale, 9)
        keys[~self.valid] = np.nan
        _, group = np.unique(keys, axis=0, return_inverse=True)
        group = group.reshape(-1)
        group[~self.valid] = -1 - np.arange(int((~self.valid).sum()))
        return group

    def __len__(self):
        return len(self.indices)

    def barycentric(self, tri, uv):
        """(l0, l1, l2) weights (m, 3) of UV points uv (m, 2) in triangles tri (m,)."""
        d = uv - self.uv[tri, 0]
        inv = self.inv[tri]
        l1 = inv[:, 0, 0] * d[:, 0] + inv[:, 0, 1] * d[:, 1]
        l2 = inv[:, 1, 0] * d[:, 0] + inv[:, 1, 1] * d[:, 1]
        return np.stack([1.0 - l1 - l2, l1, l2], -1)

    def direction(self, tri, lam):
        """Unit displacement direction at barycentric lam (m, 3) of tri (m,)."""
        if self.normals is None:
            return self.face_normal[tri]
        n = np.einsum("mi,mij->mj", lam, self.normals[tri])
        norm = np.linalg.norm(n, axis=1)
        bad = norm <= 0
        n = n / np.where(bad, 1.0, norm)[:, None]
        n[bad] = self.face_normal[tri][bad]
        flip = np.einsum("ij,ij->i", n, self.face_normal[tri]) < 0
        n[flip] = -n[flip]
        return n

    def lift(self, tri, uv, height):
        """World points (m, 3) at UV uv (m, 2) of tri (m,), raised by height (m,)."""
        lam = self.barycentric(tri, uv)
        base = np.einsum("mi,mij->mj", lam, self.world[tri])
        return base + (height * self.scale[tri])[:, None] * self.direction(tri, lam)

    def world_normals(self, tri, uv, n_tex):
        """Shading normals (m, 3): texture-space normals n_tex (m, 3) through
        the frame M = [dP/du, dP/dv, s n] at each point (normals go by M^-T),
        as the grooves method shades facets."""
        lam = self.barycentric(tri, uv)
        M = np.stack([self.dpdu[tri], self.dpdv[tri],
                      self.direction(tri, lam) * self.scale[tri][:, None]], -1)
        n = np.linalg.solve(np.transpose(M, (0, 2, 1)), n_tex[:, :, None])[:, :, 0]
        return n / np.linalg.norm(n, axis=1, keepdims=True)
