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

// Any tangent pair spanning the plane, for surfaces without usable UVs.
void arbitraryFrame(const Vec3d& n, Vec3d& t, Vec3d& b) {
  const Vec3d a = std::abs(n.x) > 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0};
  t = normalize(cross(a, n));
  b = cross(n, t);
}

// dP/du, dP/dv from the derivatives of P and (u, v) along two surface
// parameters a, b: [dP/da dP/db] = [dP/du dP/dv] J, J = d(u,v)/d(a,b).
bool uvTangents(const Vec3d& dpda, const Vec3d& dpdb, const Vec2d& duvda, const Vec2d& duvdb,
                Vec3d& dpdu, Vec3d& dpdv) {
  const double det = duvda.x * duvdb.y - duvdb.x * duvda.y;
  if (!(std::abs(det) > 1e-30)) return false;
  const double inv = 1.0 / det;
  dpdu = (dpda * duvdb.y - dpdb * duvda.y) * inv;
  dpdv = (dpdb * duvda.x - dpda * duvdb.x) * inv;
  return length(cross(dpdu, dpdv)) > 0;
}

void triangleHit(const Mesh& m, size_t tri, double b1, double b2, SurfaceInteraction& si) {
  const double b0 = 1.0 - b1 - b2;
  const Vec3d p0 = vertex(m, tri, 0), p1 = vertex(m, tri, 1), p2 = vertex(m, tri, 2);
  si.p = p0 * b0 + p1 * b1 + p2 * b2;
  si.ng = normalize(cross(p1 - p0, p2 - p0));
  si.ns = si.ng;
  if (!m.normals.empty()) {
    const Vec3d n = normalize(corner3(m.normals, tri, 0) * b0 + corner3(m.normals, tri, 1) * b1 +
                              corner3(m.normals, tri, 2) * b2);
    if (dot(n, n) > 0) si.ns = n;
  }
  if (!m.uvs.empty()) {
    const Vec2d t0 = corner2(m.uvs, tri, 0), t1 = corner2(m.uvs, tri, 1),
                t2 = corner2(m.uvs, tri, 2);
    si.uv = t0 * b0 + t1 * b1 + t2 * b2;
    si.hasUV = uvTangents(p1 - p0, p2 - p0, t1 - t0, t2 - t0, si.dpdu, si.dpdv);
  }
  if (m.colors.size() == m.triangleCount() * 9 && !m.colors.empty()) {
    const Vec3d c = corner3(m.colors, tri, 0) * b0 + corner3(m.colors, tri, 1) * b1 +
                    corner3(m.colors, tri, 2) * b2;
    si.displayColor = Rgb(c);
    si.hasDisplayColor = true;
  }
}

// The limit surface at face parameters (u, v), by Embree's own evaluation.
void subdivisionHit(const Mesh& m, RTCGeometry g, unsigned face, float u, float v,
                    SurfaceInteraction& si) {
  float P[3], dPdu[3], dPdv[3];
  rtcInterpolate1(g, face, u, v, RTC_BUFFER_TYPE_VERTEX, 0, P, dPdu, dPdv, 3);
  const Vec3d da{dPdu[0], dPdu[1], dPdu[2]}, db{dPdv[0], dPdv[1], dPdv[2]};
  si.p = {P[0], P[1], P[2]};
  si.ng = normalize(cross(da, db));
  si.ns = si.ng;
  if (!m.uvIndices.empty()) {
    float st[2], dsda[2], dsdb[2];
    rtcInterpolate1(g, face, u, v, RTC_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0, st, dsda, dsdb, 2);
    si.uv = {st[0], st[1]};
    si.hasUV = uvTangents(da, db, {dsda[0], dsda[1]}, {dsdb[0], dsdb[1]}, si.dpdu, si.dpdv);
  }
}

}  // namespace

SurfaceInteraction makeInteraction(const Scene& scene, const Accel& accel, const RTCRayHit& rh,
                                   const Vec3d& rayDir) {
  SurfaceInteraction si;
  accel.resolve(rh.hit.geomID, rh.hit.instID[0], si.mesh, si.instance);
  const Mesh& m = scene.meshes[size_t(si.mesh)];
  si.triangle = int(rh.hit.primID);
  if (m.subdivision())
    subdivisionHit(m, accel.geometry(si.mesh), rh.hit.primID, rh.hit.u, rh.hit.v, si);
  else
    triangleHit(m, rh.hit.primID, rh.hit.u, rh.hit.v, si);
  if (!si.hasDisplayColor && !m.colors.empty() &&
      (m.colors.size() == 3 || m.colors.size() == m.primitiveCount() * 3)) {
    const float* c = &m.colors[m.colors.size() == 3 ? 0 : size_t(si.triangle) * 3];
    si.displayColor = {c[0], c[1], c[2]};
    si.hasDisplayColor = true;
  }
  if (si.instance >= 0) {  // the prototype's space to the world
    const Instance& inst = scene.instances[size_t(si.instance)];
    si.p = inst.toWorld.point(si.p);
    si.ng = inst.normal(si.ng);
    si.ns = inst.normal(si.ns);
    si.dpdu = inst.toWorld.vector(si.dpdu);
    si.dpdv = inst.toWorld.vector(si.dpdv);
  }
  si.wo = -rayDir;
  // The outward side is the authored normals' (the winding's without them,
  // as USD's orientation sets it): glass is entered there (section 6).
  si.frontFacing = dot(si.ns, si.wo) >= 0;
  if (dot(si.ng, si.wo) < 0) si.ng = -si.ng;  // surfaces are two-sided
  if (dot(si.ns, si.ng) < 0) si.ns = -si.ns;
  if (!si.hasUV) arbitraryFrame(si.ns, si.dpdu, si.dpdv);
  return si;
}

}  // namespace furrow
