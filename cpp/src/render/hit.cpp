#include "render/hit.h"

namespace furrow {
namespace {

Vec3d corner3(const std::vector<float>& a, size_t tri, int c) {
  const float* f = &a[tri * 9 + size_t(c) * 3];
  return {f[0], f[1], f[2]};
}
Vec2d corner2(const std::vector<float>& a, size_t tri, int c) {
  const float* f = &a[tri * 6 + size_t(c) * 2];
  return {f[0], f[1]};
}
Vec3d vertex(const Mesh& m, size_t tri, int c) {
  const float* f = &m.points[size_t(m.indices[tri * 3 + size_t(c)]) * 3];
  return {f[0], f[1], f[2]};
}

// Any tangent pair spanning the plane, for triangles without usable UVs.
void arbitraryFrame(const Vec3d& n, Vec3d& t, Vec3d& b) {
  const Vec3d a = std::abs(n.x) > 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0};
  t = normalize(cross(a, n));
  b = cross(n, t);
}

}  // namespace

SurfaceInteraction makeInteraction(const Scene& scene, const RTCRayHit& rh, const Vec3d& rayDir) {
  SurfaceInteraction si;
  const Mesh& m = scene.meshes[rh.hit.geomID];
  const size_t tri = rh.hit.primID;
  const double b1 = rh.hit.u, b2 = rh.hit.v, b0 = 1.0 - b1 - b2;
  si.mesh = int(rh.hit.geomID);
  si.triangle = int(tri);
  const Vec3d p0 = vertex(m, tri, 0), p1 = vertex(m, tri, 1), p2 = vertex(m, tri, 2);
  si.p = p0 * b0 + p1 * b1 + p2 * b2;
  si.wo = -rayDir;
  si.ng = normalize(cross(p1 - p0, p2 - p0));
  if (dot(si.ng, si.wo) < 0) si.ng = -si.ng;  // surfaces are two-sided
  si.ns = si.ng;
  if (!m.normals.empty()) {
    Vec3d n = normalize(corner3(m.normals, tri, 0) * b0 + corner3(m.normals, tri, 1) * b1 +
                        corner3(m.normals, tri, 2) * b2);
    if (dot(n, n) > 0) si.ns = dot(n, si.ng) < 0 ? -n : n;
  }
  if (!m.uvs.empty()) {
    const Vec2d t0 = corner2(m.uvs, tri, 0), t1 = corner2(m.uvs, tri, 1),
                t2 = corner2(m.uvs, tri, 2);
    si.uv = t0 * b0 + t1 * b1 + t2 * b2;
    const Vec2d d02 = t0 - t2, d12 = t1 - t2;
    const Vec3d dp02 = p0 - p2, dp12 = p1 - p2;
    const double det = d02.x * d12.y - d02.y * d12.x;
    if (std::abs(det) > 1e-30) {
      const double inv = 1.0 / det;
      si.dpdu = (dp02 * d12.y - dp12 * d02.y) * inv;
      si.dpdv = (dp12 * d02.x - dp02 * d12.x) * inv;
      si.hasUV = length(cross(si.dpdu, si.dpdv)) > 0;
    }
  }
  if (!si.hasUV) arbitraryFrame(si.ns, si.dpdu, si.dpdv);
  return si;
}

}  // namespace furrow
